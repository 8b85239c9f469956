//! A near-constant target (`tolerance`): each targeted GIM element may vary by at most
//! `X · max|M̄|` over the joint space instead of not at all.
//!
//! An element's variation is bounded by the sum of the magnitudes of its non-constant Fourier
//! coefficients, `|M_ij(q) − M̄_ij| ≤ Σₖ |c_k|`, each `c_k = a_kᵀ π` linear in the parameters
//! (the rows of [`crate::analysis::invariance_system`]). The budget `X · max|M̄|` (of the
//! original arm: the redesign's own mean is larger, so this is conservative) is split among an
//! element's coefficients, `|c_k| ≤ t_k` with `Σₖ t_k = X · max|M̄|` — two half-spaces per
//! coefficient, which the design solver takes as inequalities across links
//! ([`crate::design::DesignProblem::inequalities`]). A fixed split is a sufficient condition
//! (a convex inner approximation of the L1 ball). The first split follows the original arm's
//! coefficients; it is improved over [`ROUNDS`] solves, each giving every coefficient a share
//! in proportion to its size in the previous design (or, when the first solve finds none,
//! once at its nearest realizable point; plus a floor) and scaling the budget by the ratio of the tolerance to the
//! variation the previous design achieved; the lightest verified design is kept. The verification bounds
//! the variation from the design's own exact coefficients against X.

use super::request::Scope;
use super::{rows, SimplifyRequest};
use crate::{Result, Robot};
use nalgebra::{DMatrix, DVector};

/// Solves of a near-constant target, each with the budget split and scaled anew.
pub(super) const ROUNDS: usize = 6;

/// The most Fourier coefficients a near-constant target may bound: each is two inequalities
/// the solver projects onto in every cycle (cost ∝ coefficients × parameters × cycles), so
/// the PUMA 560 (1820) and the UR5 (765) run in seconds, while a whole 7-joint arm (the
/// Panda: 20 807) would take minutes and is refused up front.
pub const MAX_NEAR_CONSTANT_COEFFICIENTS: usize = 4000;

/// The solver's cycle cap for a near-constant target (each cycle also projects onto every
/// coefficient bound).
pub(super) const NEAR_MAX_CYCLES: usize = 20_000;

/// The coefficient rows of the targeted elements and the variation budget.
pub(super) struct NearConstant {
    /// One matrix per element: its non-constant coefficients as rows (10 columns per link).
    groups: Vec<DMatrix<f64>>,
    /// The factor on the budget: the split is conservative and the redesign's own `max|M̄|`
    /// differs from the original's, so after each verified design the budget is scaled by
    /// the ratio of the tolerance to the variation achieved (a little less).
    inflation: f64,
    tolerance: f64,
    /// `max|M̄|` of the original arm.
    scale: f64,
}

impl NearConstant {
    /// `mean`: the original arm's mean GIM (its exact constant coefficients).
    pub(super) fn new(
        work: &Robot,
        request: &SimplifyRequest,
        scope: &Scope,
        tolerance: f64,
        mean: &DMatrix<f64>,
    ) -> Result<Self> {
        let groups = rows::coefficient_rows(work, request.target, scope)?;
        let count: usize = groups.iter().map(|g| g.nrows()).sum();
        if count > MAX_NEAR_CONSTANT_COEFFICIENTS {
            return Err(crate::Error::TooLarge {
                what: format!("the near-constant target of {}: its Fourier coefficients", work.name()),
                size: count as u64,
                limit: MAX_NEAR_CONSTANT_COEFFICIENTS as u64,
                unit: "coefficients",
                hint: Some("target fewer elements: --joints, --elements or --lump".into()),
            });
        }
        Ok(NearConstant { groups, inflation: 1.0, tolerance, scale: scope.scale(mean) })
    }

    /// After a design whose exact variation is `achieved`: scale the budget towards the
    /// tolerance (by `0.97 · X / achieved`, within [1/20, 20] in all).
    pub(super) fn rescale(&mut self, achieved: f64) {
        if achieved > 0.0 && achieved.is_finite() {
            self.inflation = (self.inflation * 0.97 * self.tolerance / achieved).clamp(0.05, 20.0);
        }
    }

    /// The variation budget `X · max|M̄|` of the original arm, scaled (kg·m²).
    fn budget(&self) -> f64 {
        self.tolerance * self.scale * self.inflation
    }

    /// After a solve that found nothing: the tolerance is relative to the design's own
    /// `max|M̄|`, which the added material raises; take the budget at the scale `scale` of the
    /// nearest realizable point (when larger).
    pub(super) fn at_scale(&mut self, scale: f64) {
        if scale.is_finite() && scale > 0.0 {
            self.inflation = self.inflation.max(0.97 * scale / self.scale).min(20.0);
        }
    }

    /// `±a_kᵀπ ≤ w_k · budget` for every coefficient.
    pub(super) fn inequalities(&self, weights: &[Vec<f64>]) -> Vec<(DVector<f64>, f64)> {
        let mut out = Vec::new();
        for (g, w) in self.groups.iter().zip(weights) {
            for (k, wk) in w.iter().enumerate() {
                let row: DVector<f64> = g.row(k).transpose();
                let t = wk * self.budget();
                out.push((row.clone(), t));
                out.push((-row, t));
            }
        }
        out
    }

    /// Shares in proportion to each coefficient's magnitude at `pi`, with a floor of a tenth
    /// of the equal share (so that a coefficient that vanished may still move).
    pub(super) fn reweighted(&self, pi: &DVector<f64>) -> Vec<Vec<f64>> {
        self.groups
            .iter()
            .map(|g| {
                let n = g.nrows().max(1) as f64;
                let c: Vec<f64> = (g * pi).iter().map(|x| x.abs() / self.budget() + 0.1 / n).collect();
                let total: f64 = c.iter().sum();
                c.iter().map(|x| x / total).collect()
            })
            .collect()
    }
}

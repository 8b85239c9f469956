//! Nearest realizable parameters satisfying linear targets: Dykstra's alternating projections.
//!
//! # Problem
//!
//! Given the stacked standard parameters π₀ ∈ R¹⁰ⁿ of n links (see [`crate::model::LinkParameters`]),
//! linear targets `A π = b` and per-link [`LinkOptions`], find
//!
//! ```text
//! π* = argmin Σₖ ‖Xₖ(π) − Xₖ(π₀)‖²_F   subject to   A π = b,   πₖ ∈ Kₖ for every link k
//! ```
//!
//! where Kₖ is the link's convex set: realizable with a margin (`Jₖ − Eₖ ⪰ 0`, [`Margin`]),
//! optionally only gaining material (`Jₖ − J₀ₖ ⪰ 0`), mass-centre box, mass-centre ellipsoid
//! (as an inscribed polytope, conservative by the factor [`ComEllipsoid::INSCRIBED_RADIUS`]),
//! maximum added mass and the envelope of the added material (half-spaces), and chosen parameters held
//! fixed (extra rows of the affine set).
//!
//! # Metric
//!
//! The map π ↦ J is linear and invertible, so the problem can be posed on pseudo-inertias.
//! Each link is scaled by a congruence, `Xₖ = (wₖ / mₖ) Sₖ Jₖ Sₖ` with
//! `Sₖ = diag(1/ℓₖ, 1/ℓₖ, 1/ℓₖ, 1)` ([`LinkScale`] mₖ, ℓₖ and [`LinkOptions::weight`] wₖ):
//! every entry of Xₖ is then dimensionless and O(1) for a link of mass mₖ and size ℓₖ, and a
//! congruence maps the PSD cone onto itself, so `Jₖ − Eₖ ⪰ 0 ⇔ Xₖ − Eₖˣ ⪰ 0` with the scaled
//! floor `Eₖˣ = (wₖ/mₖ) Sₖ Eₖ Sₖ`. The cost is the Frobenius distance of the Xₖ; in the
//! parameters it is the quadratic form `(π − π₀)ᵀ QᵀQ (π − π₀)` with Q the (block-diagonal)
//! linear map π ↦ x, where x stacks the upper triangle of each Xₖ with off-diagonals times √2
//! (so that `‖x‖₂ = ‖X‖_F`). In these coordinates
//!
//! * the projection onto a PSD set is exact and cheap: eigenvalue clipping of a 4x4
//!   symmetric matrix ([`super::project_psd`]; exact because the Frobenius norm is
//!   unitarily invariant);
//! * the projection onto the affine set is exact: `x ↦ x − V Vᵀ (x − x_p)` with V an
//!   orthonormal basis of the row space of the scaled, row-normalized constraint matrix and
//!   x_p its minimum-norm solution, both from one SVD ([`crate::linalg::svd`], pure Rust) done up front;
//! * half-space projections are closed-form.
//!
//! Arbitrary per-parameter weights (a diagonal metric on π) would make eigenvalue clipping no
//! longer the projection; the per-link congruence scaling is the freedom that keeps every
//! projection exact.
//!
//! # Method
//!
//! Dykstra's cyclic projection algorithm (Boyle & Dykstra 1986; Bauschke & Borwein 1994) for
//! the projection of x₀ onto the intersection of the affine set and every per-link set. One
//! cycle projects onto each per-link set in turn (each with its Dykstra increment, the
//! running normal-cone vector), then onto the affine set (no increment needed: the increment
//! of an affine set lies in its normal space and is annihilated by the projection). When the
//! intersection is non-empty the iterates converge to the projection x*, the nearest point.
//!
//! Stopping: after a cycle, the *gap* (how far the affine projection moved the point, i.e.
//! the distance from the per-link side to the affine set) and the movement of the per-link
//! projections are both below `tolerance · max(‖x₀‖, 1)`: converged. Also converged, checked
//! every `stall_window` cycles: the gap and every link's constraint violation are within the
//! tolerance and the distance from x₀ exceeds the weak-duality lower bound √(2D) (below) by
//! at most the tolerance — a certificate that the point is feasible and nearest, which ends
//! runs whose per-link projections keep trading rounding-level steps (a limit cycle between
//! one link's sets). The run is declared infeasible-looking when
//!
//! * over `stall_window` cycles the gap, above the tolerance, shrinks by less than the factor
//!   `stall_ratio` while Dykstra's dual objective (which it ascends monotonically; bounded by the optimum when the
//!   sets meet) keeps growing by about gap² per cycle: the two sides have stopped approaching
//!   (a positive distance between the sets) — unless some set's Dykstra increment shrinks at
//!   a rate that spends it within the cycle cap: a constraint active early in the run is then
//!   being unwound, which holds the iterate still with a constant gap until the increment is
//!   spent (plateaus of hundreds of cycles are common among the many faces of a
//!   [`ComEllipsoid`] polytope); or
//! * the gap decays sublinearly — its decay rate per cycle, measured over doubling segments
//!   of cycles, falls by more than 1.5x from one segment to the next — and at the current rate
//!   the tolerance would not be reached within the cycle cap. Dykstra converges linearly when
//!   the sets meet in a strictly feasible point; a power-law gap is the signature of sets that
//!   meet only where some link is degenerate (as the PUMA 560 wrist for a constant GIM), which
//!   with a positive margin means they do not meet.
//!
//! Both are evidence, not proof (a feasible problem with a long slow transient would look the
//! same); the per-link report makes the situation visible. Otherwise the cycle cap ends the
//! run.
//!
//! Polish and report: the final point is projected onto the affine set once more and
//! reported as `pi` with its residual ‖Aπ − b‖ and every link's margin eigenvalue; the
//! per-link side is projected exactly onto each Kₖ and reported as `pi_realizable` (every
//! link realizable, targets possibly violated) with its residual. To make the polished point
//! satisfy the margin and bounds exactly despite the final affine step, the solver works
//! with a guard band: floors raised by `4 · tolerance · max(‖x₀‖, 1)` (scaled units) and
//! half-spaces tightened by as much. The gain-only cone has no guard (that would add a tiny
//! full-rank body to every link), so its margin can be −tolerance-sized.
//!
//! Certificates and evidence: the dual objective D gives `distance_lower_bound` = √(2D), a
//! weak-duality bound no feasible design can beat (equal to the distance found, to the
//! tolerance, when converged). Per link ([`LinkReport`]): the margin eigenvalue and the
//! largest violation of its constraints where the targets are met (`pi`), the distance to
//! the realizable point, the constraints active there, and `forced_degenerate` — the run
//! failed, and meeting the targets leaves the link short of its margin floor by more than
//! half the margin while it sits on that floor at the realizable point.
//!
//! Cost per cycle: one 4x4 symmetric eigensolve (or a Cholesky test, when the point is
//! inside) per per-link set and two products with the N × rank basis V; measured cycle
//! counts and times are in docs/design.md.
//!
//! # Files
//!
//! [`options`]: the problem and its per-link options, checked; `sets`: the scaled
//! coordinates, the per-link convex sets and the affine set, and the per-link report;
//! `dykstra`: one Dykstra cycle and the run; `stopping`: the stopping rules, one function
//! each (converged, certified, stalled, unwinding, sublinear).

mod dykstra;
pub mod options;
mod sets;
mod stopping;

pub use options::{ComEllipsoid, DesignProblem, LinkOptions, LinkScale, Margin, SolverOptions, MAX_WEIGHT, MIN_WEIGHT};

use super::pseudo_inertia::LinkParameters;
use crate::Result;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use sets::Setup;
use std::fmt;

type V10 = SVector<f64, 10>;
type M10 = SMatrix<f64, 10, 10>;

/// Default relative margin ε of [`Margin::Relative`]: every eigenvalue of the scaled
/// pseudo-inertia at least 10⁻⁶ (a condition number up to ~10⁶ is still "not degenerate").
pub const DEFAULT_MARGIN: f64 = 1e-6;

/// How the run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Targets met to rounding and every link realizable with its margin and bounds.
    Converged,
    /// The linear targets (with the fixed parameters) have no solution at all; `pi` is the
    /// least-squares compromise nearest the original.
    InconsistentConstraints,
    /// The distance between the target set and the realizable set stopped shrinking above the
    /// tolerance, or shrinks only sublinearly and would not reach it within the cycle cap: no
    /// realizable design (with the margins) meets the targets — evidence, see the per-link
    /// reports.
    Infeasible,
    /// The cycle cap was reached before convergence or a stall was seen.
    IterationLimit,
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Status::Converged => "converged",
            Status::InconsistentConstraints => "inconsistent linear constraints",
            Status::Infeasible => "infeasible (the target and realizable sets do not meet)",
            Status::IterationLimit => "iteration limit reached",
        })
    }
}

/// Size of `A π − b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual {
    /// ‖A π − b‖₂.
    pub absolute: f64,
    /// ‖A π − b‖₂ / (‖A‖_F ‖π‖₂ + ‖b‖₂): relative to the size of the problem (0 when that
    /// is zero).
    pub relative: f64,
}

/// A per-link constraint of the solver, as named in reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Constraint {
    /// `J − E ⪰ 0`.
    Margin,
    /// `J − J₀ ⪰ 0`.
    GainOnly,
    /// Mass centre on a face of its box: axis (0 = x), upper face or not.
    ComBox {
        /// 0, 1, 2 for x, y, z.
        axis: usize,
        /// True for the upper bound.
        upper: bool,
    },
    /// Mass centre on the boundary of the polytope inscribed in its [`ComEllipsoid`] (listed
    /// once however many of the polytope's faces hold it).
    ComEllipsoid,
    /// `m − m₀ ≤ Δ`.
    MaxAddedMass,
    /// `tr((J − J₀) Q_E) ≥ 0`: the added material inside the link's envelope.
    Envelope,
}

impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Constraint::Margin => f.write_str("realizability margin"),
            Constraint::GainOnly => f.write_str("only-add-material"),
            Constraint::ComBox { axis, upper } => {
                write!(f, "mass-centre box ({} {})", ["x", "y", "z"][*axis], if *upper { "upper" } else { "lower" })
            }
            Constraint::ComEllipsoid => f.write_str("mass-centre ellipsoid"),
            Constraint::MaxAddedMass => f.write_str("maximum added mass"),
            Constraint::Envelope => f.write_str("envelope of the added material"),
        }
    }
}

/// The state of one link at the end of a solve (scaled units: X = (w/m_s) S J S).
#[derive(Clone, Debug, PartialEq)]
pub struct LinkReport {
    /// Link name.
    pub name: String,
    /// Smallest eigenvalue of `X − Eˣ` at `pi` (≥ 0: realizable with its margin).
    pub margin: f64,
    /// The same at `pi_realizable`.
    pub realizable_margin: f64,
    /// Smallest eigenvalue of `X − X₀` at `pi` (gain-only links).
    pub gain_margin: Option<f64>,
    /// Largest violation of a half-space bound at `pi` (0 when all hold).
    pub bound_violation: f64,
    /// Largest violation of any of the link's constraints at `pi` (0 when all hold).
    pub violation: f64,
    /// Distance between the link's blocks of `pi` and `pi_realizable`.
    pub gap: f64,
    /// Constraints holding with equality (within the tolerance) at `pi_realizable`.
    pub active: Vec<Constraint>,
    /// The run did not converge, the target-meeting point `pi` leaves this link short of its
    /// margin floor by more than half the margin (or the tolerance when the margin is 0), and
    /// at the realizable point it sits on the margin: meeting the targets would make the link
    /// degenerate (or unphysical).
    pub forced_degenerate: bool,
}

/// The outcome of [`solve`]: the best point found, its quality and the infeasibility evidence.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// How the run ended.
    pub status: Status,
    /// The design: on the target set (to rounding), realizable when `status` is `Converged`.
    pub pi: DVector<f64>,
    /// The nearest point with every link in its set (realizable, within its bounds); equals
    /// `pi` to the tolerance when converged, otherwise the best realizable compromise.
    pub pi_realizable: DVector<f64>,
    /// Residual of `pi`.
    pub residual: Residual,
    /// Residual of `pi_realizable`.
    pub realizable_residual: Residual,
    /// Per-link state.
    pub links: Vec<LinkReport>,
    /// Dykstra cycles run.
    pub cycles: usize,
    /// Final gap between the per-link side and the target set (scaled units).
    pub gap: f64,
    /// The tolerance used, in scaled units (`tolerance · max(‖x₀‖, 1)`).
    pub tolerance: f64,
    /// Rank of the constraint rows (targets plus fixed parameters).
    pub rank: usize,
    /// Weighted distance from π₀ (the cost, scaled units).
    pub distance: f64,
    /// Weak-duality lower bound √(2D) from Dykstra's dual objective D: every design meeting
    /// the targets with every link in its (guard-banded) set is at least this far from π₀.
    /// Close to `distance` when converged (a certificate of optimality); growing without
    /// bound with the cycles when the sets do not meet.
    pub distance_lower_bound: f64,
    /// Largest violation of [`DesignProblem::inequalities`] at `pi` (scaled units; 0 when
    /// they hold or there are none).
    pub inequality_violation: f64,
}

impl Solution {
    /// Parameters of link k in `pi`.
    pub fn link(&self, k: usize) -> LinkParameters {
        block(&self.pi, k)
    }
    /// A design to use: converged, or stopped by the cycle cap with the targets and every
    /// link's constraints met to the tolerance (a feasible point whose optimality is not
    /// certified: the per-link projections kept trading steps below the stopping rules'
    /// reach, as with a gain-only link pressed against its envelope).
    pub fn usable(&self) -> bool {
        match self.status {
            Status::Converged => true,
            Status::IterationLimit => {
                self.gap <= self.tolerance
                    && self.inequality_violation <= PIN_FACTOR * self.tolerance
                    && self.links.iter().all(|l| l.violation <= PIN_FACTOR * self.tolerance)
            }
            _ => false,
        }
    }
    /// 0-based indices of the links reported as forced degenerate.
    pub fn forced_degenerate(&self) -> Vec<usize> {
        (0..self.links.len()).filter(|&k| self.links[k].forced_degenerate).collect()
    }
    /// 0-based indices of the links that block an unfinished design, whatever constraint
    /// blocks them: their `violation` at `pi` exceeds both the tolerance and 10⁻³ of the
    /// largest link's (a ranking that ignores the noise of an unfinished run). Empty when
    /// converged.
    pub fn blocking(&self) -> Vec<usize> {
        if self.status == Status::Converged {
            return vec![];
        }
        let worst = self.links.iter().map(|l| l.violation).fold(0.0, f64::max);
        let threshold = (PIN_FACTOR * self.tolerance).max(1e-3 * worst);
        (0..self.links.len()).filter(|&k| self.links[k].violation > threshold).collect()
    }
    /// A few lines for people: the status, the residuals and, when the design failed, which
    /// links block it and by which constraints.
    pub fn explain(&self) -> String {
        let mut s = format!(
            "{} after {} cycles: residual {:.2e} (relative {:.2e}), gap {:.2e}",
            self.status, self.cycles, self.residual.absolute, self.residual.relative, self.gap
        );
        if self.status != Status::Converged {
            for k in self.blocking() {
                let l = &self.links[k];
                let active: Vec<String> = l.active.iter().map(|c| c.to_string()).collect();
                s += &format!(
                    "\n  link {} ('{}'){}: violated by {:.2e} (scaled) where the targets are met, held by: {}",
                    k + 1,
                    l.name,
                    if l.forced_degenerate { " is forced degenerate" } else { " blocks the targets" },
                    l.violation,
                    if active.is_empty() { "-".into() } else { active.join(", ") }
                );
            }
        }
        s
    }
}

/// A constraint counts as active (and a gap as real) above this many tolerances.
pub(super) const PIN_FACTOR: f64 = 100.0;

/// Find the nearest realizable parameters meeting the targets (see the module documentation
/// for the method, metric and stopping rules).
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] when `a`, `b`, `pi0` and `links` do not fit together,
/// [`crate::Error::NonFinite`] for NaN or infinite data, [`crate::Error::InvalidOption`] for meaningless
/// options (non-positive scales or weights, a negative margin, an empty box, ...), naming
/// the link and the field in `what`.
///
/// ```
/// use denoc::design::{robot_parameters, solve, DesignProblem, SolverOptions, Status};
/// use nalgebra::{DMatrix, DVector};
/// // Planar 2R: put link 2's mass centre on its joint axis (h_x = h_y = 0), nothing else.
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let pi0 = robot_parameters(&robot);
/// let mut a = DMatrix::zeros(2, 20);
/// a[(0, 11)] = 1.0; // link 2, h_x
/// a[(1, 12)] = 1.0; // link 2, h_y
/// let problem = DesignProblem::new(a, DVector::zeros(2), pi0).unwrap();
/// let sol = solve(&problem, &SolverOptions::default()).unwrap();
/// assert_eq!(sol.status, Status::Converged);
/// assert!(sol.link(1)[1].abs() < 1e-12 && sol.links[1].margin >= 0.0);
/// ```
pub fn solve(problem: &DesignProblem, options: &SolverOptions) -> Result<Solution> {
    let setup = Setup::new(problem, options)?;
    Ok(setup.run(problem, options))
}

/// Parameters of link k in a stacked vector.
fn block(v: &DVector<f64>, k: usize) -> LinkParameters {
    let mut p = [0.0; 10];
    p.copy_from_slice(&v.as_slice()[10 * k..10 * k + 10]);
    p
}

/// ‖A π − b‖ and its size relative to the problem, `‖A‖_F ‖π‖ + ‖b‖`.
pub(crate) fn residual(a: &DMatrix<f64>, b: &DVector<f64>, pi: &DVector<f64>) -> Residual {
    if a.nrows() == 0 {
        return Residual { absolute: 0.0, relative: 0.0 };
    }
    let absolute = (a * pi - b).norm();
    let scale = a.norm() * pi.norm() + b.norm();
    Residual { absolute, relative: if scale > 0.0 { absolute / scale } else { 0.0 } }
}

/// The name of stacked parameter `index` (10 per link), for messages: `h2x`, `IO3zz`
/// ([`crate::model::StandardParameter::name`]).
pub fn parameter_label(index: usize) -> String {
    crate::model::StandardParameter::ALL[index % 10].name(index / 10 + 1)
}

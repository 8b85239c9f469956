//! The built-in verification of a design (module documentation of [`super`], step 4), and
//! the configuration sampling and geometry it and the reasons use.

use super::request::{GimTarget, Scope, SimplifyTarget};
use super::{MAX_CORIOLIS, MAX_GRAVITY, MAX_VARIATION};
use crate::analysis;
use crate::dynamics::{self, Workspace};
use crate::model::Severity;

use crate::model::sampling::{ConfigurationSampler, JointSpace};
use crate::{Result, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Outcome of the built-in verification of a design.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verification {
    /// Random configurations used.
    pub samples: usize,
    /// Largest `|M(q)_ij − M̄_ij|` of the targeted elements over the samples, relative to
    /// `max|M̄|` (M̄ the mean); 0 without a GIM target.
    pub max_variation: f64,
    /// The same over the whole joint space, bounded from the new arm's exact Fourier
    /// coefficients ([`crate::analysis::exact_bounds`]).
    pub exact_variation: f64,
    /// Largest `|C(q, θ̇)_ij|` over the targeted joints relative to `max|M̄| · max|θ̇|`, at
    /// random rates of those joints; 0 without a GIM target and for an element target (which
    /// does not imply vanishing Coriolis terms).
    pub max_coriolis: f64,
    /// For `decoupled`: the largest targeted off-diagonal entry of M̄ relative to its smallest
    /// diagonal one (the exact constant coefficients).
    pub max_off_diagonal: f64,
    /// For `balanced`: the largest targeted gravity torque over the samples relative to
    /// `|g| · total mass · L`; 0 otherwise.
    pub max_gravity: f64,
    /// The same, bounded from the exact coefficients.
    pub exact_gravity: f64,
    /// Validation problems of the new model (errors and warnings), as `denoc check` words them.
    pub problems: Vec<String>,
    /// The GIM variation accepted: [`MAX_VARIATION`], or the tolerance of a near-constant
    /// target (whose Coriolis terms are then not required to vanish).
    pub tolerance: f64,
    /// All checks within the tolerance, [`MAX_CORIOLIS`] (constant targets), [`MAX_GRAVITY`]
    /// and no problem.
    pub passed: bool,
}

/// The built-in verification of a design for the whole arm (module documentation, step 4).
///
/// # Errors
/// Kernel errors (none on a valid model); [`crate::Error::TooLarge`] for an arm too large
/// for the exact coefficient grids.
///
/// ```
/// use denoc::design::{verify, SimplifyTarget};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let v = verify(&robot, SimplifyTarget::CONSTANT, 100, 1).unwrap();
/// assert!(!v.passed && v.max_variation > 0.1); // the original arm's GIM varies
/// assert!(v.exact_variation >= v.max_variation); // the exact bound covers every sample
/// ```
pub fn verify(robot: &Robot, target: SimplifyTarget, samples: usize, seed: u64) -> Result<Verification> {
    let joints: Vec<usize> = (0..robot.dof()).collect();
    let exact = analysis::exact_bounds(robot)?;
    verify_with(robot, &exact, target, &Scope::new(robot, &joints, None)?, samples, seed, None)
}

/// [`verify`] for what a partial target covers, with the arm's exact bounds computed by the
/// caller (who needs them too).
pub(super) fn verify_with(
    robot: &Robot,
    exact: &analysis::ExactBounds,
    target: SimplifyTarget,
    scope: &Scope,
    samples: usize,
    seed: u64,
    tolerance: Option<f64>,
) -> Result<Verification> {
    let n = robot.dof();
    let mean = &exact.gim_mean;
    let (joints, pairs) = (&scope.joints, &scope.pairs);
    let scale = scope.scale(mean);
    let gim_target = target.gim != GimTarget::Any;
    let weight_scale = robot.gravity().norm() * robot.total_mass() * crate::design::arm_length_scale(robot);
    let relative_gravity = |g: f64| if weight_scale > 0.0 { g / weight_scale } else { g };
    let mut sampler = ConfigurationSampler::new(robot, JointSpace::FullTurn, seed ^ 0x5eed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed ^ 0x1);
    let mut ws = Workspace::new(robot);
    let (mut max_variation, mut max_coriolis, mut max_gravity) = (0.0f64, 0.0f64, 0.0f64);
    for s in 0..samples {
        let q = sampler.next().unwrap_or_default();
        if gim_target {
            let m = dynamics::gim(robot, &mut ws, &q)?.to_dmatrix();
            for &(i, j) in pairs {
                max_variation = max_variation.max((m[(i, j)] - mean[(i, j)]).abs() / scale);
            }
            if s % 5 == 0 && !scope.elements {
                let mut qd = vec![0.0f64; n];
                for &j in joints {
                    qd[j] = rng.gen_range(-1.0..1.0);
                }
                let qd_max = qd.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                let c = dynamics::coriolis(robot, &mut ws, &q, &qd)?.to_dmatrix();
                if qd_max > 0.0 {
                    for &(i, j) in pairs {
                        max_coriolis = max_coriolis.max(c[(i, j)].abs() / (scale * qd_max));
                    }
                }
            }
        }
        if target.balanced {
            let g = dynamics::gravity(robot, &mut ws, &q)?;
            for &j in joints {
                max_gravity = max_gravity.max(relative_gravity(g[j].abs()));
            }
        }
    }
    let exact_variation = if gim_target {
        pairs.iter().map(|&(i, j)| exact.gim_variation[(i, j)] / scale).fold(0.0, f64::max)
    } else {
        0.0
    };
    let dmin = joints.iter().map(|&i| mean[(i, i)]).fold(f64::INFINITY, f64::min);
    let max_off_diagonal =
        pairs.iter().filter(|(i, j)| i != j).map(|&(i, j)| mean[(i, j)].abs() / dmin).fold(0.0, f64::max);
    let exact_gravity = if target.balanced {
        joints.iter().map(|&j| relative_gravity(exact.gravity[j])).fold(0.0, f64::max)
    } else {
        0.0
    };
    let spec = robot.to_spec();
    let problems: Vec<String> = Robot::check(&spec)
        .iter()
        .map(|p| {
            let level = if p.severity == Severity::Error { "error" } else { "warning" };
            format!("{level}: {} {}: {}", p.name, p.field, p.message)
        })
        .collect();
    let accepted = tolerance.unwrap_or(MAX_VARIATION);
    let passed = max_variation <= accepted
        && exact_variation <= accepted
        && (tolerance.is_some() || max_coriolis <= MAX_CORIOLIS)
        && max_gravity <= MAX_GRAVITY
        && exact_gravity <= MAX_GRAVITY
        && problems.is_empty()
        && (target.gim != GimTarget::Decoupled || max_off_diagonal <= MAX_VARIATION);
    Ok(Verification {
        samples,
        max_variation,
        exact_variation,
        max_coriolis,
        max_off_diagonal,
        max_gravity,
        exact_gravity,
        problems,
        tolerance: accepted,
        passed,
    })
}

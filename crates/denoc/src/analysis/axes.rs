//! Which revolute joints keep parallel axes: the one test of the crate (the numeric and
//! symbolic analyses use it; so may the design).
//!
//! Two revolute axes are parallel in every configuration when the element of the GIM that
//! couples them can be made constant but never zero (its mean is ± the composite inertia
//! about the later axis; see [`super::ParallelAxes`]).

use crate::dynamics::{self, Workspace};
use crate::model::sampling::{ConfigurationSampler, JointSpace};
use crate::spatial::JointKind;
use crate::{Result, Robot};

/// Largest sine of the angle between two axes that still counts as parallel, at every
/// sampled configuration (1e-9 rad: far above the rounding of the kinematics, about 1e-15,
/// far below any designed misalignment).
pub const PARALLEL_TOLERANCE: f64 = 1e-9;

/// Random configurations [`parallel_axes`] checks besides q = 0.
pub const PARALLEL_CONFIGURATIONS: usize = 4;

/// Seed of the configurations [`parallel_axes`] checks (fixed: the answer never changes).
const PARALLEL_SEED: u64 = 3;

/// Two revolute joints whose axes stay parallel (or anti-parallel).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AxisPair {
    /// The two joints, 0-based, ascending.
    pub joints: [usize; 2],
    /// +1 for parallel axes, −1 for anti-parallel (z axes pointing opposite ways).
    pub sign: f64,
}

/// Every pair of revolute joints whose axes are parallel or anti-parallel in every
/// configuration, ascending by the later joint, then the earlier.
///
/// The test: at q = 0 and at [`PARALLEL_CONFIGURATIONS`] seeded random configurations
/// (revolute joints over the full turn), the sine of the angle between the joints' z axes
/// is at most [`PARALLEL_TOLERANCE`]. The cosine between two axes is a trigonometric
/// polynomial of the joints between them; when it is ±1 at random points it is ±1
/// everywhere, with probability one.
///
/// Cost: 5 forward-kinematics passes and n²/2 cross products.
///
/// # Errors
/// None for a valid arm (the errors of [`dynamics::forward_kinematics`]).
///
/// ```
/// use denoc::analysis::parallel_axes;
/// let puma = denoc::model::bundled("puma560").unwrap();
/// let pairs = parallel_axes(&puma).unwrap();
/// // the shoulder and the elbow (joints 2 and 3) turn about parallel axes, nothing else does
/// assert_eq!(pairs.len(), 1);
/// assert_eq!(pairs[0].joints, [1, 2]);
/// assert_eq!(pairs[0].sign, 1.0);
/// ```
pub fn parallel_axes(robot: &Robot) -> Result<Vec<AxisPair>> {
    let n = robot.dof();
    let mut ws = Workspace::new(robot);
    let mut sampler = ConfigurationSampler::new(robot, JointSpace::FullTurn, PARALLEL_SEED);
    let mut q = vec![0.0; n];
    let mut axes = Vec::with_capacity(PARALLEL_CONFIGURATIONS + 1);
    for config in 0..=PARALLEL_CONFIGURATIONS {
        if config > 0 {
            sampler.fill(&mut q);
        }
        let frames = dynamics::forward_kinematics(robot, &mut ws, &q)?;
        axes.push(frames.iter().map(|f| f.rotation.col(2)).collect::<Vec<_>>());
    }
    let revolute = |k: usize| robot.joints()[k].kind == JointKind::Revolute;
    let mut out = Vec::new();
    for r in 0..n {
        for c in 0..r {
            if !(revolute(r) && revolute(c)) {
                continue;
            }
            let sign = axes[0][r].dot(&axes[0][c]).signum();
            let parallel = axes.iter().all(|a| {
                let (u, v) = (&a[r], &a[c]);
                let sine = u.cross(v).norm() / (u.norm() * v.norm());
                sine <= PARALLEL_TOLERANCE && u.dot(v).signum() == sign
            });
            if parallel {
                out.push(AxisPair { joints: [c, r], sign });
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bundled_arms_have_the_parallel_axes_of_their_drawings() {
        let pairs = |name: &str| -> Vec<[usize; 2]> {
            parallel_axes(&crate::model::bundled(name).unwrap()).unwrap().iter().map(|p| p.joints).collect()
        };
        // planar arms: every pair
        assert_eq!(pairs("planar-3r"), [[0, 1], [0, 2], [1, 2]]);
        // UR5: shoulder, elbow and wrist 1 parallel
        assert_eq!(pairs("ur5"), [[1, 2], [1, 3], [2, 3]]);
    }
}

//! Whether an arm has forward dynamics at all: a GIM that is singular at every configuration
//! (a joint whose motion moves no mass — a point mass on its own axis, two prismatic joints
//! along one line with nothing between them) passes every per-link check and still makes
//! `q̈ = I⁻¹(τ − C q̇ − g)` undefined everywhere.
//!
//! The GIM's determinant is a trigonometric polynomial in the joint angles (and a polynomial
//! in prismatic displacements), so unless it vanishes identically its zeros are a set of
//! measure zero: a GIM singular at a few random configurations is singular everywhere. The
//! test below asks exactly that of the configurations it is given.

use super::{forward_dynamics_cholesky, Workspace};
use crate::model::sampling::{configurations, JointSpace};
use crate::model::{Problem, Severity};
use crate::{Error, Result, Robot};

/// The problem (at most one) of an arm whose GIM is singular at every one of
/// `configurations`, naming the joint of the first failing pivot: a
/// [`Severity::Error`] problem of kind `"joint"`, field `"motion"`.
///
/// Give a handful (3–5) of random configurations within the joint ranges: one that happens
/// to be singular (a kinematic singularity of the GIM) does not condemn the arm.
///
/// # Errors
/// [`Error::DimensionMismatch`] / [`Error::NonFinite`] for a bad configuration.
///
/// ```
/// use denoc::{dynamics, model::{bundled, bundled_spec}, spatial::Sym3, Robot};
/// let configurations = [vec![0.3, -0.4], vec![1.2, 0.7], vec![-2.0, 2.5]];
/// let arm = bundled("planar-2r").unwrap();
/// assert!(dynamics::singular_everywhere(&arm, &configurations).unwrap().is_none());
/// // make the second link a point mass on its own joint axis: joint 2 moves nothing
/// let mut spec = bundled_spec("planar-2r").unwrap();
/// spec.links[1].inertial.com = denoc::spatial::Vec3::zero();
/// spec.links[1].inertial.inertia = Sym3::zero();
/// let bad = Robot::new(spec).unwrap(); // every per-link check passes
/// let p = dynamics::singular_everywhere(&bad, &configurations).unwrap().unwrap();
/// assert_eq!((p.kind, p.name.as_str(), p.field.as_str()), ("joint", "joint2", "motion"));
/// ```
pub fn singular_everywhere(robot: &Robot, configurations: &[Vec<f64>]) -> Result<Option<Problem>> {
    let n = robot.dof();
    let mut ws = Workspace::new(robot);
    let zero = vec![0.0; n];
    let mut first = None;
    for q in configurations {
        match forward_dynamics_cholesky(robot, &mut ws, q, &zero, &zero) {
            Ok(_) => return Ok(None),
            Err(Error::SingularInertia { joint, .. }) => {
                first.get_or_insert(joint);
            }
            Err(e) => return Err(e),
        }
    }
    Ok(first.map(|joint| {
        let name = robot.joints()[joint - 1].name.clone();
        let message = format!(
            "the generalized inertia matrix is singular at every one of the {} configurations tried (first at \
             this joint's pivot): the motion of this joint, with the joints before it, moves no mass or inertia \
             of its own (e.g. a point mass on its own axis); forward dynamics is undefined for this arm",
            configurations.len()
        );
        Problem { severity: Severity::Error, kind: "joint", name, field: "motion".into(), message }
    }))
}

/// Configurations [`check_dynamics`] tries.
pub const CHECK_CONFIGURATIONS: usize = 4;

/// The problems of an arm that only its dynamics show (today: a GIM singular at every
/// configuration, see [`singular_everywhere`]), tried at [`CHECK_CONFIGURATIONS`] seeded
/// random configurations within the joint ranges. `denoc check` adds them to the per-link
/// problems of [`Robot::check`].
///
/// # Errors
/// None for a valid arm (the kernels' errors, should they fail).
///
/// ```
/// for name in ["puma560", "ur5", "panda", "stanford", "scara", "saha2006-fig3"] {
///     let arm = denoc::model::bundled(name).unwrap();
///     assert!(denoc::dynamics::check_dynamics(&arm).unwrap().is_empty(), "{name}");
/// }
/// ```
pub fn check_dynamics(robot: &Robot) -> Result<Vec<Problem>> {
    let qs = configurations(robot, CHECK_CONFIGURATIONS, JointSpace::Limits { margin: 0.0 }, 0x5e7)?;
    Ok(singular_everywhere(robot, &qs)?.into_iter().collect())
}

//! Forward kinematics: the placement of every link frame.

use super::workspace::Workspace;
use crate::spatial::{TwistPropagation, Vec3};
use crate::{Result, Robot, Scalar};

/// Update `ws.x` from `ws.position`: X_i = placement_i · motion_i(q_i).
///
/// Revolute: `(R_p Rz(θ), p_p)`; prismatic: `(R_p, p_p + q R_p ẑ)`.
#[inline]
pub(crate) fn update_joint_placements<S: Scalar>(robot: &Robot<S>, ws: &mut Workspace<S>) {
    for ((x, joint), pos) in ws.x.iter_mut().zip(robot.joints()).zip(&ws.position) {
        pos.placed_into(&joint.placement, x);
    }
}

/// Whether some body's parent is not the body before it (a branched chain). The kernels then
/// accumulate the children's terms in their buffers instead of carrying one in a local.
#[inline]
pub(crate) fn is_branched(parents: &[Option<usize>]) -> bool {
    parents.iter().enumerate().any(|(i, p)| *p != i.checked_sub(1))
}

/// Placements of all link frames in the base frame at joint values `q`.
///
/// ⁰X_i = ⁰X_{i−1} · X_i, with X_i the fixed placement followed by the joint motion.
/// Cost O(n). Frame i is the compiled frame of link i: origin on joint axis i, z along it.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for a bad `q`.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let frames = dynamics::forward_kinematics(&robot, &mut ws, &[0.0, 0.0]).unwrap();
/// assert!((frames[1].translation.x - 1.0).abs() < 1e-12); // joint 2 one link length out
/// ```
pub fn forward_kinematics<'w>(robot: &Robot, ws: &'w mut Workspace, q: &[f64]) -> Result<&'w [TwistPropagation]> {
    ws.set_q(robot, q)?;
    Ok(forward_kinematics_from_workspace(robot, ws))
}

/// [`forward_kinematics`] at the positions already set in the workspace (any scalar).
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}, spatial::{JointPosition, Vec3}};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// // shoulder at 0, elbow at 90°: link 2's x axis points along base y
/// let (zero, quarter) = (JointPosition::Angle { cos: 1.0, sin: 0.0 }, JointPosition::Angle { cos: 0.0, sin: 1.0 });
/// ws.set_positions(&robot, &[zero, quarter]).unwrap();
/// let frames = dynamics::forward_kinematics_from_workspace(&robot, &mut ws);
/// assert!((&frames[1].translation - &Vec3::new(1.0, 0.0, 0.0)).max_abs() < 1e-15);
/// assert!((&frames[1].rotation.col(0) - &Vec3::new(0.0, 1.0, 0.0)).max_abs() < 1e-15);
/// ```
pub fn forward_kinematics_from_workspace<'w, S: Scalar>(
    robot: &Robot<S>,
    ws: &'w mut Workspace<S>,
) -> &'w [TwistPropagation<S>] {
    update_joint_placements(robot, ws);
    for i in 0..robot.dof() {
        let placed = match robot.parents()[i] {
            Some(p) => ws.world[p].then(&ws.x[i]),
            None => ws.x[i].clone(),
        };
        ws.world[i] = placed;
    }
    &ws.world
}

/// Mass centre of each link in the base frame at joint values `q`.
///
/// # Errors
/// As [`forward_kinematics`].
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}, spatial::Vec3};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let mut c = vec![Vec3::zero(); 2];
/// // arm straight up (+y): the rods' middles at 0.5 m and 1 + 0.4 m
/// dynamics::mass_centres(&robot, &mut ws, &[std::f64::consts::FRAC_PI_2, 0.0], &mut c).unwrap();
/// assert!((&c[0] - &Vec3::new(0.0, 0.5, 0.0)).max_abs() < 1e-12);
/// assert!((&c[1] - &Vec3::new(0.0, 1.4, 0.0)).max_abs() < 1e-12);
/// assert!(dynamics::mass_centres(&robot, &mut ws, &[0.0, 0.0], &mut c[..1]).is_err());
/// ```
pub fn mass_centres(robot: &Robot, ws: &mut Workspace, q: &[f64], out: &mut [Vec3]) -> Result<()> {
    robot.check_len("mass-centre output", out)?;
    forward_kinematics(robot, ws, q)?;
    for ((o, w), l) in out.iter_mut().zip(&ws.world).zip(robot.links()) {
        *o = w.point_to_parent(&l.inertial.com);
    }
    Ok(())
}

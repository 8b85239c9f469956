//! Recursive inverse dynamics by the DeNOC (Newton–Euler) recursion.

use super::kinematics::update_joint_placements;
use super::workspace::{check_vector, JointPosition, Workspace};
use crate::spatial::{Twist, Vec3, Wrench};
use crate::{Result, Robot, Scalar};

/// Joint forces τ = I(θ)θ̈ + C(θ, θ̇)θ̇ + g(θ) by the recursive DeNOC / Newton–Euler algorithm.
///
/// ```text
/// t_i = A_{i,i−1} t_{i−1} + p_i θ̇_i                        (eq. 4, base to tip)
/// ṫ_i = A_{i,i−1} ṫ_{i−1} + p_i θ̈_i + t_i × p_i θ̇_i        (ṫ_0 = [0; −g]: gravity as base acceleration)
/// w_i = M_i ṫ_i + t_i ×* M_i t_i                             (uncoupled Newton–Euler)
/// w̃_i = w_i + A_{i+1,i}ᵀ w̃_{i+1},  τ_i = p_iᵀ w̃_i           (tip to base, τ = T_dᵀ T_lᵀ w)
/// ```
/// Saha 1999 (DeNOC inverse dynamics); the transpose products of eq. (2a). ṫ_i is the
/// spatial acceleration, which is why the velocity term is `t_i ×* M_i t_i`
/// (`docs/theory.md#inverse-dynamics`).
///
/// What the workspace holds afterwards (all in link i's frame, at O_i):
///
/// | quantity | buffer |
/// |---|---|
/// | t_i, the twist of link i | `ws.v[i]` |
/// | ṫ_i, including the base's −g | `ws.a[i]` |
/// | w_i, the wrench of link i alone (its weight included), not the transmitted w̃_i | `ws.f[i]` |
/// | w̃_i, the wrench joint i transmits (links i..n) | not stored (a local) |
/// | τ_i | `ws.tau[i]`, returned |
///
/// Cost O(n). Units: N·m for revolute joints, N for prismatic ones.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for bad vectors.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("ur5").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let q = [0.1, -0.4, 0.3, 0.2, 0.5, -0.1];
/// let tau = dynamics::inverse_dynamics(&robot, &mut ws, &q, &[0.0; 6], &[0.0; 6]).unwrap().to_vec();
/// let g = dynamics::gravity(&robot, &mut ws, &q).unwrap();
/// assert!(tau.iter().zip(g).all(|(a, b)| (a - b).abs() < 1e-9));
/// ```
pub fn inverse_dynamics<'w>(
    robot: &Robot,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<&'w [f64]> {
    ws.set_q(robot, q)?;
    check_vector(robot, "qd", qd)?;
    check_vector(robot, "qdd", qdd)?;
    Ok(inverse_dynamics_at_positions(robot, ws, qd, qdd, true))
}

/// [`inverse_dynamics`] for any scalar, joint positions as (cos, sin) pairs or displacements.
/// `with_gravity: false` gives I θ̈ + C θ̇ alone.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] when a vector has the wrong length.
///
/// ```
/// use denoc::{model, dynamics::{self, JointPosition, Workspace}};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let q = [0.4_f64, -1.1];
/// let position = q.map(|t| JointPosition::Angle { cos: t.cos(), sin: t.sin() });
/// // without gravity and at rest, τ = I θ̈: θ̈ = (1, 0) gives the first GIM column
/// let tau = dynamics::inverse_dynamics_at(&robot, &mut ws, &position, &[0.0; 2], &[1.0, 0.0], false)
///     .unwrap()
///     .to_vec();
/// let gim = dynamics::gim(&robot, &mut ws, &q).unwrap();
/// assert!((tau[0] - gim.get(0, 0)).abs() < 1e-12 && (tau[1] - gim.get(1, 0)).abs() < 1e-12);
/// ```
pub fn inverse_dynamics_at<'w, S: Scalar>(
    robot: &Robot<S>,
    ws: &'w mut Workspace<S>,
    position: &[JointPosition<S>],
    qd: &[S],
    qdd: &[S],
    with_gravity: bool,
) -> Result<&'w [S]> {
    ws.set_positions(robot, position)?;
    robot.check_len("qd", qd)?;
    robot.check_len("qdd", qdd)?;
    Ok(inverse_dynamics_at_positions(robot, ws, qd, qdd, with_gravity))
}

/// The recursion at the positions already in the workspace.
pub(crate) fn inverse_dynamics_at_positions<'w, S: Scalar>(
    robot: &Robot<S>,
    ws: &'w mut Workspace<S>,
    qd: &[S],
    qdd: &[S],
    with_gravity: bool,
) -> &'w [S] {
    let n = robot.dof();
    update_joint_placements(robot, ws);
    let base_acc = if with_gravity { Twist::new(Vec3::zero(), -robot.gravity().clone()) } else { Twist::zero() };
    let joints = robot.joints();
    let inertias = robot.spatial_inertias();
    // t_i = A t_{i−1} + p_i θ̇_i;  ṫ_i = A ṫ_{i−1} + p_i θ̈_i + t_i × p_i θ̇_i;  w_i = M_i ṫ_i + t_i ×* M_i t_i
    // (serial chain: t_{i−1}, ṫ_{i−1} are carried in locals, not re-read from the buffers)
    let (mut v, mut a) = (Twist::zero(), base_acc);
    for i in 0..n {
        let rate = joints[i].rate();
        v = ws.x[i].apply(&v).add(&rate.twist(&qd[i]));
        a = ws.x[i].apply(&a).add(&rate.twist(&qdd[i])).add(&rate.cross_from(&v, &qd[i]));
        let momentum = inertias[i].mul_twist(&v);
        ws.f[i] = inertias[i].mul_twist(&a).add(&v.cross_force(&momentum));
        ws.v[i] = v.clone();
        ws.a[i] = a.clone();
    }
    // τ_i = p_iᵀ w̃_i;  w̃_{i−1} = w_{i−1} + A_{i,i−1}ᵀ w̃_i
    let mut w_tilde = Wrench::zero();
    for i in (0..n).rev() {
        w_tilde.add_assign(&ws.f[i]);
        ws.tau[i] = joints[i].rate().project(&w_tilde);
        if i > 0 {
            w_tilde = ws.x[i].apply_transpose(&w_tilde);
        }
    }
    &ws.tau
}

//! Recursive inverse dynamics by the DeNOC (Newton–Euler) recursion.

use super::kinematics::update_joint_placements;
use super::workspace::{check_vector, Workspace};
use crate::spatial::{JointPosition, Twist, Vec3, Wrench};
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
/// (`docs/theory.md#inverse-dynamics`). Written for a serial chain (i − 1 is the parent of i);
/// the code walks `robot.parents()`.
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
    Ok(inverse_dynamics_from_workspace(robot, ws, qd, qdd, Gravity::Included))
}

/// Whether the inverse dynamics include gravity (as the base acceleration ṫ_0 = −g).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gravity {
    /// τ = I θ̈ + C θ̇ + g, as [`inverse_dynamics`].
    Included,
    /// τ = I θ̈ + C θ̇: the arm in free space (θ̇ = 0 gives the GIM columns).
    Omitted,
}

/// [`inverse_dynamics`] for any scalar, joint positions as (cos, sin) pairs or displacements,
/// with or without gravity.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] when a vector has the wrong length.
///
/// ```
/// use denoc::{model, dynamics::{self, Gravity, Workspace}, spatial::JointPosition};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let q = [0.4_f64, -1.1];
/// let position = q.map(|t| JointPosition::Angle { cos: t.cos(), sin: t.sin() });
/// // without gravity and at rest, τ = I θ̈: θ̈ = (1, 0) gives the first GIM column
/// let tau = dynamics::inverse_dynamics_from_positions(&robot, &mut ws, &position, &[0.0; 2], &[1.0, 0.0], Gravity::Omitted)
///     .unwrap()
///     .to_vec();
/// let gim = dynamics::gim(&robot, &mut ws, &q).unwrap();
/// assert!((tau[0] - gim.get(0, 0)).abs() < 1e-12 && (tau[1] - gim.get(1, 0)).abs() < 1e-12);
/// ```
pub fn inverse_dynamics_from_positions<'w, S: Scalar>(
    robot: &Robot<S>,
    ws: &'w mut Workspace<S>,
    position: &[JointPosition<S>],
    qd: &[S],
    qdd: &[S],
    gravity: Gravity,
) -> Result<&'w [S]> {
    ws.set_positions(robot, position)?;
    robot.check_len("qd", qd)?;
    robot.check_len("qdd", qdd)?;
    Ok(inverse_dynamics_from_workspace(robot, ws, qd, qdd, gravity))
}

/// The recursion at the positions already in the workspace.
pub(crate) fn inverse_dynamics_from_workspace<'w, S: Scalar>(
    robot: &Robot<S>,
    ws: &'w mut Workspace<S>,
    qd: &[S],
    qdd: &[S],
    gravity: Gravity,
) -> &'w [S] {
    let n = robot.dof();
    update_joint_placements(robot, ws);
    let base_acc = match gravity {
        Gravity::Included => Twist::new(Vec3::zero(), -robot.gravity().clone()),
        Gravity::Omitted => Twist::zero(),
    };
    let (joints, parents, inertias) = (robot.joints(), robot.parents(), robot.spatial_inertias());
    // t_i = A t_{p(i)} + p_i θ̇_i;  ṫ_i = A ṫ_{p(i)} + p_i θ̈_i + t_i × p_i θ̇_i;  w_i = M_i ṫ_i + t_i ×* M_i t_i
    // (the parent's t, ṫ are carried in locals when it is the previous body, not re-read
    // from the buffers just written)
    let (mut v, mut a) = (Twist::zero(), base_acc.clone());
    for i in 0..n {
        let (v_parent, a_parent) = match parents[i] {
            Some(p) if p + 1 == i => (v, a),
            Some(p) => (ws.v[p].clone(), ws.a[p].clone()),
            None => (Twist::zero(), base_acc.clone()),
        };
        let rate = joints[i].rate();
        v = ws.x[i].apply(&v_parent).add(&rate.twist(&qd[i]));
        a = ws.x[i].apply(&a_parent).add(&rate.twist(&qdd[i])).add(&rate.cross_from(&v, &qd[i]));
        let momentum = inertias[i].mul_twist(&v);
        ws.f[i] = inertias[i].mul_twist(&a).add(&v.cross_force(&momentum));
        ws.v[i] = v.clone();
        ws.a[i] = a.clone();
    }
    // w̃_i = w_i + Σ_{c: p(c) = i} A_{c,i}ᵀ w̃_c;  τ_i = p_iᵀ w̃_i
    // (A_{i+1,i}ᵀ w̃_{i+1} is carried when body i is the parent of i + 1; the wrenches of
    // other children are added to ws.f of their parent)
    let mut carried = Wrench::zero();
    for i in (0..n).rev() {
        let w_tilde = ws.f[i].add(&carried);
        ws.tau[i] = joints[i].rate().project(&w_tilde);
        carried = Wrench::zero();
        if let Some(p) = parents[i] {
            let to_parent = ws.x[i].apply_transpose(&w_tilde);
            if p + 1 == i {
                carried = to_parent;
            } else {
                ws.f[p].add_assign(&to_parent);
            }
        }
    }
    &ws.tau
}

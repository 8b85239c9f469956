//! The generalized gravity vector.

use super::kinematics::{is_branched, update_joint_placements};
use super::workspace::Workspace;
use crate::spatial::{JointKind, JointPosition, SpatialInertia, Vec3};
use crate::{Result, Robot, Scalar};

/// Generalized gravity forces g(θ) = ∂V/∂θ, the joint forces that hold the arm still.
///
/// ```text
/// g⁽ⁱ⁾ = R_iᵀ g⁽ⁱ⁻¹⁾                          (gravity in frame i, base to tip)
/// m̃_i = Σ_{k≥i} m_k,  δ̃_i = Σ_{k≥i} m_k ρ_ik  (eq. 11b, tip to base)
/// g_i = −p_iᵀ [δ̃_i × g⁽ⁱ⁾; m̃_i g⁽ⁱ⁾]
/// ```
/// Only the composite masses and first moments of eq. (11b) enter: no inertia tensors, no
/// velocities (`docs/theory.md#gravity`). Cost O(n). Equal to `inverse_dynamics(q, 0, 0)`.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for a bad `q`.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// // stretched out horizontally: shoulder holds (m1 a1/2 + m2 (a1 + a2/2)) g
/// let g = dynamics::gravity(&robot, &mut ws, &[0.0, 0.0]).unwrap();
/// assert!((g[0] - (2.0 * 0.5 + 1.5 * 1.4) * 9.81).abs() < 1e-9);
/// ```
pub fn gravity<'w>(robot: &Robot, ws: &'w mut Workspace, q: &[f64]) -> Result<&'w [f64]> {
    ws.set_q(robot, q)?;
    Ok(gravity_from_workspace(robot, ws))
}

/// [`gravity`] for any scalar.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] when `position` has the wrong length.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}, spatial::{JointKind, JointPosition}};
/// let robot = model::bundled("stanford").unwrap(); // joint 3 is prismatic
/// let q = [0.3_f64, -0.8, 0.25, 0.1, 0.6, -0.2];
/// let position: Vec<_> = (robot.joints().iter().zip(q))
///     .map(|(j, x)| match j.kind {
///         JointKind::Revolute => JointPosition::Angle { cos: x.cos(), sin: x.sin() },
///         JointKind::Prismatic => JointPosition::Displacement(x),
///     })
///     .collect();
/// let mut ws = Workspace::new(&robot);
/// let g_at = dynamics::gravity_from_positions(&robot, &mut ws, &position).unwrap().to_vec();
/// let g = dynamics::gravity(&robot, &mut ws, &q).unwrap();
/// assert!(g_at.iter().zip(g).all(|(a, b)| (a - b).abs() < 1e-12));
/// ```
pub fn gravity_from_positions<'w, S: Scalar>(
    robot: &Robot<S>,
    ws: &'w mut Workspace<S>,
    position: &[JointPosition<S>],
) -> Result<&'w [S]> {
    ws.set_positions(robot, position)?;
    Ok(gravity_from_workspace(robot, ws))
}

pub(crate) fn gravity_from_workspace<'w, S: Scalar>(robot: &Robot<S>, ws: &'w mut Workspace<S>) -> &'w [S] {
    let n = robot.dof();
    update_joint_placements(robot, ws);
    let (parents, inertias) = (robot.parents(), robot.spatial_inertias());
    // g⁽ⁱ⁾ = R_iᵀ g⁽ᵖ⁽ⁱ⁾⁾ (the previous body's value is carried in a local when it is the parent)
    let mut g = robot.gravity().clone();
    for i in 0..n {
        let g_parent = match parents[i] {
            Some(p) if p + 1 == i => g,
            Some(p) => ws.gravity[p].clone(),
            None => robot.gravity().clone(),
        };
        g = ws.x[i].rotation.tr_mul_vec(&g_parent);
        ws.gravity[i] = g.clone();
    }
    // m̃_i, δ̃_i from the tip (child i + 1 carried in locals, other children through the mass
    // and first moment of ws.composite of their parent);  g_i = −p_iᵀ [δ̃_i × g⁽ⁱ⁾; m̃_i g⁽ⁱ⁾]
    let branched = is_branched(parents);
    if branched {
        ws.composite.iter_mut().for_each(|c| *c = SpatialInertia::zero());
    }
    let (mut m, mut h) = (S::zero(), Vec3::zero());
    for i in (0..n).rev() {
        m += inertias[i].mass.clone();
        h += &inertias[i].h;
        if branched {
            m += ws.composite[i].mass.clone();
            h += &ws.composite[i].h;
        }
        let g = &ws.gravity[i];
        ws.tau[i] = match robot.joints()[i].kind {
            JointKind::Revolute => -(h.x.clone() * g.y.clone() - h.y.clone() * g.x.clone()),
            JointKind::Prismatic => -(m.clone() * g.z.clone()),
        };
        match parents[i] {
            // the parent is the next body of the loop: m̃ carries on, δ̃ moves to its frame
            Some(p) if p + 1 == i => h = &ws.x[i].rotation.mul_vec(&h) + &ws.x[i].translation.scale(&m),
            Some(p) => {
                let h_in_parent = &ws.x[i].rotation.mul_vec(&h) + &ws.x[i].translation.scale(&m);
                ws.composite[p].mass += std::mem::replace(&mut m, S::zero());
                ws.composite[p].h += &h_in_parent;
                h = Vec3::zero();
            }
            None => (m, h) = (S::zero(), Vec3::zero()),
        }
    }
    &ws.tau
}

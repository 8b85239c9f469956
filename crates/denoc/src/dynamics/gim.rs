//! The generalized inertia matrix by the DeNOC composite-body recursion.

use super::kinematics::{is_branched, update_joint_placements};
use super::workspace::Workspace;
use super::Gim;
use crate::spatial::{JointPosition, SpatialInertia};
use crate::{Result, Robot, Scalar};

/// Generalized inertia matrix I(θ) by the DeNOC composite-body recursion.
///
/// ```text
/// M̃_i = M_i + A_{i+1,i}ᵀ M̃_{i+1} A_{i+1,i}     (eq. 8, backwards from the tip)
/// i_ij = p_iᵀ M̃_i A_ij p_j,  i ≥ j              (eq. 7)
/// ```
/// Saha, Shirinzadeh & Alici 2006, eqs. (7)–(10); derivation in `docs/theory.md#the-gim`.
///
/// | paper | code | type | frame |
/// |---|---|---|---|
/// | M_i | `robot.spatial_inertias()[i]` | `SpatialInertia` | link i at O_i |
/// | M̃_i | `ws.composite[i]` | `SpatialInertia` | link i at O_i |
/// | A_{i,i−1} | `ws.x[i]` | `TwistPropagation` | i−1 → i |
/// | p_i | `joint.rate()` | `JointRate` | link i (ẑ) |
///
/// Cost O(n²) (n composite-inertia shifts, n(n−1)/2 wrench shifts). Units: kg·m² for
/// revolute-revolute entries, kg for prismatic-prismatic, kg·m for mixed. Both triangles are
/// filled.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for a bad `q`.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("saha2006-fig3").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let gim = dynamics::gim(&robot, &mut ws, &[0.1, 0.2, 0.3]).unwrap();
/// assert_eq!(gim.get(1, 0), 0.0); // i21 vanishes identically for this arm
/// ```
pub fn gim<'w>(robot: &Robot, ws: &'w mut Workspace, q: &[f64]) -> Result<&'w Gim> {
    ws.set_q(robot, q)?;
    Ok(gim_from_workspace(robot, ws))
}

/// [`gim`] for any scalar, with joint positions given as (cos, sin) pairs or displacements.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] when `position` has the wrong length.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}, spatial::JointPosition};
/// let robot = model::bundled("ur5").unwrap();
/// let q = [0.1_f64, -0.4, 0.3, 0.2, 0.5, -0.1];
/// let position: Vec<_> = q.iter().map(|t| JointPosition::Angle { cos: t.cos(), sin: t.sin() }).collect();
/// let mut ws = Workspace::new(&robot);
/// let by_pairs = dynamics::gim_from_positions(&robot, &mut ws, &position).unwrap().clone();
/// let gim = dynamics::gim(&robot, &mut ws, &q).unwrap();
/// assert!((0..6).all(|i| (0..6).all(|j| (by_pairs.get(i, j) - gim.get(i, j)).abs() < 1e-12)));
/// assert!(dynamics::gim_from_positions(&robot, &mut ws, &position[..5]).is_err());
/// ```
pub fn gim_from_positions<'w, S: Scalar>(
    robot: &Robot<S>,
    ws: &'w mut Workspace<S>,
    position: &[JointPosition<S>],
) -> Result<&'w Gim<S>> {
    ws.set_positions(robot, position)?;
    Ok(gim_from_workspace(robot, ws))
}

/// [`gim`] at the positions already in the workspace.
pub(crate) fn gim_from_workspace<'w, S: Scalar>(robot: &Robot<S>, ws: &'w mut Workspace<S>) -> &'w Gim<S> {
    let n = robot.dof();
    update_joint_placements(robot, ws);
    let (joints, parents, inertias) = (robot.joints(), robot.parents(), robot.spatial_inertias());
    // M̃_i = M_i + Σ_{c: p(c) = i} A_{c,i}ᵀ M̃_c A_{c,i}   (eq. 8, tip to base). The child
    // i + 1 passes its term in a local (in a serial chain it is the only child) instead of
    // through the buffer just written (a store-forwarding stall on the hot path); in a
    // branched chain other children add theirs to ws.composite of their parent.
    let branched = is_branched(parents);
    if branched {
        ws.composite.iter_mut().for_each(|c| *c = SpatialInertia::zero());
        ws.gim.as_mut_slice().iter_mut().for_each(|x| *x = S::zero());
    }
    let mut carried = SpatialInertia::zero();
    for i in (0..n).rev() {
        let mut m_tilde = std::mem::replace(&mut carried, SpatialInertia::zero());
        m_tilde.add_assign(&inertias[i]);
        if branched {
            m_tilde.add_assign(&ws.composite[i]);
        }
        if let Some(p) = parents[i] {
            let to_parent = ws.x[i].inertia_to_parent(&m_tilde);
            if p + 1 == i {
                carried = to_parent;
            } else {
                ws.composite[p].add_assign(&to_parent);
            }
        }
        ws.composite[i] = m_tilde;
    }
    // column j: ψ = M̃_j p_j, then ψ ← A_{k,p(k)}ᵀ ψ towards the base; i_{p(k),j} = p_{p(k)}ᵀ ψ   (eq. 7)
    for j in 0..n {
        let mut psi = joints[j].rate().inertia_mul(&ws.composite[j]);
        ws.gim.set(j, j, joints[j].rate().project(&psi));
        let mut k = j;
        while let Some(p) = parents[k] {
            psi = ws.x[k].apply_transpose(&psi);
            let entry = joints[p].rate().project(&psi);
            ws.gim.set(j, p, entry.clone());
            ws.gim.set(p, j, entry);
            k = p;
        }
    }
    &ws.gim
}

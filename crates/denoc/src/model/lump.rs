//! Locking the distal joints of an arm: the links beyond them become one rigid payload.

use super::{Inertial, Robot};
use crate::spatial::{JointPosition, TwistPropagation};
use crate::{Error, Result};

impl Robot {
    /// The arm with joints `keep + 1 … n` (1-based) locked at `at`: a `keep`-joint arm whose
    /// last link carries links `keep + 1 … n` as one rigid payload.
    ///
    /// ```text
    /// ᵏX_j = X_{k+1}(at_1) ⋯ X_j(at_{j−k})        (link j in frame k, forward kinematics)
    /// M'_k = M_k + Σ_{j>k} ᵏX_jᵀ M_j ᵏX_j          (spatial inertias about O_k, eq. 8's shift)
    /// ```
    /// with k = `keep` (1-based; `links()[keep - 1]` in code). The lumped link's mass, mass
    /// centre and inertia about that centre are read off `M'_k`; joints `1 … keep`, links
    /// `1 … keep − 1`, gravity, base and source are unchanged, and a DH table keeps its
    /// first `keep` rows. The lumped link's geometry ([`super::Link::geometry`]) is its own
    /// and that of links `keep + 1 … n`, placed by ᵏX_j. The name gains a `-lumped` suffix.
    ///
    /// This is the arm's own dynamics with the distal joints held still: at any proximal
    /// `q`, its GIM is the upper-left `keep × keep` block of the full GIM at `(q, at)`, its
    /// gravity vector the first `keep` entries of the full one, and its inverse dynamics the
    /// first `keep` joint forces of the full arm moving with zero distal rates and
    /// accelerations. The total mass is unchanged. Cost O(n).
    ///
    /// `at` holds one value per locked joint, base to tip: radians for revolute joints,
    /// metres for prismatic ones. Limits are not enforced (a locked value outside them is
    /// still a rigid configuration).
    ///
    /// # Errors
    /// [`Error::InvalidOption`] unless `1 ≤ keep < n`; [`Error::DimensionMismatch`] when `at`
    /// does not have `n − keep` values; [`Error::NonFinite`] for NaN or an infinity in `at`;
    /// [`Error::InvalidModel`] if the lumped link fails validation (it cannot for a valid
    /// arm).
    ///
    /// ```
    /// use denoc::dynamics::{self, Workspace};
    /// let puma = denoc::model::bundled("puma560").unwrap();
    /// // joints 1–3 with the spherical wrist as a rigid payload on link 3
    /// let at = [0.3, -0.5, 1.2];
    /// let arm = puma.lumped(3, &at).unwrap();
    /// assert_eq!((arm.dof(), arm.name()), (3, "puma560-lumped"));
    /// assert!((arm.total_mass() - puma.total_mass()).abs() < 1e-12);
    /// let q = [0.1, -0.7, 0.4];
    /// let gim = dynamics::gim(&arm, &mut Workspace::new(&arm), &q).unwrap().clone();
    /// let mut ws = Workspace::new(&puma);
    /// let full = dynamics::gim(&puma, &mut ws, &[0.1, -0.7, 0.4, 0.3, -0.5, 1.2]).unwrap();
    /// // the lumped arm's GIM is the full GIM's upper-left 3×3 block at (q, at)
    /// for i in 0..3 {
    ///     for j in 0..3 {
    ///         assert!((gim.get(i, j) - full.get(i, j)).abs() < 1e-12 * full.max_abs());
    ///     }
    /// }
    /// assert!(puma.lumped(6, &[]).is_err() && puma.lumped(3, &[0.0; 2]).is_err());
    /// ```
    pub fn lumped(&self, keep: usize, at: &[f64]) -> Result<Robot> {
        let n = self.dof();
        if keep == 0 || keep >= n {
            return Err(Error::InvalidOption {
                what: format!("joints of {} kept when lumping", self.name()),
                value: keep.to_string(),
                reason: format!(
                    "keep at least 1 and at most {} of its {n} joints (at least one is locked)",
                    n.saturating_sub(1)
                ),
            });
        }
        let what = format!("locked joint values (joints {}–{n})", keep + 1);
        if at.len() != n - keep {
            return Err(Error::DimensionMismatch { what, expected: n - keep, found: at.len() });
        }
        if let Some(index) = at.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite { what, index, value: at[index] });
        }
        // ᵏX_j = X_{k+1}(at_1) ⋯ X_j(at_{j−k}); M'_k = M_k + Σ_{j>k} ᵏX_jᵀ M_j ᵏX_j
        let mut payload = self.spatial_inertias()[keep - 1].clone();
        let mut geometry = self.links()[keep - 1].geometry.clone();
        let (mut chain, mut x) = (TwistPropagation::identity(), TwistPropagation::identity());
        let distal = self.joints()[keep..].iter().zip(&self.spatial_inertias()[keep..]).zip(&self.links()[keep..]);
        for (((joint, m), link), &q) in distal.zip(at) {
            JointPosition::of(joint.kind, q).placed_into(&joint.placement, &mut x);
            chain = chain.then(&x);
            payload.add_assign(&chain.inertia_to_parent(m));
            // the link's collision or visual elements, placed in the payload link's frame
            geometry.extend(link.geometry.iter().map(|g| g.placed(&chain)));
        }
        let mut spec = self.to_spec();
        spec.name = format!("{}-lumped", self.name());
        spec.joints.truncate(keep);
        spec.links.truncate(keep);
        spec.links[keep - 1].inertial =
            Inertial { mass: payload.mass, com: payload.com(), inertia: payload.inertia_about_com() };
        spec.links[keep - 1].geometry = geometry;
        if let Some(dh) = &mut spec.dh {
            dh.rows.truncate(keep);
        }
        Robot::new(spec)
    }
}

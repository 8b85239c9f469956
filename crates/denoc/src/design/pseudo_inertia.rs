//! The pseudo-inertia matrix of a link and its physical-realizability cone.
//!
//! A rigid body with mass density ρ in a frame with origin O has the 4x4 pseudo-inertia
//! (Wensing, Kim & Slotine 2017, "Linear matrix inequalities for physically consistent
//! inertial parameter identification", IEEE RA-L 3(1))
//!
//! ```text
//! J = ∫ [r; 1][r; 1]ᵀ dm = [[Σ, h], [hᵀ, m]],   Σ = ∫ r rᵀ dm = ½ tr(I_O)·1 − I_O,   h = m c
//! ```
//!
//! with `I_O` the rotational inertia about O. The map from the ten standard parameters
//! π = (m, h_x, h_y, h_z, I_xx, I_yy, I_zz, I_xy, I_xz, I_yz) to J is linear and invertible
//! (`I_O = tr(Σ)·1 − Σ`), and the parameters come from a physical body exactly when J ⪰ 0
//! (J is then the limit of sums `Σ m_k [r_k; 1][r_k; 1]ᵀ` of point masses). J ⪰ 0 is
//! equivalent to m ≥ 0 together with the central second moment `Σ_C = Σ − m c cᵀ ⪰ 0`, which
//! is the triangle inequality of the central principal moments (`Σ_C`'s eigenvalues are
//! `(I_j + I_k − I_i)/2`).
//!
//! Here `I_xy` and the other off-diagonal parameters are the entries of the inertia *matrix*
//! (`I_xy = −∫ x y dm`), as in [`SpatialInertia`]'s [`Sym3`].

use crate::model::{spatial_inertia_of, standard_parameters_of};
use crate::spatial::{SpatialInertia, Sym3, Vec3};
use nalgebra::{Matrix3, Matrix4, Vector3};
use std::ops::{Add, Sub};

pub use crate::model::LinkParameters;

/// A link's 4x4 pseudo-inertia `J = [[Σ, h], [hᵀ, m]]` (kg·m², kg·m, kg), in the link frame.
///
/// Always stored symmetric. Sums and differences are those of bodies (material added or
/// removed); `J ⪰ 0` ⇔ physically realizable.
///
/// ```
/// use denoc::design::PseudoInertia;
/// use denoc::spatial::{Sym3, Vec3};
/// // A 2 kg box-like body at x = 0.2 m.
/// let j = PseudoInertia::from_mass_com(2.0, &Vec3::new(0.2, 0.0, 0.0), &Sym3::new(0.02, 0.03, 0.04, 0.0, 0.0, 0.0));
/// assert!(j.min_eigenvalue() > 0.0);
/// let (m, c, ic) = j.mass_com_inertia().unwrap();
/// assert!((m - 2.0).abs() < 1e-15 && (c.x - 0.2).abs() < 1e-15 && (ic.zz - 0.04).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PseudoInertia {
    j: Matrix4<f64>,
}

impl PseudoInertia {
    /// From a 4x4 matrix; the symmetric part `(M + Mᵀ)/2` is kept.
    pub fn from_matrix(m: &Matrix4<f64>) -> Self {
        PseudoInertia { j: (m + m.transpose()) * 0.5 }
    }
    /// The 4x4 matrix.
    pub fn matrix(&self) -> &Matrix4<f64> {
        &self.j
    }
    /// From the ten standard parameters: `Σ = ½ tr(I_O)·1 − I_O`.
    pub fn from_parameters(p: &LinkParameters) -> Self {
        let [m, hx, hy, hz, ixx, iyy, izz, ixy, ixz, iyz] = *p;
        let half_trace = 0.5 * (ixx + iyy + izz);
        #[rustfmt::skip]
        let j = Matrix4::new(
            half_trace - ixx, -ixy,             -ixz,             hx,
            -ixy,             half_trace - iyy, -iyz,             hy,
            -ixz,             -iyz,             half_trace - izz, hz,
            hx,               hy,               hz,               m,
        );
        PseudoInertia { j }
    }
    /// The ten standard parameters: `I_O = tr(Σ)·1 − Σ`.
    pub fn parameters(&self) -> LinkParameters {
        let j = &self.j;
        let trace = j[(0, 0)] + j[(1, 1)] + j[(2, 2)];
        [
            j[(3, 3)],
            j[(0, 3)],
            j[(1, 3)],
            j[(2, 3)],
            trace - j[(0, 0)],
            trace - j[(1, 1)],
            trace - j[(2, 2)],
            -j[(0, 1)],
            -j[(0, 2)],
            -j[(1, 2)],
        ]
    }
    /// From a spatial inertia about the link origin.
    pub fn from_spatial(si: &SpatialInertia) -> Self {
        Self::from_parameters(&standard_parameters_of(si))
    }
    /// The spatial inertia about the link origin.
    pub fn spatial(&self) -> SpatialInertia {
        spatial_inertia_of(&self.parameters())
    }
    /// From mass, mass centre and inertia about the mass centre (link frame).
    pub fn from_mass_com(mass: f64, com: &Vec3, inertia_com: &Sym3) -> Self {
        Self::from_spatial(&SpatialInertia::from_mass_com(mass, com, inertia_com))
    }
    /// A point mass `m` at `p`: `m [p; 1][p; 1]ᵀ` (rank one).
    pub fn point_mass(mass: f64, position: &Vec3) -> Self {
        let v = nalgebra::Vector4::new(position.x, position.y, position.z, 1.0);
        PseudoInertia { j: v * v.transpose() * mass }
    }
    /// Mass m (kg).
    pub fn mass(&self) -> f64 {
        self.j[(3, 3)]
    }
    /// First moment h = m c (kg·m).
    pub fn first_moment(&self) -> Vec3 {
        Vec3::new(self.j[(0, 3)], self.j[(1, 3)], self.j[(2, 3)])
    }
    /// Second moment about the origin, `Σ = ∫ r rᵀ dm` (kg·m²).
    pub fn second_moment(&self) -> Matrix3<f64> {
        self.j.fixed_view::<3, 3>(0, 0).into_owned()
    }
    /// Mass, mass centre and inertia about the mass centre; `None` unless the mass is
    /// positive and finite.
    pub fn mass_com_inertia(&self) -> Option<(f64, Vec3, Sym3)> {
        let m = self.mass();
        if !(m > 0.0 && m.is_finite()) {
            return None;
        }
        let si = self.spatial();
        let c = si.com();
        Some((m, c.clone(), si.inertia.add_point_mass(&(-m), &c)))
    }
    /// Central second moment `Σ_C = Σ − h hᵀ / m` (kg·m²); `None` unless the mass is positive.
    pub fn central_second_moment(&self) -> Option<Matrix3<f64>> {
        let m = self.mass();
        if !(m > 0.0 && m.is_finite()) {
            return None;
        }
        let h = Vector3::new(self.j[(0, 3)], self.j[(1, 3)], self.j[(2, 3)]);
        Some(self.second_moment() - h * h.transpose() / m)
    }
    /// Eigenvalues in ascending order.
    pub fn eigenvalues(&self) -> [f64; 4] {
        sorted_eigenvalues(&self.j)
    }
    /// Smallest eigenvalue (≥ 0 ⇔ physically realizable).
    pub fn min_eigenvalue(&self) -> f64 {
        self.eigenvalues()[0]
    }
    /// True when J ⪰ −rtol·‖J‖_F·1: realizable up to a relative tolerance.
    pub fn is_physical(&self, rtol: f64) -> bool {
        self.min_eigenvalue() >= -rtol * self.j.norm()
    }
    /// The nearest pseudo-inertia (Frobenius norm) with `J − floor ⪰ 0`; see [`project_psd`].
    pub fn project(&self, floor: &Matrix4<f64>) -> PseudoInertia {
        PseudoInertia { j: project_psd(&self.j, floor) }
    }
    /// The margin matrix `ε m diag(ℓ², ℓ², ℓ², 1)` (kg·m², kg): `J ⪰` it means the link,
    /// minus a small body of mass εm at its origin with second moment εmℓ²·1 (an isotropic
    /// spread of radius of gyration ~ℓ), is still a physical body; see
    /// [`crate::design::Margin`].
    pub fn margin_matrix(epsilon: f64, mass: f64, length: f64) -> Matrix4<f64> {
        let l2 = length * length;
        Matrix4::from_diagonal(&nalgebra::Vector4::new(l2, l2, l2, 1.0)) * (epsilon * mass)
    }
}

impl Add for PseudoInertia {
    type Output = PseudoInertia;
    fn add(self, o: PseudoInertia) -> PseudoInertia {
        PseudoInertia { j: self.j + o.j }
    }
}

impl Sub for PseudoInertia {
    type Output = PseudoInertia;
    fn sub(self, o: PseudoInertia) -> PseudoInertia {
        PseudoInertia { j: self.j - o.j }
    }
}

/// Eigenvalues of a symmetric 4x4 matrix in ascending order ([`symmetric_eigen`]).
pub(crate) fn sorted_eigenvalues(m: &Matrix4<f64>) -> [f64; 4] {
    let mut e: [f64; 4] = symmetric_eigen(m).0.into();
    e.sort_by(|a, b| a.total_cmp(b));
    e
}

pub use crate::linalg::symmetric_eigen;

/// Exact Frobenius-norm projection of the symmetric matrix `y` onto `{X : X − floor ⪰ 0}`:
/// `floor + V max(Λ, 0) Vᵀ` where `y − floor = V Λ Vᵀ` ([`symmetric_eigen`]). The Frobenius
/// norm is unitarily invariant, so clipping the negative eigenvalues of the shifted matrix is
/// the nearest point of the shifted cone (Higham 1988).
///
/// ```
/// use denoc::design::project_psd;
/// use nalgebra::Matrix4;
/// let y = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, -2.0, 3.0, 0.5));
/// let x = project_psd(&y, &Matrix4::zeros());
/// assert!((x - Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 0.0, 3.0, 0.5))).norm() < 1e-15);
/// ```
pub fn project_psd(y: &Matrix4<f64>, floor: &Matrix4<f64>) -> Matrix4<f64> {
    let d = (y + y.transpose()) * 0.5 - floor;
    // Inside (positive definite): nothing to do. Cholesky is much cheaper than an eigensolve.
    if d.cholesky().is_some() {
        return *y;
    }
    let (lambda, v) = symmetric_eigen(&d);
    let mut clipped = Matrix4::zeros();
    for k in 0..4 {
        if lambda[k] > 0.0 {
            let col = v.column(k);
            clipped += col * col.transpose() * lambda[k];
        }
    }
    floor + (clipped + clipped.transpose()) * 0.5
}

//! The explicit DeNOC matrices of Saha's formulation, as dense matrices: a test oracle and a
//! teaching aid, never a fast path. The derivation is in `docs/theory.md#denoc`.
//!
//! With every quantity in the base frame and twists `t_i = [ω_i; v_i]` at the link origins
//! O_i (on joint axis i), the generalized twist `t = [t_1; …; t_n]` is
//!
//! ```text
//! t = T_l T_d θ̇                                  (eqs. 3–4)
//! T_l: 6n×6n block lower-triangular, block (i, j) = A_ij = [[1, 0], [−a_ji×, 1]], a_ji = O_j→O_i
//! T_d: 6n×n block diagonal, block i = p_i = [e_i; 0] (revolute) or [0; e_i] (prismatic)
//! ```
//! and the uncoupled Newton–Euler equations of the links about their origins,
//! `w_i = M_i ṫ_i + W_i M_i E_i t_i` with
//!
//! ```text
//! M_i = [[I_i, m_i d_i×], [−m_i d_i×, m_i 1]]   (I_i about O_i, d_i = O_i→C_i)
//! W_i = [[ω_i×, 0], [0, ω_i×]],   E_i = [[1, 0], [0, 0]]
//! ```
//! premultiplied by the DeNOC matrices `T = T_l T_d` give the equations of motion (eq. 2a):
//!
//! ```text
//! I = T_dᵀ T_lᵀ M T_l T_d                               (the GIM)
//! C_denoc = T_dᵀ T_lᵀ (M Ṫ_l T_d + M T_l Ṫ_d + W M E T_l T_d)   (convective inertia matrix)
//! τ = I θ̈ + C_denoc θ̇ + g,  g = −T_dᵀ T_lᵀ w_gravity
//! ```
//! `Ṫ_l` has blocks `[[0, 0], [−ȧ_ji×, 0]]` with `ȧ_ji = v_i − v_j`; `Ṫ_d` has `ė_i = ω_i × e_i`.
//!
//! `C_denoc` gives the same Coriolis and centrifugal forces `C_denoc θ̇` as the Christoffel
//! matrix of [`crate::dynamics::coriolis()`], but it is a different matrix: only the Christoffel
//! form is unique and satisfies `İ = C + Cᵀ`. Both are exposed; the CLI reports the
//! Christoffel form.

use super::{forward_kinematics, Workspace};
use crate::spatial::{JointKind, Vec3};
use crate::{Result, Robot};
use nalgebra::{DMatrix, DVector, Matrix3};

/// The DeNOC matrices of a robot at one state (θ, θ̇), all in the base frame.
#[derive(Clone, Debug)]
pub struct DenocMatrices {
    /// T_l (6n×6n): twist propagation.
    pub t_l: DMatrix<f64>,
    /// T_d (6n×n): joint-motion propagation.
    pub t_d: DMatrix<f64>,
    /// M (6n×6n): block-diagonal link mass matrices about the link origins.
    pub m: DMatrix<f64>,
    /// W (6n×6n): block-diagonal angular-velocity cross-product matrices.
    pub w: DMatrix<f64>,
    /// E (6n×6n): block-diagonal selector of the angular parts.
    pub e: DMatrix<f64>,
    /// Ṫ_l (6n×6n).
    pub t_l_dot: DMatrix<f64>,
    /// Ṫ_d (6n×n).
    pub t_d_dot: DMatrix<f64>,
    /// Generalized twist t = T_l T_d θ̇ (6n).
    pub twist: DVector<f64>,
    /// Gravity wrenches on the links about their origins (6n).
    pub w_gravity: DVector<f64>,
}

fn cross_matrix(a: &Vec3) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

fn to_na(a: &Vec3) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::new(a.x, a.y, a.z)
}

impl DenocMatrices {
    /// Build every matrix at joint values `q` and rates `qd`.
    ///
    /// # Errors
    /// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for bad vectors.
    ///
    /// ```
    /// use denoc::dynamics::{self, reference::DenocMatrices, Workspace};
    /// let robot = denoc::model::bundled("planar-3r").unwrap();
    /// let q = [0.2, -0.4, 0.9];
    /// let d = DenocMatrices::at(&robot, &q, &[0.0; 3]).unwrap();
    /// let mut ws = Workspace::new(&robot);
    /// let fast = dynamics::gim(&robot, &mut ws, &q).unwrap().to_dmatrix();
    /// assert!((d.gim() - fast).abs().max() < 1e-12);
    /// ```
    pub fn at(robot: &Robot, q: &[f64], qd: &[f64]) -> Result<DenocMatrices> {
        super::check_vector(robot, "qd", qd)?;
        let n = robot.dof();
        let mut ws = Workspace::new(robot);
        let frames = forward_kinematics(robot, &mut ws, q)?.to_vec();
        let origin: Vec<Vec3> = frames.iter().map(|f| f.translation.clone()).collect();
        let axis: Vec<Vec3> = frames.iter().map(|f| f.rotation.col(2)).collect();
        let mut t_d = DMatrix::zeros(6 * n, n);
        for (i, joint) in robot.joints().iter().enumerate() {
            let row = match joint.kind {
                JointKind::Revolute => 6 * i,
                JointKind::Prismatic => 6 * i + 3,
            };
            t_d.view_mut((row, i), (3, 1)).copy_from(&to_na(&axis[i]));
        }
        let mut t_l = DMatrix::zeros(6 * n, 6 * n);
        for i in 0..n {
            for j in 0..=i {
                let a_ji = &origin[i] - &origin[j];
                t_l.view_mut((6 * i, 6 * j), (6, 6)).fill_with_identity();
                t_l.view_mut((6 * i + 3, 6 * j), (3, 3)).copy_from(&(-cross_matrix(&a_ji)));
            }
        }
        let twist = &t_l * &t_d * DVector::from_row_slice(qd);
        let omega = |i: usize| Vec3::new(twist[6 * i], twist[6 * i + 1], twist[6 * i + 2]);
        let vel = |i: usize| Vec3::new(twist[6 * i + 3], twist[6 * i + 4], twist[6 * i + 5]);
        let mut m = DMatrix::zeros(6 * n, 6 * n);
        let mut w = DMatrix::zeros(6 * n, 6 * n);
        let mut e = DMatrix::zeros(6 * n, 6 * n);
        let mut w_gravity = DVector::zeros(6 * n);
        let g = robot.gravity();
        for (i, link) in robot.links().iter().enumerate() {
            let r = &frames[i].rotation;
            let mass = link.inertial.mass;
            let d = r.mul_vec(&link.inertial.com);
            let inertia_o = link.inertial.inertia.rotated(r).add_point_mass(&mass, &d);
            let i_o = Matrix3::from_row_slice(&inertia_o.to_rows().concat());
            let md = cross_matrix(&d) * mass;
            let mut block = DMatrix::zeros(6, 6);
            block.view_mut((0, 0), (3, 3)).copy_from(&i_o);
            block.view_mut((0, 3), (3, 3)).copy_from(&md);
            block.view_mut((3, 0), (3, 3)).copy_from(&(-md));
            block.view_mut((3, 3), (3, 3)).fill_diagonal(mass);
            m.view_mut((6 * i, 6 * i), (6, 6)).copy_from(&block);
            let om = cross_matrix(&omega(i));
            w.view_mut((6 * i, 6 * i), (3, 3)).copy_from(&om);
            w.view_mut((6 * i + 3, 6 * i + 3), (3, 3)).copy_from(&om);
            e.view_mut((6 * i, 6 * i), (3, 3)).fill_with_identity();
            let f = g.scale(&mass);
            w_gravity.rows_mut(6 * i, 3).copy_from(&to_na(&d.cross(&f)));
            w_gravity.rows_mut(6 * i + 3, 3).copy_from(&to_na(&f));
        }
        let mut t_l_dot = DMatrix::zeros(6 * n, 6 * n);
        for i in 0..n {
            for j in 0..i {
                let a_dot = &vel(i) - &vel(j);
                t_l_dot.view_mut((6 * i + 3, 6 * j), (3, 3)).copy_from(&(-cross_matrix(&a_dot)));
            }
        }
        let mut t_d_dot = DMatrix::zeros(6 * n, n);
        for (i, joint) in robot.joints().iter().enumerate() {
            let e_dot = omega(i).cross(&axis[i]);
            let row = match joint.kind {
                JointKind::Revolute => 6 * i,
                JointKind::Prismatic => 6 * i + 3,
            };
            t_d_dot.view_mut((row, i), (3, 1)).copy_from(&to_na(&e_dot));
        }
        Ok(DenocMatrices { t_l, t_d, m, w, e, t_l_dot, t_d_dot, twist, w_gravity })
    }

    /// The DeNOC matrix T = T_l T_d (6n×n), the natural orthogonal complement.
    ///
    /// ```
    /// use denoc::dynamics::reference::DenocMatrices;
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let t = DenocMatrices::at(&robot, &[0.0, 0.0], &[0.0; 2]).unwrap().t();
    /// assert_eq!(t.shape(), (12, 2));
    /// // rows 9..12: velocity of O_2 (1 m out along x) per unit joint rate
    /// assert!((t[(10, 0)] - 1.0).abs() < 1e-12); // joint 1 moves it along y
    /// assert!(t.view((9, 1), (3, 1)).iter().all(|x| x.abs() < 1e-12)); // joint 2 turns about it
    /// ```
    pub fn t(&self) -> DMatrix<f64> {
        &self.t_l * &self.t_d
    }

    /// I = T_dᵀ T_lᵀ M T_l T_d (eq. 2a).
    ///
    /// ```
    /// use denoc::{model, dynamics::{self, reference::DenocMatrices, Workspace}};
    /// let robot = model::bundled("puma560").unwrap();
    /// let q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
    /// let explicit = DenocMatrices::at(&robot, &q, &[0.0; 6]).unwrap().gim();
    /// let fast = dynamics::gim(&robot, &mut Workspace::new(&robot), &q).unwrap().to_dmatrix();
    /// assert!((explicit - fast).abs().max() < 1e-12);
    /// ```
    pub fn gim(&self) -> DMatrix<f64> {
        let t = self.t();
        t.transpose() * &self.m * t
    }

    /// C_denoc = T_dᵀ T_lᵀ (M Ṫ_l T_d + M T_l Ṫ_d + W M E T_l T_d) (eq. 2a, convective form).
    ///
    /// ```
    /// use denoc::{model, dynamics::{self, reference::DenocMatrices, Workspace}};
    /// let robot = model::bundled("ur5").unwrap();
    /// let (q, qd) = ([0.1, -0.4, 0.3, 0.2, 0.5, -0.1], [0.5, -1.0, 0.8, 0.2, -0.3, 1.1]);
    /// let c_qd = DenocMatrices::at(&robot, &q, &qd).unwrap().convective() * nalgebra::DVector::from_row_slice(&qd);
    /// // C θ̇ = τ(θ, θ̇, 0) − g(θ)
    /// let mut ws = Workspace::new(&robot);
    /// let tau = dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &[0.0; 6]).unwrap().to_vec();
    /// let g = dynamics::gravity(&robot, &mut ws, &q).unwrap();
    /// assert!((0..6).all(|i| (c_qd[i] - (tau[i] - g[i])).abs() < 1e-10));
    /// ```
    pub fn convective(&self) -> DMatrix<f64> {
        let t = self.t();
        let t_dot = &self.t_l_dot * &self.t_d + &self.t_l * &self.t_d_dot;
        t.transpose() * (&self.m * t_dot + &self.w * &self.m * &self.e * &t)
    }

    /// g = −T_dᵀ T_lᵀ w_gravity.
    ///
    /// ```
    /// use denoc::{model, dynamics::{self, reference::DenocMatrices, Workspace}};
    /// let robot = model::bundled("stanford").unwrap(); // joint 3 prismatic
    /// let q = [0.3, -0.8, 0.25, 0.1, 0.6, -0.2];
    /// let explicit = DenocMatrices::at(&robot, &q, &[0.0; 6]).unwrap().gravity();
    /// let fast = dynamics::gravity(&robot, &mut Workspace::new(&robot), &q).unwrap().to_vec();
    /// assert!((0..6).all(|i| (explicit[i] - fast[i]).abs() < 1e-10));
    /// ```
    pub fn gravity(&self) -> DVector<f64> {
        -(self.t().transpose() * &self.w_gravity)
    }

    /// τ = I θ̈ + C_denoc θ̇ + g at this state.
    ///
    /// # Panics
    /// Never for `qdd` of length n; a wrong length is a programming error (test oracle).
    ///
    /// ```
    /// use denoc::{model, dynamics::{self, reference::DenocMatrices, Workspace}};
    /// let robot = model::bundled("panda").unwrap();
    /// let (q, qd, qdd) = ([0.1, -0.4, 0.3, -1.2, 0.5, 1.0, -0.1], [0.5, -1.0, 0.8, 0.2, -0.3, 1.1, 0.4], [1.0; 7]);
    /// let explicit = DenocMatrices::at(&robot, &q, &qd).unwrap().inverse_dynamics(&qd, &qdd);
    /// let mut ws = Workspace::new(&robot);
    /// let fast = dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap();
    /// assert!((0..7).all(|i| (explicit[i] - fast[i]).abs() < 1e-10));
    /// ```
    pub fn inverse_dynamics(&self, qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        self.gim() * DVector::from_row_slice(qdd) + self.convective() * DVector::from_row_slice(qd) + self.gravity()
    }

    /// Kinetic energy Σ ½ t_iᵀ M_i t_i.
    ///
    /// ```
    /// use denoc::dynamics::reference::DenocMatrices;
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// // stretched out, turning at 2 rad/s about the shoulder: ½ I11 ω² with
    /// // I11 = m₁a₁²/3 + m₂a₂²/12 + m₂(a₁ + a₂/2)² = 2/3 + 0.08 + 1.5 · 1.4²
    /// let d = DenocMatrices::at(&robot, &[0.0, 0.0], &[2.0, 0.0]).unwrap();
    /// assert!((d.kinetic_energy() - 0.5 * (2.0 / 3.0 + 0.08 + 1.5 * 1.96) * 4.0).abs() < 1e-12);
    /// ```
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.twist.dot(&(&self.m * &self.twist))
    }
}

//! Forward dynamics θ̈ = I⁻¹(τ − C θ̇ − g): the recursive O(n) articulated-body algorithm,
//! and the O(n³) route through the GIM and an LDLᵀ factorisation.

use super::gim::gim_from_workspace;
use super::inverse::{inverse_dynamics_from_workspace, Gravity};
use super::kinematics::update_joint_placements;
use super::workspace::{check_vector, Workspace};
use super::JointMatrix;
use crate::spatial::{JointKind, Mat3, SpatialInertia, Sym3, Twist, Vec3, Wrench};
use crate::{linalg, Error, Result, Robot};

/// Buffers of the forward-dynamics kernels.
#[derive(Clone, Debug)]
pub(crate) struct Buffers {
    /// Articulated-body inertias M̂_i (frame i).
    articulated: Vec<ArticulatedInertia>,
    /// Bias wrenches ŵ_i (frame i).
    bias: Vec<Wrench>,
    /// Velocity-product accelerations c_i = t_i × p_i θ̇_i (frame i).
    c: Vec<Twist>,
    /// U_i = M̂_i p_i.
    u_col: Vec<Wrench>,
    /// 1 / D_i, D_i = p_iᵀ M̂_i p_i.
    d_inv: Vec<f64>,
    /// u_i = τ_i − p_iᵀ ŵ_i.
    u: Vec<f64>,
    /// The result θ̈.
    qdd: Vec<f64>,
    /// Zero joint accelerations (the θ̈ of the nonlinear-effects call).
    zeros: Vec<f64>,
    /// The LDLᵀ factors of the GIM (strict lower triangle: L; diagonal: D).
    ldl: JointMatrix,
    /// Scratch row of the factorisation.
    scratch: Vec<f64>,
}

impl Buffers {
    /// Buffers for `n` joints.
    pub(crate) fn new(n: usize) -> Self {
        Buffers {
            articulated: vec![ArticulatedInertia::zero(); n],
            bias: vec![Wrench::zero(); n],
            c: vec![Twist::zero(); n],
            u_col: vec![Wrench::zero(); n],
            d_inv: vec![0.0; n],
            u: vec![0.0; n],
            qdd: vec![0.0; n],
            zeros: vec![0.0; n],
            ldl: JointMatrix::zeros(n),
            scratch: vec![0.0; n],
        }
    }
}

/// A symmetric 6x6 articulated-body inertia `[[A, B], [Bᵀ, C]]` acting on `[ω; v]`, kept as
/// its 3x3 blocks (a rigid body's is `[[I_O, h×], [−h×, m 1]]`; articulation breaks that
/// structure, so it needs 21 numbers instead of 10).
#[derive(Clone, Debug)]
struct ArticulatedInertia {
    a: Sym3,
    b: Mat3,
    c: Sym3,
}

impl ArticulatedInertia {
    fn zero() -> Self {
        ArticulatedInertia { a: Sym3::zero(), b: Mat3::from_rows([[0.0; 3]; 3]), c: Sym3::zero() }
    }
    /// The rigid body's spatial inertia as a 6x6 one.
    #[inline(always)]
    fn from_rigid(m: &SpatialInertia) -> Self {
        let h = &m.h;
        ArticulatedInertia {
            a: m.inertia.clone(),
            b: Mat3::from_rows([[0.0, -h.z, h.y], [h.z, 0.0, -h.x], [-h.y, h.x, 0.0]]),
            c: Sym3::new(m.mass, m.mass, m.mass, 0.0, 0.0, 0.0),
        }
    }
    /// `M̂ t = [A ω + B v; Bᵀ ω + C v]`.
    #[inline(always)]
    fn mul_twist(&self, t: &Twist) -> Wrench {
        Wrench::new(&self.a.mul_vec(&t.w) + &self.b.mul_vec(&t.v), &self.b.tr_mul_vec(&t.w) + &self.c.mul_vec(&t.v))
    }
    /// `M̂ p` for the joint's unit twist p (a column of M̂).
    #[inline(always)]
    fn column(&self, kind: JointKind) -> Wrench {
        match kind {
            // column 3: [A ẑ; Bᵀ ẑ]
            JointKind::Revolute => {
                Wrench::new(self.a.col_z(), Vec3::new(self.b.m[2][0], self.b.m[2][1], self.b.m[2][2]))
            }
            // column 6: [B ẑ; C ẑ]
            JointKind::Prismatic => Wrench::new(self.b.col(2), self.c.col_z()),
        }
    }
    /// `M̂ − k U Uᵀ`.
    #[inline(always)]
    fn sub_outer(&mut self, u: &Wrench, k: f64) {
        let (n, f) = (u.n.scale(&k), &u.f);
        sub_sym_outer(&mut self.a, &n, &u.n);
        sub_sym_outer(&mut self.c, &f.scale(&k), f);
        let b = &mut self.b.m;
        for (r, nr) in b.iter_mut().zip([n.x, n.y, n.z]) {
            r[0] -= nr * f.x;
            r[1] -= nr * f.y;
            r[2] -= nr * f.z;
        }
    }
    /// `Aᵀ M̂ A`: the same inertia about O_{i−1} in frame i−1, for frame i placed at
    /// (R, p) in frame i−1. With the blocks rotated (`X_r = R X Rᵀ`) and P = [p]:
    /// `A' = A_r − B_r P + P B_rᵀ − P C_r P`, `B' = B_r + P C_r`, `C' = C_r`.
    #[inline(always)]
    fn to_parent(&self, r: &Mat3, p: &Vec3) -> ArticulatedInertia {
        let a = self.a.rotated(r);
        let c = self.c.rotated(r);
        let b = r.mul_mat(&self.b).mul_mat(&r.transpose());
        // P C_r column by column, P B_rᵀ column k = p × (row k of B_r)
        let (c0, c1) = (Vec3::new(c.xx, c.xy, c.xz), Vec3::new(c.xy, c.yy, c.yz));
        let pc = Mat3::from_cols(p.cross(&c0), p.cross(&c1), p.cross(&c.col_z()));
        let row = |k: usize| Vec3::new(b.m[k][0], b.m[k][1], b.m[k][2]);
        let pbt = [p.cross(&row(0)), p.cross(&row(1)), p.cross(&row(2))];
        // P C_r P: row i is (row i of P C_r) × p
        let pcp = |i: usize| Vec3::new(pc.m[i][0], pc.m[i][1], pc.m[i][2]).cross(p);
        let (q0, q1, q2) = (pcp(0), pcp(1), pcp(2));
        let a = Sym3::new(
            a.xx + 2.0 * pbt[0].x - q0.x,
            a.yy + 2.0 * pbt[1].y - q1.y,
            a.zz + 2.0 * pbt[2].z - q2.z,
            a.xy + pbt[1].x + pbt[0].y - q0.y,
            a.xz + pbt[2].x + pbt[0].z - q0.z,
            a.yz + pbt[2].y + pbt[1].z - q1.z,
        );
        let mut b = b;
        for i in 0..3 {
            for j in 0..3 {
                b.m[i][j] += pc.m[i][j];
            }
        }
        ArticulatedInertia { a, b, c }
    }
    #[inline(always)]
    fn add_assign(&mut self, o: &ArticulatedInertia) {
        self.a += &o.a;
        self.c += &o.c;
        for (r, s) in self.b.m.iter_mut().zip(&o.b.m) {
            r[0] += s[0];
            r[1] += s[1];
            r[2] += s[2];
        }
    }
}

/// `S −= a bᵀ` for `a bᵀ` symmetric (a ∥ b).
#[inline(always)]
fn sub_sym_outer(s: &mut Sym3, a: &Vec3, b: &Vec3) {
    s.xx -= a.x * b.x;
    s.yy -= a.y * b.y;
    s.zz -= a.z * b.z;
    s.xy -= a.x * b.y;
    s.xz -= a.x * b.z;
    s.yz -= a.y * b.z;
}

/// Forward dynamics θ̈ = I⁻¹(τ − C θ̇ − g) by the recursive articulated-body algorithm, O(n).
///
/// All link-i quantities in frame i (the frames of [`super::inverse_dynamics`]); gravity
/// enters as the base acceleration ṫ_0 = −g. The recursion (Featherstone's articulated-body
/// algorithm, the same as Saha's DeNOC-based recursive forward dynamics, which decouples
/// I = Uᵀ D U with the same articulated inertias and pivots):
///
/// ```text
/// t_i = A_{i,i−1} t_{i−1} + p_i θ̇_i,  c_i = t_i × p_i θ̇_i                 (base to tip)
/// M̂_i = M_i,  ŵ_i = t_i ×* M_i t_i
/// U_i = M̂_i p_i,  D_i = p_iᵀ U_i,  u_i = τ_i − p_iᵀ ŵ_i                    (tip to base)
/// M̂_{i−1} += A_{i,i−1}ᵀ (M̂_i − U_i U_iᵀ / D_i) A_{i,i−1}
/// ŵ_{i−1} += A_{i,i−1}ᵀ (ŵ_i + (M̂_i − U_i U_iᵀ / D_i) c_i + U_i u_i / D_i)
/// ṫ_i' = A_{i,i−1} ṫ_{i−1} + c_i,  θ̈_i = (u_i − U_iᵀ ṫ_i') / D_i,  ṫ_i = ṫ_i' + p_i θ̈_i   (base to tip)
/// ```
/// Featherstone, *Rigid Body Dynamics Algorithms* (2008), §7.3; Saha 1999 (DeNOC recursive
/// forward dynamics) and Saha 1997 (the U D Uᵀ decomposition of the GIM behind it).
///
/// | symbol | code | type | frame |
/// |---|---|---|---|
/// | t_i, ṫ_i | `ws.v[i]`, `ws.a[i]` | `Twist` | link i at O_i |
/// | c_i | `c[i]` | `Twist` | link i |
/// | M̂_i | `articulated[i]` | 3x3 blocks (21 numbers) | link i |
/// | ŵ_i | `bias[i]` | `Wrench` | link i |
/// | U_i, 1/D_i, u_i | `u_col[i]`, `d_inv[i]`, `u[i]` | | link i |
///
/// Cost O(n): one 6x6 articulated-inertia shift (3x3 blocks, closed form) per joint. Units:
/// rad/s² for revolute joints, m/s² for prismatic ones (τ in N·m and N).
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for a bad `q`, `qd` or
/// `tau`; [`crate::Error::SingularInertia`] when a pivot D_i is not positive (only possible
/// for a model built without validation, e.g. with massless links).
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let (q, qd, qdd) = ([0.3, -0.8], [0.5, 1.0], [1.0, -2.0]);
/// let tau = dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
/// let back = dynamics::forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap();
/// assert!((back[0] - 1.0).abs() < 1e-12 && (back[1] + 2.0).abs() < 1e-12);
/// ```
pub fn forward_dynamics<'w>(
    robot: &Robot,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'w [f64]> {
    ws.set_q(robot, q)?;
    check_vector(robot, "qd", qd)?;
    check_vector(robot, "tau", tau)?;
    articulated_body(robot, ws, qd, tau)
}

/// The articulated-body recursion at the positions already in the workspace.
fn articulated_body<'w>(robot: &Robot, ws: &'w mut Workspace, qd: &[f64], tau: &[f64]) -> Result<&'w [f64]> {
    let n = robot.dof();
    update_joint_placements(robot, ws);
    let (joints, parents, inertias) = (robot.joints(), robot.parents(), robot.spatial_inertias());
    let b = &mut ws.forward;
    // t_i = A t_{i−1} + p_i θ̇_i;  c_i = t_i × p_i θ̇_i;  M̂_i = M_i;  ŵ_i = t_i ×* M_i t_i
    for i in 0..n {
        let rate = joints[i].rate();
        let v_parent = match parents[i] {
            Some(p) => ws.x[i].apply(&ws.v[p]),
            None => Twist::zero(),
        };
        let v = v_parent.add(&rate.twist(&qd[i]));
        b.c[i] = rate.cross_from(&v, &qd[i]);
        b.bias[i] = v.cross_force(&inertias[i].mul_twist(&v));
        b.articulated[i] = ArticulatedInertia::from_rigid(&inertias[i]);
        ws.v[i] = v;
    }
    // U_i, D_i, u_i; then M̂_{i−1} += Aᵀ (M̂_i − U Uᵀ/D) A,  ŵ_{i−1} += Aᵀ (ŵ_i + M̂ᵃ_i c_i + U u/D)
    for i in (0..n).rev() {
        let kind = joints[i].kind;
        let u_col = b.articulated[i].column(kind);
        let d = joints[i].rate().project(&u_col);
        if d <= 0.0 || d.is_nan() {
            return Err(Error::SingularInertia { joint: i + 1, pivot: i, value: d });
        }
        let d_inv = 1.0 / d;
        let u = tau[i] - joints[i].rate().project(&b.bias[i]);
        if let Some(p) = parents[i] {
            let (head, tail) = b.articulated.split_at_mut(i);
            let articulated = &mut tail[0];
            articulated.sub_outer(&u_col, d_inv);
            let bias = b.bias[i]
                .add(&articulated.mul_twist(&b.c[i]))
                .add(&Wrench::new(u_col.n.scale(&(u * d_inv)), u_col.f.scale(&(u * d_inv))));
            let x = &ws.x[i];
            head[p].add_assign(&articulated.to_parent(&x.rotation, &x.translation));
            let back = x.apply_transpose(&bias);
            b.bias[p].add_assign(&back);
        }
        b.u_col[i] = u_col;
        b.d_inv[i] = d_inv;
        b.u[i] = u;
    }
    // ṫ_i' = A ṫ_{i−1} + c_i;  θ̈_i = (u_i − U_iᵀ ṫ_i') / D_i;  ṫ_i = ṫ_i' + p_i θ̈_i
    let base_acc = Twist::new(Vec3::zero(), -robot.gravity().clone());
    for i in 0..n {
        let rate = joints[i].rate();
        let a_parent = match parents[i] {
            Some(p) => ws.x[i].apply(&ws.a[p]),
            None => ws.x[i].apply(&base_acc),
        };
        let a = a_parent.add(&b.c[i]);
        let qdd = (b.u[i] - a.dot(&b.u_col[i])) * b.d_inv[i];
        ws.a[i] = a.add(&rate.twist(&qdd));
        b.qdd[i] = qdd;
    }
    Ok(&b.qdd)
}

/// Nonlinear effects C(θ, θ̇) θ̇ + g(θ): inverse dynamics with θ̈ = 0.
///
/// ```text
/// n(θ, θ̇) = τ(θ, θ̇, 0) = C θ̇ + g
/// ```
/// The recursion of [`super::inverse_dynamics`] with ṫ_i = A ṫ_{i−1} + t_i × p_i θ̇_i
/// (no p_i θ̈_i term). Cost O(n). Units: N·m for revolute joints, N for prismatic ones.
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for a bad `q` or `qd`.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("planar-3r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let q = [0.2, 0.4, -0.3];
/// let at_rest = dynamics::nonlinear_effects(&robot, &mut ws, &q, &[0.0; 3]).unwrap().to_vec();
/// let g = dynamics::gravity(&robot, &mut ws, &q).unwrap();
/// assert!(at_rest.iter().zip(g).all(|(a, b)| (a - b).abs() < 1e-12));
/// ```
pub fn nonlinear_effects<'w>(robot: &Robot, ws: &'w mut Workspace, q: &[f64], qd: &[f64]) -> Result<&'w [f64]> {
    ws.set_q(robot, q)?;
    check_vector(robot, "qd", qd)?;
    Ok(nonlinear_effects_from_workspace(robot, ws, qd))
}

fn nonlinear_effects_from_workspace<'w>(robot: &Robot, ws: &'w mut Workspace, qd: &[f64]) -> &'w [f64] {
    // moving the buffer out and back does not allocate (an empty Vec owns no memory)
    let zeros = std::mem::take(&mut ws.forward.zeros);
    inverse_dynamics_from_workspace(robot, ws, qd, &zeros, Gravity::Included);
    ws.forward.zeros = zeros;
    &ws.tau
}

/// Forward dynamics through the GIM: θ̈ = I⁻¹(τ − n) with n = C θ̇ + g, I = L D Lᵀ.
///
/// ```text
/// n = τ_RNEA(θ, θ̇, 0),  I = GIM(θ)                    (O(n), O(n²))
/// d_j = i_jj − Σ_{k<j} l_jk² d_k,  l_ij = (i_ij − Σ_{k<j} l_ik l_jk d_k) / d_j   (i > j)
/// L y = τ − n,  z = D⁻¹ y,  Lᵀ θ̈ = z
/// ```
/// The dense LDLᵀ factorisation (no square roots) is [`crate::linalg::ldl`], in place on the
/// workspace buffers. Equal to [`forward_dynamics`] up
/// to rounding; that one is O(n) and faster for all but the shortest chains.
///
/// | symbol | code | type |
/// |---|---|---|
/// | I | `ws.gim` | `Gim` |
/// | n | `ws.tau` | `[f64]` |
/// | L, D | `ldl` (strict lower triangle, diagonal) | `JointMatrix` |
///
/// Cost O(n³/6) for the factorisation on top of the GIM's O(n²). Units as
/// [`forward_dynamics`].
///
/// # Errors
/// [`crate::Error::DimensionMismatch`] or [`crate::Error::NonFinite`] for a bad `q`, `qd` or
/// `tau`; [`crate::Error::SingularInertia`] with the failing pivot when the GIM is not
/// positive definite.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("planar-3r").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let (q, qd, tau) = ([0.1, 0.5, -0.4], [0.3, -0.2, 0.9], [4.0, -1.0, 0.5]);
/// let by_ldl = dynamics::forward_dynamics_cholesky(&robot, &mut ws, &q, &qd, &tau).unwrap().to_vec();
/// let by_aba = dynamics::forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap();
/// assert!(by_ldl.iter().zip(by_aba).all(|(a, b)| (a - b).abs() < 1e-10));
/// ```
pub fn forward_dynamics_cholesky<'w>(
    robot: &Robot,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'w [f64]> {
    ws.set_q(robot, q)?;
    check_vector(robot, "qd", qd)?;
    check_vector(robot, "tau", tau)?;
    let n = robot.dof();
    nonlinear_effects_from_workspace(robot, ws, qd);
    gim_from_workspace(robot, ws);
    let b = &mut ws.forward;
    b.ldl.as_mut_slice().copy_from_slice(ws.gim.as_slice());
    linalg::ldl(b.ldl.as_mut_slice(), n, &mut b.scratch)?;
    for i in 0..n {
        b.qdd[i] = tau[i] - ws.tau[i];
    }
    linalg::ldl_solve(b.ldl.as_slice(), &mut b.qdd)?;
    Ok(&b.qdd)
}

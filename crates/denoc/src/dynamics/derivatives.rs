//! First derivatives of the inverse and forward dynamics by forward-mode automatic
//! differentiation: the division-free inverse-dynamics and gravity kernels run on the dual
//! scalar [`Dual`], [`LANES`] tangent directions per pass.

use super::gravity::gravity_from_positions;
use super::inverse::{inverse_dynamics_from_positions, Gravity};
use super::workspace::{check_vector, Workspace};
use super::{forward_dynamics, gim, JointMatrix};
use crate::linalg::{ldl, ldl_solve};
use crate::scalar::Dual;
use crate::spatial::{JointKind, JointPosition};
use crate::{Error, Result, Robot};

/// Tangent directions carried by one pass of a kernel over [`Dual`]: the 2n directions
/// (q_1..q_n, q̇_1..q̇_n) are processed in ⌈2n / LANES⌉ passes, the last one padded with
/// unused lanes.
pub const LANES: usize = 8;

type D = Dual<LANES>;

/// The buffers of the derivative kernels, sized for one robot: the arm and a [`Workspace`]
/// over [`Dual`]`<`[`LANES`]`>`, an `f64` workspace, the seeded inputs and the n × n results.
/// Building it allocates; calling a kernel with it does not.
///
/// The kernels take the robot too (for the `f64` parts); it must be the robot the workspace
/// was built from.
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let ws = denoc::dynamics::DerivativeWorkspace::new(&robot);
/// assert_eq!(ws.dof(), 2);
/// ```
#[derive(Clone, Debug)]
pub struct DerivativeWorkspace {
    robot: Robot<D>,
    dual: Workspace<D>,
    ws: Workspace,
    position: Vec<JointPosition<D>>,
    qd: Vec<D>,
    qdd: Vec<D>,
    qdd_f64: Vec<f64>,
    factors: Vec<f64>,
    scratch: Vec<f64>,
    column: Vec<f64>,
    dtau_dq: JointMatrix,
    dtau_dqd: JointMatrix,
    dg_dq: JointMatrix,
    dqdd_dq: JointMatrix,
    dqdd_dqd: JointMatrix,
    minv: JointMatrix,
}

impl DerivativeWorkspace {
    /// Buffers for `robot`.
    ///
    /// ```
    /// let robot = denoc::model::bundled("stanford").unwrap();
    /// assert_eq!(denoc::dynamics::DerivativeWorkspace::new(&robot).dof(), 6);
    /// ```
    pub fn new(robot: &Robot) -> Self {
        let n = robot.dof();
        let dual_robot = robot.map(|x| D::constant(*x));
        let dual = Workspace::new(&dual_robot);
        DerivativeWorkspace {
            position: dual.positions().to_vec(),
            robot: dual_robot,
            dual,
            ws: Workspace::new(robot),
            qd: vec![D::constant(0.0); n],
            qdd: vec![D::constant(0.0); n],
            qdd_f64: vec![0.0; n],
            factors: vec![0.0; n * n],
            scratch: vec![0.0; n],
            column: vec![0.0; n],
            dtau_dq: JointMatrix::zeros(n),
            dtau_dqd: JointMatrix::zeros(n),
            dg_dq: JointMatrix::zeros(n),
            dqdd_dq: JointMatrix::zeros(n),
            dqdd_dqd: JointMatrix::zeros(n),
            minv: JointMatrix::zeros(n),
        }
    }
    /// Number of joints the buffers are sized for.
    ///
    /// ```
    /// let robot = denoc::model::bundled("panda").unwrap();
    /// assert_eq!(denoc::dynamics::DerivativeWorkspace::new(&robot).dof(), 7);
    /// ```
    pub fn dof(&self) -> usize {
        self.ws.dof()
    }

    fn check(&self, robot: &Robot) -> Result<()> {
        if robot.dof() == self.dof() {
            Ok(())
        } else {
            Err(Error::DimensionMismatch {
                what: "derivative workspace (joints)".into(),
                expected: robot.dof(),
                found: self.dof(),
            })
        }
    }

    /// Seed pass `start`: joint positions at q with tangent e_l in lane l = j − start for
    /// direction j < n, velocities q̇ with lane n + j − start; q̈ constant.
    fn seed(&mut self, robot: &Robot, start: usize, q: &[f64], qd: &[f64], qdd: Option<&[f64]>) {
        let n = robot.dof();
        let lane = |dir: usize| (start..start + LANES).contains(&dir).then(|| dir - start);
        for (j, joint) in robot.joints().iter().enumerate() {
            self.position[j] = match joint.kind {
                JointKind::Revolute => {
                    let (cos, sin) = D::cos_sin(q[j], lane(j));
                    JointPosition::Angle { cos, sin }
                }
                JointKind::Prismatic => {
                    JointPosition::Displacement(lane(j).map_or(D::constant(q[j]), |l| D::variable(q[j], l)))
                }
            };
            self.qd[j] = lane(n + j).map_or(D::constant(qd[j]), |l| D::variable(qd[j], l));
            if let Some(qdd) = qdd {
                self.qdd[j] = D::constant(qdd[j]);
            }
        }
    }

    /// ∂τ/∂q and ∂τ/∂q̇ into `dtau_dq`, `dtau_dqd` (inputs already checked).
    fn inverse(&mut self, robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64]) -> Result<()> {
        let n = robot.dof();
        for start in (0..2 * n).step_by(LANES) {
            self.seed(robot, start, q, qd, Some(qdd));
            let tau = inverse_dynamics_from_positions(
                &self.robot,
                &mut self.dual,
                &self.position,
                &self.qd,
                &self.qdd,
                Gravity::Included,
            )?;
            for (i, t) in tau.iter().enumerate() {
                for (l, &d) in t.tangent().iter().enumerate() {
                    match start + l {
                        dir if dir < n => self.dtau_dq.set(i, dir, d),
                        dir if dir < 2 * n => self.dtau_dqd.set(i, dir - n, d),
                        _ => {}
                    }
                }
            }
        }
        Ok(())
    }

    /// M⁻¹(q) into `minv` (q already checked).
    fn minverse(&mut self, robot: &Robot, q: &[f64]) -> Result<()> {
        let n = robot.dof();
        self.factors.copy_from_slice(gim(robot, &mut self.ws, q)?.as_slice());
        ldl(&mut self.factors, n, &mut self.scratch)?;
        for j in 0..n {
            self.column.iter_mut().enumerate().for_each(|(i, x)| *x = if i == j { 1.0 } else { 0.0 });
            ldl_solve(&self.factors, &mut self.column)?;
            for (i, &x) in self.column.iter().enumerate() {
                self.minv.set(i, j, x);
            }
        }
        Ok(())
    }
}

/// ∂τ/∂q and ∂τ/∂q̇ of the inverse dynamics τ = ID(q, q̇, q̈) = M(q) q̈ + C(q, q̇) q̇ + g(q)
/// (∂τ/∂q̈ = M, see [`super::gim`]).
///
/// ```text
/// (∂τ/∂q)_ij = ∂τ_i/∂q_j,   (∂τ/∂q̇)_ij = ∂τ_i/∂q̇_j
/// ```
/// Forward-mode automatic differentiation: the recursion of [`super::inverse_dynamics`] runs
/// on [`Dual`] numbers with joint j's position seeded as (cos q_j − sin q_j ε, sin q_j +
/// cos q_j ε) (revolute) or q_j + ε (prismatic), and q̇_j as q̇_j + ε; the tangent of τ_i is
/// column j. The 2n directions go [`LANES`] at a time: ⌈2n/LANES⌉ passes of the O(n)
/// recursion, each LANES + 1 times the work of an `f64` pass.
///
/// Units: entry (i, j) is the unit of τ_i (N·m or N) over that of q_j (rad or m) or q̇_j
/// (rad/s or m/s). Both results are in the workspace until the next call.
///
/// # Errors
/// [`Error::DimensionMismatch`] or [`Error::NonFinite`] for a bad vector or a workspace of
/// another size.
///
/// ```
/// use denoc::{model, dynamics::{self, DerivativeWorkspace, Workspace}};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut dws = DerivativeWorkspace::new(&robot);
/// let (q, qd) = ([0.3, -0.7], [0.0, 0.0]);
/// let (dtau_dq, dtau_dqd) = dynamics::inverse_derivatives(&robot, &mut dws, &q, &qd, &[0.0; 2]).unwrap();
/// // at rest with q̈ = 0, τ = g(q): ∂τ/∂q is the gravity stiffness, ∂τ/∂q̇ = 2 C(q, 0) = 0
/// assert_eq!(dtau_dqd.max_abs(), 0.0);
/// let dtau_dq = dtau_dq.clone();
/// let dg = dynamics::gravity_derivatives(&robot, &mut dws, &q).unwrap();
/// assert!((dtau_dq.get(0, 1) - dg.get(0, 1)).abs() < 1e-12);
/// ```
pub fn inverse_derivatives<'w>(
    robot: &Robot,
    ws: &'w mut DerivativeWorkspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<(&'w JointMatrix, &'w JointMatrix)> {
    ws.check(robot)?;
    check_vector(robot, "q", q)?;
    check_vector(robot, "qd", qd)?;
    check_vector(robot, "qdd", qdd)?;
    ws.inverse(robot, q, qd, qdd)?;
    let ws: &'w DerivativeWorkspace = ws;
    Ok((&ws.dtau_dq, &ws.dtau_dqd))
}

/// ∂g/∂q of the gravity torques g(q) (the gravity stiffness).
///
/// ```text
/// (∂g/∂q)_ij = ∂g_i/∂q_j
/// ```
/// The recursion of [`super::gravity`] on [`Dual`] numbers, the n joint positions seeded
/// [`LANES`] at a time. For an arm whose joints are all revolute it is symmetric: g = ∂V/∂q
/// for the potential energy V, so ∂g/∂q is V's Hessian. Units: N·m/rad, N/m or N (mixed).
///
/// # Errors
/// [`Error::DimensionMismatch`] or [`Error::NonFinite`] for a bad `q` or a workspace of
/// another size.
///
/// ```
/// use denoc::{model, dynamics::{self, DerivativeWorkspace}};
/// let robot = model::bundled("puma560").unwrap();
/// let mut dws = DerivativeWorkspace::new(&robot);
/// let dg = dynamics::gravity_derivatives(&robot, &mut dws, &[0.1, -0.5, 0.8, 0.2, 0.4, -0.3]).unwrap();
/// // a revolute arm: the Hessian of the potential energy, symmetric
/// assert!((0..6).all(|i| (0..6).all(|j| (dg.get(i, j) - dg.get(j, i)).abs() < 1e-9 * dg.max_abs())));
/// // the first joint's axis is vertical: turning it does not change the potential energy
/// assert!((0..6).all(|j| dg.get(0, j).abs() < 1e-12));
/// ```
pub fn gravity_derivatives<'w>(robot: &Robot, ws: &'w mut DerivativeWorkspace, q: &[f64]) -> Result<&'w JointMatrix> {
    ws.check(robot)?;
    check_vector(robot, "q", q)?;
    let n = robot.dof();
    for start in (0..n).step_by(LANES) {
        // q̇ is not read by gravity; q̈ stays as it was
        ws.seed(robot, start, q, q, None);
        let g = gravity_from_positions(&ws.robot, &mut ws.dual, &ws.position)?;
        for (i, gi) in g.iter().enumerate() {
            for (l, &d) in gi.tangent().iter().enumerate().take(n.saturating_sub(start)) {
                ws.dg_dq.set(i, start + l, d);
            }
        }
    }
    Ok(&ws.dg_dq)
}

/// The inverse M⁻¹(q) of the GIM, from its L D Lᵀ factors ([`crate::linalg::ldl`]) by n
/// solves against the unit vectors: column j solves M x = e_j. Cost n³/6 + n³ multiply-adds.
/// Units: the inverse of the GIM's (1/(kg·m²) for revolute-revolute entries).
///
/// # Errors
/// [`Error::DimensionMismatch`] or [`Error::NonFinite`] for a bad `q`;
/// [`Error::SingularInertia`] when the GIM is not positive definite.
///
/// ```
/// use denoc::{model, dynamics::{self, DerivativeWorkspace, Workspace}};
/// let robot = model::bundled("ur5").unwrap();
/// let q = [0.3, -1.0, 1.2, 0.0, 0.5, 0.0];
/// let minv = dynamics::minverse(&robot, &mut DerivativeWorkspace::new(&robot), &q).unwrap().clone();
/// let m = dynamics::gim(&robot, &mut Workspace::new(&robot), &q).unwrap().clone();
/// for i in 0..6 {
///     for j in 0..6 {
///         let mm: f64 = (0..6).map(|k| m.get(i, k) * minv.get(k, j)).sum();
///         assert!((mm - if i == j { 1.0 } else { 0.0 }).abs() < 1e-9);
///     }
/// }
/// ```
pub fn minverse<'w>(robot: &Robot, ws: &'w mut DerivativeWorkspace, q: &[f64]) -> Result<&'w JointMatrix> {
    ws.check(robot)?;
    check_vector(robot, "q", q)?;
    ws.minverse(robot, q)?;
    Ok(&ws.minv)
}

/// Forward dynamics q̈ = FD(q, q̇, τ) and its derivatives ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ = M⁻¹, as
/// `(q̈, ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹)`.
///
/// ```text
/// ∂q̈/∂q = −M⁻¹ ∂τ/∂q,   ∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇,   ∂q̈/∂τ = M⁻¹
/// ```
/// with ∂τ/∂q, ∂τ/∂q̇ those of [`inverse_derivatives`] at (q, q̇, q̈ = FD(q, q̇, τ)). Why: the
/// forward dynamics is the q̈ that makes the inverse dynamics return the given τ, so
/// τ = ID(q, q̇, q̈(q, q̇, τ)) holds identically. Differentiating it in x ∈ {q, q̇} at fixed τ
/// gives 0 = ∂ID/∂x + ∂ID/∂q̈ · ∂q̈/∂x = ∂τ/∂x + M ∂q̈/∂x, and M is invertible; differentiating
/// in τ gives I = M ∂q̈/∂τ.
///
/// q̈ comes from [`super::forward_dynamics`] (articulated bodies), M⁻¹ from [`minverse`].
/// Cost: the inverse-dynamics derivatives, an n³/6 factorization, n solves and two n × n
/// products. Units: q̈ in rad/s² or m/s²; entry (i, j) the unit of q̈_i over that of q_j,
/// q̇_j or τ_j.
///
/// # Errors
/// [`Error::DimensionMismatch`] or [`Error::NonFinite`] for a bad vector or a workspace of
/// another size; [`Error::SingularInertia`] when the GIM is not positive definite.
///
/// ```
/// use denoc::{model, dynamics::{self, DerivativeWorkspace}};
/// let robot = model::bundled("planar-2r").unwrap();
/// let mut dws = DerivativeWorkspace::new(&robot);
/// let (q, qd, tau) = ([0.3, -0.8], [0.5, 1.0], [2.0, -1.0]);
/// let (qdd, dq, _dqd, minv) = dynamics::forward_derivatives(&robot, &mut dws, &q, &qd, &tau).unwrap();
/// let (qdd, dq, minv) = (qdd.to_vec(), dq.clone(), minv.clone());
/// // a small step in q₂ moves q̈ by ∂q̈/∂q₂ · h
/// let h = 1e-6;
/// let mut ws = dynamics::Workspace::new(&robot);
/// let ahead = dynamics::forward_dynamics(&robot, &mut ws, &[0.3, -0.8 + h], &qd, &tau).unwrap();
/// assert!((0..2).all(|i| ((ahead[i] - qdd[i]) / h - dq.get(i, 1)).abs() < 1e-4));
/// assert!((minv.get(0, 1) - minv.get(1, 0)).abs() < 1e-12); // M⁻¹ is symmetric
/// ```
#[allow(clippy::type_complexity)]
pub fn forward_derivatives<'w>(
    robot: &Robot,
    ws: &'w mut DerivativeWorkspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<(&'w [f64], &'w JointMatrix, &'w JointMatrix, &'w JointMatrix)> {
    ws.check(robot)?;
    let n = robot.dof();
    let qdd = forward_dynamics(robot, &mut ws.ws, q, qd, tau)?;
    ws.qdd_f64.copy_from_slice(qdd);
    let qdd = std::mem::take(&mut ws.qdd_f64);
    let done = ws.inverse(robot, q, qd, &qdd).and_then(|_| ws.minverse(robot, q));
    ws.qdd_f64 = qdd;
    done?;
    // ∂q̈/∂x = −M⁻¹ ∂τ/∂x
    for i in 0..n {
        for j in 0..n {
            let (mut a, mut b) = (0.0, 0.0);
            for k in 0..n {
                let m = ws.minv.get(i, k);
                a -= m * ws.dtau_dq.get(k, j);
                b -= m * ws.dtau_dqd.get(k, j);
            }
            ws.dqdd_dq.set(i, j, a);
            ws.dqdd_dqd.set(i, j, b);
        }
    }
    let ws: &'w DerivativeWorkspace = ws;
    Ok((&ws.qdd_f64, &ws.dqdd_dq, &ws.dqdd_dqd, &ws.minv))
}

//! Joint-torque controllers: independent-joint PD and PID with gains from the GIM diagonal,
//! PD with gravity compensation, computed torque, and no control (free motion).
//!
//! Every controller is a memoryless function of (t, q, q̇, ∫e, reference): the adaptive
//! integrator evaluates it at trial stages that may be rejected, so a controller must not
//! keep state between calls. The one piece of controller state needed here, the PID's
//! integral of the tracking error, is carried by the simulator as part of the integrated state
//! and handed to every controller in [`JointState::error_integral`].

use super::setting;
use super::trajectory::Reference;
use crate::dynamics::{self, Workspace};
use crate::model::sampling::{ConfigurationSampler, JointSpace};
use crate::text::round_trip;
use crate::{Error, Result, Robot};

/// The measured state a controller sees.
#[derive(Clone, Copy, Debug)]
pub struct JointState<'a> {
    /// Joint positions q (rad, m).
    pub q: &'a [f64],
    /// Joint velocities q̇ (rad/s, m/s).
    pub qd: &'a [f64],
    /// ∫₀ᵗ (q_ref − q) dt, integrated by the simulator with the arm (rad·s, m·s).
    pub error_integral: &'a [f64],
}

/// A joint-torque control law τ = u(t, q, q̇, reference).
pub trait Controller {
    /// Short name for records and reports (`"pd"`, `"computed-torque"`, ...).
    fn name(&self) -> &str;
    /// Write the commanded joint forces τ (N·m, N) into `tau` (one per joint). Called at
    /// every stage of every step, and must not allocate.
    ///
    /// # Errors
    /// A model-based controller returns its kernel's error (e.g. a non-finite state).
    fn torque(&mut self, t: f64, state: &JointState<'_>, reference: &Reference, tau: &mut [f64]) -> Result<()>;
}

fn check_gains(what: &str, gains: &[f64]) -> Result<()> {
    match gains.iter().position(|g| !(g.is_finite() && *g >= 0.0)) {
        None => Ok(()),
        Some(i) => Err(Error::InvalidOption {
            what: format!("{what} of joint {}", i + 1),
            value: round_trip(gains[i]),
            reason: "must be finite and not negative".into(),
        }),
    }
}

fn check_bandwidth(omega: f64, zeta: f64) -> Result<()> {
    if !(omega.is_finite() && omega > 0.0) {
        return Err(Error::InvalidOption {
            what: setting::OMEGA.into(),
            value: round_trip(omega),
            reason: "must be a positive number of rad/s".into(),
        });
    }
    if !(zeta.is_finite() && zeta >= 0.0) {
        return Err(Error::InvalidOption {
            what: setting::ZETA.into(),
            value: round_trip(zeta),
            reason: "must be finite and not negative".into(),
        });
    }
    Ok(())
}

/// A controller built for `n` joints asked for another number of torques.
fn check_output(n: usize, tau: &[f64]) -> Result<()> {
    if tau.len() == n {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            what: "controller torques (the controller was built for another arm)".into(),
            expected: n,
            found: tau.len(),
        })
    }
}

/// Proportional and derivative gains of an independent-joint controller.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PdGains {
    /// K_p per joint (N·m/rad, N/m).
    pub kp: Vec<f64>,
    /// K_d per joint (N·m·s/rad, N·s/m).
    pub kd: Vec<f64>,
}

impl PdGains {
    /// Gains placing the poles of each joint, seen as an inertia m_i = `inertia[i]` alone,
    /// at natural frequency ω (rad/s) and damping ratio ζ:
    ///
    /// ```text
    /// m_i ë + K_d,i ė + K_p,i e = 0,   K_p,i = ω² m_i,   K_d,i = 2ζω m_i
    /// ```
    /// With m_i the diagonal of a constant GIM (the simplified arm) and gravity compensated,
    /// this is each joint's exact closed loop; with the diagonal of the mean GIM
    /// ([`mean_gim_diagonal`]) it is the usual design for a configuration-dependent arm.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for ω ≤ 0, ζ < 0 or a negative or non-finite inertia.
    ///
    /// ```
    /// let g = denoc::simulate::PdGains::from_inertia(&[2.0], 10.0, 1.0).unwrap();
    /// assert_eq!((g.kp[0], g.kd[0]), (200.0, 40.0));
    /// ```
    pub fn from_inertia(inertia: &[f64], omega: f64, zeta: f64) -> Result<Self> {
        check_bandwidth(omega, zeta)?;
        check_gains("the inertia", inertia)?;
        Ok(PdGains {
            kp: inertia.iter().map(|m| omega * omega * m).collect(),
            kd: inertia.iter().map(|m| 2.0 * zeta * omega * m).collect(),
        })
    }
    fn check(&self, n: usize) -> Result<()> {
        for (what, v) in [("K_p", &self.kp), ("K_d", &self.kd)] {
            if v.len() != n {
                return Err(Error::DimensionMismatch { what: format!("gain {what}"), expected: n, found: v.len() });
            }
            check_gains(&format!("the gain {what}"), v)?;
        }
        Ok(())
    }
}

/// Proportional, integral and derivative gains of an independent-joint controller.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PidGains {
    /// K_p per joint (N·m/rad, N/m).
    pub kp: Vec<f64>,
    /// K_i per joint (N·m/(rad·s), N/(m·s)).
    pub ki: Vec<f64>,
    /// K_d per joint (N·m·s/rad, N·s/m).
    pub kd: Vec<f64>,
}

impl PidGains {
    /// Gains placing the three poles of each joint, an inertia m_i alone, at a real pole −ω
    /// and a pair of natural frequency ω and damping ratio ζ:
    ///
    /// ```text
    /// m_i s³ + K_d s² + K_p s + K_i = m_i (s + ω)(s² + 2ζωs + ω²)
    /// K_d,i = (1 + 2ζ) ω m_i,   K_p,i = (1 + 2ζ) ω² m_i,   K_i,i = ω³ m_i
    /// ```
    ///
    /// # Errors
    /// As [`PdGains::from_inertia`].
    ///
    /// ```
    /// let g = denoc::simulate::PidGains::from_inertia(&[1.0], 2.0, 1.0).unwrap();
    /// assert_eq!((g.kp[0], g.ki[0], g.kd[0]), (12.0, 8.0, 6.0));
    /// ```
    pub fn from_inertia(inertia: &[f64], omega: f64, zeta: f64) -> Result<Self> {
        check_bandwidth(omega, zeta)?;
        check_gains("the inertia", inertia)?;
        let k = 1.0 + 2.0 * zeta;
        Ok(PidGains {
            kp: inertia.iter().map(|m| k * omega * omega * m).collect(),
            ki: inertia.iter().map(|m| omega * omega * omega * m).collect(),
            kd: inertia.iter().map(|m| k * omega * m).collect(),
        })
    }
    fn check(&self, n: usize) -> Result<()> {
        for (what, v) in [("K_p", &self.kp), ("K_i", &self.ki), ("K_d", &self.kd)] {
            if v.len() != n {
                return Err(Error::DimensionMismatch { what: format!("gain {what}"), expected: n, found: v.len() });
            }
            check_gains(&format!("the gain {what}"), v)?;
        }
        Ok(())
    }
}

/// Diagonal of the GIM at one configuration `q` (the constant GIM of an arm whose GIM does
/// not depend on q, or the GIM at a nominal pose).
///
/// # Errors
/// As [`crate::dynamics::gim`].
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let d = denoc::simulate::gim_diagonal(&robot, &[0.0, 0.0]).unwrap();
/// // distal rod about joint 2: m a²/3 (plus the tiny rod-axis moment, which does not enter)
/// assert!((d[1] - 1.5 * 0.8 * 0.8 / 3.0).abs() < 1e-12);
/// ```
pub fn gim_diagonal(robot: &Robot, q: &[f64]) -> Result<Vec<f64>> {
    let mut ws = Workspace::new(robot);
    let gim = dynamics::gim(robot, &mut ws, q)?;
    Ok((0..robot.dof()).map(|i| gim.get(i, i)).collect())
}

/// Diagonal of the mean GIM: the average of I(q) over `samples` configurations drawn
/// uniformly (seeded, reproducible) from the joint ranges. A revolute range is clipped to
/// [−π, π] (it covers every angle once); a joint without limits is taken over [−π, π], or
/// [0, 0.1] m if prismatic.
///
/// # Errors
/// [`Error::InvalidOption`] for zero samples.
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let d = denoc::simulate::mean_gim_diagonal(&robot, 2000, 7).unwrap();
/// // i22 does not depend on q; i11 averages its cos q2 term away
/// assert!((d[1] - 1.5 * 0.64 / 3.0).abs() < 1e-12);
/// ```
pub fn mean_gim_diagonal(robot: &Robot, samples: usize, seed: u64) -> Result<Vec<f64>> {
    if samples == 0 {
        return Err(Error::InvalidOption {
            what: "configurations of the mean GIM".into(),
            value: "0".into(),
            reason: "at least one configuration is needed".into(),
        });
    }
    crate::model::sampling::check_count("configurations of the mean GIM", samples)?;
    let n = robot.dof();
    let mut sampler = ConfigurationSampler::new(robot, JointSpace::Limits { margin: 0.0 }, seed);
    let mut ws = Workspace::new(robot);
    let (mut q, mut sum) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..samples {
        sampler.fill(&mut q);
        let gim = dynamics::gim(robot, &mut ws, &q)?;
        for (i, s) in sum.iter_mut().enumerate() {
            *s += gim.get(i, i);
        }
    }
    Ok(sum.into_iter().map(|s| s / samples as f64).collect())
}

/// No control: τ = 0 (free motion under gravity, if any).
#[derive(Clone, Copy, Debug, Default)]
pub struct ZeroTorque;

impl Controller for ZeroTorque {
    fn name(&self) -> &str {
        "none"
    }
    fn torque(&mut self, _t: f64, _state: &JointState<'_>, _reference: &Reference, tau: &mut [f64]) -> Result<()> {
        tau.iter_mut().for_each(|t| *t = 0.0);
        Ok(())
    }
}

/// Independent-joint PD: τ_i = K_p,i e_i + K_d,i ė_i with e = q_ref − q.
///
/// ```
/// use denoc::simulate::{Controller, JointState, PdGains, Pd, Reference};
/// let mut pd = Pd::new(PdGains { kp: vec![100.0], kd: vec![20.0] }, 1).unwrap();
/// let reference = Reference { q: vec![1.0], qd: vec![0.0], qdd: vec![0.0] };
/// let mut tau = [0.0];
/// let state = JointState { q: &[0.5], qd: &[0.1], error_integral: &[0.0] };
/// pd.torque(0.0, &state, &reference, &mut tau).unwrap();
/// assert!((tau[0] - (100.0 * 0.5 - 20.0 * 0.1)).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct Pd {
    gains: PdGains,
}

impl Pd {
    /// PD with `gains` for an arm of `dof` joints.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] when a gain vector does not have `dof` entries,
    /// [`Error::InvalidOption`] for a negative or non-finite gain.
    pub fn new(gains: PdGains, dof: usize) -> Result<Self> {
        gains.check(dof)?;
        Ok(Pd { gains })
    }
    /// The gains.
    pub fn gains(&self) -> &PdGains {
        &self.gains
    }
}

/// τ_i += K_p,i (q_ref − q)_i + K_d,i (q̇_ref − q̇)_i.
#[inline]
fn add_pd(gains: &PdGains, state: &JointState<'_>, reference: &Reference, tau: &mut [f64]) {
    for i in 0..tau.len() {
        tau[i] += gains.kp[i] * (reference.q[i] - state.q[i]) + gains.kd[i] * (reference.qd[i] - state.qd[i]);
    }
}

impl Controller for Pd {
    fn name(&self) -> &str {
        "pd"
    }
    fn torque(&mut self, _t: f64, state: &JointState<'_>, reference: &Reference, tau: &mut [f64]) -> Result<()> {
        check_output(self.gains.kp.len(), tau)?;
        tau.iter_mut().for_each(|t| *t = 0.0);
        add_pd(&self.gains, state, reference, tau);
        Ok(())
    }
}

/// Independent-joint PID: τ_i = K_p,i e_i + K_i,i ∫e_i dt + K_d,i ė_i with e = q_ref − q.
#[derive(Clone, Debug)]
pub struct Pid {
    gains: PidGains,
}

impl Pid {
    /// PID with `gains` for an arm of `dof` joints.
    ///
    /// # Errors
    /// As [`Pd::new`].
    pub fn new(gains: PidGains, dof: usize) -> Result<Self> {
        gains.check(dof)?;
        Ok(Pid { gains })
    }
    /// The gains.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }
}

impl Controller for Pid {
    fn name(&self) -> &str {
        "pid"
    }
    fn torque(&mut self, _t: f64, state: &JointState<'_>, reference: &Reference, tau: &mut [f64]) -> Result<()> {
        let g = &self.gains;
        check_output(g.kp.len(), tau)?;
        for i in 0..tau.len() {
            tau[i] = g.kp[i] * (reference.q[i] - state.q[i])
                + g.ki[i] * state.error_integral[i]
                + g.kd[i] * (reference.qd[i] - state.qd[i]);
        }
        Ok(())
    }
}

/// PD with gravity compensation: τ = K_p e + K_d ė + ĝ(q), ĝ from the controller's own model
/// (the plant itself for a matched model, another arm to study a mismatch).
///
/// ```
/// use denoc::simulate::{Controller, GravityCompensatedPd, JointState, PdGains, Reference};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let gains = PdGains::from_inertia(&[1.0, 1.0], 5.0, 1.0).unwrap();
/// let mut c = GravityCompensatedPd::new(robot.clone(), gains).unwrap();
/// let q = [0.3, -0.2];
/// let reference = Reference { q: q.to_vec(), qd: vec![0.0; 2], qdd: vec![0.0; 2] };
/// let mut tau = [0.0; 2];
/// c.torque(0.0, &JointState { q: &q, qd: &[0.0; 2], error_integral: &[0.0; 2] }, &reference, &mut tau).unwrap();
/// let mut ws = denoc::dynamics::Workspace::new(&robot);
/// let g = denoc::dynamics::gravity(&robot, &mut ws, &q).unwrap();
/// assert!((tau[0] - g[0]).abs() < 1e-12 && (tau[1] - g[1]).abs() < 1e-12); // on target: gravity alone
/// ```
#[derive(Clone, Debug)]
pub struct GravityCompensatedPd {
    gains: PdGains,
    model: Robot,
    ws: Workspace,
}

impl GravityCompensatedPd {
    /// PD plus the gravity of `model`.
    ///
    /// # Errors
    /// As [`Pd::new`].
    pub fn new(model: Robot, gains: PdGains) -> Result<Self> {
        gains.check(model.dof())?;
        let ws = Workspace::new(&model);
        Ok(GravityCompensatedPd { gains, model, ws })
    }
}

impl Controller for GravityCompensatedPd {
    fn name(&self) -> &str {
        "pd-gravity"
    }
    fn torque(&mut self, _t: f64, state: &JointState<'_>, reference: &Reference, tau: &mut [f64]) -> Result<()> {
        check_output(self.model.dof(), tau)?;
        let g = dynamics::gravity(&self.model, &mut self.ws, state.q)?;
        tau.copy_from_slice(g);
        add_pd(&self.gains, state, reference, tau);
        Ok(())
    }
}

/// Computed torque (inverse-dynamics control) on the controller's model M̂, Ĉ, ĝ:
///
/// ```text
/// τ = M̂(q) (q̈_ref + K_d ė + K_p e) + Ĉ(q, q̇) q̇ + ĝ(q),   e = q_ref − q
/// ```
/// evaluated as one recursive inverse-dynamics call with θ̈ = q̈_ref + K_d ė + K_p e (O(n)).
/// On a matched model the closed loop is ë + K_d ė + K_p e = 0 for every joint, whatever the
/// coupling; gains are in acceleration units, K_p = ω², K_d = 2ζω.
///
/// ```
/// use denoc::simulate::{ComputedTorque, Controller, JointState, Reference};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let mut c = ComputedTorque::new(robot.clone(), 10.0, 1.0).unwrap();
/// let (q, qd) = ([0.3, -0.2], [0.1, 0.4]);
/// let reference = Reference { q: q.to_vec(), qd: qd.to_vec(), qdd: vec![1.0, -2.0] };
/// let mut tau = [0.0; 2];
/// c.torque(0.0, &JointState { q: &q, qd: &qd, error_integral: &[0.0; 2] }, &reference, &mut tau).unwrap();
/// let mut ws = denoc::dynamics::Workspace::new(&robot);
/// let id = denoc::dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &[1.0, -2.0]).unwrap();
/// assert!((tau[0] - id[0]).abs() < 1e-12 && (tau[1] - id[1]).abs() < 1e-12);
/// ```
#[derive(Clone, Debug)]
pub struct ComputedTorque {
    kp: Vec<f64>,
    kd: Vec<f64>,
    model: Robot,
    ws: Workspace,
    /// The commanded acceleration θ̈ = q̈_ref + K_d ė + K_p e.
    acceleration: Vec<f64>,
}

impl ComputedTorque {
    /// Computed torque on `model` with K_p = ω², K_d = 2ζω on every joint.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for ω ≤ 0 or ζ < 0.
    pub fn new(model: Robot, omega: f64, zeta: f64) -> Result<Self> {
        check_bandwidth(omega, zeta)?;
        let n = model.dof();
        ComputedTorque::with_gains(model, vec![omega * omega; n], vec![2.0 * zeta * omega; n])
    }
    /// Computed torque on `model` with per-joint gains in acceleration units (1/s², 1/s).
    ///
    /// # Errors
    /// As [`Pd::new`].
    pub fn with_gains(model: Robot, kp: Vec<f64>, kd: Vec<f64>) -> Result<Self> {
        let n = model.dof();
        let gains = PdGains { kp, kd };
        gains.check(n)?;
        let ws = Workspace::new(&model);
        Ok(ComputedTorque { kp: gains.kp, kd: gains.kd, model, ws, acceleration: vec![0.0; n] })
    }
}

impl Controller for ComputedTorque {
    fn name(&self) -> &str {
        "computed-torque"
    }
    fn torque(&mut self, _t: f64, state: &JointState<'_>, reference: &Reference, tau: &mut [f64]) -> Result<()> {
        // θ̈ = q̈_ref + K_d ė + K_p e;  τ = M̂ θ̈ + Ĉ q̇ + ĝ
        check_output(self.kp.len(), tau)?;
        for i in 0..tau.len() {
            self.acceleration[i] = reference.qdd[i]
                + self.kd[i] * (reference.qd[i] - state.qd[i])
                + self.kp[i] * (reference.q[i] - state.q[i]);
        }
        self.model.check_len("tau", tau)?;
        let id = dynamics::inverse_dynamics(&self.model, &mut self.ws, state.q, state.qd, &self.acceleration)?;
        tau.copy_from_slice(id);
        Ok(())
    }
}

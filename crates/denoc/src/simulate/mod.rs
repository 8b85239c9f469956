//! Simulation of an arm under joint-torque control: integrators, controllers, reference
//! trajectories, the run's record and its metrics.
//!
//! The closed loop integrated by [`simulate`] has the state x = (q, q̇, z), n entries each:
//!
//! ```text
//! q̇ = q̇
//! q̈ = FD(q, q̇, sat(u(t, q, q̇, z, ref(t))))     forward dynamics (ABA, O(n)) of the plant
//! ż = q_ref(t) − q                              the tracking-error integral (used by PID)
//! ```
//! with `sat` clipping each joint's command to its torque limit. Joint position limits are
//! reported (the first time each one is passed), not enforced: the plant moves on through
//! them. Sampled output (q, q̇, q̈, τ, reference) comes from the integrator's interpolant at a
//! fixed output step, independent of the integration steps.
//!
//! Joint `i` in code is joint `i + 1` in the reports. [`run`] sets a simulation up by names
//! (controller, trajectory, bandwidth: a [`Scenario`]), as `denoc simulate` and the report
//! ask for it. [`linearize`] gives the Jacobians of the plant's state equation.
//!
//! ```
//! use denoc::simulate::{self, mean_gim_diagonal, GravityCompensatedPd, PdGains, SimulationOptions};
//! let robot = denoc::model::bundled("planar-2r").unwrap();
//! let reference = simulate::demo(&robot).unwrap();
//! let gains = PdGains::from_inertia(&mean_gim_diagonal(&robot, 500, 1).unwrap(), 15.0, 1.0).unwrap();
//! let mut pd = GravityCompensatedPd::new(robot.clone(), gains).unwrap();
//! let options = SimulationOptions { duration: 3.0, ..Default::default() };
//! let run = simulate::simulate(&robot, &mut pd, &reference, reference.start(), &[0.0; 2], &options).unwrap();
//! let m = simulate::tracking(&run);
//! assert!(m.peak_error.iter().all(|e| *e < 0.1));          // follows the move...
//! assert!(m.rms_error.iter().all(|e| *e > 1e-4));          // ...but not exactly (coupling)
//! ```

mod controller;
mod integrator;
mod linearize;
mod metrics;
mod record;
mod scenario;
mod serde_infinity;
mod stop;
mod trajectory;

pub use controller::{
    gim_diagonal, mean_gim_diagonal, ComputedTorque, Controller, GravityCompensatedPd, JointState, Pd, PdGains, Pid,
    PidGains, ZeroTorque,
};
pub use integrator::{integrate, IntegrationStats, Method, OdeSystem, Step, Tolerances, MAX_RK4_STEPS};
pub use linearize::linearize;
pub use metrics::{
    coupling_share, energy_drift, torque_parts, tracking, Energy, EnergyDrift, EnergyMeter, TorqueParts,
    TrackingMetrics,
};
pub use record::{Event, EventKind, JointSeries, Trajectory};
pub use scenario::{
    controller, reference, run, run_with_model, Bandwidth, ControllerKind, Outcome, Scenario, TrajectoryKind,
    GAIN_SAMPLES, GAIN_SEED, SETTLE_TIME,
};
pub use stop::StopCause;
pub use trajectory::{
    demo, PointToPoint, Profile, ProfilePoint, Quintic, Reference, ReferenceTrajectory, Setpoint, Trapezoidal,
    DEMO_DURATION,
};

use crate::dynamics::{self, check_vector, Workspace};
use crate::text::round_trip;
use crate::{Error, Result, Robot};
use serde::{Deserialize, Serialize};

/// Largest record one run may ask for, in bytes of its sampled numbers (samples × (1 + 7n)
/// channels × 8 bytes: time, q, q̇, q̈, τ and the three reference channels): a guard against an
/// output step far too small for the duration. 256 MiB.
pub const MAX_RECORD_BYTES: u64 = 256 * 1024 * 1024;

/// The names the simulation gives its settings in errors (the `what` of
/// [`Error::InvalidOption`] and [`Error::DimensionMismatch`]), for a caller that maps them to
/// its own (the CLI to its flags).
pub mod setting {
    /// [`super::SimulationOptions::duration`].
    pub const DURATION: &str = "simulated duration";
    /// [`super::SimulationOptions::output_step`].
    pub const OUTPUT_STEP: &str = "output step";
    /// The step of [`super::Method::Rk4`].
    pub const RK4_STEP: &str = "RK4 step";
    /// [`super::Tolerances::rtol`].
    pub const RELATIVE_TOLERANCE: &str = "relative tolerance";
    /// [`super::Tolerances::atol`].
    pub const ABSOLUTE_TOLERANCE: &str = "absolute tolerance";
    /// [`super::Tolerances::initial_step`].
    pub const INITIAL_STEP: &str = "initial step";
    /// [`super::Tolerances::max_step`].
    pub const LARGEST_STEP: &str = "largest step";
    /// [`super::Bandwidth::omega`], the closed-loop natural frequency.
    pub const OMEGA: &str = "natural frequency ω";
    /// [`super::Bandwidth::zeta`], the closed-loop damping ratio.
    pub const ZETA: &str = "damping ratio ζ";
    /// [`super::Scenario::move_time`].
    pub const MOVE_TIME: &str = "move time";
    /// [`super::Scenario::from`], the start of the move (and of free motion).
    pub const START: &str = "start of the move";
    /// [`super::Scenario::to`], the goal of the move.
    pub const GOAL: &str = "goal of the move";
    /// The initial joint positions of [`super::simulate`].
    pub const INITIAL_Q: &str = "initial q";
    /// The initial joint velocities of [`super::simulate`].
    pub const INITIAL_QD: &str = "initial qd";
}

/// Settings of one simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimulationOptions {
    /// Simulated time from t = 0 (s).
    pub duration: f64,
    /// Integration method and its step or tolerances.
    pub method: Method,
    /// Time between recorded samples (s); the end time is always recorded.
    pub output_step: f64,
    /// Torque limit per joint, |τ_i| ≤ limit_i (N·m, N; `f64::INFINITY` for none), or `None`
    /// for no saturation. [`torque_limits`] reads them from the model's effort limits. In
    /// JSON an infinite limit is `null`.
    #[serde(default, with = "serde_infinity::list")]
    pub torque_limits: Option<Vec<f64>>,
}

impl Default for SimulationOptions {
    /// [`DEMO_DURATION`] seconds, Dormand–Prince with default tolerances, samples every 10 ms,
    /// no torque limits.
    fn default() -> Self {
        SimulationOptions { duration: DEMO_DURATION, method: Method::default(), output_step: 0.01, torque_limits: None }
    }
}

impl SimulationOptions {
    /// Refuse settings that cannot run, or would run too long or record too much, before
    /// anything is allocated.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] naming the setting ([`setting`]); [`Error::TooLarge`] for a
    /// record over [`MAX_RECORD_BYTES`] (unit `"bytes"`) or an RK4 run over
    /// [`MAX_RK4_STEPS`] (unit `"steps"`); [`Error::DimensionMismatch`] for torque limits of
    /// another length than `n`.
    ///
    /// ```
    /// use denoc::simulate::{SimulationOptions, MAX_RECORD_BYTES};
    /// // 1000 s sampled every microsecond: 10⁹ samples of 15 channels for the planar 2R arm
    /// let options = SimulationOptions { duration: 1000.0, output_step: 1e-6, ..Default::default() };
    /// let err = options.check(2).unwrap_err();
    /// assert!(matches!(err, denoc::Error::TooLarge { unit: "bytes", size, limit, .. } if size > 100_000_000_000 && limit == MAX_RECORD_BYTES));
    /// assert!(SimulationOptions::default().check(2).is_ok());
    /// ```
    pub fn check(&self, n: usize) -> Result<()> {
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidOption {
                    what: what.into(),
                    value: round_trip(v),
                    reason: "must be a positive number of seconds".into(),
                })
            }
        };
        positive(setting::DURATION, self.duration)?;
        positive(setting::OUTPUT_STEP, self.output_step)?;
        let bytes = (self.duration / self.output_step + 2.0) * (1 + 7 * n) as f64 * 8.0;
        if bytes > MAX_RECORD_BYTES as f64 {
            return Err(Error::TooLarge {
                what: format!(
                    "the record of {} s sampled every {} s ({} channels)",
                    round_trip(self.duration),
                    round_trip(self.output_step),
                    1 + 7 * n
                ),
                size: bytes.min(u64::MAX as f64) as u64,
                limit: MAX_RECORD_BYTES,
                unit: "bytes",
                hint: Some("a larger output step or a shorter duration".into()),
            });
        }
        self.method.check_run(self.duration)?;
        if let Some(limits) = &self.torque_limits {
            if limits.len() != n {
                return Err(Error::DimensionMismatch {
                    what: "torque limits".into(),
                    expected: n,
                    found: limits.len(),
                });
            }
            if let Some(i) = limits.iter().position(|l| l.is_nan() || *l < 0.0) {
                return Err(Error::InvalidOption {
                    what: format!("torque limit of joint {}", i + 1),
                    value: round_trip(limits[i]),
                    reason: "must not be negative (N·m or N; infinite for none)".into(),
                });
            }
        }
        Ok(())
    }
    /// The sample times 0, Δ, 2Δ, … and the end time.
    fn sample_times(&self) -> Vec<f64> {
        let last = (self.duration / self.output_step * (1.0 + 1e-12)).floor() as usize;
        let mut times: Vec<f64> = (0..=last).map(|k| (k as f64 * self.output_step).min(self.duration)).collect();
        match times.last() {
            Some(&t) if self.duration - t <= 1e-9 * self.output_step => {
                if let Some(t) = times.last_mut() {
                    *t = self.duration;
                }
            }
            _ => times.push(self.duration),
        }
        times
    }
}

/// The torque limits of a model's joints, from their effort limits (URDF `effort`, TOML
/// `limits.effort`): `None` when no joint has one, else one entry per joint, ∞ for joints
/// without.
///
/// ```
/// let panda = denoc::model::bundled("panda").unwrap();
/// let limits = denoc::simulate::torque_limits(&panda).unwrap();
/// assert_eq!(limits[0], 87.0);
/// assert!(denoc::simulate::torque_limits(&denoc::model::bundled("planar-2r").unwrap()).is_none());
/// ```
pub fn torque_limits(robot: &Robot) -> Option<Vec<f64>> {
    let limits: Vec<f64> = robot
        .joints()
        .iter()
        .map(|j| match j.limits {
            Some(l) if l.effort > 0.0 && l.effort.is_finite() => l.effort,
            _ => f64::INFINITY,
        })
        .collect();
    limits.iter().any(|l| l.is_finite()).then_some(limits)
}

/// Wrap an error of the controller or the dynamics with the simulated time (once).
fn at_time(t: f64) -> impl Fn(Error) -> Error {
    move |e| match e {
        Error::SimulationStopped { .. } => e,
        other => Error::SimulationStopped { time: t, cause: StopCause::Dynamics(Box::new(other)) },
    }
}

/// The closed loop plant + controller + reference as an ODE system on x = (q, q̇, z).
struct ClosedLoop<'a> {
    plant: &'a Robot,
    ws: Workspace,
    controller: &'a mut dyn Controller,
    reference: &'a dyn ReferenceTrajectory,
    /// |τ_i| limits (∞: none).
    limits: Vec<f64>,
    /// The reference at the last evaluation.
    now: Reference,
    /// The applied (saturated) torque of the last evaluation.
    tau: Vec<f64>,
    /// Whether each joint's command exceeded its limit at the last evaluation.
    saturated: Vec<bool>,
}

impl ClosedLoop<'_> {
    /// Reference, controller and saturation at (t, x): fills `now`, `tau`, `saturated`.
    fn command(&mut self, t: f64, x: &[f64]) -> Result<()> {
        let n = self.plant.dof();
        let (q, rest) = x.split_at(n);
        let (qd, z) = rest.split_at(n);
        self.reference.sample(t, &mut self.now);
        let state = JointState { q, qd, error_integral: z };
        self.controller.torque(t, &state, &self.now, &mut self.tau)?;
        for ((tau, limit), saturated) in self.tau.iter_mut().zip(&self.limits).zip(&mut self.saturated) {
            *saturated = tau.abs() > *limit;
            *tau = tau.clamp(-limit, *limit);
        }
        Ok(())
    }
    /// q̈ of the plant under the torque of the last [`ClosedLoop::command`].
    fn acceleration(&mut self, x: &[f64]) -> Result<&[f64]> {
        let n = self.plant.dof();
        dynamics::forward_dynamics(self.plant, &mut self.ws, &x[..n], &x[n..2 * n], &self.tau)
    }
}

impl OdeSystem for ClosedLoop<'_> {
    fn dim(&self) -> usize {
        3 * self.plant.dof()
    }
    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
        let n = self.plant.dof();
        self.command(t, x).map_err(at_time(t))?;
        // q̇ = q̇,  ż = q_ref − q,  q̈ = FD(q, q̇, τ)
        dx[..n].copy_from_slice(&x[n..2 * n]);
        dx[2 * n..].iter_mut().zip(self.now.q.iter().zip(&x[..n])).for_each(|(dz, (r, q))| *dz = r - q);
        let qdd = self.acceleration(x).map_err(at_time(t))?;
        dx[n..2 * n].copy_from_slice(qdd);
        Ok(())
    }
}

/// What the observer keeps between steps: the record, the sample schedule, the events seen.
struct Recorder {
    run: Trajectory,
    times: Vec<f64>,
    next: usize,
    output_step: f64,
    /// (lower, upper) position limits of each joint, if known.
    position_limits: Vec<Option<(f64, f64)>>,
    /// Reported already: [lower, upper, torque] per joint.
    reported: Vec<[bool; 3]>,
    /// Scratch states for interpolation.
    x: Vec<f64>,
    probe: Vec<f64>,
}

impl Recorder {
    fn report(&mut self, time: f64, joint: usize, kind: EventKind, limit: f64) {
        let slot = match kind {
            EventKind::LowerLimit => 0,
            EventKind::UpperLimit => 1,
            EventKind::TorqueSaturation => 2,
        };
        if !self.reported[joint][slot] {
            self.reported[joint][slot] = true;
            self.run.events.push(Event { time, joint, kind, limit });
        }
    }
    /// Report the joints whose last command was clipped.
    fn check_saturation(&mut self, sys: &ClosedLoop<'_>, t: f64) {
        for j in 0..sys.saturated.len() {
            if sys.saturated[j] {
                self.report(t, j, EventKind::TorqueSaturation, sys.limits[j]);
            }
        }
    }
    /// Record one sample of state `x` (in `self.x`) at time t.
    fn sample(&mut self, sys: &mut ClosedLoop<'_>, t: f64) -> Result<()> {
        let n = sys.plant.dof();
        sys.command(t, &self.x).map_err(at_time(t))?;
        let qdd = sys.acceleration(&self.x).map_err(at_time(t))?;
        let run = &mut self.run;
        run.time.push(t);
        run.q.push(&self.x[..n]);
        run.qd.push(&self.x[n..2 * n]);
        run.qdd.push(qdd);
        run.tau.push(&sys.tau);
        run.q_ref.push(&sys.now.q);
        run.qd_ref.push(&sys.now.qd);
        run.qdd_ref.push(&sys.now.qdd);
        self.check_saturation(sys, t);
        Ok(())
    }
    /// Position limits of the initial state.
    fn check_initial_limits(&mut self, q: &[f64]) {
        for j in 0..q.len() {
            if let Some((lo, hi)) = self.position_limits[j] {
                if q[j] < lo {
                    self.report(0.0, j, EventKind::LowerLimit, lo);
                }
                if q[j] > hi {
                    self.report(0.0, j, EventKind::UpperLimit, hi);
                }
            }
        }
    }
    /// The first time in the step at which joint j is beyond `bound` (`above`: q > bound,
    /// else q < bound): scan the interpolant at the output resolution, then bisect.
    fn crossing(&mut self, step: &Step<'_>, j: usize, bound: f64, above: bool) -> Option<f64> {
        let beyond = |q: f64| if above { q > bound } else { q < bound };
        let h = step.t1 - step.t0;
        let parts = (h / self.output_step).ceil().clamp(1.0, 64.0) as usize;
        let mut lo = step.t0;
        for k in 1..=parts {
            let t = if k == parts { step.t1 } else { step.t0 + h * k as f64 / parts as f64 };
            step.interpolate(t, &mut self.probe);
            if beyond(self.probe[j]) {
                // beyond at t, not at lo: bisect to 1e-9 of the step
                let mut hi = t;
                while hi - lo > 1e-9 * h {
                    let mid = 0.5 * (lo + hi);
                    step.interpolate(mid, &mut self.probe);
                    if beyond(self.probe[j]) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return Some(hi);
            }
            lo = t;
        }
        None
    }
    /// Everything to do after an accepted step.
    fn observe(&mut self, sys: &mut ClosedLoop<'_>, step: &Step<'_>) -> Result<()> {
        // position limits passed inside the step
        for j in 0..self.position_limits.len() {
            if let Some((lower, upper)) = self.position_limits[j] {
                if !self.reported[j][0] {
                    if let Some(t) = self.crossing(step, j, lower, false) {
                        self.report(t, j, EventKind::LowerLimit, lower);
                    }
                }
                if !self.reported[j][1] {
                    if let Some(t) = self.crossing(step, j, upper, true) {
                        self.report(t, j, EventKind::UpperLimit, upper);
                    }
                }
            }
        }
        // output samples in (t0, t1]
        let tol = 1e-9 * self.output_step;
        while self.next < self.times.len() && self.times[self.next] <= step.t1 + tol {
            let t = self.times[self.next];
            if (t - step.t1).abs() <= tol {
                self.x.copy_from_slice(step.x1);
            } else {
                step.interpolate(t, &mut self.x);
            }
            self.sample(sys, t)?;
            self.next += 1;
        }
        // torque saturation at the step's end
        if sys.limits.iter().any(|l| l.is_finite()) {
            sys.command(step.t1, step.x1).map_err(at_time(step.t1))?;
            self.check_saturation(sys, step.t1);
        }
        Ok(())
    }
}

/// Simulate `plant` under `controller` following `reference`, from (q0, q̇0) at t = 0 for
/// `options.duration` seconds, and return the sampled record.
///
/// See the module documentation for the integrated system. The controller sees the plant's
/// true state; a model-based controller uses its own model (the plant for a matched model).
/// Buffers are allocated once before the run (the record with room for every sample); the
/// integration steps allocate nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] or [`Error::NonFinite`] for bad initial vectors or a
/// reference with another number of joints; as [`SimulationOptions::check`] for bad or too
/// large options; [`Error::SimulationStopped`] with the time and a [`StopCause`] when the
/// integration cannot go on (the controller or the dynamics fail, the state or torque becomes
/// non-finite, the step size underflows, the step budget runs out).
///
/// ```
/// use denoc::simulate::{simulate, tracking, ComputedTorque, SimulationOptions};
/// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
/// let reference = denoc::simulate::demo(&robot).unwrap();
/// let mut ct = ComputedTorque::new(robot.clone(), 20.0, 1.0).unwrap();
/// let run = simulate(&robot, &mut ct, &reference, reference.start(), &[0.0; 3], &SimulationOptions::default()).unwrap();
/// assert_eq!(run.len(), 201); // 2 s every 10 ms, both ends
/// assert!(tracking(&run).peak_error.iter().all(|e| *e < 1e-6));
/// ```
pub fn simulate(
    plant: &Robot,
    controller: &mut dyn Controller,
    reference: &dyn ReferenceTrajectory,
    q0: &[f64],
    qd0: &[f64],
    options: &SimulationOptions,
) -> Result<Trajectory> {
    simulate_with_progress(plant, controller, reference, q0, qd0, options, &mut |_| {})
}

/// [`simulate`], calling `progress(t)` with the simulated time reached after every accepted
/// integration step (from the integrator's observer; for a progress bar).
///
/// # Errors
/// As [`simulate`].
///
/// ```
/// use denoc::simulate::{simulate_with_progress, SimulationOptions, Setpoint, ZeroTorque};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let options = SimulationOptions { duration: 0.5, ..Default::default() };
/// let mut reached = Vec::new();
/// let hold = Setpoint::new(vec![0.0; 2]);
/// simulate_with_progress(&robot, &mut ZeroTorque, &hold, &[0.1, 0.2], &[0.0; 2], &options, &mut |t| reached.push(t)).unwrap();
/// assert!(reached.windows(2).all(|w| w[0] < w[1]));
/// assert_eq!(reached.last(), Some(&0.5));
/// ```
pub fn simulate_with_progress(
    plant: &Robot,
    controller: &mut dyn Controller,
    reference: &dyn ReferenceTrajectory,
    q0: &[f64],
    qd0: &[f64],
    options: &SimulationOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Trajectory> {
    let n = plant.dof();
    check_vector(plant, setting::INITIAL_Q, q0)?;
    check_vector(plant, setting::INITIAL_QD, qd0)?;
    if reference.dof() != n {
        return Err(Error::DimensionMismatch {
            what: "reference trajectory".into(),
            expected: n,
            found: reference.dof(),
        });
    }
    options.check(n)?;
    let times = options.sample_times();
    let mut sys = ClosedLoop {
        plant,
        ws: Workspace::new(plant),
        controller,
        reference,
        limits: options.torque_limits.clone().unwrap_or_else(|| vec![f64::INFINITY; n]),
        now: Reference::zeros(n),
        tau: vec![0.0; n],
        saturated: vec![false; n],
    };
    let run = Trajectory::with_capacity(plant.name(), sys.controller.name(), plant.joint_names(), times.len());
    let position_limits = plant
        .joints()
        .iter()
        .map(|j| j.limits.filter(|l| l.lower.is_finite() && l.upper.is_finite() && l.lower <= l.upper))
        .map(|l| l.map(|l| (l.lower, l.upper)))
        .collect();
    let mut x = [q0, qd0, &vec![0.0; n]].concat();
    let mut rec = Recorder {
        run,
        times,
        next: 1,
        output_step: options.output_step,
        position_limits,
        reported: vec![[false; 3]; n],
        x: x.clone(),
        probe: x.clone(),
    };
    rec.run.events.reserve(3 * n);
    rec.check_initial_limits(q0);
    rec.sample(&mut sys, 0.0)?;
    let stats = integrate(&mut sys, &options.method, 0.0, options.duration, &mut x, |sys, step| {
        progress(step.t1);
        rec.observe(sys, step)
    })?;
    let mut run = rec.run;
    run.stats = stats;
    run.events.sort_by(|a, b| a.time.total_cmp(&b.time));
    Ok(run)
}

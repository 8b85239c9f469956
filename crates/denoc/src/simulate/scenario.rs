//! One simulation set up by names — controller, trajectory, bandwidth — as `denoc simulate`
//! and the report ask for it, and its summary (tracking metrics, coupling share, events, and
//! for free motion the energy drift).

use super::{
    coupling_share, demo, energy_drift, mean_gim_diagonal, setting, simulate_with_progress, torque_limits, tracking,
    ComputedTorque, Controller, EnergyDrift, GravityCompensatedPd, Method, Pd, PdGains, Pid, PidGains, PointToPoint,
    ReferenceTrajectory, SimulationOptions, TrackingMetrics, Trajectory, ZeroTorque, DEMO_DURATION,
};
use crate::text::round_trip;
use crate::{Error, Result, Robot};
use serde::Serialize;

/// Configurations averaged for the mean GIM diagonal that sets the independent-joint gains.
pub const GAIN_SAMPLES: usize = 2000;

/// Seed of those configurations (reproducible gains).
pub const GAIN_SEED: u64 = 1;

/// Simulated time after the end of the move when no duration is given (s).
pub const SETTLE_TIME: f64 = 0.5;

/// The control laws by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// Independent-joint PD, gains from the mean GIM diagonal ([`PdGains::from_inertia`]).
    Pd,
    /// Independent-joint PID, gains from the mean GIM diagonal ([`PidGains::from_inertia`]).
    Pid,
    /// PD plus the arm's gravity.
    PdGravity,
    /// Computed torque on the arm's own model (K_p = ω², K_d = 2ζω).
    ComputedTorque,
    /// No control ([`ZeroTorque`]): the arm moves freely under gravity from the start of the
    /// move, at rest; the run's energy drift measures the integration error.
    #[serde(rename = "none")]
    Free,
}

impl ControllerKind {
    /// The name used on the command line and in records.
    ///
    /// ```
    /// use denoc::simulate::ControllerKind;
    /// assert_eq!(ControllerKind::PdGravity.name(), "pd-gravity");
    /// assert_eq!(ControllerKind::Free.name(), "none");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::Pd => "pd",
            ControllerKind::Pid => "pid",
            ControllerKind::PdGravity => "pd-gravity",
            ControllerKind::ComputedTorque => "computed-torque",
            ControllerKind::Free => "none",
        }
    }
    /// Whether the law is an independent-joint one (PD, PID, PD + gravity), whose gains come
    /// from an inertia per joint.
    ///
    /// ```
    /// use denoc::simulate::ControllerKind;
    /// assert!(ControllerKind::Pid.is_independent_joint());
    /// assert!(!ControllerKind::ComputedTorque.is_independent_joint());
    /// ```
    pub fn is_independent_joint(self) -> bool {
        matches!(self, ControllerKind::Pd | ControllerKind::Pid | ControllerKind::PdGravity)
    }
}

/// The reference trajectories by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrajectoryKind {
    /// The arm's demo move ([`crate::simulate::demo`]).
    Demo,
    /// Rest-to-rest quintics, all joints in the move time.
    Quintic,
    /// Synchronised trapezoidal-velocity moves in the move time: each joint accelerates for
    /// a third of it, cruises a third and decelerates a third (v = 1.5 D/T, a = 4.5 D/T²).
    Trapezoidal,
}

impl TrajectoryKind {
    /// The name used on the command line.
    ///
    /// ```
    /// assert_eq!(denoc::simulate::TrajectoryKind::Trapezoidal.name(), "trapezoidal");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            TrajectoryKind::Demo => "demo",
            TrajectoryKind::Quintic => "quintic",
            TrajectoryKind::Trapezoidal => "trapezoidal",
        }
    }
}

/// Independent-joint gains: a closed loop of natural frequency ω and damping ratio ζ per joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Bandwidth {
    /// Natural frequency ω (rad/s).
    pub omega: f64,
    /// Damping ratio ζ.
    pub zeta: f64,
}

impl Default for Bandwidth {
    /// ω = 10 rad/s, ζ = 1 (critically damped).
    fn default() -> Self {
        Bandwidth { omega: 10.0, zeta: 1.0 }
    }
}

/// One simulation described by names.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    /// Control law.
    pub controller: ControllerKind,
    /// Reference trajectory.
    pub trajectory: TrajectoryKind,
    /// Start of a quintic or trapezoidal move, or of free motion (default: the demo's start).
    pub from: Option<Vec<f64>>,
    /// Goal of a quintic or trapezoidal move (default: the demo's goal).
    pub to: Option<Vec<f64>>,
    /// Joint velocities at t = 0 (rad/s, m/s); `None`: at rest.
    pub initial_velocity: Option<Vec<f64>>,
    /// Duration of a quintic or trapezoidal move (s).
    pub move_time: f64,
    /// Simulated time (s); `None`: the move's duration plus [`SETTLE_TIME`].
    pub duration: Option<f64>,
    /// Integrator.
    pub method: Method,
    /// Time between recorded samples (s).
    pub output_step: f64,
    /// Closed-loop bandwidth of every controller.
    pub bandwidth: Bandwidth,
    /// Clip the torques at the model's effort limits ([`crate::simulate::torque_limits`]).
    pub torque_limits: bool,
}

impl Default for Scenario {
    /// PD on the demo move, Dormand–Prince with default tolerances, samples every 10 ms,
    /// ω = 10 rad/s, ζ = 1, the model's torque limits.
    fn default() -> Self {
        Scenario {
            controller: ControllerKind::Pd,
            trajectory: TrajectoryKind::Demo,
            from: None,
            to: None,
            initial_velocity: None,
            move_time: DEMO_DURATION,
            duration: None,
            method: Method::default(),
            output_step: 0.01,
            bandwidth: Bandwidth::default(),
            torque_limits: true,
        }
    }
}

/// The reference move of a scenario for `robot`. For free motion ([`ControllerKind::Free`])
/// it holds the start for the move time: the arm's displacement from where it was let go is
/// then its "tracking error".
///
/// # Errors
/// [`Error::Conflict`] for `from`/`to` with the demo trajectory under a controller (it has its
/// own ends), and for a goal or a trajectory other than the demo with free motion;
/// [`Error::DimensionMismatch`] / [`Error::NonFinite`] for bad end vectors (`what`
/// [`setting::START`] or [`setting::GOAL`]); [`Error::InvalidOption`] for a move time that is
/// not positive.
///
/// ```
/// use denoc::simulate::{reference, ReferenceTrajectory, Scenario, TrajectoryKind};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let s = Scenario { trajectory: TrajectoryKind::Trapezoidal, to: Some(vec![1.0, 0.0]), move_time: 3.0, ..Default::default() };
/// let m = reference(&robot, &s).unwrap();
/// assert_eq!(m.start(), &[-0.4, 0.8]); // the demo's start
/// assert!((m.duration() - 3.0).abs() < 1e-12);
/// ```
pub fn reference(robot: &Robot, scenario: &Scenario) -> Result<PointToPoint> {
    let demo = demo(robot)?;
    let t = scenario.move_time;
    if !(t.is_finite() && t > 0.0) {
        return Err(Error::InvalidOption {
            what: setting::MOVE_TIME.into(),
            value: round_trip(t),
            reason: "must be a positive number of seconds".into(),
        });
    }
    if scenario.controller == ControllerKind::Free {
        if scenario.to.is_some() {
            return Err(Error::Conflict {
                what: "a goal with free motion".into(),
                reason: "an arm without control goes where gravity takes it; only its start can be set".into(),
            });
        }
        if scenario.trajectory != TrajectoryKind::Demo {
            return Err(Error::Conflict {
                what: format!("the {} trajectory with free motion", scenario.trajectory.name()),
                reason: "an arm without control follows no trajectory".into(),
            });
        }
        let start = scenario.from.as_deref().unwrap_or(demo.start());
        crate::dynamics::check_vector(robot, setting::START, start)?;
        return PointToPoint::quintic(start, start, t);
    }
    if scenario.trajectory == TrajectoryKind::Demo {
        if scenario.from.is_some() || scenario.to.is_some() {
            return Err(Error::Conflict {
                what: "a start or goal with the demo trajectory".into(),
                reason: "the demo move has its own start and goal; a quintic or trapezoidal trajectory takes them"
                    .into(),
            });
        }
        return Ok(demo);
    }
    let start = scenario.from.as_deref().unwrap_or(demo.start());
    let goal = scenario.to.as_deref().unwrap_or(demo.goal());
    crate::dynamics::check_vector(robot, setting::START, start)?;
    crate::dynamics::check_vector(robot, setting::GOAL, goal)?;
    match scenario.trajectory {
        TrajectoryKind::Trapezoidal => {
            let distance: Vec<f64> = start.iter().zip(goal).map(|(a, b)| (b - a).abs()).collect();
            let vmax: Vec<f64> = distance.iter().map(|d| if *d > 0.0 { 1.5 * d / t } else { 1.0 }).collect();
            let amax: Vec<f64> = distance.iter().map(|d| if *d > 0.0 { 4.5 * d / (t * t) } else { 1.0 }).collect();
            PointToPoint::trapezoidal(start, goal, &vmax, &amax, Some(t))
        }
        _ => PointToPoint::quintic(start, goal, t),
    }
}

/// A controller of `kind` for `model`. The independent-joint laws (PD, PID, PD + g) take their
/// gains from `inertia` (one per joint, typically a mean GIM diagonal) and the bandwidth; the
/// gravity and computed-torque laws use `model`'s own dynamics; free motion uses neither.
///
/// # Errors
/// [`Error::InvalidOption`] for ω ≤ 0, ζ < 0 or a bad inertia; [`Error::DimensionMismatch`].
///
/// ```
/// use denoc::simulate::{controller, Bandwidth, ControllerKind};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let pd = controller(&robot, ControllerKind::Pd, &[1.0, 0.5], Bandwidth::default()).unwrap();
/// assert_eq!(pd.name(), "pd");
/// let slow = Bandwidth { omega: 0.0, zeta: 1.0 };
/// let err = controller(&robot, ControllerKind::Pd, &[1.0, 0.5], slow).err().unwrap();
/// assert!(matches!(err, denoc::Error::InvalidOption { ref what, .. } if what == denoc::simulate::setting::OMEGA));
/// ```
pub fn controller(
    model: &Robot,
    kind: ControllerKind,
    inertia: &[f64],
    bandwidth: Bandwidth,
) -> Result<Box<dyn Controller>> {
    let (n, w, z) = (model.dof(), bandwidth.omega, bandwidth.zeta);
    Ok(match kind {
        ControllerKind::Pd => Box::new(Pd::new(PdGains::from_inertia(inertia, w, z)?, n)?),
        ControllerKind::Pid => Box::new(Pid::new(PidGains::from_inertia(inertia, w, z)?, n)?),
        ControllerKind::PdGravity => {
            Box::new(GravityCompensatedPd::new(model.clone(), PdGains::from_inertia(inertia, w, z)?)?)
        }
        ControllerKind::ComputedTorque => Box::new(ComputedTorque::new(model.clone(), w, z)?),
        ControllerKind::Free => Box::new(ZeroTorque),
    })
}

/// A finished simulation and its measures.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The sampled record.
    pub trajectory: Trajectory,
    /// Tracking error and torque per joint.
    pub metrics: TrackingMetrics,
    /// Share of each joint's torque caused by coupling ([`crate::simulate::coupling_share`]).
    pub coupling_share: Vec<f64>,
    /// For free motion ([`ControllerKind::Free`]), how far the mechanical energy wandered
    /// ([`energy_drift`]); `None` under control, where the controller does work on the arm.
    pub energy_drift: Option<EnergyDrift>,
}

/// Simulate `plant` under `scenario`, with independent-joint gains from the mean GIM diagonal
/// of `gains_from` ([`GAIN_SAMPLES`] configurations, seed [`GAIN_SEED`]; pass the plant
/// itself, or the original arm to give a modified one the same gains), starting at the
/// reference's start with the scenario's initial velocity (at rest by default);
/// `progress(t)` after every integration step.
///
/// # Errors
/// As [`reference()`], [`controller`] and [`crate::simulate::simulate`];
/// [`Error::DimensionMismatch`] when `gains_from` has another number of joints.
///
/// ```
/// use denoc::simulate::{run, ControllerKind, Method, Scenario};
/// // the planar 2R arm let go at rest, under RK4 in 1 ms steps: a pendulum that keeps its energy
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let free = Scenario { controller: ControllerKind::Free, method: Method::Rk4 { step: 1e-3 }, ..Default::default() };
/// let out = run(&robot, &robot, &free, &mut |_| {}).unwrap();
/// assert!(out.metrics.peak_torque.iter().all(|t| *t == 0.0));
/// let drift = out.energy_drift.unwrap();
/// assert!(drift.peak_kinetic > 1.0 && drift.relative < 1e-6);
/// ```
///
/// ```
/// use denoc::simulate::{run, Scenario};
/// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
/// let s = Scenario { duration: Some(1.0), ..Default::default() };
/// let out = run(&robot, &robot, &s, &mut |_| {}).unwrap();
/// assert_eq!(out.trajectory.len(), 101);
/// assert!(out.metrics.peak_error.iter().all(|e| *e > 0.0 && *e < 0.5));
/// ```
pub fn run(plant: &Robot, gains_from: &Robot, scenario: &Scenario, progress: &mut dyn FnMut(f64)) -> Result<Outcome> {
    run_with_model(plant, plant, gains_from, scenario, progress)
}

/// [`run`] with a controller that believes the arm is `model`: the gravity of PD + gravity
/// and the inverse dynamics of computed torque come from `model` (pass the plant for a
/// matched model, as [`run`] does), the motion from `plant`. A model with other masses than
/// the plant shows what a wrong model costs in tracking.
///
/// # Errors
/// As [`run`]; [`Error::DimensionMismatch`] when `model` or `gains_from` has another number
/// of joints than the plant.
///
/// ```
/// use denoc::simulate::{run, run_with_model, ControllerKind, Scenario};
/// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
/// let mut spec = robot.to_spec();
/// spec.links.iter_mut().for_each(|l| l.inertial.mass *= 1.5); // masses 50 % too high
/// let wrong = denoc::Robot::new(spec).unwrap();
/// let s = Scenario { controller: ControllerKind::ComputedTorque, ..Default::default() };
/// let matched = run(&robot, &robot, &s, &mut |_| {}).unwrap();
/// let mismatched = run_with_model(&robot, &wrong, &robot, &s, &mut |_| {}).unwrap();
/// let worst = |m: &[f64]| m.iter().cloned().fold(0.0, f64::max);
/// assert!(worst(&mismatched.metrics.peak_error) > 100.0 * worst(&matched.metrics.peak_error));
/// ```
pub fn run_with_model(
    plant: &Robot,
    model: &Robot,
    gains_from: &Robot,
    scenario: &Scenario,
    progress: &mut dyn FnMut(f64),
) -> Result<Outcome> {
    for (role, other) in [("controller model", model), ("gain model", gains_from)] {
        if other.dof() != plant.dof() {
            return Err(Error::DimensionMismatch {
                what: format!("joints of the {role} '{}'", other.name()),
                expected: plant.dof(),
                found: other.dof(),
            });
        }
    }
    let reference = reference(plant, scenario)?;
    let options = SimulationOptions {
        duration: scenario.duration.unwrap_or(reference.duration() + SETTLE_TIME),
        method: scenario.method,
        output_step: scenario.output_step,
        torque_limits: if scenario.torque_limits { torque_limits(plant) } else { None },
    };
    // the size checks before the mean GIM's 2000 configurations
    options.check(plant.dof())?;
    let inertia = if scenario.controller.is_independent_joint() {
        mean_gim_diagonal(gains_from, GAIN_SAMPLES, GAIN_SEED)?
    } else {
        vec![0.0; plant.dof()]
    };
    let mut control = controller(model, scenario.controller, &inertia, scenario.bandwidth)?;
    let qd0 = scenario.initial_velocity.clone().unwrap_or_else(|| vec![0.0; plant.dof()]);
    let trajectory =
        simulate_with_progress(plant, control.as_mut(), &reference, reference.start(), &qd0, &options, progress)?;
    let metrics = tracking(&trajectory);
    let coupling_share = coupling_share(plant, &trajectory)?;
    let energy_drift = match scenario.controller {
        ControllerKind::Free => Some(energy_drift(plant, &trajectory)?),
        _ => None,
    };
    Ok(Outcome { trajectory, metrics, coupling_share, energy_drift })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_controller_and_trajectory_runs_and_tracks() {
        let robot = crate::model::bundled("saha2006-fig3").unwrap();
        for c in [ControllerKind::Pd, ControllerKind::Pid, ControllerKind::PdGravity, ControllerKind::ComputedTorque] {
            for t in [TrajectoryKind::Demo, TrajectoryKind::Quintic, TrajectoryKind::Trapezoidal] {
                let s = Scenario { controller: c, trajectory: t, ..Default::default() };
                let out = run(&robot, &robot, &s, &mut |_| {}).unwrap();
                assert_eq!(out.trajectory.controller, c.name());
                // 2 s move + 0.5 s settling, every 10 ms
                assert_eq!(out.trajectory.len(), 251);
                let worst = out.metrics.peak_error.iter().copied().fold(0.0, f64::max);
                // PD and PID without gravity compensation lag under gravity; the others follow closely
                let bound = if matches!(c, ControllerKind::Pd | ControllerKind::Pid) { 0.5 } else { 0.05 };
                assert!(worst < bound, "{} on {t:?}: peak error {worst}", c.name());
            }
        }
    }

    #[test]
    fn trapezoidal_moves_accelerate_for_a_third_of_the_move() {
        let robot = crate::model::bundled("planar-2r").unwrap();
        let s = Scenario {
            trajectory: TrajectoryKind::Trapezoidal,
            from: Some(vec![0.0, 0.0]),
            to: Some(vec![0.9, 0.0]),
            move_time: 3.0,
            ..Default::default()
        };
        let m = reference(&robot, &s).unwrap();
        match &m.profiles()[0] {
            super::super::Profile::Trapezoidal(p) => {
                assert!((p.blend_time() - 1.0).abs() < 1e-9);
                assert!((p.cruise_velocity() - 0.45).abs() < 1e-9);
            }
            other => panic!("not trapezoidal: {other:?}"),
        }
    }

    #[test]
    fn bad_scenarios_are_refused_with_reasons() {
        let robot = crate::model::bundled("planar-2r").unwrap();
        let conflict = |s: &Scenario| matches!(reference(&robot, s), Err(Error::Conflict { .. }));
        assert!(conflict(&Scenario { to: Some(vec![0.0, 0.0]), ..Default::default() }));
        let free = Scenario { controller: ControllerKind::Free, ..Default::default() };
        assert!(conflict(&Scenario { to: Some(vec![0.0, 0.0]), ..free.clone() }));
        assert!(conflict(&Scenario { trajectory: TrajectoryKind::Quintic, ..free.clone() }));
        assert!(reference(&robot, &Scenario { from: Some(vec![0.1, 0.2]), ..free }).is_ok());
        let short = Scenario { trajectory: TrajectoryKind::Quintic, to: Some(vec![0.0]), ..Default::default() };
        assert!(
            matches!(reference(&robot, &short), Err(Error::DimensionMismatch { ref what, .. }) if what == setting::GOAL)
        );
        let option =
            |r: Result<Outcome>, name: &str| matches!(r, Err(Error::InvalidOption { ref what, .. }) if what == name);
        let no_time = Scenario { trajectory: TrajectoryKind::Quintic, move_time: 0.0, ..Default::default() };
        assert!(option(run(&robot, &robot, &no_time, &mut |_| {}), setting::MOVE_TIME));
        let slow = Scenario { bandwidth: Bandwidth { omega: 0.0, zeta: 1.0 }, ..Default::default() };
        assert!(option(run(&robot, &robot, &slow, &mut |_| {}), setting::OMEGA));
        let long_step = Scenario { duration: Some(1.0), method: Method::Rk4 { step: 2.0 }, ..Default::default() };
        assert!(option(run(&robot, &robot, &long_step, &mut |_| {}), setting::RK4_STEP));
        let other = crate::model::bundled("saha2006-fig3").unwrap();
        assert!(matches!(run(&robot, &other, &Scenario::default(), &mut |_| {}), Err(Error::DimensionMismatch { .. })));
    }

    #[test]
    fn free_motion_holds_the_start_as_its_reference_and_measures_the_energy() {
        let robot = crate::model::bundled("saha2006-fig3").unwrap();
        let free = Scenario { controller: ControllerKind::Free, from: Some(vec![0.0, 1.0, 0.5]), ..Default::default() };
        let out = run(&robot, &robot, &free, &mut |_| {}).unwrap();
        assert_eq!(out.trajectory.controller, "none");
        assert!(out.trajectory.q_ref.rows().all(|q| q == [0.0, 1.0, 0.5]));
        // it fell: the displacement from the start is the "error"
        assert!(out.metrics.peak_error[1] > 0.1, "{:?}", out.metrics.peak_error);
        let drift = out.energy_drift.unwrap();
        assert!(drift.peak_kinetic > 0.1 && drift.relative < 1e-6, "{drift:?}");
        let controlled = run(&robot, &robot, &Scenario::default(), &mut |_| {}).unwrap();
        assert!(controlled.energy_drift.is_none());
        // thrown instead of let go: the record starts with the velocity, T(0) = ½ q̇ᵀ M q̇ > 0
        let thrown = Scenario { initial_velocity: Some(vec![1.0, -0.5, 2.0]), ..free };
        let out = run(&robot, &robot, &thrown, &mut |_| {}).unwrap();
        assert_eq!(out.trajectory.qd.row(0), [1.0, -0.5, 2.0]);
        let mut meter = super::super::EnergyMeter::new(&robot);
        let e0 = meter.energy(&robot, out.trajectory.q.row(0), out.trajectory.qd.row(0)).unwrap();
        assert!(e0.kinetic > 0.01 && (out.energy_drift.unwrap().initial - e0.total()).abs() < 1e-12);
        let wrong = Scenario { initial_velocity: Some(vec![1.0]), ..Scenario::default() };
        let err = run(&robot, &robot, &wrong, &mut |_| {}).err().unwrap();
        assert!(matches!(err, Error::DimensionMismatch { ref what, .. } if what == setting::INITIAL_QD), "{err}");
    }
}

//! `denoc.simulate`: one closed-loop simulation set up by names, as `denoc simulate` runs it.
//!
//! The keyword arguments are the CLI's flags (`--move-time` → `move_time=`, `--from` →
//! `from_=` since `from` is a Python keyword, `--no-torque-limits` → `no_torque_limits=True`);
//! the library's [`denoc::simulate::run_with_model`] integrates with the GIL released. The
//! result is a [`Simulation`] (`simulation.rs`).

use crate::arrays;
use crate::errors;
use crate::simulation::Simulation;
use denoc::simulate::{self as sim, setting, Bandwidth, ControllerKind, Method, Scenario, Tolerances, TrajectoryKind};
use denoc::Error;
use pyo3::prelude::*;

/// The controller names (`--controller`).
const CONTROLLERS: &str = "pd, pid, pd-gravity, computed-torque or none";

/// The trajectory names (`--trajectory`).
const TRAJECTORIES: &str = "demo, quintic or trapezoidal";

fn controller_kind(name: &str) -> PyResult<ControllerKind> {
    Ok(match name.replace('_', "-").as_str() {
        "pd" => ControllerKind::Pd,
        "pid" => ControllerKind::Pid,
        "pd-gravity" => ControllerKind::PdGravity,
        "computed-torque" => ControllerKind::ComputedTorque,
        "none" => ControllerKind::Free,
        _ => return Err(errors::option("controller", name, &format!("must be {CONTROLLERS}"))),
    })
}

/// A trajectory by its name.
pub(crate) fn trajectory_kind(name: &str) -> Option<TrajectoryKind> {
    Some(match name {
        "demo" => TrajectoryKind::Demo,
        "quintic" => TrajectoryKind::Quintic,
        "trapezoidal" => TrajectoryKind::Trapezoidal,
        _ => return None,
    })
}

/// The keyword argument of a setting the library names ([`setting`]).
fn keyword(what: &str) -> Option<&'static str> {
    Some(match what {
        setting::DURATION => "duration",
        setting::OUTPUT_STEP => "output_step",
        setting::RK4_STEP => "step",
        setting::RELATIVE_TOLERANCE => "rtol",
        setting::ABSOLUTE_TOLERANCE => "atol",
        setting::INITIAL_STEP => "initial_step",
        setting::LARGEST_STEP => "max_step",
        setting::OMEGA => "omega",
        setting::ZETA => "zeta",
        setting::MOVE_TIME => "move_time",
        setting::START => "from_",
        setting::GOAL => "to",
        setting::INITIAL_QD => "from_qd",
        _ => return None,
    })
}

/// A library error in the words of this function: settings named by their keywords, size
/// limits with the keywords that resolve them.
fn in_keywords(mut e: Error) -> PyErr {
    match &mut e {
        Error::InvalidOption { what, .. } | Error::DimensionMismatch { what, .. } | Error::NonFinite { what, .. } => {
            if let Some(k) = keyword(what) {
                *what = k.to_string();
            }
        }
        Error::TooLarge { unit, hint, .. } => {
            *hint = match *unit {
                "steps" => Some("give a longer step=, or integrator=\"dopri5\"".into()),
                "bytes" => Some("give a larger output_step= or a shorter duration=".into()),
                _ => hint.take(),
            };
        }
        _ => {}
    }
    errors::to_py(e)
}

/// A positive finite number, as the CLI's flags require.
fn positive(what: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(errors::option(what, &v.to_string(), "must be a positive number"))
    }
}

fn positive_opt(what: &str, v: Option<f64>) -> PyResult<Option<f64>> {
    v.map(|v| positive(what, v)).transpose()
}

/// A `denoc.Robot` argument, or a model name or path loaded as `denoc.load` does.
fn arm(py: Python<'_>, what: &str, obj: &Bound<'_, PyAny>) -> PyResult<denoc::Robot> {
    Ok(crate::robot::robot_arg(py, what, obj)?.get().robot.clone())
}

/// The integrator settings (`--integrator`, `--step`, `--rtol`, `--atol`, and the adaptive
/// integrator's finer controls), refusing settings of the other integrator.
struct Integrator {
    name: String,
    step: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    initial_step: Option<f64>,
    max_step: Option<f64>,
    max_steps: Option<usize>,
}

impl Integrator {
    fn method(&self) -> PyResult<Method> {
        let conflict =
            |what: &str, reason: &str| errors::to_py(Error::Conflict { what: what.into(), reason: reason.into() });
        let adaptive = self.rtol.is_some()
            || self.atol.is_some()
            || self.initial_step.is_some()
            || self.max_step.is_some()
            || self.max_steps.is_some();
        match self.name.as_str() {
            "rk4" => {
                if adaptive {
                    return Err(conflict(
                        "rtol, atol, initial_step, max_step or max_steps with integrator \"rk4\"",
                        "they set the adaptive integrator's error control; RK4 takes step=",
                    ));
                }
                Ok(Method::Rk4 { step: positive_opt("step", self.step)?.unwrap_or(1e-3) })
            }
            "dopri5" => {
                if self.step.is_some() {
                    return Err(conflict(
                        "step with integrator \"dopri5\"",
                        "step= is the fixed step of RK4; dopri5 chooses its steps from rtol= and atol=",
                    ));
                }
                let d = Tolerances::default();
                Ok(Method::DormandPrince(Tolerances {
                    rtol: positive_opt("rtol", self.rtol)?.unwrap_or(d.rtol),
                    atol: positive_opt("atol", self.atol)?.unwrap_or(d.atol),
                    initial_step: self.initial_step,
                    max_step: self.max_step.unwrap_or(d.max_step),
                    max_steps: self.max_steps.unwrap_or(d.max_steps),
                }))
            }
            other => Err(errors::option("integrator", other, "must be rk4 or dopri5")),
        }
    }
}

/// Simulate an arm under joint-torque control, as ``denoc simulate`` does; returns a
/// :class:`denoc.Simulation` (a read-only mapping of NumPy arrays: ``run["t"]`` ``(N,)`` in s,
/// ``run["q"]`` ``(N, n)``, ...).
///
/// ``robot``: a :class:`denoc.Robot` or a model name or path. ``controller``: ``"pd"``,
/// ``"pid"``, ``"pd-gravity"``, ``"computed-torque"`` or ``"none"`` (no torque: free motion
/// from ``from_`` at rest; the run's energy drift measures the integration error).
/// ``trajectory``: ``"demo"`` (the arm's 2 s demo move), ``"quintic"`` or ``"trapezoidal"``
/// from ``from_`` to ``to`` (joint vectors ``(n,)``, rad or m; default the demo's ends) in
/// ``move_time`` s. ``from_qd``: joint velocities at t = 0 ``(n,)`` (default at rest).
/// ``duration``: simulated time in s (default the move plus 0.5 s). ``integrator``:
/// ``"dopri5"`` (adaptive, ``rtol`` default 1e-8, ``atol`` default 1e-10; also
/// ``initial_step`` and ``max_step`` in s and ``max_steps``, the step budget) or ``"rk4"``
/// (fixed ``step`` in s, default 1e-3). ``output_step``: time between recorded samples (s).
/// ``omega`` (rad/s) and ``zeta``: closed-loop natural frequency and damping ratio of every
/// joint. ``no_torque_limits``: do not clip the torques at the model's effort limits.
/// ``model``: the arm the controller believes it drives (PD + gravity and computed torque
/// use its dynamics; default ``robot`` itself). ``gains_from``: the arm whose mean GIM
/// diagonal sets the PD/PID gains (default ``robot``).
///
/// The GIL is released while the library integrates. Raises :class:`denoc.OptionError` for a
/// bad name or value (``what`` names the keyword), :class:`denoc.InputError` for a vector of
/// the wrong length, :class:`denoc.ConflictError` for settings that contradict each other,
/// :class:`denoc.TooLargeError` for a run refused for its size before it starts, and
/// :class:`denoc.SimulationError` (``time``, ``cause``) for a run that stopped early.
#[pyfunction]
#[pyo3(signature = (
    robot, *, controller = "pd", trajectory = "demo", from_ = None, to = None, from_qd = None,
    move_time = sim::DEMO_DURATION, duration = None, integrator = "dopri5", step = None, rtol = None,
    atol = None, initial_step = None, max_step = None, max_steps = None, output_step = 0.01,
    omega = Bandwidth::default().omega, zeta = Bandwidth::default().zeta, no_torque_limits = false,
    model = None, gains_from = None
))]
#[pyo3(text_signature = "(robot, *, controller=\"pd\", trajectory=\"demo\", from_=None, to=None, from_qd=None, \
    move_time=2.0, duration=None, integrator=\"dopri5\", step=None, rtol=None, atol=None, initial_step=None, \
    max_step=None, max_steps=None, output_step=0.01, omega=10.0, zeta=1.0, no_torque_limits=False, model=None, \
    gains_from=None)")]
#[allow(clippy::too_many_arguments)] // the CLI's flags, one keyword each
pub fn simulate(
    py: Python<'_>,
    robot: &Bound<'_, PyAny>,
    controller: &str,
    trajectory: &str,
    from_: Option<&Bound<'_, PyAny>>,
    to: Option<&Bound<'_, PyAny>>,
    from_qd: Option<&Bound<'_, PyAny>>,
    move_time: f64,
    duration: Option<f64>,
    integrator: &str,
    step: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    initial_step: Option<f64>,
    max_step: Option<f64>,
    max_steps: Option<usize>,
    output_step: f64,
    omega: f64,
    zeta: f64,
    no_torque_limits: bool,
    model: Option<&Bound<'_, PyAny>>,
    gains_from: Option<&Bound<'_, PyAny>>,
) -> PyResult<Simulation> {
    let plant = arm(py, "robot", robot)?;
    let n = plant.dof();
    let kind = controller_kind(controller)?;
    let path = trajectory_kind(trajectory)
        .ok_or_else(|| errors::option("trajectory", trajectory, &format!("must be {TRAJECTORIES}")))?;
    let method =
        Integrator { name: integrator.to_string(), step, rtol, atol, initial_step, max_step, max_steps }.method()?;
    let scenario = Scenario {
        controller: kind,
        trajectory: path,
        from: arrays::one_state(from_, "from_", n)?,
        to: arrays::one_state(to, "to", n)?,
        initial_velocity: arrays::one_state(from_qd, "from_qd", n)?,
        move_time: positive("move_time", move_time)?,
        duration: positive_opt("duration", duration)?,
        method,
        output_step: positive("output_step", output_step)?,
        bandwidth: Bandwidth { omega: positive("omega", omega)?, zeta: positive("zeta", zeta)? },
        torque_limits: !no_torque_limits,
    };
    let model = model.filter(|m| !m.is_none()).map(|m| arm(py, "model", m)).transpose()?;
    let gains_from = gains_from.filter(|m| !m.is_none()).map(|m| arm(py, "gains_from", m)).transpose()?;
    let outcome = py
        .detach(|| {
            let model = model.as_ref().unwrap_or(&plant);
            let gains = gains_from.as_ref().unwrap_or(&plant);
            sim::run_with_model(&plant, model, gains, &scenario, &mut |_| {})
        })
        .map_err(in_keywords)?;
    let trajectory = (kind != ControllerKind::Free).then_some(path);
    Ok(Simulation::new(outcome, plant.source().to_string(), trajectory))
}

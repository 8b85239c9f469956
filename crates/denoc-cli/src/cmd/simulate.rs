//! `denoc simulate MODEL --controller C --trajectory T [...] [--out run.csv|run.json] [--json]`.

use crate::format::{joints, num, Align, Table};
use crate::{joint_vector, JointVector, MODEL_HELP};
use anyhow::bail;
use denoc::simulate::{self, setting, Bandwidth, ControllerKind, Outcome, Scenario, StopCause, TrajectoryKind};
use denoc::simulate::{EnergyDrift, Event, IntegrationStats, Method, Tolerances, DEMO_DURATION};
use denoc::{Error, Robot};
use serde::Serialize;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Controller names on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ControllerArg {
    /// Independent-joint PD, gains from the mean GIM diagonal
    Pd,
    /// Independent-joint PID, gains from the mean GIM diagonal
    Pid,
    /// PD plus the arm's gravity
    PdGravity,
    /// Computed torque on the arm's own model
    ComputedTorque,
    /// No control: zero torque, free motion under gravity from --from (at rest); prints the energy drift
    None,
}

impl From<ControllerArg> for ControllerKind {
    fn from(c: ControllerArg) -> Self {
        match c {
            ControllerArg::Pd => ControllerKind::Pd,
            ControllerArg::Pid => ControllerKind::Pid,
            ControllerArg::PdGravity => ControllerKind::PdGravity,
            ControllerArg::ComputedTorque => ControllerKind::ComputedTorque,
            ControllerArg::None => ControllerKind::Free,
        }
    }
}

/// Trajectory names on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TrajectoryArg {
    /// The arm's demo move (2 s quintic)
    Demo,
    /// Rest-to-rest quintic from --from to --to
    Quintic,
    /// Trapezoidal velocity from --from to --to (a third accelerating, cruising, decelerating)
    Trapezoidal,
}

impl From<TrajectoryArg> for TrajectoryKind {
    fn from(t: TrajectoryArg) -> Self {
        match t {
            TrajectoryArg::Demo => TrajectoryKind::Demo,
            TrajectoryArg::Quintic => TrajectoryKind::Quintic,
            TrajectoryArg::Trapezoidal => TrajectoryKind::Trapezoidal,
        }
    }
}

/// Integrators on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IntegratorArg {
    /// Classical Runge–Kutta 4 with the fixed step --step
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with --rtol and --atol
    Dopri5,
}

/// The arguments of `simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// Control law
    #[arg(long, value_enum, default_value_t = ControllerArg::Pd)]
    controller: ControllerArg,
    /// Reference trajectory
    #[arg(long, value_enum, default_value_t = TrajectoryArg::Demo)]
    trajectory: TrajectoryArg,
    /// Start of a quintic or trapezoidal move, or of free motion (default: the demo's start)
    #[arg(long, value_name = "Q", value_parser = joint_vector, allow_hyphen_values = true)]
    from: Option<JointVector>,
    /// Goal of a quintic or trapezoidal move (default: the demo's goal)
    #[arg(long, value_name = "Q", value_parser = joint_vector, allow_hyphen_values = true)]
    to: Option<JointVector>,
    /// Joint velocities at t = 0 (rad/s, m/s) [default: at rest]
    #[arg(long, value_name = "QD", value_parser = joint_vector, allow_hyphen_values = true)]
    from_qd: Option<JointVector>,
    /// Duration of a quintic or trapezoidal move (s); with --controller none, of the hold at --from
    #[arg(long, value_name = "T", default_value_t = DEMO_DURATION, value_parser = positive, allow_negative_numbers = true)]
    move_time: f64,
    /// Simulated time (s) [default: the move's duration + 0.5 s]
    #[arg(long, value_name = "T", value_parser = positive, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Integrator
    #[arg(long, value_enum, default_value_t = IntegratorArg::Dopri5)]
    integrator: IntegratorArg,
    /// RK4 step (s) [default: 0.001]
    #[arg(long, value_name = "H", value_parser = positive, allow_negative_numbers = true)]
    step: Option<f64>,
    /// Dormand–Prince relative tolerance [default: 1e-8]
    #[arg(long, value_name = "R", value_parser = positive, allow_negative_numbers = true)]
    rtol: Option<f64>,
    /// Dormand–Prince absolute tolerance [default: 1e-10]
    #[arg(long, value_name = "A", value_parser = positive, allow_negative_numbers = true)]
    atol: Option<f64>,
    /// Time between recorded samples (s)
    #[arg(long, value_name = "DT", default_value_t = 0.01, value_parser = positive, allow_negative_numbers = true)]
    output_step: f64,
    /// Closed-loop natural frequency of every joint (rad/s)
    #[arg(long, value_name = "W", default_value_t = Bandwidth::default().omega, value_parser = positive, allow_negative_numbers = true)]
    omega: f64,
    /// Closed-loop damping ratio of every joint
    #[arg(long, value_name = "Z", default_value_t = Bandwidth::default().zeta, value_parser = positive, allow_negative_numbers = true)]
    zeta: f64,
    /// Do not clip the torques at the model's effort limits
    #[arg(long)]
    no_torque_limits: bool,
    /// Write the sampled trajectory: .csv (one line per sample) or .json (everything)
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Print one JSON object (the metrics) instead of tables
    #[arg(long)]
    json: bool,
}

/// A positive finite number.
fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("'{text}' is not a positive number")),
    }
}

/// The output format, from the extension of `--out`.
#[derive(Clone, Copy, PartialEq, Eq)]
enum OutFormat {
    Csv,
    Json,
}

fn out_format(path: &Path) -> anyhow::Result<OutFormat> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("csv") => Ok(OutFormat::Csv),
        Some("json") => Ok(OutFormat::Json),
        _ => bail!("{}: --out must end in .csv or .json (the extension picks the format)", path.display()),
    }
}

impl SimulateArgs {
    /// The model argument.
    pub fn model(&self) -> &str {
        &self.model
    }

    /// The integrator settings, refusing options that belong to the other integrator.
    fn method(&self) -> anyhow::Result<Method> {
        match self.integrator {
            IntegratorArg::Rk4 => {
                if self.rtol.is_some() || self.atol.is_some() {
                    bail!("--rtol and --atol set the adaptive integrator's error control; with --integrator rk4 give --step");
                }
                Ok(Method::Rk4 { step: self.step.unwrap_or(1e-3) })
            }
            IntegratorArg::Dopri5 => {
                if self.step.is_some() {
                    bail!(
                        "--step is the fixed step of --integrator rk4; dopri5 chooses its steps from --rtol and --atol"
                    );
                }
                let d = Tolerances::default();
                Ok(Method::DormandPrince(Tolerances::new(self.rtol.unwrap_or(d.rtol), self.atol.unwrap_or(d.atol))))
            }
        }
    }

    fn scenario(&self) -> anyhow::Result<Scenario> {
        Ok(Scenario {
            controller: self.controller.into(),
            trajectory: self.trajectory.into(),
            from: self.from.as_ref().map(|v| v.0.clone()),
            to: self.to.as_ref().map(|v| v.0.clone()),
            initial_velocity: self.from_qd.as_ref().map(|v| v.0.clone()),
            move_time: self.move_time,
            duration: self.duration,
            method: self.method()?,
            output_step: self.output_step,
            bandwidth: Bandwidth { omega: self.omega, zeta: self.zeta },
            torque_limits: !self.no_torque_limits,
        })
    }
}

/// A progress bar on stderr that appears only when stderr is a terminal and the run has taken
/// longer than [`Progress::DELAY`].
struct Progress {
    enabled: bool,
    started: Instant,
    duration: f64,
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    const DELAY: Duration = Duration::from_millis(300);
    const TICKS: u64 = 1000;

    fn new(duration: f64) -> Self {
        Progress { enabled: std::io::stderr().is_terminal(), started: Instant::now(), duration, bar: None }
    }

    fn at(&mut self, t: f64) {
        if !self.enabled {
            return;
        }
        if self.bar.is_none() && self.started.elapsed() > Self::DELAY {
            let bar = indicatif::ProgressBar::new(Self::TICKS);
            if let Ok(style) = indicatif::ProgressStyle::with_template("simulating {bar:40} {percent:>3}% ({elapsed})")
            {
                bar.set_style(style);
            }
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            bar.set_position(((t / self.duration).clamp(0.0, 1.0) * Self::TICKS as f64) as u64);
        }
    }

    fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}

/// One limit event in the JSON summary (joint 1-based).
#[derive(Serialize)]
struct EventJson {
    time: f64,
    joint: usize,
    kind: denoc::simulate::EventKind,
    limit: f64,
    description: String,
}

/// What `simulate --json` prints.
#[derive(Serialize)]
struct Summary<'a> {
    model: &'a str,
    controller: &'a str,
    /// `null` for free motion (`--controller none`).
    trajectory: Option<TrajectoryKind>,
    dof: usize,
    joints: &'a [String],
    duration: f64,
    samples: usize,
    rms_error: &'a [f64],
    peak_error: &'a [f64],
    peak_torque: &'a [f64],
    rms_torque: &'a [f64],
    coupling_share: &'a [f64],
    /// Free motion only (`null` under control): E = T + V over the run.
    energy_drift: Option<EnergyDrift>,
    events: Vec<EventJson>,
    stats: IntegrationStats,
    output: Option<String>,
}

fn events(run: &denoc::simulate::Trajectory) -> Vec<EventJson> {
    let describe = |e: &Event| e.describe(&run.joint_names);
    run.events
        .iter()
        .map(|e| EventJson { time: e.time, joint: e.joint + 1, kind: e.kind, limit: e.limit, description: describe(e) })
        .collect()
}

/// The flag of a setting the library names ([`denoc::simulate::setting`]).
fn flag(what: &str) -> Option<&'static str> {
    Some(match what {
        setting::DURATION => "--duration",
        setting::OUTPUT_STEP => "--output-step",
        setting::RK4_STEP => "--step",
        setting::RELATIVE_TOLERANCE => "--rtol",
        setting::ABSOLUTE_TOLERANCE => "--atol",
        setting::OMEGA => "--omega",
        setting::ZETA => "--zeta",
        setting::MOVE_TIME => "--move-time",
        setting::START => "--from",
        setting::GOAL => "--to",
        setting::INITIAL_QD => "--from-qd",
        _ => return None,
    })
}

/// A library error in the words of this command: settings named by their flags, conflicts
/// and limits with the flags that resolve them.
fn in_flags(mut e: Error, args: &SimulateArgs) -> anyhow::Error {
    match &mut e {
        Error::InvalidOption { what, .. } | Error::DimensionMismatch { what, .. } | Error::NonFinite { what, .. } => {
            if let Some(f) = flag(what) {
                *what = f.to_string();
            }
        }
        Error::TooLarge { unit, hint, .. } => {
            *hint = match *unit {
                "steps" => Some("give a longer --step, or --integrator dopri5".into()),
                "bytes" => Some("give a larger --output-step or a shorter --duration".into()),
                _ => hint.take(),
            };
        }
        Error::Conflict { .. } => {
            let free = args.controller == ControllerArg::None;
            let message = if free && args.to.is_some() {
                "--to with --controller none: an arm without control goes where gravity takes it; give only --from"
                    .to_string()
            } else if free && args.trajectory != TrajectoryArg::Demo {
                "--trajectory with --controller none: an arm without control follows no trajectory".to_string()
            } else if args.trajectory == TrajectoryArg::Demo && (args.from.is_some() || args.to.is_some()) {
                "--from/--to with --trajectory demo: the demo move has its own start and goal; give --trajectory quintic or trapezoidal".to_string()
            } else {
                e.to_string()
            };
            return anyhow::anyhow!(message);
        }
        Error::SimulationStopped { cause: StopCause::StepBudget { .. } | StopCause::StepUnderflow { .. }, .. } => {
            return anyhow::anyhow!(
                "{e}; looser --rtol/--atol take fewer steps, or --integrator rk4 with a --step takes a fixed number"
            );
        }
        _ => {}
    }
    e.into()
}

/// Run `simulate`: integrate, write `--out` atomically, print the metrics.
///
/// # Errors
/// Bad options (naming them), a bad `--out` extension or directory, a failed simulation.
pub fn run(robot: &Robot, args: &SimulateArgs) -> anyhow::Result<()> {
    let format = args.out.as_deref().map(out_format).transpose()?;
    let scenario = args.scenario()?;
    let duration = match scenario.duration {
        Some(d) => d,
        None => {
            let reference = simulate::reference(robot, &scenario).map_err(|e| in_flags(e, args))?;
            simulate::ReferenceTrajectory::duration(&reference) + simulate::SETTLE_TIME
        }
    };
    let mut progress = Progress::new(duration);
    let outcome = simulate::run(robot, robot, &scenario, &mut |t| progress.at(t));
    progress.finish();
    let outcome = outcome.map_err(|e| in_flags(e, args))?;
    let run = &outcome.trajectory;
    if let (Some(path), Some(format)) = (args.out.as_deref(), format) {
        let bytes = match format {
            OutFormat::Csv => {
                let mut csv = Vec::new();
                run.write_csv(&mut csv)?;
                csv
            }
            OutFormat::Json => run.to_json().into_bytes(),
        };
        denoc::file::write_atomic(path, &bytes)?;
    }
    if args.json {
        let m = &outcome.metrics;
        let summary = Summary {
            model: robot.name(),
            controller: &run.controller,
            trajectory: (scenario.controller != ControllerKind::Free).then_some(scenario.trajectory),
            dof: robot.dof(),
            joints: &run.joint_names,
            duration,
            samples: run.len(),
            rms_error: &m.rms_error,
            peak_error: &m.peak_error,
            peak_torque: &m.peak_torque,
            rms_torque: &m.rms_torque,
            coupling_share: &outcome.coupling_share,
            energy_drift: outcome.energy_drift,
            events: events(run),
            stats: run.stats,
            output: args.out.as_ref().map(|p| p.display().to_string()),
        };
        println!("{}", denoc::json::to_string(&summary)?);
    } else {
        print!("{}", render(robot, &scenario, &outcome));
        if let Some(path) = &args.out {
            println!("wrote {} ({} samples)", path.display(), run.len());
        }
    }
    Ok(())
}

/// The metrics as text: a header line, one table row per joint (the energy for free motion),
/// the limit events and the integrator's work.
fn render(robot: &Robot, scenario: &Scenario, outcome: &Outcome) -> String {
    let run = &outcome.trajectory;
    let t_end = run.time.last().copied().unwrap_or(0.0);
    let motion = match scenario.controller {
        ControllerKind::Free => "free motion (zero torque)".to_string(),
        _ => format!("controller {}, trajectory {}", run.controller, scenario.trajectory.name()),
    };
    let mut out = format!(
        "{} ({}): {}, {motion}, {} s simulated, {} samples\n\n",
        robot.name(),
        robot.source(),
        joints(robot.dof()),
        num(t_end),
        run.len()
    );
    match outcome.energy_drift {
        Some(drift) => out.push_str(&free_motion(outcome, &drift)),
        None => out.push_str(&tracking(outcome)),
    }
    if run.events.is_empty() {
        out.push_str("\nNo joint-limit or torque-saturation event.\n");
    } else {
        out.push_str("\nEvents (first crossing of each limit)\n");
        for e in &run.events {
            out.push_str(&format!("  {}\n", e.describe(&run.joint_names)));
        }
    }
    let s = run.stats;
    out.push_str(&format!(
        "\nIntegrator: {} accepted steps, {} rejected, {} evaluations\n",
        s.steps, s.rejected, s.evaluations
    ));
    out
}

/// The displacement from the start per joint and the energy drift of free motion.
fn free_motion(outcome: &Outcome, drift: &EnergyDrift) -> String {
    let (run, m) = (&outcome.trajectory, &outcome.metrics);
    let mut t = Table::new(&[
        ("#", Align::Right),
        ("joint", Align::Left),
        ("RMS displacement", Align::Right),
        ("peak displacement", Align::Right),
    ]);
    for (j, name) in run.joint_names.iter().enumerate() {
        t.row(vec![(j + 1).to_string(), name.clone(), num(m.rms_error[j]), num(m.peak_error[j])]);
    }
    let mut out = String::from("Displacement from the start (rad or m)\n");
    out.push_str(&t.render());
    out.push_str(&format!(
        "\nEnergy E = T + V (J): E(0) = {}, peak kinetic energy {}, max |E - E(0)| = {}\n\
         Energy drift max |E - E(0)| / peak kinetic energy: {} (integration error; 0 for exact free motion)\n",
        num(drift.initial),
        num(drift.peak_kinetic),
        num(drift.max_abs),
        num(drift.relative)
    ));
    out
}

/// The tracking table of a controlled run.
fn tracking(outcome: &Outcome) -> String {
    let (run, m) = (&outcome.trajectory, &outcome.metrics);
    let mut t = Table::new(&[
        ("#", Align::Right),
        ("joint", Align::Left),
        ("RMS error", Align::Right),
        ("peak error", Align::Right),
        ("peak torque", Align::Right),
        ("RMS torque", Align::Right),
        ("coupling share", Align::Right),
    ]);
    for (j, name) in run.joint_names.iter().enumerate() {
        t.row(vec![
            (j + 1).to_string(),
            name.clone(),
            num(m.rms_error[j]),
            num(m.peak_error[j]),
            num(m.peak_torque[j]),
            num(m.rms_torque[j]),
            format!("{:.1} %", 100.0 * outcome.coupling_share[j]),
        ]);
    }
    let mut out = String::from("Tracking (error e = q_ref - q in rad or m, torque in N·m or N)\n");
    out.push_str(&t.render());
    out
}

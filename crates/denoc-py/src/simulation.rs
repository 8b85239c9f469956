//! `denoc.Simulation`: the record of one run as a read-only mapping of NumPy arrays, with its
//! metrics, events, integrator statistics, its CSV and JSON, and pickling.

use crate::arrays;
use crate::errors::IntoPy;
use crate::simulation_text::num;
use denoc::simulate::{self as sim, Event, EventKind, IntegrationStats, JointSeries, Outcome, TrajectoryKind};
use numpy::PyArray1;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};

/// The keys of a Simulation, in the CSV's column order: the time, then one `(N, n)` series
/// per CSV column group.
const KEYS: [&str; 8] = ["t", "q", "qd", "qdd", "tau", "q_ref", "qd_ref", "qdd_ref"];

/// The result of :func:`denoc.simulate`: a read-only mapping from a series name to a new
/// float64 NumPy array (``keys()``: ``t`` ``(N,)`` in s; ``q``, ``qd``, ``qdd`` ``(N, n)``
/// the arm's joint positions, velocities, accelerations (rad, rad/s, rad/s² or m, m/s,
/// m/s²); ``tau`` ``(N, n)`` the applied joint forces after saturation (N·m or N);
/// ``q_ref``, ``qd_ref``, ``qdd_ref`` ``(N, n)`` the reference), the same columns as the CSV
/// of ``denoc simulate --out run.csv``. Also ``metrics``, ``events``, ``stats``,
/// ``summary()`` (the CLI's ``--json``), ``to_csv``, ``to_json``. Pickles through its arrays
/// (exact ``f64`` bytes), not by running again.
#[pyclass(module = "denoc", name = "Simulation", frozen)]
pub struct Simulation {
    outcome: Outcome,
    /// Where the simulated model came from.
    source: String,
    /// The reference trajectory; `None` for free motion.
    trajectory: Option<TrajectoryKind>,
}

impl Simulation {
    /// A Simulation from the library's outcome.
    pub fn new(outcome: Outcome, source: String, trajectory: Option<TrajectoryKind>) -> Simulation {
        Simulation { outcome, source, trajectory }
    }

    fn run(&self) -> &sim::Trajectory {
        &self.outcome.trajectory
    }

    fn series(&self, key: &str) -> Option<&JointSeries> {
        let r = self.run();
        Some(match key {
            "q" => &r.q,
            "qd" => &r.qd,
            "qdd" => &r.qdd,
            "tau" => &r.tau,
            "q_ref" => &r.q_ref,
            "qd_ref" => &r.qd_ref,
            "qdd_ref" => &r.qdd_ref,
            _ => return None,
        })
    }

    fn array<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        if key == "t" {
            return Ok(Some(arrays::vector(py, &self.run().time).into_any()));
        }
        let Some(s) = self.series(key) else { return Ok(None) };
        let flat: Vec<f64> = s.rows().flatten().copied().collect();
        Ok(Some(arrays::matrix(py, s.len(), s.dof(), &flat)?.into_any()))
    }

    fn end_time(&self) -> f64 {
        self.run().time.last().copied().unwrap_or(0.0)
    }

    fn events_list<'py>(&self, py: Python<'py>, one_based: bool) -> PyResult<Bound<'py, PyList>> {
        let run = self.run();
        let items = run
            .events
            .iter()
            .map(|e| {
                let d = PyDict::new(py);
                d.set_item("time", e.time)?;
                d.set_item("joint", e.joint + usize::from(one_based))?;
                d.set_item("kind", kind_name(e.kind))?;
                d.set_item("limit", e.limit)?;
                d.set_item("description", e.describe(&run.joint_names))?;
                Ok(d)
            })
            .collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, items)
    }

    fn drift<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(d) = self.outcome.energy_drift else { return Ok(None) };
        let out = PyDict::new(py);
        out.set_item("initial", d.initial)?;
        out.set_item("max_abs", d.max_abs)?;
        out.set_item("peak_kinetic", d.peak_kinetic)?;
        out.set_item("relative", d.relative)?;
        Ok(Some(out))
    }

    /// The motion in words: the controller and trajectory, or free motion.
    fn motion(&self) -> String {
        match self.trajectory {
            Some(t) => format!("controller {}, trajectory {}", self.run().controller, t.name()),
            None => "free motion (zero torque)".into(),
        }
    }
}

fn kind_name(k: EventKind) -> &'static str {
    match k {
        EventKind::LowerLimit => "lower-limit",
        EventKind::UpperLimit => "upper-limit",
        EventKind::TorqueSaturation => "torque-saturation",
    }
}

fn kind_from(name: &str) -> Option<EventKind> {
    Some(match name {
        "lower-limit" => EventKind::LowerLimit,
        "upper-limit" => EventKind::UpperLimit,
        "torque-saturation" => EventKind::TorqueSaturation,
        _ => return None,
    })
}

fn stats_dict<'py>(py: Python<'py>, s: &IntegrationStats) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("steps", s.steps)?;
    d.set_item("rejected", s.rejected)?;
    d.set_item("evaluations", s.evaluations)?;
    Ok(d)
}

fn f64_bytes(v: impl Iterator<Item = f64>) -> Vec<u8> {
    v.flat_map(f64::to_le_bytes).collect()
}

fn from_bytes(b: &[u8]) -> Vec<f64> {
    b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes"))).collect()
}

#[pymethods]
impl Simulation {
    /// The series named ``key`` as a new float64 array: ``"t"`` ``(N,)``, the others
    /// ``(N, n)``. Raises ``KeyError`` for another name.
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        self.array(py, key)?.ok_or_else(|| PyKeyError::new_err(key.to_string()))
    }

    /// The series named ``key``, or ``default`` for another name.
    #[pyo3(signature = (key, default = None))]
    fn get<'py>(&self, py: Python<'py>, key: &str, default: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        Ok(self.array(py, key)?.or(default).unwrap_or_else(|| py.None().into_bound(py)))
    }

    /// The series names, in the CSV's column order.
    fn keys(&self) -> Vec<&'static str> {
        KEYS.to_vec()
    }

    /// The series, in the order of :meth:`keys`.
    fn values<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        KEYS.iter().map(|k| self.__getitem__(py, k)).collect()
    }

    /// ``(name, array)`` pairs, in the order of :meth:`keys`.
    fn items<'py>(&self, py: Python<'py>) -> PyResult<Vec<(&'static str, Bound<'py, PyAny>)>> {
        KEYS.iter().map(|k| Ok((*k, self.__getitem__(py, k)?))).collect()
    }

    /// Iterate over the series names (as :meth:`keys`).
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyList::new(py, KEYS)?.try_iter().map(Bound::into_any)
    }

    /// The number of series (8); the number of samples is :attr:`samples`.
    fn __len__(&self) -> usize {
        KEYS.len()
    }

    /// Whether ``key`` is a series name.
    fn __contains__(&self, key: &Bound<'_, PyAny>) -> bool {
        key.extract::<String>().is_ok_and(|k| KEYS.contains(&k.as_str()))
    }

    /// A plain dict: every series as an array, plus ``"metrics"``, ``"events"`` and
    /// ``"stats"`` (as the properties of the same names).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for k in KEYS {
            d.set_item(k, self.__getitem__(py, k)?)?;
        }
        d.set_item("metrics", self.metrics(py)?)?;
        d.set_item("events", self.events(py)?)?;
        d.set_item("stats", self.stats(py)?)?;
        Ok(d)
    }

    /// The tracking metrics ``denoc simulate`` prints, per joint as arrays ``(n,)``:
    /// ``rms_error`` and ``peak_error`` of e = q_ref − q (rad or m; for free motion the
    /// displacement from the start), ``peak_torque`` and ``rms_torque`` (N·m or N),
    /// ``coupling_share`` (the share of each joint's torque caused by the other joints, 0–1);
    /// ``energy_drift``: for ``controller="none"`` a dict ``initial``, ``max_abs``,
    /// ``peak_kinetic`` (J) and ``relative`` (max |E − E(0)| / peak kinetic energy), else
    /// ``None``.
    #[getter]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (m, d) = (&self.outcome.metrics, PyDict::new(py));
        d.set_item("rms_error", PyArray1::from_slice(py, &m.rms_error))?;
        d.set_item("peak_error", PyArray1::from_slice(py, &m.peak_error))?;
        d.set_item("peak_torque", PyArray1::from_slice(py, &m.peak_torque))?;
        d.set_item("rms_torque", PyArray1::from_slice(py, &m.rms_torque))?;
        d.set_item("coupling_share", PyArray1::from_slice(py, &self.outcome.coupling_share))?;
        d.set_item("energy_drift", self.drift(py)?)?;
        Ok(d)
    }

    /// The first crossing of each joint's position and torque limits, in time order: a list
    /// of dicts ``time`` (s), ``joint`` (0-based), ``kind`` (``"lower-limit"``,
    /// ``"upper-limit"``, ``"torque-saturation"``), ``limit`` (rad, m, N·m or N) and
    /// ``description``.
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        self.events_list(py, false)
    }

    /// The integrator's work: a dict ``steps`` (accepted), ``rejected``, ``evaluations``.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        stats_dict(py, &self.run().stats)
    }

    /// The same content as ``denoc simulate --json`` (``output`` is ``None``; event joints
    /// are 1-based there), as Python dicts, lists and floats.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (run, m, d) = (self.run(), &self.outcome.metrics, PyDict::new(py));
        d.set_item("model", &run.robot)?;
        d.set_item("controller", &run.controller)?;
        d.set_item("trajectory", self.trajectory.map(TrajectoryKind::name))?;
        d.set_item("dof", run.dof())?;
        d.set_item("joints", &run.joint_names)?;
        d.set_item("duration", self.end_time())?;
        d.set_item("samples", run.len())?;
        d.set_item("rms_error", &m.rms_error)?;
        d.set_item("peak_error", &m.peak_error)?;
        d.set_item("peak_torque", &m.peak_torque)?;
        d.set_item("rms_torque", &m.rms_torque)?;
        d.set_item("coupling_share", &self.outcome.coupling_share)?;
        d.set_item("energy_drift", self.drift(py)?)?;
        d.set_item("events", self.events_list(py, true)?)?;
        d.set_item("stats", self.stats(py)?)?;
        d.set_item("output", py.None())?;
        Ok(d)
    }

    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.run().joint_names.clone()
    }

    /// Name of the simulated arm.
    #[getter]
    fn robot(&self) -> &str {
        &self.run().robot
    }

    /// Where the simulated model came from (a path or ``bundled:NAME``).
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The controller's name (``"pd"``, ..., ``"none"``).
    #[getter]
    fn controller(&self) -> &str {
        &self.run().controller
    }

    /// The reference trajectory's name, or ``None`` for free motion.
    #[getter]
    fn trajectory(&self) -> Option<&'static str> {
        self.trajectory.map(TrajectoryKind::name)
    }

    /// Number of joints n.
    #[getter]
    fn dof(&self) -> usize {
        self.run().dof()
    }

    /// Number of samples N.
    #[getter]
    fn samples(&self) -> usize {
        self.run().len()
    }

    /// Simulated time (s): the last sample's time.
    #[getter]
    fn duration(&self) -> f64 {
        self.end_time()
    }

    /// The samples as CSV, exactly as ``denoc simulate --out run.csv`` writes them (header
    /// ``t,q_<joint>...,qd_...,qdd_...,tau_...,q_ref_...,qd_ref_...,qdd_ref_...``): written
    /// to ``path`` (whole or not at all) when given, else returned as a string.
    #[pyo3(signature = (path = None))]
    fn to_csv(&self, path: Option<std::path::PathBuf>) -> PyResult<Option<String>> {
        let mut csv = Vec::new();
        self.run()
            .write_csv(&mut csv)
            .map_err(|e| denoc::Error::Output { what: "CSV".into(), reason: e.to_string() })
            .py()?;
        match path {
            Some(p) => crate::robot::write_file(&p, &csv).map(|_| None),
            None => Ok(Some(String::from_utf8_lossy(&csv).into_owned())),
        }
    }

    /// The whole record as JSON, as ``denoc simulate --out run.json`` writes it: written to
    /// ``path`` when given, else returned as a string.
    #[pyo3(signature = (path = None))]
    fn to_json(&self, path: Option<std::path::PathBuf>) -> PyResult<Option<String>> {
        let json = self.run().to_json();
        match path {
            Some(p) => crate::robot::write_file(&p, json.as_bytes()).map(|_| None),
            None => Ok(Some(json)),
        }
    }

    /// Pickle through the arrays' exact bytes and the run's events, statistics and metrics.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let run = self.run();
        let state = PyDict::new(py);
        state.set_item("robot", &run.robot)?;
        state.set_item("controller", &run.controller)?;
        state.set_item("joint_names", &run.joint_names)?;
        state.set_item("source", &self.source)?;
        state.set_item("trajectory", self.trajectory.map(TrajectoryKind::name))?;
        let series = PyDict::new(py);
        series.set_item("t", PyBytes::new(py, &f64_bytes(run.time.iter().copied())))?;
        for k in &KEYS[1..] {
            let s = self.series(k).expect("a series key");
            series.set_item(*k, PyBytes::new(py, &f64_bytes(s.rows().flatten().copied())))?;
        }
        state.set_item("arrays", series)?;
        let events: Vec<_> = run.events.iter().map(|e| (e.time, e.joint, kind_name(e.kind), e.limit)).collect();
        state.set_item("events", events)?;
        state.set_item("stats", (run.stats.steps, run.stats.rejected, run.stats.evaluations))?;
        state.set_item("coupling_share", &self.outcome.coupling_share)?;
        let drift = self.outcome.energy_drift.map(|d| (d.initial, d.max_abs, d.peak_kinetic, d.relative));
        state.set_item("energy_drift", drift)?;
        let f = py.import("denoc._denoc")?.getattr("_unpickle_simulation")?;
        PyTuple::new(py, [f.into_any(), PyTuple::new(py, [state])?.into_any()])
    }

    /// A one-line description: arm, controller, trajectory, samples, duration.
    fn __repr__(&self) -> String {
        format!(
            "<denoc.Simulation '{}' {}: {} samples over {} s>",
            self.run().robot,
            self.motion(),
            self.run().len(),
            self.end_time()
        )
    }

    /// The run's summary: what ran, per-joint metrics, events and integrator work.
    fn __str__(&self) -> String {
        crate::simulation_text::render(&self.outcome, &self.source, &self.motion())
    }

    /// The metrics as an HTML table (Jupyter).
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let (run, m) = (self.run(), &self.outcome.metrics);
        let title = format!(
            "{} ({}): {}, {} s, {} samples",
            run.robot,
            self.source,
            self.motion(),
            num(self.end_time()),
            run.len()
        );
        let header = ["#", "joint", "RMS error", "peak error", "peak torque", "RMS torque", "coupling share"];
        let rows: Vec<Vec<String>> = run
            .joint_names
            .iter()
            .enumerate()
            .map(|(j, name)| {
                vec![
                    (j + 1).to_string(),
                    name.clone(),
                    num(m.rms_error[j]),
                    num(m.peak_error[j]),
                    num(m.peak_torque[j]),
                    num(m.rms_torque[j]),
                    format!("{:.1} %", 100.0 * self.outcome.coupling_share[j]),
                ]
            })
            .collect();
        let notes = crate::simulation_text::notes(&self.outcome);
        let html = py.import("denoc._html")?.getattr("simulation_html")?;
        html.call1((title, header.to_vec(), rows, notes))?.extract()
    }
}

/// Rebuild a pickled Simulation (see ``Simulation.__reduce__``).
#[pyfunction]
pub fn _unpickle_simulation(state: &Bound<'_, PyDict>) -> PyResult<Simulation> {
    let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        state.get_item(k)?.ok_or_else(|| PyKeyError::new_err(k.to_string()))
    };
    let joint_names: Vec<String> = get("joint_names")?.extract()?;
    let n = joint_names.len();
    let arrays = get("arrays")?;
    let column = |k: &str| -> PyResult<Vec<f64>> { Ok(from_bytes(arrays.get_item(k)?.cast::<PyBytes>()?.as_bytes())) };
    let time = column("t")?;
    let robot: String = get("robot")?.extract()?;
    let controller: String = get("controller")?.extract()?;
    let mut run = sim::Trajectory::with_capacity(&robot, &controller, joint_names, time.len());
    for k in &KEYS[1..] {
        let values = column(k)?;
        let target = match *k {
            "q" => &mut run.q,
            "qd" => &mut run.qd,
            "qdd" => &mut run.qdd,
            "tau" => &mut run.tau,
            "q_ref" => &mut run.q_ref,
            "qd_ref" => &mut run.qd_ref,
            _ => &mut run.qdd_ref,
        };
        values.chunks_exact(n.max(1)).for_each(|row| target.push(row));
    }
    run.time = time;
    let events: Vec<(f64, usize, String, f64)> = get("events")?.extract()?;
    for (time, joint, kind, limit) in events {
        let kind = kind_from(&kind).ok_or_else(|| PyKeyError::new_err(kind.clone()))?;
        run.events.push(Event { time, joint, kind, limit });
    }
    let (steps, rejected, evaluations): (usize, usize, usize) = get("stats")?.extract()?;
    run.stats = IntegrationStats { steps, rejected, evaluations };
    let drift: Option<(f64, f64, f64, f64)> = get("energy_drift")?.extract()?;
    let trajectory: Option<String> = get("trajectory")?.extract()?;
    let outcome = Outcome {
        metrics: sim::tracking(&run),
        trajectory: run,
        coupling_share: get("coupling_share")?.extract()?,
        energy_drift: drift.map(|(initial, max_abs, peak_kinetic, relative)| sim::EnergyDrift {
            initial,
            max_abs,
            peak_kinetic,
            relative,
        }),
    };
    let trajectory = trajectory.as_deref().and_then(crate::simulate::trajectory_kind);
    Ok(Simulation::new(outcome, get("source")?.extract()?, trajectory))
}

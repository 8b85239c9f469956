//! `denoc.Robot`: a validated arm, how it was loaded, its properties, its files and pickling.
//! The dynamics methods are in `kernels.rs`.

use crate::errors::{self, IntoPy};
use denoc::dynamics::Workspace;
use denoc::model::{self, samples, toml_format, urdf, LoadOptions, RobotSpec, SymbolicModel};
use denoc::spatial::JointKind;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::sync::Mutex;

/// A serial robot arm: joints, links and gravity, validated; its dynamics as methods.
///
/// Make one with :func:`denoc.load` (a bundled name, a ``.urdf`` or ``.toml`` path) or
/// :func:`denoc.loads` (the text of a model). A Robot is immutable. It pickles through the
/// text it was read from (unpickled, it is the same arm bit for bit), or, for an arm denoc
/// built (a redesign), through its TOML form (the TOML writer rounds float noise within 2
/// ulps; the dynamics measured equal to 7.4e-16 relative).
#[pyclass(module = "denoc", name = "Robot", frozen)]
pub struct Robot {
    /// The compiled arm the kernels run on.
    pub robot: denoc::Robot,
    /// The arm as read (the frame its file writes the mass properties in, its DH table).
    pub spec: RobotSpec,
    /// The text of a TOML model, with its source: the exact analysis reads the model's
    /// symbols and DH frames from it, as `denoc analyze --symbolic` does; `None` for a URDF.
    pub symbolic: Option<(String, String)>,
    /// The text of a URDF model and its tip link, `None` for any other arm.
    pub urdf: Option<(String, Option<String>)>,
    /// The values given to symbols when it was loaded.
    pub set: Vec<(String, f64)>,
    /// The buffers of the one-state kernels, allocated once.
    pub ws: Mutex<Workspace>,
    /// The buffers of the derivatives, allocated on their first use.
    pub derivative_ws: Mutex<Option<denoc::dynamics::DerivativeWorkspace>>,
}

impl Robot {
    /// A Python `Robot` from a spec (validated here).
    pub fn from_spec(spec: RobotSpec, symbolic: Option<(String, String)>, set: Vec<(String, f64)>) -> PyResult<Robot> {
        let robot = denoc::Robot::new(spec.clone()).py()?;
        Ok(Robot::from_parts(robot, spec, symbolic, set))
    }

    /// A Python `Robot` from an arm the library built (a redesign, a lumped arm).
    pub fn from_robot(robot: denoc::Robot) -> Robot {
        let spec = robot.to_spec();
        Robot::from_parts(robot, spec, None, Vec::new())
    }

    fn from_parts(
        robot: denoc::Robot,
        spec: RobotSpec,
        symbolic: Option<(String, String)>,
        set: Vec<(String, f64)>,
    ) -> Robot {
        let ws = Mutex::new(Workspace::new(&robot));
        Robot { robot, spec, symbolic, urdf: None, set, ws, derivative_ws: Mutex::new(None) }
    }

    /// The symbolic model of this arm for the exact analysis: the TOML model's own symbols,
    /// else the arm's numbers (symbols made by the analysis).
    pub fn symbolic_model(&self) -> PyResult<SymbolicModel> {
        match &self.symbolic {
            Some((text, source)) => SymbolicModel::from_toml_str(text, source).py(),
            None => Ok(SymbolicModel::from_robot(&self.robot)),
        }
    }

    /// The one-state buffers (a fresh set if another call holds them).
    pub fn with_workspace<T>(&self, f: impl FnOnce(&mut Workspace) -> T) -> T {
        match self.ws.try_lock() {
            Ok(mut ws) => f(&mut ws),
            Err(_) => f(&mut Workspace::new(&self.robot)),
        }
    }
}

/// The text of a TOML model that reads as a symbolic model, else `None`.
fn symbolic_text(text: &str, source: &str) -> Option<(String, String)> {
    SymbolicModel::from_toml_str(text, source).ok()?;
    Some((text.to_string(), source.to_string()))
}

pub(crate) fn set_values(set: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<(String, f64)>> {
    let mut out = Vec::new();
    if let Some(d) = set {
        for (k, v) in d.iter() {
            let name: String = k.extract()?;
            let value: f64 =
                v.extract().map_err(|_| errors::option(&format!("set[{name}]"), &v.to_string(), "must be a number"))?;
            out.push((name, value));
        }
    }
    Ok(out)
}

/// Load a model: a bundled name (``"ur5"``, ``"saha2006-fig3"``, ...), or the path of a
/// ``.urdf`` or ``.toml`` file (a ``str`` or a ``pathlib.Path``).
///
/// ``tip``: for a URDF whose tree branches, the tip link of the chain (joints off the chain are
/// held at 0 and their links lumped). ``set``: values for the named symbols of a TOML model,
/// e.g. ``{"a1": 0.0}``. Raises :class:`denoc.ModelError` (with ``file``, ``link``,
/// ``field``) for a model that cannot be read or is not a valid arm.
#[pyfunction]
#[pyo3(signature = (model, *, tip = None, set = None))]
pub fn load(model: std::path::PathBuf, tip: Option<String>, set: Option<&Bound<'_, PyDict>>) -> PyResult<Robot> {
    let shown = model.display().to_string();
    let model = model
        .to_str()
        .ok_or_else(|| errors::option("model", &shown, "the path is not valid UTF-8: rename the file"))?;
    load_model(model, tip, set_values(set)?)
}

/// The arm argument: a `denoc.Robot`, or a model name or path for :func:`denoc.load`.
pub(crate) fn robot_arg<'py>(py: Python<'py>, what: &str, v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, Robot>> {
    if let Ok(r) = v.cast::<Robot>() {
        return Ok(r.clone());
    }
    match v.extract::<String>() {
        Ok(model) => Bound::new(py, load_model(&model, None, Vec::new())?),
        Err(_) => Err(errors::option(what, &v.to_string(), "must be a denoc.Robot or a model name or path")),
    }
}

/// [`load`] for Rust callers: a model name or path, its tip link, values for its symbols.
pub(crate) fn load_model(model: &str, tip: Option<String>, set: Vec<(String, f64)>) -> PyResult<Robot> {
    let options = LoadOptions { tip };
    let spec = model::load_spec_with_values(model, &options, &set).py()?;
    let symbolic = match samples::toml_text(model) {
        Some(text) => symbolic_text(text, &spec.source),
        None if model.to_ascii_lowercase().ends_with(".toml") => {
            std::fs::read_to_string(model).ok().and_then(|t| symbolic_text(&t, &spec.source))
        }
        None => None,
    };
    let urdf = match samples::urdf_text(model) {
        Some(text) => Some(text.to_string()),
        None if symbolic.is_none() && [".urdf", ".xml"].iter().any(|e| model.to_ascii_lowercase().ends_with(e)) => {
            std::fs::read_to_string(model).ok()
        }
        None => None,
    };
    Ok(Robot { urdf: urdf.map(|text| (text, options.tip)), ..Robot::from_spec(spec, symbolic, set)? })
}

/// Every problem of a model, as ``denoc check`` lists them: errors (the model is refused)
/// and warnings, as a list of :class:`denoc.Problem`, errors first. Unlike :func:`load`, an
/// invalid model is not an exception here (its problems are the answer); a model that cannot
/// be read or parsed still raises :class:`denoc.ModelError` or :class:`denoc.FileError`.
#[pyfunction]
#[pyo3(signature = (model, *, tip = None))]
pub fn check(py: Python<'_>, model: std::path::PathBuf, tip: Option<String>) -> PyResult<Bound<'_, PyList>> {
    let shown = model.display().to_string();
    let model = model
        .to_str()
        .ok_or_else(|| errors::option("model", &shown, "the path is not valid UTF-8: rename the file"))?;
    let spec = model::load_spec(model, &LoadOptions { tip }).py()?;
    let mut problems = denoc::Robot::check(&spec);
    if problems.iter().all(|p| p.severity != model::Severity::Error) {
        // what only the dynamics show (a GIM singular everywhere)
        problems.extend(denoc::dynamics::check_dynamics(&denoc::Robot::new(spec).py()?).py()?);
    }
    problems.sort_by_key(|p| p.severity != model::Severity::Error);
    errors::problems(py, &problems)
}

/// Load a model from its text: URDF (XML) or denoc TOML. ``format`` is ``"urdf"`` or
/// ``"toml"``; by default a text whose first non-blank character is ``<`` is URDF.
/// ``source`` names the model in messages.
#[pyfunction]
#[pyo3(signature = (text, *, format = None, tip = None, set = None, source = "<string>"))]
pub fn loads(
    text: &str,
    format: Option<&str>,
    tip: Option<String>,
    set: Option<&Bound<'_, PyDict>>,
    source: &str,
) -> PyResult<Robot> {
    let set = set_values(set)?;
    let urdf_text = match format {
        Some("urdf") => true,
        Some("toml") => false,
        Some(other) => return Err(errors::option("format", other, "must be \"urdf\" or \"toml\"")),
        None => text.trim_start().starts_with('<'),
    };
    if urdf_text {
        if !set.is_empty() {
            return Err(errors::to_py(denoc::Error::Conflict {
                what: "set".into(),
                reason: "a URDF model has no named symbols".into(),
            }));
        }
        let spec = urdf::parse_str(text, source, tip.as_deref()).py()?;
        return Ok(Robot { urdf: Some((text.to_string(), tip)), ..Robot::from_spec(spec, None, set)? });
    }
    if let Some(tip) = tip {
        return Err(errors::to_py(denoc::Error::Conflict {
            what: format!("tip link '{tip}'"),
            reason: "a TOML model is a serial chain already".into(),
        }));
    }
    let spec = toml_format::parse_str_with_values(text, source, &set).py()?;
    Robot::from_spec(spec, symbolic_text(text, source), set)
}

/// Rebuild a pickled Robot (see ``Robot.__reduce__``): from the text it was read from, else
/// from its TOML form.
#[pyfunction]
#[pyo3(signature = (toml, source, symbolic, set, urdf = None))]
pub fn _unpickle_robot(
    toml: Option<String>,
    source: &str,
    symbolic: Option<(String, String)>,
    set: Vec<(String, f64)>,
    urdf: Option<(String, Option<String>)>,
) -> PyResult<Robot> {
    if let Some((text, tip)) = urdf {
        let spec = urdf::parse_str(&text, source, tip.as_deref()).py()?;
        return Ok(Robot { urdf: Some((text, tip)), ..Robot::from_spec(spec, None, set)? });
    }
    let mut spec = match (&symbolic, toml) {
        (Some((text, from)), _) => toml_format::parse_str_with_values(text, from, &set).py()?,
        (None, Some(toml)) => toml_format::parse_str(&toml, source).py()?,
        (None, None) => return Err(errors::option("toml", "None", "a pickled Robot needs its model text")),
    };
    spec.source = source.to_string();
    Robot::from_spec(spec, symbolic, set)
}

fn kind_name(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

#[pymethods]
impl Robot {
    /// Number of joints (degrees of freedom).
    #[getter]
    fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// Number of joints (Pinocchio's name for :attr:`dof`).
    #[getter]
    fn nv(&self) -> usize {
        self.robot.dof()
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// Where the model came from: a file path or ``bundled:NAME``.
    #[getter]
    fn source(&self) -> &str {
        self.robot.source()
    }

    /// The name of the fixed base link.
    #[getter]
    fn base(&self) -> &str {
        self.robot.base()
    }

    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.joint_names()
    }

    /// Link names, base to tip (link i is moved by joint i).
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.robot.links().iter().map(|l| l.name.clone()).collect()
    }

    /// Joint types, ``"revolute"`` or ``"prismatic"``.
    #[getter]
    fn joint_types(&self) -> Vec<&'static str> {
        self.robot.joints().iter().map(|j| kind_name(j.kind)).collect()
    }

    /// Joint limits as a dict of arrays ``lower``, ``upper``, ``velocity``, ``effort`` (SI,
    /// radians); a joint without limits has ``-inf``/``inf`` positions and 0 rates.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let js = self.robot.joints();
        let col =
            |f: &dyn Fn(Option<&model::Limits>) -> f64| js.iter().map(|j| f(j.limits.as_ref())).collect::<Vec<_>>();
        d.set_item("lower", PyArray1::from_vec(py, col(&|l| l.map_or(f64::NEG_INFINITY, |l| l.lower))))?;
        d.set_item("upper", PyArray1::from_vec(py, col(&|l| l.map_or(f64::INFINITY, |l| l.upper))))?;
        d.set_item("velocity", PyArray1::from_vec(py, col(&|l| l.map_or(0.0, |l| l.velocity))))?;
        d.set_item("effort", PyArray1::from_vec(py, col(&|l| l.map_or(0.0, |l| l.effort))))?;
        Ok(d)
    }

    /// Gravity in the base frame, shape ``(3,)`` (m/s²).
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.robot.gravity().to_array())
    }

    /// Link masses, shape ``(n,)`` (kg).
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.robot.links().iter().map(|l| l.inertial.mass).collect())
    }

    /// Total mass of the links (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.robot.total_mass()
    }

    /// The DH table the model was written with, or ``None``: a dict with ``convention``
    /// (``"standard"`` or ``"modified"``) and arrays ``a``, ``alpha``, ``d``, ``theta``.
    #[getter]
    fn dh<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(dh) = &self.spec.dh else { return Ok(None) };
        let d = PyDict::new(py);
        let convention = match dh.convention {
            model::DhConvention::Standard => "standard",
            model::DhConvention::Modified => "modified",
        };
        d.set_item("convention", convention)?;
        let col = |f: fn(&model::DhRow) -> f64| PyArray1::from_vec(py, dh.rows.iter().map(f).collect());
        d.set_item("a", col(|r| r.a))?;
        d.set_item("alpha", col(|r| r.alpha))?;
        d.set_item("d", col(|r| r.d))?;
        d.set_item("theta", col(|r| r.theta))?;
        d.set_item("joint_types", dh.rows.iter().map(|r| kind_name(r.kind)).collect::<Vec<_>>())?;
        Ok(Some(d))
    }

    /// The links' mass properties as arrays: ``mass`` ``(n,)`` kg, ``com`` ``(n, 3)`` m and
    /// ``inertia`` ``(n, 3, 3)`` kg·m² about the mass centre.
    ///
    /// ``frame="written"``: in the frame the model file writes them (DH frame i of a DH table,
    /// the URDF or TOML link frame); ``frame="joint"``: in the compiled joint frame the kernels
    /// use (origin on joint axis i, z along it).
    #[pyo3(signature = (frame = "written"))]
    fn inertial_parameters<'py>(&self, py: Python<'py>, frame: &str) -> PyResult<Bound<'py, PyDict>> {
        let inertials: Vec<model::Inertial> = match frame {
            "joint" => self.robot.links().iter().map(|l| l.inertial.clone()).collect(),
            "written" => self
                .spec
                .links
                .iter()
                .enumerate()
                .map(|(i, l)| match &self.spec.dh {
                    Some(dh) => dh.inertial_as_written(i, &l.inertial),
                    None => l.inertial.clone(),
                })
                .collect(),
            other => return Err(errors::option("frame", other, "must be \"written\" or \"joint\"")),
        };
        let n = inertials.len();
        let d = PyDict::new(py);
        d.set_item("mass", PyArray1::from_vec(py, inertials.iter().map(|i| i.mass).collect()))?;
        let com: Vec<f64> = inertials.iter().flat_map(|i| i.com.to_array()).collect();
        d.set_item("com", PyArray1::from_vec(py, com).reshape([n, 3])?)?;
        let inertia: Vec<f64> = inertials.iter().flat_map(|i| i.inertia.to_rows().into_iter().flatten()).collect();
        d.set_item("inertia", PyArray1::from_vec(py, inertia).reshape([n, 3, 3])?)?;
        d.set_item("frame", frame)?;
        Ok(d)
    }

    /// The warnings found when the model was loaded (a list of :class:`denoc.Problem`).
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        errors::problems(py, self.robot.warnings())
    }

    /// The named symbols of a TOML model and their values, as a dict (empty for a model
    /// without symbols).
    #[getter]
    fn symbols<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        if self.symbolic.is_some() {
            let m = self.symbolic_model()?; // no symbols: an empty dict
            for s in &m.symbols {
                let given = self.set.iter().find(|(n, _)| *n == s.name).map(|(_, v)| *v);
                d.set_item(&s.name, given.or(s.default))?;
            }
        }
        Ok(d)
    }

    /// Every problem of the model (errors and warnings, as ``denoc check`` lists them,
    /// including a GIM singular at every configuration): a list of :class:`denoc.Problem`.
    fn check<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let mut ps = denoc::Robot::check(&self.spec);
        ps.extend(denoc::dynamics::check_dynamics(&self.robot).py()?);
        errors::problems(py, &ps)
    }

    /// The same arm with other values for its named symbols (a TOML model with symbols).
    #[pyo3(signature = (**values))]
    fn with_values(&self, values: Option<&Bound<'_, PyDict>>) -> PyResult<Robot> {
        let values = set_values(values)?;
        let Some((text, source)) = &self.symbolic else {
            return match values.first() {
                Some((name, _)) => {
                    Err(errors::to_py(denoc::Error::UnknownSymbol { name: name.clone(), known: Vec::new() }))
                }
                None => Ok(Robot::from_spec(self.spec.clone(), None, self.set.clone())?),
            };
        };
        let mut set = self.set.clone();
        for (name, value) in values {
            set.retain(|(n, _)| *n != name);
            set.push((name, value));
        }
        let spec = toml_format::parse_str_with_values(text, source, &set).py()?;
        Robot::from_spec(spec, self.symbolic.clone(), set)
    }

    /// The arm as URDF text (URDF has no gravity field: a non-standard gravity is lost).
    fn to_urdf(&self) -> String {
        urdf::to_string(&self.robot)
    }

    /// The arm as denoc TOML text (keeps gravity; loads back to the same dynamics).
    fn to_toml(&self) -> String {
        toml_format::to_string(&self.robot)
    }

    /// Write the arm to ``path`` as URDF (``.urdf``, ``.xml``) or TOML (``.toml``), by its
    /// extension. The file is replaced whole or not at all.
    fn save(&self, path: std::path::PathBuf) -> PyResult<()> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        let text = match ext.as_str() {
            "urdf" | "xml" => urdf::to_string(&self.robot),
            "toml" => toml_format::to_string(&self.robot),
            _ => {
                return Err(errors::option(
                    "path",
                    &path.display().to_string(),
                    "the extension names the format: .urdf, .xml or .toml",
                ))
            }
        };
        write_file(&path, text.as_bytes())
    }

    /// Pickle support: rebuild from the model text the arm was read from (URDF or TOML, with
    /// its symbol values), or from its TOML form for an arm denoc built.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let f = py.import("denoc._denoc")?.getattr("_unpickle_robot")?;
        // the text it was read from when there is one (exact), else the TOML form
        let toml = (self.symbolic.is_none() && self.urdf.is_none()).then(|| self.to_toml());
        let args = (toml, self.robot.source(), self.symbolic.clone(), self.set.clone(), self.urdf.clone());
        PyTuple::new(py, [f.into_any(), args.into_pyobject(py)?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "<denoc.Robot '{}' ({} joints, {} kg) from {}>",
            self.robot.name(),
            self.robot.dof(),
            round(self.robot.total_mass()),
            self.robot.source()
        )
    }

    /// The arm as an HTML table for Jupyter: one row per joint and its link.
    fn _repr_html_(slf: &Bound<'_, Self>) -> PyResult<String> {
        slf.py().import("denoc._html")?.getattr("robot_html")?.call1((slf,))?.extract()
    }

    fn __len__(&self) -> usize {
        self.robot.dof()
    }
}

fn round(x: f64) -> String {
    format!("{}", (x * 1e3).round() / 1e3)
}

/// Write a file whole or not at all (the library's one atomic writer).
pub(crate) fn write_file(path: &std::path::Path, bytes: &[u8]) -> PyResult<()> {
    denoc::file::write_atomic(path, bytes).py()
}

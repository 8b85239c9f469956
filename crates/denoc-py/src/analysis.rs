//! `denoc.analyze` and `denoc.Analysis`: which GIM elements are zero, constant or varying,
//! numerically or exactly in the model's symbols (`denoc analyze [--symbolic]`). The element
//! objects and the structured forms `to_sympy` reads are in `analysis/element.rs`.

mod element;

pub use element::Element;

use crate::errors::{self, IntoPy};
use crate::robot::{set_values, Robot};
use denoc::analysis::symbolic::DEFAULT_MAX_MEMORY_BYTES;
use denoc::analysis::{self as lib, AnalyzeOptions, SymbolicAnalysis, SymbolicOptions, Target};
use denoc::model::{load_spec_with_values, LoadOptions, SymbolicModel};
use denoc::spatial::JointKind;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::sync::Arc;

/// The library's result of one route.
pub(crate) enum Route {
    Numeric(Box<lib::Analysis>),
    Symbolic(Box<SymbolicAnalysis>),
}

/// Everything an `Analysis` and its elements read, shared.
pub(crate) struct Inner {
    pub route: Route,
    /// The CLI's `--json` object.
    pub json: serde_json::Value,
    /// The symbolic model analysed (symbolic route) or rendered by `to_latex` (numeric route).
    pub model: SymbolicModel,
    /// The numeric arm (the numeric route's, or the symbolic model at its values when every
    /// symbol has one).
    pub arm: Option<denoc::Robot>,
    /// The values given to symbols.
    pub set: Vec<(String, f64)>,
    pub max_memory: u64,
    pub kinds: Vec<JointKind>,
}

/// The inputs, kept for pickling (the analysis pickles by being run again).
struct Inputs {
    robot: Py<PyAny>,
    symbolic: bool,
    set: Vec<(String, f64)>,
    max_memory: Option<u64>,
    conditions: bool,
    tip: Option<String>,
}

/// The analysis of an arm's generalized inertia matrix (GIM) and gravity vector, from
/// :func:`denoc.analyze`.
///
/// Rows and columns are 1-based, as in the paper and the CLI: ``a.element(3, 2)`` is
/// i32. It pickles by storing its inputs (the robot or model name and the options) and
/// running the analysis again when loaded.
#[pyclass(module = "denoc", name = "Analysis", frozen)]
pub struct Analysis {
    pub(crate) inner: Arc<Inner>,
    inputs: Inputs,
}

/// `max_memory=`: an int of bytes or a size text such as ``"4G"``.
fn memory(value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    let Some(v) = value else { return Ok(None) };
    if let Ok(text) = v.extract::<String>() {
        return match denoc::text::parse_memory_size(&text) {
            Ok(bytes) => Ok(Some(bytes)),
            Err(denoc::Error::InvalidOption { reason, .. }) => Err(errors::option("max_memory", &text, &reason)),
            Err(e) => Err(errors::to_py(e)),
        };
    }
    match v.extract::<i64>() {
        Ok(n) if n >= 1 && !v.is_instance_of::<pyo3::types::PyBool>() => Ok(Some(n as u64)),
        _ => Err(errors::option(
            "max_memory",
            &v.to_string(),
            "must be a number of bytes (at least 1) or a size such as \"4G\" or \"500M\"",
        )),
    }
}

/// The later value of a symbol wins.
fn merged(first: &[(String, f64)], later: &[(String, f64)]) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> =
        first.iter().filter(|(n, _)| !later.iter().any(|(m, _)| m == n)).cloned().collect();
    out.extend(later.iter().cloned());
    out
}

/// The numeric arm (if any), the symbolic model and the values of the symbols.
type Resolved = (Option<denoc::Robot>, SymbolicModel, Vec<(String, f64)>);

/// Refuse a name in `set` that is not a symbol of the model (before anything runs).
fn check_names(model: &SymbolicModel, set: &[(String, f64)]) -> PyResult<()> {
    match set.iter().find(|(n, _)| model.symbol(n).is_none()) {
        Some((name, _)) => Err(errors::to_py(denoc::Error::UnknownSymbol {
            name: name.clone(),
            known: model.symbols.iter().map(|s| s.name.clone()).collect(),
        })),
        None => Ok(()),
    }
}

/// The numeric arm and the symbolic model of the input (a Robot or a model text), the
/// values of the symbols, as the CLI reads them. On the symbolic route a model without
/// symbols gets its inertial parameters as symbols here.
fn resolve(robot: &Bound<'_, PyAny>, tip: Option<String>, set: &[(String, f64)], symbolic: bool) -> PyResult<Resolved> {
    let loaded = robot.cast::<Robot>().ok();
    let (mut model, set, name) = match &loaded {
        Some(r) => {
            let r = r.get();
            if let Some(tip) = tip.as_ref() {
                return Err(errors::to_py(denoc::Error::Conflict {
                    what: format!("tip link '{tip}'"),
                    reason: "a loaded Robot is a serial chain already (give tip= to denoc.load)".into(),
                }));
            }
            (r.symbolic_model()?, merged(&r.set, set), None)
        }
        None => {
            let name: String = robot.extract().map_err(|_| {
                let found = robot.get_type().to_string();
                let message = "analyze: robot must be a denoc.Robot or a model name or path".to_string();
                errors::input("robot", "a denoc.Robot or a model name or path".into(), found, message)
            })?;
            let options = LoadOptions { tip: tip.clone() };
            (SymbolicModel::load(&name, &options).py()?, set.to_vec(), Some((name, options)))
        }
    };
    if symbolic && model.symbols.is_empty() {
        model.make_all_inertial_symbolic().py()?;
    }
    check_names(&model, &set)?;
    let arm = match (&loaded, name) {
        (Some(r), _) if set == r.get().set => Some(r.get().robot.clone()),
        (None, Some((name, options))) if !symbolic => {
            Some(denoc::Robot::new(load_spec_with_values(&name, &options, &set).py()?).py()?)
        }
        // the values must make a valid arm (e.g. no mass set to 0), as the CLI checks
        _ if model.missing().is_empty() => Some(model.substitute(&set).py()?),
        _ => None,
    };
    Ok((arm, model, set))
}

/// Run the analysis of the resolved input.
fn run(
    py: Python<'_>,
    arm: Option<denoc::Robot>,
    model: SymbolicModel,
    set: Vec<(String, f64)>,
    symbolic: bool,
    max_memory: u64,
    conditions: bool,
) -> PyResult<Inner> {
    let result = py.detach(|| -> denoc::Result<(Route, serde_json::Value)> {
        if symbolic {
            let options = SymbolicOptions { set: set.clone(), max_memory_bytes: max_memory };
            let a = lib::analyze_symbolic(&model, &options)?;
            let json = a.to_json();
            Ok((Route::Symbolic(Box::new(a)), json))
        } else {
            let arm = arm.as_ref().expect("the numeric route has an arm");
            let a = lib::analyze(arm, &AnalyzeOptions { conditions, ..Default::default() })?;
            let json = serde_json::from_str(&a.to_json()?)
                .map_err(|e| denoc::Error::Output { what: "analysis JSON".into(), reason: e.to_string() })?;
            Ok((Route::Numeric(Box::new(a)), json))
        }
    });
    let (route, json) = result.py()?;
    let kinds = model.robot.joints().iter().map(|j| j.kind).collect();
    Ok(Inner { route, json, model, arm, set, max_memory, kinds })
}

/// Analyse which elements of the GIM (and of the gravity vector) are zero, constant or
/// varying with the configuration, as ``denoc analyze`` does.
///
/// ``robot``: a :class:`denoc.Robot`, or a model name or path (then ``tip=`` picks the chain
/// of a branching URDF). Numeric route (default): the exact Fourier form of every element
/// with floating-point coefficients, its amplitude (max − min over the joint space) and,
/// with ``conditions=True``, the linear conditions on the standard inertial parameters that
/// make it constant. ``symbolic=True``: the exact route in the model's named symbols (a model
/// without symbols gets every inertial parameter as one: m1, d1x..d1z, I1xx..I1yz, ...),
/// with exact classes and simplified conditions; ``max_memory`` (bytes as an int, or text
/// such as ``"4G"``, ``"500M"``; K, M, G, T are powers of 1024; default 2G) bounds the memory
/// it may need, estimated before it starts (:class:`denoc.TooLargeError` past it).
/// ``set``: values for some symbols, e.g. ``{"a1": 0.0}`` (added to those the Robot was
/// loaded with). For a Robot loaded from a model without symbols the symbolic route names
/// the inertial parameters in the compiled joint frames; pass the model name to get the
/// CLI's names in the frames of the file.
///
/// Raises :class:`denoc.UnknownSymbolError` for a name in ``set`` the model lacks,
/// :class:`denoc.OptionError` for a bad ``max_memory``, :class:`denoc.TooLargeError` for a
/// problem past a limit.
#[pyfunction]
#[pyo3(signature = (robot, *, symbolic = false, set = None, max_memory = None, conditions = true, tip = None))]
pub fn analyze(
    py: Python<'_>,
    robot: &Bound<'_, PyAny>,
    symbolic: bool,
    set: Option<&Bound<'_, PyDict>>,
    max_memory: Option<&Bound<'_, PyAny>>,
    conditions: bool,
    tip: Option<String>,
) -> PyResult<Analysis> {
    let set = set_values(set)?;
    let max_memory = memory(max_memory)?;
    analyze_inputs(py, robot, symbolic, set, max_memory, conditions, tip)
}

/// Run an analysis from its inputs: :func:`analyze` after reading its arguments, and the
/// rebuilding of a pickled Analysis (see ``Analysis.__reduce__``).
#[pyfunction(name = "_unpickle_analysis")]
#[pyo3(signature = (robot, symbolic, set, max_memory, conditions, tip))]
pub fn analyze_inputs(
    py: Python<'_>,
    robot: &Bound<'_, PyAny>,
    symbolic: bool,
    set: Vec<(String, f64)>,
    max_memory: Option<u64>,
    conditions: bool,
    tip: Option<String>,
) -> PyResult<Analysis> {
    let (arm, model, all_set) = resolve(robot, tip.clone(), &set, symbolic)?;
    let limit = max_memory.unwrap_or(DEFAULT_MAX_MEMORY_BYTES);
    let inner = run(py, arm, model, all_set, symbolic, limit, conditions)?;
    let inputs = Inputs { robot: robot.clone().unbind(), symbolic, set, max_memory, conditions, tip };
    Ok(Analysis { inner: Arc::new(inner), inputs })
}

fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

#[pymethods]
impl Analysis {
    /// True for the exact route (``symbolic=True``), False for the numeric one.
    #[getter]
    fn symbolic(&self) -> bool {
        matches!(self.inner.route, Route::Symbolic(_))
    }

    /// ``"numeric"`` or ``"symbolic"``.
    #[getter]
    fn route(&self) -> &'static str {
        if self.symbolic() {
            "symbolic"
        } else {
            "numeric"
        }
    }

    /// The model's name.
    #[getter]
    fn model(&self) -> String {
        match &self.inner.route {
            Route::Numeric(a) => a.model.clone(),
            Route::Symbolic(a) => a.model.clone(),
        }
    }

    /// Number of joints n (the GIM is n × n).
    #[getter]
    fn dof(&self) -> usize {
        self.inner.kinds.len()
    }

    /// Joint names, base to tip.
    #[getter]
    fn joints(&self) -> Vec<String> {
        self.inner.model.robot.joint_names()
    }

    /// The symbols left in the expressions (symbolic route; empty for the numeric one).
    #[getter]
    fn parameters(&self) -> Vec<String> {
        match &self.inner.route {
            Route::Numeric(_) => Vec::new(),
            Route::Symbolic(a) => a.parameters.clone(),
        }
    }

    /// The model's symbols and their values as a dict: the value given in ``set`` (or when
    /// the Robot was loaded), else the model's default, else ``None``. On the symbolic route
    /// a model without symbols has those the analysis made (m1, d1x, ... = the arm's numbers). Substitute these into
    /// :meth:`Element.to_sympy` to get numbers.
    #[getter]
    fn symbols<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let names = self.inner.model.symbols.iter().map(|s| (s.name.clone(), s.default));
        for (name, default) in names {
            let given = self.inner.set.iter().find(|(n, _)| *n == name).map(|(_, v)| *v);
            d.set_item(name, given.or(default))?;
        }
        Ok(d)
    }

    /// The element i_rc at 1-based ``row``, ``col`` (either order: the GIM is symmetric).
    /// Raises :class:`denoc.OutOfRangeError` for a row or column outside 1..n.
    fn element(slf: &Bound<'_, Self>, row: usize, col: usize) -> PyResult<Element> {
        let this = slf.get();
        let n = this.dof();
        for (what, i) in [("row", row), ("column", col)] {
            if i == 0 || i > n {
                return Err(errors::to_py(denoc::Error::OutOfRange {
                    what: if what == "row" { "GIM row" } else { "GIM column" },
                    index: i,
                    count: n,
                    arm: format!("arm '{}'", this.model()),
                }));
            }
        }
        let (r, c) = if row >= col { (row - 1, col - 1) } else { (col - 1, row - 1) };
        Ok(Element::gim(this.inner.clone(), r * (r + 1) / 2 + c, slf.clone().into_any().unbind()))
    }

    /// Every element of the lower triangle, row by row: i11, i21, i22, i31, ...
    #[getter]
    fn elements(slf: &Bound<'_, Self>) -> Vec<Element> {
        let n = slf.get().dof();
        (0..n * (n + 1) / 2)
            .map(|k| Element::gim(slf.get().inner.clone(), k, slf.clone().into_any().unbind()))
            .collect()
    }

    /// The gravity vector g(q), one :class:`denoc.Element` per joint (``row`` = the joint,
    /// ``col`` = None), with the same kind, joints, expression and ``to_sympy``.
    #[getter]
    fn gravity(slf: &Bound<'_, Self>) -> Vec<Element> {
        let parent = || slf.clone().into_any().unbind();
        (0..slf.get().dof()).map(|k| Element::gravity(slf.get().inner.clone(), k, parent())).collect()
    }

    /// True when every element is constant: the Coriolis and centrifugal terms then vanish.
    #[getter]
    fn coriolis_vanishes(&self) -> bool {
        match &self.inner.route {
            Route::Numeric(a) => a.coriolis_vanishes,
            Route::Symbolic(a) => a.coriolis_vanishes,
        }
    }

    /// True when the gravity vector is identically zero (the arm is statically balanced).
    #[getter]
    fn gravity_vanishes(&self) -> bool {
        match &self.inner.route {
            Route::Numeric(a) => a.gravity_vanishes,
            Route::Symbolic(a) => a.gravity_vanishes,
        }
    }

    /// Statements about the result a reader should know (the CLI's ``note:`` lines).
    #[getter]
    fn notes(&self) -> Vec<String> {
        match &self.inner.route {
            Route::Numeric(a) => a.notes.clone(),
            Route::Symbolic(a) => a.notes.clone(),
        }
    }

    /// Every condition of the analysis as a list of :class:`denoc.Condition` (``target``,
    /// ``text``, ``latex``): per element what makes it constant (and zero); on the symbolic
    /// route also a constant GIM, a constant diagonal GIM and a zero gravity vector, each a
    /// :class:`denoc.Conditions`.
    #[getter]
    fn conditions<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyList>> {
        let (py, this) = (slf.py(), slf.get());
        let out = PyList::empty(py);
        for e in Analysis::elements(slf) {
            for c in e.condition_records(py)? {
                out.append(c)?;
            }
        }
        if let Route::Symbolic(a) = &this.inner.route {
            for (target, c) in [
                ("constant GIM", &a.gim_constant),
                ("constant diagonal GIM", &a.gim_constant_diagonal),
                ("zero gravity", &a.gravity_conditions),
            ] {
                out.append(element::condition(py, target, &element::conditions_object(py, c)?)?)?;
            }
        }
        Ok(out)
    }

    /// Constant GIM, constant diagonal GIM and zero gravity as :class:`denoc.Conditions`
    /// (symbolic route; None on the numeric one).
    #[getter]
    fn gim_conditions<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Route::Symbolic(a) = &self.inner.route else { return Ok(None) };
        let d = PyDict::new(py);
        d.set_item("constant", element::conditions_object(py, &a.gim_constant)?)?;
        d.set_item("constant_diagonal", element::conditions_object(py, &a.gim_constant_diagonal)?)?;
        d.set_item("gravity_zero", element::conditions_object(py, &a.gravity_conditions)?)?;
        Ok(Some(d))
    }

    /// The linear system ``A π = 0`` over the 10n standard inertial parameters π (per link,
    /// in its compiled joint frame: m, h = m c, inertia about the frame origin) whose
    /// solutions make every element constant: the system the numeric conditions are rows of.
    /// A dict: ``matrix`` (rows × 10n NumPy array), ``rhs`` (zeros, rows), ``parameters``
    /// (the 10n names, e.g. ``h2x``), ``values`` (π of this arm), ``rows`` (per row the
    /// element ``(row, col)`` and its basis function, e.g. ``cos(q2)``), ``rank``,
    /// ``nullity``, ``null_space`` (10n × nullity), ``involved`` (parameters with a
    /// non-zero column). ``target="decoupled"`` also makes the off-diagonal elements zero.
    /// None when the analysis has no numeric arm (symbols without values).
    #[pyo3(signature = (target = "constant"))]
    fn linear_system<'py>(&self, py: Python<'py>, target: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
        let target = match target {
            "constant" => Target::Constant,
            "decoupled" => Target::Decoupled,
            other => return Err(errors::option("target", other, "must be \"constant\" or \"decoupled\"")),
        };
        let Some(arm) = &self.inner.arm else { return Ok(None) };
        let sys = py.detach(|| lib::invariance_system(arm, &target)).py()?;
        let d = PyDict::new(py);
        let (rows, cols) = sys.a.shape();
        let flat: Vec<f64> =
            (0..rows).flat_map(|i| (0..cols).map(move |j| (i, j))).map(|(i, j)| sys.a[(i, j)]).collect();
        d.set_item("matrix", crate::arrays::matrix(py, rows, cols, &flat)?)?;
        d.set_item("rhs", PyArray1::from_vec(py, vec![0.0; rows]))?;
        d.set_item("parameters", sys.cols.iter().map(|c| c.name.clone()).collect::<Vec<_>>())?;
        d.set_item("values", PyArray1::from_vec(py, lib::standard_parameters(arm).iter().copied().collect()))?;
        let labels = PyList::empty(py);
        for r in &sys.rows {
            let l = PyDict::new(py);
            l.set_item("row", r.row)?;
            l.set_item("col", r.col)?;
            l.set_item("basis", &r.basis)?;
            labels.append(l)?;
        }
        d.set_item("rows", labels)?;
        d.set_item("rank", sys.rank)?;
        d.set_item("nullity", sys.nullity)?;
        let (nr, nc) = sys.null_space.shape();
        let ns: Vec<f64> =
            (0..nr).flat_map(|i| (0..nc).map(move |j| (i, j))).map(|(i, j)| sys.null_space[(i, j)]).collect();
        d.set_item("null_space", PyArray1::from_vec(py, ns).reshape([nr, nc])?)?;
        d.set_item("involved", sys.involved())?;
        Ok(Some(d))
    }

    /// The same content as ``denoc analyze --json`` (``--symbolic --json`` on the exact
    /// route), as Python dicts and lists.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.inner.json)
    }

    /// The expressions and conditions as a LaTeX ``align*`` block, as ``denoc analyze
    /// --latex``: on the numeric route this runs the exact route in the model's numbers (its
    /// own symbols, if it has some).
    fn to_latex(&self, py: Python<'_>) -> PyResult<String> {
        if let Route::Symbolic(a) = &self.inner.route {
            return Ok(a.to_latex());
        }
        let options = SymbolicOptions { set: self.inner.set.clone(), max_memory_bytes: self.inner.max_memory };
        let model = &self.inner.model;
        Ok(py.detach(|| lib::analyze_symbolic(model, &options)).py()?.to_latex())
    }

    fn __str__(&self) -> String {
        match &self.inner.route {
            Route::Numeric(a) => a.to_string(),
            Route::Symbolic(a) => a.to_string(),
        }
    }

    fn __repr__(&self) -> String {
        let n = self.dof();
        let count = |kind: &str| (0..n * (n + 1) / 2).filter(|&k| Element::kind_at(&self.inner, k) == kind).count();
        format!(
            "<denoc.Analysis '{}' ({} route, {n} joints: {} zero, {} constant, {} varying elements)>",
            self.model(),
            self.route(),
            count("zero"),
            count("constant"),
            count("varying")
        )
    }

    fn __len__(&self) -> usize {
        let n = self.dof();
        n * (n + 1) / 2
    }

    /// An HTML table for Jupyter: element, kind, joints, amplitude, expression, conditions.
    fn _repr_html_(slf: &Bound<'_, Self>) -> PyResult<String> {
        let (py, this) = (slf.py(), slf.get());
        let title = format!("{} — {} analysis of the GIM", this.model(), this.route());
        let rows: Vec<Bound<'_, PyAny>> =
            Analysis::elements(slf).iter().map(|e| e.html_row(py)).collect::<PyResult<_>>()?;
        py.import("denoc._html")?.getattr("analysis_table")?.call1((title, rows))?.extract()
    }

    /// Pickle support: keep the inputs (the Robot or model name and the options) and run the
    /// analysis again when unpickled.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let f = py.import("denoc._denoc")?.getattr("_unpickle_analysis")?;
        let i = &self.inputs;
        let args = (i.robot.clone_ref(py), i.symbolic, i.set.clone(), i.max_memory, i.conditions, i.tip.clone());
        PyTuple::new(py, [f.into_any(), args.into_pyobject(py)?.into_any()])
    }
}

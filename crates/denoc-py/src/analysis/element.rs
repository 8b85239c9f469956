//! `denoc.Element`: one GIM element or gravity component of an analysis, and the structured
//! form of its expression that `denoc._sympy` turns into a SymPy expression.

use super::{json_to_py, Inner, Route};
use denoc::analysis::symbolic::Conditions;
use denoc::analysis::Wave;
use denoc::spatial::JointKind;
use denoc::symbolic::{Atom, AtomNames, Poly};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::sync::Arc;

#[derive(Clone, Copy)]
enum Which {
    /// Lower-triangle position, row by row.
    Gim(usize),
    /// 0-based joint.
    Gravity(usize),
}

/// One element i_rc of the GIM (or one component g_i of the gravity vector) as analysed:
/// its kind (``"zero"``, ``"constant"``, ``"varying"``), the joints it depends on, its
/// expression and the conditions that make it constant.
///
/// ``row`` and ``col`` are 1-based (i32 is row 3, column 2); a gravity component has
/// ``row`` = its joint and ``col`` = None. Pickles with its analysis.
#[pyclass(module = "denoc", name = "Element", frozen)]
pub struct Element {
    inner: Arc<Inner>,
    which: Which,
    /// The `denoc.Analysis` it belongs to (an element pickles as "element k of that analysis").
    parent: Py<PyAny>,
}

/// A `denoc.Conditions` of the library's conditions.
pub(crate) fn conditions_object<'py>(py: Python<'py>, c: &Conditions) -> PyResult<Bound<'py, PyAny>> {
    let cls = py.import("denoc._analysis")?.getattr("Conditions")?;
    let clauses: Vec<Vec<String>> =
        c.clauses.iter().map(|cl| cl.alternatives.iter().map(|e| e.text.clone()).collect()).collect();
    let kw = PyDict::new(py);
    kw.set_item("text", c.text())?;
    kw.set_item("latex", c.latex())?;
    kw.set_item("clauses", clauses)?;
    kw.set_item("assumed_nonzero", c.assumed_nonzero.clone())?;
    kw.set_item("possible", c.possible())?;
    kw.set_item("reason", c.impossible.clone())?;
    cls.call((), Some(&kw))
}

/// A `denoc.Condition` record: what it is for and the `Conditions` (or text) that achieve it.
pub(crate) fn condition<'py>(py: Python<'py>, target: &str, c: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let cls = py.import("denoc._analysis")?.getattr("Condition")?;
    if c.is_instance_of::<pyo3::types::PyString>() {
        let text: String = c.extract()?;
        return cls.call1((target, text, py.None(), py.None()));
    }
    cls.call1((target, c.getattr("text")?, c.getattr("latex")?, c))
}

fn poly_structure<'py>(py: Python<'py>, p: &Poly, names: &AtomNames) -> PyResult<Bound<'py, PyTuple>> {
    let terms = PyList::empty(py);
    for t in p.terms() {
        let c = t.coefficient();
        let coef: Bound<'py, PyAny> = match c.rational() {
            Some(r) => (r.num().to_string(), r.den().to_string()).into_pyobject(py)?.into_any(),
            None => c.to_f64().into_pyobject(py)?.into_any(),
        };
        let factors: Vec<(&str, Bound<'py, PyAny>, u32)> = t
            .factors()
            .map(|(a, e)| -> PyResult<_> {
                Ok(match a {
                    Atom::Param(_) => ("param", names.text(a).into_pyobject(py)?.into_any(), e),
                    Atom::Cos(j) => ("cos", (j + 1).into_pyobject(py)?.into_any(), e),
                    Atom::Sin(j) => ("sin", (j + 1).into_pyobject(py)?.into_any(), e),
                    Atom::Displacement(j) => ("q", (j + 1).into_pyobject(py)?.into_any(), e),
                })
            })
            .collect::<PyResult<_>>()?;
        terms.append((coef, factors))?;
    }
    PyTuple::new(py, ["poly".into_pyobject(py)?.into_any(), terms.into_any()])
}

fn fourier_structure<'py>(py: Python<'py>, f: &denoc::analysis::TrigPoly) -> PyResult<Bound<'py, PyTuple>> {
    let kinds: Vec<&str> = f
        .kinds
        .iter()
        .map(|k| match k {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        })
        .collect();
    let terms: Vec<(f64, Vec<i32>, &str)> = f
        .terms
        .iter()
        .map(|t| (t.coefficient, t.index.clone(), if t.wave == Wave::Sin { "sin" } else { "cos" }))
        .collect();
    PyTuple::new(py, ["fourier".into_pyobject(py)?.into_any(), kinds.into_pyobject(py)?, terms.into_pyobject(py)?])
}

impl Element {
    pub(crate) fn gim(inner: Arc<Inner>, k: usize, parent: Py<PyAny>) -> Element {
        Element { inner, which: Which::Gim(k), parent }
    }

    pub(crate) fn gravity(inner: Arc<Inner>, k: usize, parent: Py<PyAny>) -> Element {
        Element { inner, which: Which::Gravity(k), parent }
    }

    /// The class of the GIM element `k` (lower triangle, row by row) of an analysis.
    pub(crate) fn kind_at(inner: &Inner, k: usize) -> &str {
        inner.json["elements"][k]["class"].as_str().unwrap_or("")
    }

    fn json(&self) -> &serde_json::Value {
        match self.which {
            Which::Gim(k) => &self.inner.json["elements"][k],
            Which::Gravity(k) => &self.inner.json["gravity"][k],
        }
    }

    fn strings(&self, key: &str) -> Vec<String> {
        self.json()[key]
            .as_array()
            .map_or(Vec::new(), |a| a.iter().filter_map(|s| s.as_str().map(String::from)).collect())
    }

    fn name(&self) -> String {
        match (self.which, self.col()) {
            (Which::Gim(_), Some(c)) => format!("i{}{c}", self.row()),
            _ => format!("g{}", self.row()),
        }
    }

    /// The per-element `denoc.Condition` records of `Analysis.conditions`.
    pub(crate) fn condition_records<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let name = self.name();
        let mut out = Vec::new();
        match (&self.inner.route, self.which) {
            (Route::Symbolic(a), Which::Gim(k)) => {
                let e = &a.elements[k];
                if e.class == denoc::analysis::ElementClass::Varying {
                    out.push(condition(py, &format!("{name} constant"), &conditions_object(py, &e.constant)?)?);
                }
                if let Some(z) = e.zero.as_ref().filter(|_| e.class != denoc::analysis::ElementClass::Zero) {
                    out.push(condition(py, &format!("{name} zero"), &conditions_object(py, z)?)?);
                }
            }
            _ => {
                for (what, key) in [("constant", "conditions"), ("zero", "zero_conditions")] {
                    for c in self.strings(key) {
                        out.push(condition(py, &format!("{name} {what}"), &c.into_pyobject(py)?.into_any())?);
                    }
                }
            }
        }
        Ok(out)
    }

    /// The row of the HTML table of `Analysis._repr_html_`.
    pub(crate) fn html_row<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let d = PyDict::new(py);
        d.set_item("element", self.name())?;
        d.set_item("kind", self.kind())?;
        d.set_item("joints", self.joints())?;
        d.set_item("amplitude", self.amplitude())?;
        d.set_item("expression", self.expression())?;
        let texts: Vec<String> = self
            .condition_records(py)?
            .iter()
            .map(|c| -> PyResult<String> { Ok(format!("{}: {}", c.getattr("target")?, c.getattr("text")?)) })
            .collect::<PyResult<_>>()?;
        d.set_item("conditions", texts)?;
        Ok(d.into_any())
    }
}

#[pymethods]
impl Element {
    /// 1-based row r of i_rc (for a gravity component: its joint).
    #[getter]
    fn row(&self) -> usize {
        let j = self.json();
        j.get("row").or(j.get("joint")).and_then(|v| v.as_u64()).unwrap_or(0) as usize
    }

    /// 1-based column c of i_rc (c ≤ r); None for a gravity component.
    #[getter]
    fn col(&self) -> Option<usize> {
        self.json().get("col").and_then(|v| v.as_u64()).map(|c| c as usize)
    }

    /// ``"zero"``, ``"constant"`` or ``"varying"`` (exact on the symbolic route, decided
    /// with a relative tolerance of 1e-12 on the numeric one).
    #[getter]
    pub(crate) fn kind(&self) -> String {
        self.json()["class"].as_str().unwrap_or("").to_string()
    }

    /// The joints (1-based) the element depends on, ascending.
    #[getter]
    fn joints(&self) -> Vec<usize> {
        self.json()["depends_on"]
            .as_array()
            .map_or(Vec::new(), |a| a.iter().filter_map(|v| v.as_u64()).map(|v| v as usize).collect())
    }

    /// Largest minus smallest value over the joint space (numeric route, SI units of the
    /// element: kg·m², kg·m or kg); None on the symbolic route or when unbounded.
    #[getter]
    fn amplitude(&self) -> Option<f64> {
        self.json()["amplitude"].as_f64()
    }

    /// The expression as the CLI prints it. Numeric route: the multiple-angle Fourier form
    /// with 6 significant digits, in the joint positions ``q1..qn``
    /// (``0.5 + 0.2*cos(q2 + q3)``). Symbolic route: the exact product form grouped by the
    /// inertial parameters, with ``Ck = cos(qk)``, ``Sk = sin(qk)``, ``qk`` a prismatic
    /// displacement.
    #[getter]
    fn expression(&self) -> String {
        self.json()["expression"].as_str().unwrap_or("").to_string()
    }

    /// The multiple-angle form as text (on the numeric route the same as ``expression``).
    #[getter]
    fn fourier(&self) -> String {
        let j = self.json();
        j.get("fourier").and_then(|v| v.as_str()).unwrap_or_else(|| j["expression"].as_str().unwrap_or("")).to_string()
    }

    /// The expression in LaTeX (symbolic route); None on the numeric route (see
    /// ``Analysis.to_latex()``, or ``sympy.latex(element.to_sympy())``).
    #[getter]
    fn latex(&self) -> Option<String> {
        self.json().get("latex").and_then(|v| v.as_str()).map(String::from)
    }

    /// What makes the element constant, as the CLI's JSON lists it: on the numeric route
    /// linear equations in the standard parameters (one independent equation each), on the
    /// symbolic route the clauses in the model's symbols (all must hold). Empty when it is
    /// constant already.
    #[getter]
    fn conditions(&self) -> Vec<String> {
        self.strings("conditions")
    }

    /// Off the diagonal: the further conditions that make it zero (empty when there are
    /// none or it is zero already).
    #[getter]
    fn zero_conditions(&self) -> Vec<String> {
        self.strings("zero_conditions")
    }

    /// Symbolic route: the :class:`denoc.Conditions` for a constant element (text, LaTeX,
    /// clauses, symbols assumed non-zero, possible); None on the numeric route.
    #[getter]
    fn constant<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match (&self.inner.route, self.which) {
            (Route::Symbolic(a), Which::Gim(k)) => Ok(Some(conditions_object(py, &a.elements[k].constant)?)),
            _ => Ok(None),
        }
    }

    /// Symbolic route, off the diagonal: the :class:`denoc.Conditions` for a zero element
    /// (all of them, those of ``constant`` included); None otherwise.
    #[getter]
    fn zero<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match (&self.inner.route, self.which) {
            (Route::Symbolic(a), Which::Gim(k)) => {
                a.elements[k].zero.as_ref().map(|z| conditions_object(py, z)).transpose()
            }
            _ => Ok(None),
        }
    }

    /// Structural facts about the element (symbolic route).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.strings("notes")
    }

    /// The element's object of the CLI's ``--json`` output, as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, self.json())
    }

    /// The expression as a SymPy expression (needs ``sympy``; ImportError without it).
    ///
    /// Symbols: the joint positions ``q1..qn`` (radians for revolute joints, metres for
    /// prismatic ones; the CLI's ``Ck``, ``Sk`` are ``cos(qk)``, ``sin(qk)``) and, on the
    /// symbolic route, the model's symbols by their names (``m3``, ``a2``, ``d3x``, ...; see
    /// ``Analysis.symbols`` for their values). Exact coefficients become SymPy Rationals;
    /// the numeric route's coefficients are Floats (the exact Fourier coefficients up to
    /// rounding, not the 6 digits of ``expression``).
    fn to_sympy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let s = self._structure(py)?;
        py.import("denoc._sympy")?.getattr("to_sympy")?.call1((s,))
    }

    /// The expression as nested lists (what ``to_sympy`` reads): ``("poly", [(coef,
    /// [(kind, id, exponent), ...]), ...])`` with coef a ``(numerator, denominator)`` pair of
    /// decimal strings or a float, kind ``"param"`` (id the name), ``"cos"``, ``"sin"`` or
    /// ``"q"`` (id the 1-based joint); or ``("fourier", kinds, [(coef, index, "cos"|"sin"),
    /// ...])``: coef · Π_prismatic q_k^index_k · cos|sin(Σ_revolute index_k q_k).
    fn _structure<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        match (&self.inner.route, self.which) {
            (Route::Symbolic(a), Which::Gim(k)) => poly_structure(py, &a.elements[k].poly, &a.names),
            (Route::Symbolic(a), Which::Gravity(k)) => poly_structure(py, &a.gravity[k].poly, &a.names),
            (Route::Numeric(a), Which::Gim(k)) => fourier_structure(py, &a.elements[k].value.fourier),
            (Route::Numeric(a), Which::Gravity(k)) => fourier_structure(py, &a.gravity[k].value.fourier),
        }
    }

    /// A one-row HTML table for Jupyter.
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let row = self.html_row(py)?;
        py.import("denoc._html")?.getattr("analysis_table")?.call1((py.None(), vec![row]))?.extract()
    }

    /// Pickle support: an element pickles as "element k of its analysis" (the analysis
    /// pickles by its inputs and runs again when unpickled).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let f = py.import("denoc._analysis")?.getattr("_element_of")?;
        let (part, k) = match self.which {
            Which::Gim(k) => ("gim", k),
            Which::Gravity(k) => ("gravity", k),
        };
        let args = (self.parent.clone_ref(py), part, k);
        PyTuple::new(py, [f.into_any(), args.into_pyobject(py)?.into_any()])
    }

    fn __repr__(&self) -> String {
        let joints: Vec<String> = self.joints().iter().map(|j| format!("q{j}")).collect();
        let within = if joints.is_empty() { String::new() } else { format!(" in {}", joints.join(", ")) };
        format!("<denoc.Element {}: {}{within}>", self.name(), self.kind())
    }

    fn __str__(&self) -> String {
        format!("{} = {}", self.name(), self.expression())
    }
}

//! The library's [`denoc::Error`] as the Python exceptions of `denoc.errors`.
//!
//! The classes live in Python (`python/denoc/errors.py`) so that each can derive from the
//! built-in exception a program already catches (`ValueError`, `OSError`, `LookupError`):
//! PyO3's `create_exception!` takes one base only. Every variant maps to one class, and its
//! fields become the exception's attributes; the message is the library's.

use denoc::model::{Problem, Severity};
use denoc::simulate::StopCause;
use denoc::Error;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The Python exception for a library error.
pub fn to_py(e: Error) -> PyErr {
    Python::attach(|py| match build(py, &e) {
        Ok(err) => err,
        Err(failed) => failed,
    })
}

/// `denoc.InputError` (a `ValueError`) for a bad argument found on the Python side: its
/// name, what was expected and what was found.
pub fn input(what: &str, expected: String, found: String, message: String) -> PyErr {
    Python::attach(|py| {
        let fields = PyDict::new(py);
        let built = (|| {
            fields.set_item("what", what)?;
            fields.set_item("expected", expected)?;
            fields.set_item("found", found)?;
            raise(py, "InputError", "Input", &message, &fields)
        })();
        built.unwrap_or_else(|e| e)
    })
}

/// `denoc.OptionError` for a keyword argument with a value it cannot take.
pub fn option(what: &str, value: &str, reason: &str) -> PyErr {
    to_py(Error::InvalidOption { what: what.into(), value: value.into(), reason: reason.into() })
}

fn raise(py: Python<'_>, class: &str, kind: &str, message: &str, fields: &Bound<'_, PyDict>) -> PyResult<PyErr> {
    let module = py.import("denoc.errors")?;
    let cls = module.getattr(class)?;
    fields.set_item("kind", kind)?;
    let value = cls.call((message,), Some(fields))?;
    Ok(PyErr::from_value(value))
}

/// One [`Problem`] of a model as a `denoc.Problem`.
pub fn problem<'py>(py: Python<'py>, p: &Problem) -> PyResult<Bound<'py, PyAny>> {
    let cls = py.import("denoc")?.getattr("Problem")?;
    let severity = match p.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    cls.call1((severity, p.kind, p.name.as_str(), p.field.as_str(), p.message.as_str()))
}

/// The problems of a model as a list of `denoc.Problem`.
pub fn problems<'py>(py: Python<'py>, ps: &[Problem]) -> PyResult<Bound<'py, PyList>> {
    let items = ps.iter().map(|p| problem(py, p)).collect::<PyResult<Vec<_>>>()?;
    PyList::new(py, items)
}

fn build(py: Python<'_>, e: &Error) -> PyResult<PyErr> {
    let message = e.to_string();
    let f = PyDict::new(py);
    let (class, kind) = match e {
        Error::Io { path, .. } => {
            f.set_item("path", path.display().to_string())?;
            ("FileError", "Io")
        }
        Error::Parse { file, line, .. } => {
            f.set_item("file", file)?;
            f.set_item("line", *line)?;
            f.set_item("link", py.None())?;
            f.set_item("field", py.None())?;
            f.set_item("problems", PyList::empty(py))?;
            ("ModelError", "Parse")
        }
        Error::InvalidModel { file, problems: ps } => {
            let first = ps.iter().find(|p| p.severity == Severity::Error).or(ps.first());
            f.set_item("file", file)?;
            f.set_item("line", py.None())?;
            f.set_item("link", first.map(|p| p.name.as_str()))?;
            f.set_item("field", first.map(|p| p.field.as_str()))?;
            f.set_item("problems", problems(py, ps)?)?;
            ("ModelError", "InvalidModel")
        }
        Error::UnknownModel { name, available } => {
            f.set_item("file", name)?;
            f.set_item("name", name)?;
            f.set_item("available", available.clone())?;
            f.set_item("line", py.None())?;
            f.set_item("link", py.None())?;
            f.set_item("field", py.None())?;
            f.set_item("problems", PyList::empty(py))?;
            ("UnknownModelError", "UnknownModel")
        }
        Error::BranchingTree { file, link, tips } => {
            f.set_item("file", file)?;
            f.set_item("line", py.None())?;
            f.set_item("link", link)?;
            f.set_item("field", "tip")?;
            f.set_item("tips", tips.clone())?;
            f.set_item("problems", PyList::empty(py))?;
            ("BranchingTreeError", "BranchingTree")
        }
        Error::DimensionMismatch { what, expected, found } => {
            f.set_item("what", what)?;
            f.set_item("expected", *expected)?;
            f.set_item("found", *found)?;
            ("InputError", "DimensionMismatch")
        }
        Error::NonFinite { what, index, value } => {
            f.set_item("what", what)?;
            f.set_item("index", *index)?;
            f.set_item("value", *value)?;
            ("InputError", "NonFinite")
        }
        Error::InvalidOption { what, value, reason } => {
            f.set_item("what", what)?;
            f.set_item("value", value)?;
            f.set_item("reason", reason)?;
            ("OptionError", "InvalidOption")
        }
        Error::UnknownSymbol { name, known } => {
            f.set_item("name", name)?;
            f.set_item("known", known.clone())?;
            ("UnknownSymbolError", "UnknownSymbol")
        }
        Error::OutOfRange { what, index, count, arm } => {
            f.set_item("what", *what)?;
            f.set_item("index", *index)?;
            f.set_item("count", *count)?;
            f.set_item("arm", arm)?;
            ("OutOfRangeError", "OutOfRange")
        }
        Error::Conflict { what, reason } => {
            f.set_item("what", what)?;
            f.set_item("reason", reason)?;
            ("ConflictError", "Conflict")
        }
        Error::TooLarge { what, size, limit, unit, hint } => {
            f.set_item("what", what)?;
            f.set_item("size", *size)?;
            f.set_item("limit", *limit)?;
            f.set_item("unit", *unit)?;
            f.set_item("hint", hint.as_deref())?;
            ("TooLargeError", "TooLarge")
        }
        Error::SingularInertia { joint, pivot, value } => {
            f.set_item("joint", *joint)?;
            f.set_item("pivot", *pivot)?;
            f.set_item("value", *value)?;
            ("SingularInertiaError", "SingularInertia")
        }
        Error::NotPhysical { what, reason } => {
            f.set_item("what", what)?;
            f.set_item("reason", reason)?;
            ("NotPhysicalError", "NotPhysical")
        }
        Error::Degree { term, degree, needed } => {
            f.set_item("term", term)?;
            f.set_item("degree", *degree)?;
            f.set_item("needed", needed)?;
            ("DegreeError", "Degree")
        }
        Error::Output { what, reason } => {
            f.set_item("what", what)?;
            f.set_item("reason", reason)?;
            ("OutputError", "Output")
        }
        Error::SimulationStopped { time, cause } => {
            f.set_item("time", *time)?;
            f.set_item("cause", cause.to_string())?;
            let reason = match cause {
                StopCause::StepBudget { .. } => "step_budget",
                StopCause::StepUnderflow { .. } => "step_underflow",
                StopCause::Dynamics(_) => "dynamics",
                _ => "other",
            };
            f.set_item("reason", reason)?;
            ("SimulationError", "SimulationStopped")
        }
        _ => ("Error", "Other"),
    };
    raise(py, class, kind, &message, &f)
}

/// `Result<T, denoc::Error>` → `PyResult<T>`.
pub trait IntoPy<T> {
    /// The error as its Python exception.
    fn py(self) -> PyResult<T>;
}

impl<T> IntoPy<T> for denoc::Result<T> {
    fn py(self) -> PyResult<T> {
        self.map_err(to_py)
    }
}

//! `denoc.report`: the library's HTML report of an arm ([`denoc::report::render`]), optionally
//! compared with a second arm (e.g. a redesign), as `denoc report` writes it.

use crate::errors;
use crate::robot::robot_arg;
use crate::robot::write_file;
use denoc::report::{render, ReportOptions};
use denoc::simulate::{setting, Bandwidth, ControllerKind};
use denoc::Error;
use pyo3::prelude::*;

/// The library's error in the words of the keyword arguments (``omega``, ``zeta``).
pub(crate) fn in_kwargs(mut e: Error) -> PyErr {
    if let Error::InvalidOption { what, .. } = &mut e {
        match what.as_str() {
            setting::OMEGA => *what = "omega".into(),
            setting::ZETA => *what = "zeta".into(),
            _ => {}
        }
    }
    errors::to_py(e)
}

/// The report's settings from the keyword arguments ``controller``, ``omega`` and ``zeta``
/// (:func:`denoc.report` and ``Design.report``).
pub(crate) fn report_options(controller: &str, omega: Option<f64>, zeta: Option<f64>) -> PyResult<ReportOptions> {
    let controller = match controller {
        "pd" => ControllerKind::Pd,
        "pid" => ControllerKind::Pid,
        "pd-gravity" | "pd_gravity" => ControllerKind::PdGravity,
        other => return Err(errors::option("controller", other, "must be \"pd\", \"pid\" or \"pd-gravity\"")),
    };
    let default = Bandwidth::default();
    Ok(ReportOptions {
        bandwidth: Bandwidth { omega: omega.unwrap_or(default.omega), zeta: zeta.unwrap_or(default.zeta) },
        controller,
        ..ReportOptions::default()
    })
}

/// The HTML report of ``robot`` (GIM sweeps, element ranges, step responses under a shared
/// independent-joint controller), compared with ``compare`` when given (an arm with the same
/// joints, e.g. ``denoc.simplify(robot).robot``): a self-contained page with inline SVG plots.
///
/// ``robot`` and ``compare``: a :class:`denoc.Robot` or a model name or path. ``controller``:
/// the law whose gains (from ``robot``'s mean GIM diagonal) both arms share, ``"pd"``,
/// ``"pid"`` or ``"pd-gravity"`` (default). ``omega``: closed-loop natural frequency of every
/// joint (rad/s, > 0, default 10); ``zeta``: its damping ratio (> 0, default 1).
///
/// Returns the HTML text (a ``str``). With ``path``, also writes it there, whole or not at all
/// (the CLI's ``--out``; any extension); a file that cannot be written raises
/// :class:`denoc.FileError` (an ``OSError``).
#[pyfunction]
#[pyo3(signature = (robot, *, compare = None, path = None, controller = "pd-gravity", omega = None, zeta = None))]
pub fn report<'py>(
    py: Python<'py>,
    robot: &Bound<'py, PyAny>,
    compare: Option<&Bound<'py, PyAny>>,
    path: Option<std::path::PathBuf>,
    controller: &str,
    omega: Option<f64>,
    zeta: Option<f64>,
) -> PyResult<String> {
    let options = report_options(controller, omega, zeta)?;
    let first = robot_arg(py, "robot", robot)?;
    let other = compare.map(|c| robot_arg(py, "compare", c)).transpose()?;
    let (a, b) = (first.get(), other.as_ref().map(|o| o.get()));
    let html = py.detach(|| render(&a.robot, b.map(|b| &b.robot), &options)).map_err(in_kwargs)?;
    if let Some(path) = path {
        write_file(&path, html.as_bytes())?;
    }
    Ok(html)
}

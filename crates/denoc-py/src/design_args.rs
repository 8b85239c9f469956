//! The keyword arguments of `denoc.simplify` as the library's [`SimplifyOptions`]: each value
//! (a string as the CLI flag takes it, a number, a sequence, a dict by link) is written as the
//! flag's text and read by the library's parser (`denoc::design::simplify::options`), so the
//! CLI and Python accept the same text and refuse it with the same message.

use crate::errors;
use denoc::design::simplify::options::{self as opts, SimplifyOptions};
use denoc::design::SimplifyTarget;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

/// The keyword arguments of `denoc.simplify`, as given (kept for pickling).
pub struct Kwargs<'py> {
    pub target: Bound<'py, PyAny>,
    pub joints: Option<Bound<'py, PyAny>>,
    pub elements: Option<Bound<'py, PyAny>>,
    pub lump: Option<Bound<'py, PyAny>>,
    pub lump_at: Option<Bound<'py, PyAny>>,
    pub link: Option<Bound<'py, PyAny>>,
    pub com_box: Option<Bound<'py, PyAny>>,
    pub com_ellipsoid: Option<Bound<'py, PyAny>>,
    pub max_added_mass: Option<Bound<'py, PyAny>>,
    pub weight: Option<Bound<'py, PyAny>>,
    pub counter_masses_only: bool,
    pub free: bool,
    pub envelope: Option<Bound<'py, PyAny>>,
    pub envelope_radius: Option<f64>,
    pub material: Option<String>,
    pub shape: Option<String>,
    pub tolerance: Option<f64>,
    pub objective: Option<String>,
    pub samples: i64,
    pub seed: i64,
}

impl<'py> Kwargs<'py> {
    /// Every argument by its name, copied (what `_unpickle_design` passes back to
    /// `simplify`; a list changed by the caller afterwards does not change it).
    pub fn to_dict(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.given(py)?;
        let copy = py.import("copy")?.getattr("deepcopy")?.call1((d,))?;
        Ok(copy.cast_into::<PyDict>()?)
    }

    fn given(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("target", &self.target)?;
        let optional = [
            ("joints", &self.joints),
            ("elements", &self.elements),
            ("lump", &self.lump),
            ("lump_at", &self.lump_at),
            ("link", &self.link),
            ("com_box", &self.com_box),
            ("com_ellipsoid", &self.com_ellipsoid),
            ("max_added_mass", &self.max_added_mass),
            ("weight", &self.weight),
            ("envelope", &self.envelope),
        ];
        for (name, value) in optional {
            if let Some(v) = value {
                d.set_item(name, v)?;
            }
        }
        d.set_item("counter_masses_only", self.counter_masses_only)?;
        d.set_item("free", self.free)?;
        d.set_item("envelope_radius", self.envelope_radius)?;
        d.set_item("material", &self.material)?;
        d.set_item("shape", &self.shape)?;
        d.set_item("tolerance", self.tolerance)?;
        d.set_item("objective", &self.objective)?;
        d.set_item("samples", self.samples)?;
        d.set_item("seed", self.seed)?;
        Ok(d)
    }

    /// The target and the library options.
    pub fn options(&self) -> PyResult<(SimplifyTarget, SimplifyOptions)> {
        let target = parsed("target", &list_text("target", &self.target, "")?, opts::target_arg)?;
        let one = |name: &str, v: &Option<Bound<'py, PyAny>>, sep: &str| -> PyResult<Option<String>> {
            v.as_ref().map(|v| list_text(name, v, sep)).transpose()
        };
        let samples = usize::try_from(self.samples)
            .map_err(|_| errors::option("samples", &self.samples.to_string(), "must be a whole number from 1"))?;
        let seed = u64::try_from(self.seed)
            .map_err(|_| errors::option("seed", &self.seed.to_string(), "must be a whole number from 0"))?;
        let options = SimplifyOptions {
            joints: one("joints", &self.joints, ",")?.map(|t| parsed("joints", &t, opts::joint_list)).transpose()?,
            elements: one("elements", &self.elements, ",")?
                .map(|t| parsed("elements", &t, opts::element_list))
                .transpose()?,
            lump: one("lump", &self.lump, "-")?.map(|t| parsed("lump", &t, opts::lump_range)).transpose()?,
            lump_at: one("lump_at", &self.lump_at, ",")?
                .map(|t| parsed("lump_at", &t, opts::lump_at_arg))
                .transpose()?,
            link: each("link", &self.link, opts::link_arg)?,
            com_box: each("com_box", &self.com_box, opts::com_box_arg)?,
            com_ellipsoid: each("com_ellipsoid", &self.com_ellipsoid, opts::com_ellipsoid_arg)?,
            max_added_mass: each("max_added_mass", &self.max_added_mass, opts::max_added_mass_arg)?,
            weight: each("weight", &self.weight, opts::weight_arg)?,
            counter_masses_only: self.counter_masses_only,
            free: self.free,
            envelope: each("envelope", &self.envelope, opts::envelope_option)?,
            envelope_radius: self.envelope_radius,
            material: parsed("material", self.material.as_deref().unwrap_or("steel"), opts::material_arg)?,
            shape: parsed("shape", self.shape.as_deref().unwrap_or("block"), opts::shape_arg)?,
            tolerance: self.tolerance,
            objective: parsed(
                "objective",
                self.objective.as_deref().unwrap_or("mass"),
                denoc::design::Objective::parse,
            )?,
            samples,
            seed,
        };
        Ok((target, options))
    }
}

/// The library's parser on each text of a repeatable per-link argument.
fn each<T>(name: &str, v: &Option<Bound<'_, PyAny>>, f: fn(&str) -> Result<T, String>) -> PyResult<Vec<T>> {
    let texts = v.as_ref().map_or(Ok(Vec::new()), |v| per_link_texts(name, v))?;
    texts.iter().map(|t| parsed(name, t, f)).collect()
}

/// The library's parser on one text; its refusal as an `OptionError` naming the argument.
fn parsed<T>(name: &str, text: &str, f: fn(&str) -> Result<T, String>) -> PyResult<T> {
    f(text).map_err(|reason| errors::option(name, text, &reason))
}

/// A number as the CLI would read it back exactly (Rust's shortest round-trip form).
fn number_text(name: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_instance_of::<PyBool>() {
        return Err(errors::option(name, &v.to_string(), "a bool is not a number"));
    }
    if v.is_instance_of::<PyInt>() {
        let k: i64 = v.extract()?;
        return Ok(k.to_string());
    }
    let x: f64 = v.extract().map_err(|_| errors::option(name, &repr(v), "must be a number or a string"))?;
    Ok(x.to_string())
}

/// A string as it is; a number; a sequence of numbers or strings joined by `sep` (`","` for
/// lists, `"-"` for a `(first, last)` range, `""` for targets, joined by `,`).
fn list_text(name: &str, v: &Bound<'_, PyAny>, sep: &str) -> PyResult<String> {
    if let Ok(s) = v.cast::<PyString>() {
        return s.extract::<String>();
    }
    if v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() {
        return number_text(name, v);
    }
    let items: Vec<Bound<'_, PyAny>> = v
        .try_iter()
        .map_err(|_| errors::option(name, &repr(v), "must be a string, a number or a sequence of them"))?
        .collect::<PyResult<_>>()?;
    let texts = items.iter().map(|item| item_text(name, item)).collect::<PyResult<Vec<_>>>()?;
    Ok(texts.join(if sep.is_empty() { "," } else { sep }))
}

/// One item of a list: a string, a number, or a `(row, col)` pair written `row:col`.
fn item_text(name: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = v.cast::<PyString>() {
        return s.extract::<String>();
    }
    if let Ok((r, c)) = v.extract::<(Bound<'_, PyAny>, Bound<'_, PyAny>)>() {
        return Ok(format!("{}:{}", number_text(name, &r)?, number_text(name, &c)?));
    }
    number_text(name, v)
}

/// The texts of a repeatable per-link flag: a string (`"2:mass"`), a dict by 1-based link
/// (`{2: "mass"}`, `{2: [..6 numbers]}`, `{2: 10.0}`), a bare number (for `max_added_mass`,
/// every link), or a list of any of these.
fn per_link_texts(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Vec<String>> {
    if let Ok(d) = v.cast::<PyDict>() {
        return d
            .iter()
            .map(|(k, value)| Ok(format!("{}:{}", number_text(name, &k)?, list_text(name, &value, ",")?)))
            .collect();
    }
    if v.is_instance_of::<PyString>() || v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() {
        return Ok(vec![list_text(name, v, ",")?]);
    }
    let items: Vec<Bound<'_, PyAny>> = v
        .try_iter()
        .map_err(|_| errors::option(name, &repr(v), "must be a string such as \"2:...\", a dict by link or a list"))?
        .collect::<PyResult<_>>()?;
    let mut out = Vec::new();
    for item in &items {
        out.extend(per_link_texts(name, item)?);
    }
    Ok(out)
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into())
}

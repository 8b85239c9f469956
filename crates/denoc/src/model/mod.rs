//! Robot models: the validated [`Robot`], its sources (DH tables, URDF, denoc's TOML) and
//! the bundled arms.
//!
//! Loaders produce a [`RobotSpec`] (the numbers as read); [`Robot::new`] validates it and
//! compiles it into the immutable form the kernels read.

pub mod dh;
mod lump;
mod robot;
pub mod samples;
pub mod sampling;
pub mod symbolic_model;
pub mod toml_format;
pub mod urdf;
mod validate;

pub use dh::{DhConvention, DhRow, DhTable};
pub use robot::{Inertial, Joint, JointSpec, Limits, Link, LinkSpec, Robot, RobotSpec};
pub use symbolic_model::{parse_set, Symbol, SymbolicModel};
pub use validate::{check_inertial, Problem, Severity, INERTIA_RTOL};

use crate::{Error, Result};
use std::path::Path;

/// Options of the loaders.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// URDF only: the tip link of the chain when the tree branches.
    pub tip: Option<String>,
}

/// Read a model as written: a `.urdf` or `.toml` file, or the name of a bundled model. The
/// symbols of a TOML model take their `[symbols]` defaults.
///
/// # Errors
/// [`Error::Io`], [`Error::Parse`] with file and line (including a symbol without a
/// default), or [`Error::UnknownModel`].
///
/// ```
/// let spec = denoc::model::load_spec("saha2006-fig3", &Default::default()).unwrap();
/// assert_eq!(spec.joints.len(), 3);
/// ```
pub fn load_spec(model: &str, options: &LoadOptions) -> Result<RobotSpec> {
    load_spec_with_values(model, options, &[])
}

/// [`load_spec`] with values for some symbols of a TOML model (the command line's
/// `--set a2=0.5`, read by [`parse_set`]); the other symbols take their defaults.
///
/// # Errors
/// As [`load_spec`]; also a name in `values` that is not a symbol of the model (a URDF or
/// planar model has none), a symbol set twice, and symbols left without a value (all listed).
///
/// ```
/// use denoc::model::{self, parse_set};
/// let set = [parse_set("a2=0.6").unwrap()];
/// let spec = model::load_spec_with_values("saha2006-fig3-symbolic", &Default::default(), &set).unwrap();
/// assert_eq!(spec.dh.unwrap().rows[1].a, 0.6);
/// assert!(model::load_spec_with_values("ur5", &Default::default(), &set).is_err());
/// ```
pub fn load_spec_with_values(model: &str, options: &LoadOptions, values: &[(String, f64)]) -> Result<RobotSpec> {
    let no_symbols = |source: &str| -> Result<()> {
        match values.first() {
            None => Ok(()),
            Some((name, _)) => Err(Error::Parse {
                file: source.to_string(),
                line: None,
                message: format!("cannot set '{name}': the model has no symbols"),
            }),
        }
    };
    let path = Path::new(model);
    if path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?;
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        return match ext.as_str() {
            "urdf" | "xml" => {
                no_symbols(model)?;
                urdf::parse_str(&text, model, options.tip.as_deref())
            }
            "toml" => toml_format::parse_str_with_values(&text, model, values),
            _ => Err(Error::Parse {
                file: model.to_string(),
                line: None,
                message: format!("unknown model format '.{ext}': use a .urdf or .toml file"),
            }),
        };
    }
    if let Some(text) = samples::toml_text(model) {
        return toml_format::parse_str_with_values(text, &format!("bundled:{model}"), values);
    }
    if let Some(spec) = samples::spec(model) {
        no_symbols(&format!("bundled:{model}"))?;
        return spec;
    }
    if model.ends_with(".urdf") || model.ends_with(".toml") || model.contains('/') {
        return Err(Error::Io {
            path: path.into(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        });
    }
    Err(Error::UnknownModel {
        name: model.to_string(),
        available: samples::names().iter().map(|s| s.to_string()).collect(),
    })
}

/// Read and validate a model with values for some of its symbols (see
/// [`load_spec_with_values`] and [`Robot::new`]).
///
/// # Errors
/// As [`load_spec_with_values`], plus [`Error::InvalidModel`].
///
/// ```
/// let set = [("m3".to_string(), 1.0)];
/// let robot = denoc::model::load_with_values("saha2006-fig3-symbolic", &Default::default(), &set).unwrap();
/// assert_eq!(robot.links()[2].inertial.mass, 1.0);
/// ```
pub fn load_with_values(model: &str, options: &LoadOptions, values: &[(String, f64)]) -> Result<Robot> {
    Robot::new(load_spec_with_values(model, options, values)?)
}

/// Read and validate a model (see [`load_spec`] and [`Robot::new`]).
///
/// # Errors
/// As [`load_spec`], plus [`Error::InvalidModel`] listing every error-level problem.
///
/// ```
/// let robot = denoc::model::load("puma560", &Default::default()).unwrap();
/// assert_eq!(robot.dof(), 6);
/// ```
pub fn load(model: &str, options: &LoadOptions) -> Result<Robot> {
    Robot::new(load_spec(model, options)?)
}

/// A bundled model by name, validated.
///
/// # Errors
/// [`Error::UnknownModel`] when no bundled model has that name.
///
/// ```
/// assert_eq!(denoc::model::bundled("planar-3r").unwrap().dof(), 3);
/// ```
pub fn bundled(name: &str) -> Result<Robot> {
    Robot::new(bundled_spec(name)?)
}

/// The spec of a bundled model by name.
///
/// # Errors
/// [`Error::UnknownModel`] when no bundled model has that name.
///
/// ```
/// assert!(denoc::model::bundled_spec("stanford").is_ok());
/// ```
pub fn bundled_spec(name: &str) -> Result<RobotSpec> {
    samples::spec(name).unwrap_or_else(|| {
        Err(Error::UnknownModel {
            name: name.to_string(),
            available: samples::names().iter().map(|s| s.to_string()).collect(),
        })
    })
}

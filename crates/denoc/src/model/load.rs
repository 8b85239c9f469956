//! From a model argument (a path or a bundled name) to a [`RobotSpec`].
//!
//! # Which model a name means
//!
//! * A name **without a path separator and without an extension** of a model format
//!   (`.urdf`, `.xml`, `.toml`, any case) names a **bundled model**: `puma560`, `ur5`, ...
//!   A file of the same name in the working folder does not shadow it; when such a file
//!   exists, both could be meant and the load is refused ([`Error::Conflict`], naming both):
//!   write `./puma560` for the file.
//! * Any other name is a **path**: `my_arm.urdf`, `./puma560`, `models/x.toml`. It must be a
//!   regular file of at most [`MAX_MODEL_BYTES`] bytes; a directory, a device such as
//!   `/dev/null`, or a missing file is refused, saying which.

use super::{samples, toml_format, urdf, Robot, RobotSpec};
use crate::{Error, Result};
use std::path::Path;

/// Largest model file read (bytes): far above any real arm (the bundled files are under
/// 30 kB), small enough that parsing stays well under a second.
pub const MAX_MODEL_BYTES: u64 = 16 << 20;

/// Most links (and, separately, joints) a model file may declare.
pub const MAX_LINKS: u64 = 10_000;

/// Options of the loaders.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// The tip link of the chain, for a URDF (file or bundled) whose tree branches: the model
    /// is the chain from the root link to this link. Every joint off that chain (the side
    /// branches: other arms, gripper fingers) is **held at q = 0** and its links are lumped
    /// into the chain link they hang on; those joints do not appear in the model.
    ///
    /// TOML and planar models are serial chains already: a tip other than their last link
    /// is refused with [`Error::Conflict`].
    pub tip: Option<String>,
}

/// What a model argument names, resolved by the rule of the module documentation.
pub(crate) enum Source {
    /// A model file, read.
    File {
        /// The path as given.
        path: String,
        /// Its text.
        text: String,
        /// URDF (`.urdf`, `.xml`) rather than TOML.
        urdf: bool,
    },
    /// A bundled model by name.
    Bundled(String),
}

/// Whether `model` is read as a path (it has a path separator or a model file extension).
fn is_path(model: &str) -> bool {
    let ext = Path::new(model).extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    model.chars().any(std::path::is_separator) || matches!(ext.as_deref(), Some("urdf" | "xml" | "toml"))
}

/// Resolve `model` and read its file if it is one.
///
/// # Errors
/// [`Error::Conflict`] for a bundled name that is also an entry of the working folder,
/// [`Error::UnknownModel`], [`Error::Io`] (missing, not a regular file, unreadable),
/// [`Error::TooLarge`], [`Error::Parse`] for an unknown extension.
pub(crate) fn resolve(model: &str) -> Result<Source> {
    let path = Path::new(model);
    if !is_path(model) {
        let bundled = samples::names().contains(&model);
        return match (bundled, path.symlink_metadata().is_ok()) {
            (true, true) => Err(Error::Conflict {
                what: format!("model '{model}'"),
                reason: format!(
                    "both the bundled model '{model}' and the entry '{model}' of the working folder could be \
                     meant; a name without a path separator or a .urdf/.toml extension is read as the bundled \
                     model, so write './{model}' for the file, or rename it"
                ),
            }),
            (true, false) => Ok(Source::Bundled(model.to_string())),
            (false, true) => Err(Error::Parse {
                file: model.to_string(),
                line: None,
                message: "not a bundled model, and a file name needs the extension of its format: \
                          rename it to .urdf or .toml"
                    .into(),
            }),
            (false, false) => Err(Error::UnknownModel {
                name: model.to_string(),
                available: samples::names().iter().map(|s| s.to_string()).collect(),
            }),
        };
    }
    let io = |kind: std::io::ErrorKind, what: String| Error::Io {
        path: path.into(),
        source: std::io::Error::new(kind, what),
    };
    let meta = std::fs::metadata(path).map_err(|source| match source.kind() {
        std::io::ErrorKind::NotFound => io(source.kind(), "no such file".into()),
        _ => Error::Io { path: path.into(), source },
    })?;
    if !meta.is_file() {
        return Err(io(std::io::ErrorKind::InvalidInput, format!("{}, not a model file", kind_of(&meta))));
    }
    if meta.len() > MAX_MODEL_BYTES {
        return Err(Error::TooLarge {
            what: format!("model file {model}"),
            size: meta.len(),
            limit: MAX_MODEL_BYTES,
            unit: "bytes",
            hint: None,
        });
    }
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let urdf = match ext.as_str() {
        "urdf" | "xml" => true,
        "toml" => false,
        _ => {
            let found = if ext.is_empty() { "no extension".to_string() } else { format!("'.{ext}'") };
            return Err(Error::Parse {
                file: model.to_string(),
                line: None,
                message: format!("unknown model format ({found}): use a .urdf or .toml file"),
            });
        }
    };
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io { path: path.into(), source })?;
    Ok(Source::File { path: model.to_string(), text, urdf })
}

/// "a directory", "a character device", ... for a path that is not a regular file.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a named pipe";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Read a model as written: a `.urdf` or `.toml` file, or the name of a bundled model. A
/// name without a path separator and without a `.urdf`, `.xml` or `.toml` extension is a
/// bundled model, refused ([`Error::Conflict`]) when the working folder also has an entry of
/// that name (write `./NAME` for the file); anything else is a path, which must be a regular
/// file of at most [`MAX_MODEL_BYTES`] bytes (`docs/model-format.md`, "Which model a name
/// means"). The symbols of a TOML model
/// take their `[symbols]` defaults.
///
/// # Errors
/// [`Error::Io`], [`Error::Parse`] with file and line (including a symbol without a
/// default), [`Error::TooLarge`], [`Error::UnknownModel`], [`Error::Conflict`] (an ambiguous
/// name, or a tip for a model that is a serial chain already).
///
/// ```
/// let spec = denoc::model::load_spec("saha2006-fig3", &Default::default()).unwrap();
/// assert_eq!(spec.joints.len(), 3);
/// ```
pub fn load_spec(model: &str, options: &LoadOptions) -> Result<RobotSpec> {
    load_spec_with_values(model, options, &[])
}

/// [`load_spec`] with values for some symbols of a TOML model (the command line's
/// `--set a2=0.5`, read by [`super::parse_set`]); the other symbols take their defaults.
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
    let no_symbols = || -> Result<()> {
        match values.first() {
            None => Ok(()),
            Some((name, _)) => Err(Error::UnknownSymbol { name: name.clone(), known: Vec::new() }),
        }
    };
    let tip = options.tip.as_deref();
    let spec = match resolve(model)? {
        Source::File { path, text, urdf: true } => {
            no_symbols()?;
            return urdf::parse_str(&text, &path, tip);
        }
        Source::File { path, text, urdf: false } => toml_format::parse_str_with_values(&text, &path, values)?,
        Source::Bundled(name) => {
            let source = format!("bundled:{name}");
            if let Some(text) = samples::toml_text(&name) {
                toml_format::parse_str_with_values(text, &source, values)?
            } else {
                no_symbols()?;
                match (samples::urdf_text(&name), tip) {
                    (Some(text), Some(_)) => return urdf::parse_str(text, &source, tip),
                    _ => bundled_spec(&name)?,
                }
            }
        }
    };
    serial_tip(spec, tip)
}

/// A serial model (TOML, planar) with `tip`: itself when the tip is its last link.
///
/// # Errors
/// [`Error::Conflict`] for any other tip.
fn serial_tip(spec: RobotSpec, tip: Option<&str>) -> Result<RobotSpec> {
    check_serial_tip(spec.links.last().map_or("", |l| l.name.as_str()), &spec.source, tip)?;
    Ok(spec)
}

/// Refuse a `tip` for a serial model (source `source`, last link `last`) unless it names the
/// last link.
///
/// # Errors
/// [`Error::Conflict`] naming the tip, the model and its last link.
pub(crate) fn check_serial_tip(last: &str, source: &str, tip: Option<&str>) -> Result<()> {
    match tip {
        Some(tip) if tip != last => Err(Error::Conflict {
            what: format!("tip link '{}' for {source}", crate::text::truncated(tip, 80)),
            reason: format!(
                "a tip chooses one chain of a branching URDF; this model is a serial chain already, \
                 ending at link '{last}': drop the tip, or name '{last}'"
            ),
        }),
        _ => Ok(()),
    }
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

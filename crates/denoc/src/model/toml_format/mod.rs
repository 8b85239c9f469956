//! denoc's own model format: one TOML file per arm, holding either a DH table (`[dh]` with
//! one `[[link]]` row per joint) or explicit joint frames (`origin` and `axis` per link),
//! the mass properties of every link and the model's provenance (`[source]`).
//!
//! The full reference, with a complete example of each form, is `docs/model-format.md`.
//!
//! This module checks syntax, types, units and structure only (unknown keys, wrong vector
//! lengths, strings where numbers belong, a file mixing the two forms). The physics (mass > 0,
//! inertia positive semidefinite, non-zero axis, finite mass properties) is checked by
//! [`Robot::new`], which names the link and field of every problem.
//!
//! Every number in the file is read through one helper type, `Num`, which is either a value
//! or a symbol name (`a = "a2"`). DH lengths and offsets (`a`, `d`), frame origins
//! (`origin.xyz`), masses, mass centres and inertia entries may be symbols; a `[symbols]`
//! table gives their optional default values. The file is first read into a document whose
//! numbers are values or symbols; [`parse_str`] and [`parse_str_with_values`] then give every
//! symbol its value (a default, or one passed in) and build the numeric [`RobotSpec`], while
//! [`super::symbolic_model::SymbolicModel`] keeps the symbols as polynomial atoms. Angles,
//! axes, gravity and limits must be numbers (see `docs/model-format.md`, "Symbolic
//! parameters", for why).
//!
//! Non-finite numbers (TOML `nan`, `inf`): in the geometry (`a`, `alpha`, `d`, `theta`,
//! `origin`, `axis`) they are rejected here, naming link and field, because the compiled
//! joint placement no longer knows which field it came from; in mass properties, limits and
//! gravity they are passed on to [`Robot::new`], whose validation names link and field.
//!
//! The module has four parts along its seams: `schema` (the TOML tables as serde reads
//! them), `read` (every check of the format, turning those tables into the shared form),
//! `document` (that shared form, its numbers still values or symbols, read by both
//! [`parse_str`] and [`super::symbolic_model::SymbolicModel`]) and `write` ([`to_string`]).

mod document;
mod read;
mod schema;
mod write;

pub(crate) use document::{name_problem, DocLink, DocSymbol, Document, Form, FrameParams, Param};
pub(crate) use read::parse_document;
pub use write::to_string;

#[cfg(doc)]
use super::Robot;
use super::RobotSpec;
#[cfg(doc)]
use crate::Error;
use crate::Result;

/// Parse a denoc TOML model. `source` names the text in messages and becomes
/// [`RobotSpec::source`] (a file path, or `bundled:NAME`). Symbols take their `[symbols]`
/// defaults (see [`parse_str_with_values`] to give other values).
///
/// Only syntax, types, units and structure are checked; [`Robot::new`] validates the physics.
///
/// # Errors
/// [`Error::Parse`] with the line of the offending key or table: TOML syntax, unknown keys
/// (named), missing keys, a string or boolean where a number belongs, a symbol where a number
/// must be written (angles, axes, gravity, limits), an invalid or reserved symbol name, a
/// `[symbols]` entry no link uses, a symbol without a default (every one listed), vectors of
/// the wrong length, non-finite geometry, an unknown joint type, units, angle unit, DH
/// convention or `com_from`, a file mixing the DH and frames forms.
///
/// ```
/// let text = r#"
/// name = "one-link"
/// [[link]]
/// type = "revolute"
/// mass = 1.0
/// com = [0.5, 0, 0]
/// inertia = { xx = 0.001, yy = 0.02, zz = 0.02 }
/// "#;
/// let spec = denoc::model::toml_format::parse_str(text, "one-link.toml").unwrap();
/// let robot = denoc::Robot::new(spec).unwrap();
/// assert_eq!(robot.dof(), 1);
/// ```
pub fn parse_str(text: &str, source: &str) -> Result<RobotSpec> {
    parse_str_with_values(text, source, &[])
}

/// [`parse_str`] with values for some of the file's symbols (`--set a2=0.5` on the command
/// line); the other symbols take their `[symbols]` defaults.
///
/// # Errors
/// As [`parse_str`]; also a name in `values` that is not a symbol of the file, a symbol set
/// twice, a non-finite value, and symbols left without a value (every one listed, with where
/// it is used).
///
/// ```
/// use denoc::model::{samples, toml_format};
/// let text = samples::toml_text("saha2006-fig3-symbolic").unwrap();
/// let spec = toml_format::parse_str_with_values(text, "fig3.toml", &[("a2".into(), 0.7)]).unwrap();
/// assert_eq!(spec.dh.unwrap().rows[1].a, 0.7);
/// assert!(toml_format::parse_str_with_values(text, "fig3.toml", &[("a9".into(), 0.7)]).is_err());
/// ```
pub fn parse_str_with_values(text: &str, source: &str, values: &[(String, f64)]) -> Result<RobotSpec> {
    let doc = parse_document(text, source)?;
    let values = doc.values(values)?;
    Ok(doc.to_spec(&values))
}

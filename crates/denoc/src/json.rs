//! The one way denoc writes JSON (the CLI's `--json`, `Analysis::to_json`, a simulation
//! record's JSON): serde_json, with every `-0.0` written as `0.0`.
//!
//! A negative zero is a real `f64` (e.g. a zero times a negative number) but no reader wants
//! it: a diff of two runs shows `-0.0` against `0.0`, and JavaScript's `Object.is` tells them
//! apart. Writing numbers through one formatter here covers every command, keeps the keys in
//! the order the types give them and changes nothing else.

use crate::{Error, Result};
use serde::Serialize;
use serde_json::ser::{CompactFormatter, Formatter, PrettyFormatter};
use std::io::{self, Write};

/// `value` as one line of JSON, without negative zeros.
///
/// # Errors
/// [`Error::Output`] when serialization fails (a map with non-string keys; not produced by
/// denoc's types).
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let mut ws = denoc::dynamics::Workspace::new(&robot);
/// let g = denoc::dynamics::gravity(&robot, &mut ws, &[0.0, 0.0]).unwrap();
/// // -0.0 (a zero torque times a negative number) would be written "-0.0" by serde_json alone
/// assert_eq!(denoc::json::to_string(&[-0.0, g[1]]).unwrap(), format!("[0.0,{:?}]", g[1]));
/// ```
pub fn to_string(value: &impl Serialize) -> Result<String> {
    write(value, NoNegativeZero(CompactFormatter))
}

/// `value` as indented JSON, without negative zeros.
///
/// # Errors
/// As [`to_string`].
///
/// ```
/// let text = denoc::json::to_string_pretty(&serde_json::json!({"x": -0.0})).unwrap();
/// assert_eq!(text, "{\n  \"x\": 0.0\n}");
/// ```
pub fn to_string_pretty(value: &impl Serialize) -> Result<String> {
    write(value, NoNegativeZero(PrettyFormatter::new()))
}

fn write<F: Formatter>(value: &impl Serialize, formatter: F) -> Result<String> {
    let fail = |reason: String| Error::Output { what: "JSON".into(), reason };
    let mut out = Vec::new();
    value
        .serialize(&mut serde_json::Serializer::with_formatter(&mut out, formatter))
        .map_err(|e| fail(e.to_string()))?;
    String::from_utf8(out).map_err(|e| fail(e.to_string()))
}

/// A serde_json formatter writing `-0.0` as `0.0` and otherwise exactly as the one it wraps.
struct NoNegativeZero<F>(F);

/// `-0.0` → `0.0`, every other value unchanged.
fn unsigned_zero(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x
    }
}

impl<F: Formatter> Formatter for NoNegativeZero<F> {
    fn write_f64<W: ?Sized + Write>(&mut self, w: &mut W, value: f64) -> io::Result<()> {
        self.0.write_f64(w, unsigned_zero(value))
    }
    fn write_f32<W: ?Sized + Write>(&mut self, w: &mut W, value: f32) -> io::Result<()> {
        self.0.write_f32(w, unsigned_zero(value as f64) as f32)
    }
    // the layout is the wrapped formatter's
    fn begin_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.begin_array(w)
    }
    fn end_array<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_array(w)
    }
    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.0.begin_array_value(w, first)
    }
    fn end_array_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_array_value(w)
    }
    fn begin_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.begin_object(w)
    }
    fn end_object<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_object(w)
    }
    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        self.0.begin_object_key(w, first)
    }
    fn end_object_key<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_object_key(w)
    }
    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.begin_object_value(w)
    }
    fn end_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        self.0.end_object_value(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_is_written_as_zero_everywhere_and_nothing_else_changes() {
        let v = serde_json::json!({"a": -0.0, "b": [1.5, -0.0, {"c": -0.0}], "d": -2.0, "n": 0, "s": "-0.0"});
        assert_eq!(to_string(&v).unwrap(), r#"{"a":0.0,"b":[1.5,0.0,{"c":0.0}],"d":-2.0,"n":0,"s":"-0.0"}"#);
        let pretty = to_string_pretty(&v).unwrap();
        assert_eq!(
            pretty,
            serde_json::to_string_pretty(&v).unwrap().replace("-0.0,", "0.0,").replace("-0.0\n", "0.0\n")
        );
        assert!(!pretty.contains(": -0.0"), "{pretty}");
    }
}

//! The Pinocchio 4.1.0 fixtures under tests/data/pinocchio and the measure they are compared
//! with, shared by the tests that read them.

use serde_json::Value;
use std::path::{Path, PathBuf};

/// Agreement with Pinocchio's numbers, relative to max(1, largest entry).
pub const PINOCCHIO_RTOL: f64 = 1e-9;

/// The folder of the fixtures (robots.txt, urdf/, one JSON file per arm, derivatives/).
pub fn pinocchio_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/pinocchio")
}

/// Every number of a JSON value (nested arrays flattened row after row).
pub fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(a) => a.iter().flat_map(numbers).collect(),
        x => vec![x.as_f64().unwrap()],
    }
}

/// The largest magnitude of the entries (0 for none).
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// max |a − b| / max(1, max |a|, max |b|).
pub fn rel_dev(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = 1f64.max(max_abs(a)).max(max_abs(b));
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

//! denoc TOML models with symbols: `denoc::model::SymbolicModel::from_toml_str`. When it
//! reads a model whose symbols all have defaults, the numeric loader reads the same file, and
//! the symbolic model at its defaults is that robot (same joints, same dynamics).
#![no_main]

use denoc::model::{toml_format, SymbolicModel};
use denoc::Robot;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let model = match SymbolicModel::from_toml_str(text, "fuzz.toml") {
        Err(e) => return denoc_fuzz::assert_message(&e),
        Ok(model) => model,
    };
    let mut names: Vec<&str> = model.symbols.iter().map(|s| s.name.as_str()).collect();
    names.sort_unstable();
    let count = names.len();
    names.dedup();
    assert_eq!(names.len(), count, "symbol names are unique");
    if !model.missing().is_empty() {
        return;
    }
    let numeric = toml_format::parse_str(text, "fuzz.toml")
        .and_then(Robot::new)
        .unwrap_or_else(|e| panic!("the symbolic reader accepts the file, the numeric one says: {e}"));
    let at_defaults = model.substitute(&[]).unwrap_or_else(|e| panic!("substitute at the defaults: {e}"));
    denoc_fuzz::assert_same_joints(&numeric, &at_defaults, "symbolic at defaults vs numeric");
    denoc_fuzz::assert_same_dynamics(&numeric, &at_defaults, "symbolic at defaults vs numeric");
});

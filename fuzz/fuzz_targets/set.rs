//! `--set NAME=VALUE` assignments: `denoc::model::parse_set`, one per line, then the values
//! of the bundled symbolic Fig. 3 arm (`SymbolicModel::values`, read once) and, for one input
//! in eight (the TOML is parsed again each time), `load_spec_with_values`. A parsed value is
//! finite, the name trimmed and non-empty, and `NAME=VALUE` written back parses to the same
//! pair; the values are accepted exactly when every name is a symbol of the arm and none is
//! set twice, and then hold the values given; a loaded spec is finite.
#![no_main]

use denoc::model::{self, parse_set, SymbolicModel};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn fig3() -> &'static SymbolicModel {
    static MODEL: OnceLock<SymbolicModel> = OnceLock::new();
    MODEL.get_or_init(|| SymbolicModel::load("saha2006-fig3-symbolic", &Default::default()).expect("bundled"))
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let mut values = Vec::new();
    for arg in text.split('\n') {
        match parse_set(arg) {
            Err(e) => return denoc_fuzz::assert_message(&e),
            Ok((name, value)) => {
                assert!(value.is_finite(), "'{arg}' gave {value}");
                assert!(!name.is_empty() && name.trim() == name, "'{arg}' gave the name '{name}'");
                assert!(arg.contains('='), "'{arg}' has no '='");
                let again = parse_set(&format!("{name}={value}")).expect("a pair written back parses");
                assert_eq!(again.0, name);
                assert_eq!(again.1.to_bits(), value.to_bits(), "'{arg}': {value} written back");
                values.push((name, value));
            }
        }
    }
    let fig = fig3();
    let known = values.iter().all(|(n, _)| fig.symbol(n).is_some());
    let mut names: Vec<&str> = values.iter().map(|(n, _)| n.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    let distinct = names.len() == values.len();
    match fig.values(&values) {
        Ok(resolved) => {
            assert!(known && distinct, "{values:?} accepted");
            for (name, value) in &values {
                let k = fig.symbols.iter().position(|s| &s.name == name).expect("a symbol");
                assert_eq!(resolved[k].to_bits(), value.to_bits(), "{name} takes the value given");
            }
        }
        Err(e) => {
            assert!(!(known && distinct), "{values:?} refused: {e}");
            denoc_fuzz::assert_message(&e);
        }
    }
    if data.len() % 8 != 0 {
        return;
    }
    match model::load_spec_with_values("saha2006-fig3-symbolic", &Default::default(), &values) {
        Ok(spec) => {
            assert!(known && distinct, "{values:?} accepted");
            denoc_fuzz::assert_finite_spec(&spec);
        }
        Err(e) => {
            assert!(!(known && distinct), "{values:?} refused: {e}");
            denoc_fuzz::assert_message(&e);
        }
    }
});

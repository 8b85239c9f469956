//! The CLI's joint-space vectors (`--q 0.1,-0.5,2`): `crates/denoc-cli/src/vector.rs`, included
//! as it is (the CLI is a binary crate). Parsed numbers are finite, one per comma-separated
//! item, and written back with `{}` they parse to the same bits; a refusal has a message
//! naming the value.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/denoc-cli/src/vector.rs"]
#[allow(dead_code)]
mod vector;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match vector::parse(text) {
        Err(message) => assert!(!message.is_empty()),
        Ok(v) => {
            assert!(v.iter().all(|x| x.is_finite()), "'{text}' gave {v:?}");
            assert_eq!(v.len(), text.split(',').count(), "'{text}': one number per item");
            let written: Vec<String> = v.iter().map(|x| x.to_string()).collect();
            let again = vector::parse(&written.join(",")).expect("written back parses");
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&again), bits(&v), "'{text}' written back");
        }
    }
});

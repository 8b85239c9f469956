//! The simplify target words (`constant`, `decoupled+balanced`, ...):
//! `denoc::design::SimplifyTarget::parse`. A parsed target is not empty and its text parses
//! back to it.
#![no_main]

use denoc::design::{GimTarget, SimplifyTarget};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match SimplifyTarget::parse(text) {
        Err(e) => denoc_fuzz::assert_message(&e),
        Ok(target) => {
            assert!(target.gim != GimTarget::Any || target.balanced, "'{text}' gave an empty target");
            let written = target.to_string();
            assert_eq!(SimplifyTarget::parse(&written).ok(), Some(target), "'{text}' written as '{written}'");
        }
    }
});

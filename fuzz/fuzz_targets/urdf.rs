//! URDF text: `denoc::model::urdf::parse_str`. A first line `tip=NAME` chooses the tip link.
//! A model that loads and validates must write back (URDF and TOML) to the same joints and
//! dynamics; every number a loader returns is finite; errors have a message.
#![no_main]

use denoc::model::urdf;
use denoc::Robot;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let (tip, text) = match text.strip_prefix("tip=").and_then(|rest| rest.split_once('\n')) {
        Some((tip, rest)) => (Some(tip), rest),
        None => (None, text),
    };
    match urdf::parse_str(text, "fuzz.urdf", tip) {
        Err(e) => denoc_fuzz::assert_message(&e),
        Ok(spec) => {
            denoc_fuzz::assert_finite_spec(&spec);
            match Robot::new(spec) {
                Err(e) => denoc_fuzz::assert_message(&e),
                Ok(robot) => denoc_fuzz::assert_round_trips(&robot),
            }
        }
    }
});

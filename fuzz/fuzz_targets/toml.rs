//! denoc TOML models (frames and DH forms, symbols at their defaults):
//! `denoc::model::toml_format::parse_str`. A model that loads and validates must write back
//! (URDF and TOML) to the same joints and dynamics; the geometry it returns is finite (`Robot::new`
//! checks the mass properties); errors have a message.
#![no_main]

use denoc::model::toml_format;
use denoc::Robot;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match toml_format::parse_str(text, "fuzz.toml") {
        Err(e) => denoc_fuzz::assert_message(&e),
        Ok(spec) => {
            denoc_fuzz::assert_finite_geometry(&spec);
            let had_dh = spec.dh.is_some();
            match Robot::new(spec) {
                Err(e) => denoc_fuzz::assert_message(&e),
                Ok(robot) => {
                    assert_eq!(robot.dh().is_some(), had_dh, "the DH table is kept");
                    denoc_fuzz::assert_round_trips(&robot);
                }
            }
        }
    }
});

//! The argument parsers of `simplify` (`--link`, `--com-box`, `--com-ellipsoid`,
//! `--max-added-mass`, `--weight`, `--joints`, `--elements`, `--lump`, `--lump-at`, `--target`):
//! the library's `denoc::design::simplify::options` (shared with the Python package), with
//! the vector parser it uses. The first byte picks the parser. Joints and links come out
//! 1-based, ranges ascending, lists of numbers finite, and every refusal has a message.
#![no_main]

use libfuzzer_sys::fuzz_target;

use denoc::design::simplify::options as args;

fn refused(message: String) {
    assert!(!message.trim().is_empty(), "a refusal without a message");
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, rest)) = data.split_first() else { return };
    let Ok(text) = std::str::from_utf8(rest) else { return };
    match which % 10 {
        0 => match args::link_arg(text) {
            Ok(r) => {
                assert!(r.link >= 1 && r.text == text);
                if let args::Freedom::Change { com, inertia, .. } = r.value {
                    assert!(!com || inertia, "'{text}': a moving mass centre with the inertia held");
                }
            }
            Err(m) => refused(m),
        },
        1 => match args::com_box_arg(text) {
            Ok(r) => assert!(r.link >= 1 && r.value.iter().flatten().all(|x| x.is_finite()), "'{text}'"),
            Err(m) => refused(m),
        },
        2 => match args::com_ellipsoid_arg(text) {
            Ok(r) => assert!(r.link >= 1 && r.value.iter().all(|x| x.is_finite()), "'{text}'"),
            Err(m) => refused(m),
        },
        3 => match args::max_added_mass_arg(text) {
            Ok(r) => assert!(r.link.is_none_or(|k| k >= 1) && r.text == text),
            Err(m) => refused(m),
        },
        4 => match args::weight_arg(text) {
            Ok(r) => assert!(r.link >= 1),
            Err(m) => refused(m),
        },
        5 => match args::joint_list(text) {
            Ok(r) => assert!(!r.ranges.is_empty() && r.ranges.iter().all(|&(a, b)| 1 <= a && a <= b), "'{text}'"),
            Err(m) => refused(m),
        },
        6 => match args::element_list(text) {
            Ok(r) => assert!(!r.pairs.is_empty() && r.pairs.iter().all(|&(a, b)| a >= 1 && b >= 1), "'{text}'"),
            Err(m) => refused(m),
        },
        7 => match args::lump_range(text) {
            Ok(r) => {
                assert!(2 <= r.first && r.first <= r.last, "'{text}'");
                // written back, the range reads the same
                let again = args::lump_range(&r.to_string()).expect("a written range parses");
                assert_eq!((again.first, again.last), (r.first, r.last));
            }
            Err(m) => refused(m),
        },
        8 => match args::lump_at_arg(text) {
            Ok(r) => assert!(r.0.iter().all(|x| x.is_finite())),
            Err(m) => refused(m),
        },
        _ => match args::target_arg(text) {
            Ok(t) => assert_eq!(args::target_arg(&t.to_string()).ok(), Some(t), "'{text}' written back"),
            Err(m) => refused(m),
        },
    }
});

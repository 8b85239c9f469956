//! denoc's TOML model format: the documented examples, DH against frames, round trips,
//! units of angles, and the messages of malformed files.

use denoc::dynamics::{self, Workspace};
use denoc::model::{self, toml_format, Severity};
use denoc::{Error, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Agreement of two computations of the same dynamics (relative to the largest entry, and
/// absolute below 1).
const DYN_TOL: f64 = 1e-12;

fn parse(text: &str) -> denoc::Result<Robot> {
    Robot::new(toml_format::parse_str(text, "example.toml")?)
}

fn build(text: &str) -> Robot {
    match parse(text) {
        Ok(r) => r,
        Err(e) => panic!("model does not build: {e}\n{text}"),
    }
}

/// Largest difference of GIM, gravity and inverse dynamics over random states, relative to
/// the size of the values (at least 1).
fn dynamics_difference(a: &Robot, b: &Robot, seed: u64) -> f64 {
    assert_eq!(a.dof(), b.dof());
    let n = a.dof();
    let (mut wa, mut wb) = (Workspace::new(a), Workspace::new(b));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst: f64 = 0.0;
    for _ in 0..8 {
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-3.0..3.0)).collect();
        let qd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let ma = dynamics::gim(a, &mut wa, &q).unwrap().clone();
        let mb = dynamics::gim(b, &mut wb, &q).unwrap().clone();
        let ga = dynamics::gravity(a, &mut wa, &q).unwrap().to_vec();
        let gb = dynamics::gravity(b, &mut wb, &q).unwrap().to_vec();
        let ta = dynamics::inverse_dynamics(a, &mut wa, &q, &qd, &qdd).unwrap().to_vec();
        let tb = dynamics::inverse_dynamics(b, &mut wb, &q, &qd, &qdd).unwrap().to_vec();
        let pairs = ma.as_slice().iter().zip(mb.as_slice()).chain(ga.iter().zip(&gb)).chain(ta.iter().zip(&tb));
        for (x, y) in pairs {
            worst = worst.max((x - y).abs() / x.abs().max(y.abs()).max(1.0));
        }
    }
    worst
}

/// The fenced blocks of a markdown file: (info string, body).
fn fenced_blocks(md: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut current: Option<(String, String)> = None;
    for line in md.lines() {
        match (&mut current, line.strip_prefix("```")) {
            (None, Some(info)) => current = Some((info.trim().to_string(), String::new())),
            (Some(_), Some(_)) => out.extend(current.take()),
            (Some((_, body)), None) => {
                body.push_str(line);
                body.push('\n');
            }
            (None, None) => {}
        }
    }
    out
}

fn docs() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/model-format.md");
    std::fs::read_to_string(path).expect("docs/model-format.md is readable")
}

#[test]
fn every_documented_example_builds_and_every_error_example_gives_its_message() {
    let blocks = fenced_blocks(&docs());
    let mut valid = 0;
    let mut invalid = 0;
    for (k, (info, body)) in blocks.iter().enumerate() {
        match info.as_str() {
            "toml" => {
                let robot = build(body);
                assert!(robot.dof() >= 2, "example {k} has {} joints", robot.dof());
                valid += 1;
            }
            "toml invalid" => {
                let err = parse(body).expect_err("an error example must fail");
                let (next_info, expected) = blocks.get(k + 1).expect("an error example is followed by its message");
                assert_eq!(next_info, "text", "the message of an error example is a ```text block");
                assert_eq!(err.to_string().trim(), expected.trim(), "message of error example {k}:\n{err}");
                invalid += 1;
            }
            _ => {}
        }
    }
    assert!(valid >= 3, "the reference shows an example of each form ({valid} found)");
    assert!(invalid >= 5, "{invalid} error examples");
}

#[test]
fn documented_dh_and_frames_examples_are_the_same_arm() {
    let blocks: Vec<_> = fenced_blocks(&docs()).into_iter().filter(|(i, _)| i == "toml").collect();
    let dh = build(&blocks[0].1);
    let frames = build(&blocks[2].1);
    assert!(dh.dh().is_some() && frames.dh().is_none());
    let diff = dynamics_difference(&dh, &frames, 1);
    assert!(diff < DYN_TOL, "difference {diff:e}");
}

/// The paper's Fig. 3 arm in standard DH (radians).
const FIG3_DH: &str = r#"
name = "fig3-dh"
[dh]
convention = "standard"
[[link]]
type = "revolute"
alpha = 1.5707963267948966
d = 0.5
mass = 2.015
com = [0, -0.25, 0]
inertia = { xx = 0.04425, yy = 0.004558, zz = 0.04425 }
[[link]]
type = "revolute"
a = 0.5
mass = 0.7252
com = [-0.25, 0.01, 0.02]
inertia = { xx = 0.0005907, yy = 0.0154, zz = 0.0154, xy = 0.0001 }
[[link]]
type = "revolute"
a = 0.4
mass = 0.4029
com = [-0.2, 0, 0.03]
inertia = { xx = 0.0002279, yy = 0.005486, zz = 0.005486, yz = -0.0002 }
"#;

/// The same arm as explicit frames, every placement and mass property moved by hand:
/// joint i sits on axis i, `origin` = Tx(a_{i−1}) Rx(α_{i−1}) Tz(d_i);
/// `com_body = Rx(α_i) com_dh + a_i x̂`, `I_body = Rx(α_i) I_dh Rx(α_i)ᵀ`.
const FIG3_FRAMES: &str = r#"
name = "fig3-frames"
[[link]]
type = "revolute"
origin = { xyz = [0, 0, 0.5] }
mass = 2.015
com = [0, 0, -0.25]
inertia = { xx = 0.04425, yy = 0.04425, zz = 0.004558 }
[[link]]
type = "revolute"
origin = { rpy = [1.5707963267948966, 0, 0] }
mass = 0.7252
com = [0.25, 0.01, 0.02]
inertia = { xx = 0.0005907, yy = 0.0154, zz = 0.0154, xy = 0.0001 }
[[link]]
type = "revolute"
origin = { xyz = [0.5, 0, 0] }
mass = 0.4029
com = [0.2, 0, 0.03]
inertia = { xx = 0.0002279, yy = 0.005486, zz = 0.005486, yz = -0.0002 }
"#;

/// A DH arm with general twists and offsets and full inertia tensors (products of inertia),
/// so that writing its mass properties back into the DH frames is tested in every component.
const GENERAL_DH: &str = r#"
name = "general-dh"
[dh]
convention = "standard"
[[link]]
type = "revolute"
a = 0.1
alpha = 0.7
d = 0.2
theta = 0.3
mass = 2.0
com = [0.05, -0.02, 0.03]
inertia = { xx = 0.03, yy = 0.025, zz = 0.02, xy = 0.002, xz = -0.003, yz = 0.001 }
[[link]]
type = "prismatic"
a = 0.3
alpha = -1.1
d = 0.1
theta = -0.4
mass = 1.0
com = [-0.1, 0.04, 0.02]
inertia = { xx = 0.01, yy = 0.012, zz = 0.008, xy = -0.001, xz = 0.0005, yz = 0.002 }
[[link]]
type = "revolute"
a = 0.25
alpha = 2.0
d = -0.05
theta = 1.2
mass = 0.5
com = [-0.12, 0.01, -0.03]
inertia = { xx = 0.004, yy = 0.005, zz = 0.003, xy = 0.0004, xz = 0.0002, yz = -0.0006 }
"#;

#[test]
fn standard_dh_and_hand_converted_frames_give_identical_dynamics() {
    let dh = build(FIG3_DH);
    let frames = build(FIG3_FRAMES);
    let diff = dynamics_difference(&dh, &frames, 2);
    assert!(diff < DYN_TOL, "difference {diff:e}");
    // and the test can fail: a 1 mm change of one mass centre is seen
    let moved = build(&FIG3_FRAMES.replace("com = [0.2, 0, 0.03]", "com = [0.201, 0, 0.03]"));
    assert!(dynamics_difference(&dh, &moved, 2) > 1e-6);
}

#[test]
fn degrees_and_radians_give_the_same_model() {
    let deg = FIG3_DH.replacen("name = \"fig3-dh\"", "name = \"fig3-dh\"\nangles = \"deg\"", 1).replace(
        "alpha = 1.5707963267948966",
        "alpha = 90\nlimits = { lower = -90, upper = 45, velocity = 180, effort = 3 }",
    );
    let rad = FIG3_DH.replace(
        "alpha = 1.5707963267948966",
        "alpha = 1.5707963267948966\nlimits = { lower = -1.5707963267948966, upper = 0.7853981633974483, velocity = 3.141592653589793, effort = 3 }",
    );
    let (d, r) = (build(&deg), build(&rad));
    assert_eq!(d.dh().unwrap().rows[0].alpha, std::f64::consts::FRAC_PI_2);
    assert!(dynamics_difference(&d, &r, 3) < DYN_TOL);
    let (ld, lr) = (d.joints()[0].limits.unwrap(), r.joints()[0].limits.unwrap());
    for (x, y) in [(ld.lower, lr.lower), (ld.upper, lr.upper), (ld.velocity, lr.velocity), (ld.effort, lr.effort)] {
        assert!((x - y).abs() < 1e-15, "{x} vs {y}");
    }
    // frames form: rpy in degrees too, and prismatic limits stay metres
    let frames_deg = FIG3_FRAMES
        .replacen("name = \"fig3-frames\"", "name = \"f\"\nangles = \"deg\"", 1)
        .replace("rpy = [1.5707963267948966, 0, 0]", "rpy = [90, 0, 0]");
    assert!(dynamics_difference(&build(&frames_deg), &build(FIG3_FRAMES), 4) < DYN_TOL);
    let prismatic = "name = \"p\"\nangles = \"deg\"\n[[link]]\ntype = \"prismatic\"\nmass = 1\ncom = [0, 0, 0]\n\
                     inertia = { xx = 1, yy = 1, zz = 1 }\nlimits = { lower = 0, upper = 0.5 }\n";
    let p = build(prismatic);
    assert_eq!(p.joints()[0].limits.unwrap().upper, 0.5);
}

#[test]
fn round_trip_keeps_the_dynamics_of_every_bundled_model_and_of_random_chains() {
    let mut robots: Vec<Robot> = Vec::new();
    for name in model::samples::names() {
        if let Ok(r) = model::bundled(name) {
            robots.push(r);
        }
    }
    assert!(robots.len() >= 6, "the TOML and planar bundled models build");
    for (n, seed) in [(1, 1), (4, 2), (7, 3), (12, 4)] {
        robots.push(Robot::new(model::samples::random_chain(n, seed, 0.3)).unwrap());
    }
    robots.push(build(FIG3_DH));
    robots.push(build(GENERAL_DH));
    robots.push(build(&GENERAL_DH.replace("\"standard\"", "\"modified\"")));
    for b in fenced_blocks(&docs()).into_iter().filter(|(i, _)| i == "toml") {
        robots.push(build(&b.1));
    }
    for robot in &robots {
        let text = toml_format::to_string(robot);
        let again = match toml_format::parse_str(&text, robot.source()).and_then(Robot::new) {
            Ok(r) => r,
            Err(e) => panic!("{}: written text does not parse: {e}\n{text}", robot.name()),
        };
        assert_eq!(again.name(), robot.name());
        assert_eq!(again.joint_names(), robot.joint_names());
        assert_eq!(again.dh().is_some(), robot.dh().is_some(), "{}: form kept", robot.name());
        if let (Some(a), Some(b)) = (again.dh(), robot.dh()) {
            assert_eq!(a.convention, b.convention);
        }
        for (a, b) in again.joints().iter().zip(robot.joints()) {
            assert_eq!(a.kind, b.kind);
            assert_eq!(a.limits.is_some(), b.limits.is_some());
        }
        let diff = dynamics_difference(robot, &again, 5);
        assert!(diff < DYN_TOL, "{}: round trip changed the dynamics by {diff:e}", robot.name());
        // a second round trip writes the same text, unless general rotations are involved
        // (rpy → matrix → rpy is not exact to the bit for angles off multiples of 90°)
        if !robot.name().starts_with("random-") {
            assert_eq!(toml_format::to_string(&again), text, "{}: writing is stable", robot.name());
        }
    }
}

#[test]
fn written_dh_form_restores_the_published_numbers() {
    let text = toml_format::to_string(&model::bundled("puma560").unwrap());
    assert!(text.contains("convention = \"standard\""));
    assert!(text.contains("angles = \"deg\""));
    assert!(text.contains("com = [-0.3638, 0.006, 0.2275]"), "{text}");
    assert!(text.contains("com = [-0.0203, -0.0141, 0.07]"), "{text}");
    assert!(text.contains("alpha = -90"));
    assert!(text.contains("limits = { lower = -45, upper = 225 }"));
}

// ---- malformed files -------------------------------------------------------------------

const GOOD_LINK: &str =
    "name = \"l1\"\ntype = \"revolute\"\nmass = 1.0\ncom = [0, 0, 0]\ninertia = { xx = 0.1, yy = 0.1, zz = 0.1 }\n";

/// A parse error's line and message.
fn parse_error(text: &str) -> (Option<usize>, String) {
    match toml_format::parse_str(text, "bad.toml") {
        Err(Error::Parse { file, line, message }) => {
            assert_eq!(file, "bad.toml");
            (line, message)
        }
        Err(e) => panic!("expected a parse error, got {e}"),
        Ok(_) => panic!("expected a parse error, the text parsed:\n{text}"),
    }
}

/// The error-level problems of a text that parses but does not validate.
fn validation_problems(text: &str) -> Vec<(String, String, String)> {
    let spec = toml_format::parse_str(text, "bad.toml").expect("parses");
    match Robot::new(spec) {
        Err(Error::InvalidModel { file, problems }) => {
            assert_eq!(file, "bad.toml");
            problems
                .into_iter()
                .filter(|p| p.severity == Severity::Error)
                .map(|p| (p.name, p.field, p.message))
                .collect()
        }
        Err(e) => panic!("expected InvalidModel, got {e}"),
        Ok(_) => panic!("expected InvalidModel, the model validated:\n{text}"),
    }
}

fn one_link(extra_top: &str, link: &str) -> String {
    format!("name = \"m\"\n{extra_top}[[link]]\n{link}")
}

#[test]
fn the_good_link_is_good() {
    // the malformed cases below are each one edit away from this model
    assert_eq!(build(&one_link("", GOOD_LINK)).dof(), 1);
}

#[test]
fn unknown_keys_are_named_with_their_line() {
    let (line, msg) = parse_error(&one_link("nmae = \"x\"\n", GOOD_LINK));
    assert_eq!(line, Some(2));
    assert!(msg.contains("unknown field `nmae`"), "{msg}");
    let (line, msg) = parse_error(&one_link("", &format!("{GOOD_LINK}alpah = 90\n")));
    assert_eq!(line, Some(8));
    assert!(msg.contains("unknown field `alpah`") && msg.contains("expected one of"), "{msg}");
    let (_, msg) = parse_error(&one_link("", &GOOD_LINK.replace("zz = 0.1", "zz = 0.1, ixy = 0")));
    assert!(msg.contains("unknown field `ixy`"), "{msg}");
}

#[test]
fn missing_mass_is_an_error() {
    let (line, msg) = parse_error(&one_link("", &GOOD_LINK.replace("mass = 1.0\n", "")));
    assert!(msg.contains("missing field `mass`"), "{msg}");
    assert!(line.is_some());
}

#[test]
fn com_of_wrong_length_names_link_and_field() {
    let (line, msg) = parse_error(&one_link("", &GOOD_LINK.replace("com = [0, 0, 0]", "com = [1, 2]")));
    assert_eq!(line, Some(6));
    assert_eq!(msg, "link 'l1', field 'com': expected 3 numbers [x, y, z], found 2");
    let (_, msg) = parse_error(&one_link("gravity = [0, -9.81]\n", GOOD_LINK));
    assert!(msg.contains("field 'gravity': expected 3 numbers"), "{msg}");
}

#[test]
fn wrong_types_are_errors() {
    let (line, msg) = parse_error(&one_link("", &GOOD_LINK.replace("com = [0, 0, 0]", "com = \"0 0 0\"")));
    assert_eq!(line, Some(6));
    assert!(msg.contains("invalid type: string \"0 0 0\", expected a sequence"), "{msg}");
    let (_, msg) = parse_error(&one_link("", &GOOD_LINK.replace("mass = 1.0", "mass = true")));
    assert!(msg.contains("expected a number") && msg.contains("mass = true"), "{msg}");
    let (_, msg) = parse_error(&one_link("", &GOOD_LINK.replace("mass = 1.0", "mass = \"1.0\"")));
    assert_eq!(msg, "link 'l1', field 'mass': \"1.0\" is a string, not a number: write it without the quotes");
}

#[test]
fn symbols_need_values_and_are_refused_where_numbers_must_be() {
    // the full behaviour of symbols is tested in tests/symbolic_model.rs
    let dh = "[dh]\nconvention = \"standard\"\n";
    let (line, msg) = parse_error(&one_link(dh, &format!("{GOOD_LINK}a = \"a2\"\n")));
    assert_eq!(line, Some(10));
    assert_eq!(
        msg,
        "symbol 'a2' has no value (used by link 'l1', field 'a'): give it a default in the [symbols] table (a2 = ...) or a value (--set a2=...)"
    );
    let with_default = one_link(&format!("[symbols]\na2 = 0.4\n{dh}"), &format!("{GOOD_LINK}a = \"a2\"\n"));
    assert_eq!(build(&with_default).dh().unwrap().rows[0].a, 0.4);
    let (_, msg) = parse_error(&one_link(dh, &format!("{GOOD_LINK}alpha = \"alpha1\"\n")));
    assert!(msg.starts_with("link 'l1', field 'alpha': angles cannot be symbols"), "{msg}");
    let (_, msg) = parse_error(&one_link("[symbols]\na2 = 0.4\n", GOOD_LINK));
    assert!(msg.contains("[symbols]: 'a2' is not used by any link"), "{msg}");
}

#[test]
fn mixing_dh_and_frames_is_an_error() {
    let dh = "[dh]\nconvention = \"standard\"\n";
    let (_, msg) = parse_error(&one_link(dh, &format!("{GOOD_LINK}axis = [0, 0, 1]\n")));
    assert!(msg.contains("link 'l1' has the frame field 'axis' but the file has a [dh] table"), "{msg}");
    let (line, msg) = parse_error(&one_link("", &format!("{GOOD_LINK}theta = 0.3\n")));
    assert_eq!(line, Some(8));
    assert!(msg.contains("link 'l1' has the DH field 'theta' but the file has no [dh] table"), "{msg}");
}

#[test]
fn unknown_words_are_errors() {
    let (line, msg) = parse_error(&one_link("", &GOOD_LINK.replace("\"revolute\"", "\"spherical\"")));
    assert_eq!(line, Some(4));
    assert_eq!(msg, "link 'l1': unknown joint type 'spherical': use \"revolute\" or \"prismatic\"");
    let (line, msg) = parse_error(&one_link("angles = \"grad\"\n", GOOD_LINK));
    assert_eq!(line, Some(2));
    assert!(msg.contains("unknown angle unit 'grad'"), "{msg}");
    let (_, msg) = parse_error(&one_link("units = \"mm\"\n", GOOD_LINK));
    assert!(msg.contains("units 'mm' are not supported") && msg.contains("SI"), "{msg}");
    let (_, msg) = parse_error(&one_link("[dh]\nconvention = \"khalil\"\n", GOOD_LINK));
    assert!(msg.contains("convention 'khalil' is unknown"), "{msg}");
}

#[test]
fn non_finite_geometry_is_a_parse_error() {
    let dh = "[dh]\nconvention = \"modified\"\n";
    let (_, msg) = parse_error(&one_link(dh, &format!("{GOOD_LINK}a = nan\n")));
    assert_eq!(msg, "link 'l1', field 'a': NaN is not a finite number");
    let (_, msg) = parse_error(&one_link("", &format!("{GOOD_LINK}origin = {{ xyz = [0, inf, 0] }}\n")));
    assert_eq!(msg, "link 'l1', field 'origin.xyz': inf is not a finite number");
}

#[test]
fn syntax_errors_and_empty_models_have_messages() {
    let (line, msg) = parse_error("name = \"m\"\n[[link]]\ncom = [0, 0\n");
    assert!(matches!(line, Some(3 | 4)), "{line:?}");
    assert!(!msg.is_empty());
    let (line, msg) = parse_error(&format!("[[link]]\n{GOOD_LINK}"));
    assert_eq!((line, msg.as_str()), (None, "the model has no name: add `name = \"...\"` at the top of the file"));
    let (line, msg) = parse_error("name = \"m\"\n");
    assert_eq!(line, None);
    assert!(msg.contains("no [[link]] table"), "{msg}");
}

#[test]
fn nan_mass_is_found_by_validation_naming_link_and_field() {
    let problems = validation_problems(&one_link("", &GOOD_LINK.replace("mass = 1.0", "mass = nan")));
    assert_eq!(problems.len(), 1, "{problems:?}");
    let (link, field, message) = &problems[0];
    assert_eq!((link.as_str(), field.as_str()), ("l1", "mass"));
    assert!(message.contains("not finite"), "{message}");
    let problems = validation_problems(&one_link("", &GOOD_LINK.replace("com = [0, 0, 0]", "com = [0, -inf, 0]")));
    assert_eq!((problems[0].0.as_str(), problems[0].1.as_str()), ("l1", "com"));
}

#[test]
fn negative_mass_non_psd_inertia_and_zero_axis_are_validation_errors() {
    let text = one_link("", &GOOD_LINK.replace("mass = 1.0", "mass = -2.0"));
    let problems = validation_problems(&text);
    assert!(
        problems.iter().any(|(l, f, m)| l == "l1" && f == "mass" && m.contains("must be positive")),
        "{problems:?}"
    );
    let text = one_link("", &GOOD_LINK.replace("zz = 0.1", "zz = 0.1, xy = 0.5"));
    let problems = validation_problems(&text);
    assert!(
        problems.iter().any(|(l, f, m)| l == "l1" && f == "inertia" && m.contains("not positive semidefinite")),
        "{problems:?}"
    );
    let text = one_link("", &format!("{GOOD_LINK}joint = \"j1\"\naxis = [0, 0, 0]\n"));
    let problems = validation_problems(&text);
    assert!(problems.iter().any(|(j, f, m)| j == "j1" && f == "axis" && m.contains("zero length")), "{problems:?}");
}

// ---------- hostile and broken input ----------

#[test]
fn control_characters_in_names_are_refused_by_field() {
    // escapes TOML allows in strings: C0, DEL, C1, in each kind of name
    for (escape, code) in
        [("\\u0000", "U+0000"), ("\\u001b[2J", "U+001B"), ("\\u007f", "U+007F"), ("\\u0085", "U+0085")]
    {
        let cases = [
            (one_link("", &GOOD_LINK.replace("\"l1\"", &format!("\"l{escape}\""))), 3, "field 'name': the link name"),
            (one_link("", &format!("joint = \"j{escape}\"\n{GOOD_LINK}")), 3, "field 'joint': the joint name"),
            (format!("name = \"m{escape}\"\n[[link]]\n{GOOD_LINK}"), 1, "the model name"),
            (one_link(&format!("base = \"b{escape}\"\n"), GOOD_LINK), 2, "the base link name"),
        ];
        for (text, line, field) in cases {
            let (got, message) = parse_error(&text);
            assert_eq!(got, Some(line), "{message}");
            assert!(message.contains(field) && message.contains(code), "{message}");
            assert!(!message.chars().any(char::is_control), "terminal-safe: {message:?}");
        }
    }
}

#[test]
fn raw_control_bytes_are_reported_at_their_line_and_column() {
    for c in ['\0', '\u{1b}', '\u{7f}'] {
        let text = one_link("", &GOOD_LINK.replace("\"l1\"", &format!("\"l{c}1\"")));
        let (line, message) = parse_error(&text);
        // `name = "l` is 9 characters: the byte is column 10 of line 3
        assert_eq!(line, Some(3), "{message}");
        assert!(message.starts_with("column 10: ") && message.contains(&format!("U+{:04X}", c as u32)), "{message}");
    }
}

#[test]
fn negative_velocity_and_effort_limits_are_refused() {
    for (limits, field) in [("velocity = -1", "limits.velocity"), ("effort = -0.5", "limits.effort")] {
        let text = one_link("", &format!("{GOOD_LINK}limits = {{ lower = -1, upper = 1, {limits} }}\n"));
        let (line, message) = parse_error(&text);
        assert_eq!(line, Some(8), "{message}");
        assert!(message.contains(&format!("link 'l1', field '{field}'")) && message.contains("negative"), "{message}");
    }
}

#[test]
fn dates_and_overflowing_numbers_are_named_as_such() {
    let text = one_link("", &GOOD_LINK.replace("mass = 1.0", "mass = 1979-05-27"));
    let (line, message) = parse_error(&text);
    assert_eq!(line, Some(5));
    assert!(message.starts_with("field 'mass': 1979-05-27 is a date, and a date is not a number"), "{message}");
    let text = one_link("", &GOOD_LINK.replace("xx = 0.1", "xx = 07:32:00"));
    let (_, message) = parse_error(&text);
    assert!(message.starts_with("field 'xx': 07:32:00 is a date"), "{message}");
    // the toml crate refuses 1e400 itself, and reads -2.5e309 as -inf
    for (written, start) in
        [("mass = 1e400", "field 'mass': 1e400"), ("mass = -2.5e309", "link 'l1', field 'mass': -2.5e309")]
    {
        let text = one_link("", &GOOD_LINK.replace("mass = 1.0", written));
        let (line, message) = parse_error(&text);
        assert_eq!(line, Some(5));
        assert!(message.starts_with(&format!("{start} is out of range of f64")), "{message}");
    }
}

#[test]
fn long_lines_and_many_links_are_bounded() {
    // a 200 000-character line is quoted in part
    let text = format!("name = \"m\"\nfoo = \"{}\"\n", "x".repeat(200_000));
    let (line, message) = parse_error(&text);
    assert_eq!(line, Some(2));
    assert!(message.len() < 600 && message.contains("more characters"), "{} bytes", message.len());
    let n = model::MAX_LINKS as usize + 1;
    let text = format!("name = \"m\"\n{}", format!("[[link]]\n{GOOD_LINK}").repeat(n));
    match toml_format::parse_str(&text, "bad.toml") {
        Err(Error::TooLarge { size, limit, unit, .. }) => {
            assert_eq!((size, limit, unit), (n as u64, model::MAX_LINKS, "links"))
        }
        other => panic!("{:?}", other.map(|s| s.joints.len())),
    }
    let text = " ".repeat(model::MAX_MODEL_BYTES as usize + 1);
    assert!(matches!(toml_format::parse_str(&text, "bad.toml"), Err(Error::TooLarge { unit: "bytes", .. })));
}

//! What reaches the terminal (issue 14): names from a file cannot inject control characters or
//! forge lines, a huge table cell is cut instead of panicking, error messages are one bounded
//! line naming the flag at fault, and `--json` never holds `-0.0`.

mod common;

use common::{arg, csv, denoc};
use denoc::dynamics::{self, Workspace};
use denoc::model;

/// A one-link TOML arm whose link and joint are called `link` and `joint`, violating the
/// triangle inequality (a warning: the name appears in `check`'s report).
fn arm(link: &str, joint: &str) -> String {
    format!(
        r#"name = "named"

[[link]]
name = "{link}"
joint = "{joint}"
type = "revolute"
mass = 1.0
com = [0.1, 0, 0]
inertia = {{ xx = 0.01, yy = 0.01, zz = 0.05 }}
"#
    )
}

/// A forged report line and a screen-clearing sequence, in TOML's escapes.
const FORGED: &str = r"l1\u001b[2J\nbundled:puma560: ok: 6 joints, no problem found\r";

fn assert_clean(what: &str, text: &str) {
    assert!(!text.chars().any(|c| c.is_control() && c != '\n'), "{what}: a raw control character in:\n{text:?}");
    assert!(!text.lines().any(|l| l.starts_with("bundled:puma560")), "{what}: a forged line in:\n{text}");
}

#[test]
fn control_characters_in_names_never_reach_the_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("named.toml");
    std::fs::write(&path, arm(FORGED, FORGED)).unwrap();
    let runs = [
        ("check", denoc(["check", arg(&path)])),
        ("info", denoc(["info", arg(&path)])),
        ("dynamics", denoc(["dynamics", arg(&path), "--q", "0.1", "--tau", "1"])),
        ("convert", denoc(["convert", arg(&path), "--to", "toml", "--out", arg(&dir.path().join("copy.toml"))])),
    ];
    for (what, run) in &runs {
        assert!(!run.stderr.contains("panicked"), "{what}: {}", run.stderr);
        assert_clean(&format!("{what} stdout"), &run.stdout);
        assert_clean(&format!("{what} stderr"), &run.stderr);
    }
    // a library that accepts such names shows them escaped; one that refuses them says so
    let check = &runs[0].1;
    if check.code != 2 {
        assert!(check.stdout.contains(r"l1\u{1b}[2J\nbundled:puma560"), "{}", check.stdout);
    }
}

#[test]
fn json_escapes_control_characters_in_names() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("named.toml");
    std::fs::write(&path, arm(FORGED, "j1")).unwrap();
    let run = denoc(["dynamics", arg(&path), "--q", "0.1", "--json"]);
    assert_clean("json", &run.stdout);
    assert_clean("json stderr", &run.stderr);
}

#[test]
fn a_file_name_with_control_characters_is_escaped() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a\u{1b}[31m\nbundled:puma560: ok.toml");
    std::fs::write(&path, arm("l1", "j1")).unwrap();
    for args in [vec!["check", arg(&path)], vec!["info", arg(&path)], vec!["dynamics", arg(&path), "--q", "1,2"]] {
        let run = denoc(&args);
        assert_clean(&format!("{args:?} stdout"), &run.stdout);
        assert_clean(&format!("{args:?} stderr"), &run.stderr);
    }
    let missing = denoc(["info", "no\u{1b}[2J\nsuch"]).expect_code(2);
    assert_eq!(missing.stderr.lines().count(), 1, "{}", missing.stderr);
    assert!(missing.stderr.contains(r"no\u{1b}[2J\nsuch"), "{}", missing.stderr);
}

#[test]
fn a_name_of_70000_characters_is_cut_in_tables_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.toml");
    let long = "n".repeat(70_000);
    std::fs::write(&path, arm(&long, &format!("j{long}"))).unwrap();
    let out = dir.path().join("copy.toml");
    for args in [
        vec!["info", arg(&path)],
        vec!["dynamics", arg(&path), "--q", "0.1", "--qdd", "1"],
        vec!["convert", arg(&path), "--to", "toml", "--out", arg(&out)],
    ] {
        let run = denoc(&args).expect_code(0);
        assert!(!run.stdout.contains(&long), "{args:?}: the whole name is not printed in a table");
        assert!(run.stdout.contains("more characters)") || args[0] == "convert", "{args:?}: {}", head(&run.stdout));
    }
    // the file written keeps the whole name
    assert!(std::fs::read_to_string(&out).unwrap().contains(&long));
}

#[test]
fn library_errors_name_the_flag_and_stay_one_bounded_line() {
    let run = denoc(["dynamics", "planar-2r", "--q", "0,0", "--qdd", "1,2,3"]).expect_code(2);
    assert!(run.stderr.contains("--qdd") && run.stderr.contains("expected 2"), "{}", run.stderr);
    // an unknown model named by 100 000 characters: the message quotes a bounded part
    let name = "x".repeat(100_000);
    let run = denoc(["info", name.as_str()]).expect_code(2);
    assert_eq!(run.stderr.lines().count(), 1, "one line");
    assert!(run.stderr.len() < 2_500, "{} bytes of message", run.stderr.len());
    assert!(run.stderr.contains("more characters)"), "{}", head(&run.stderr));
}

#[test]
fn a_model_with_hundreds_of_errors_is_refused_in_a_bounded_message() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("heavy.toml");
    let mut text = String::from("name = \"many\"\n");
    for i in 0..300 {
        text += &format!(
            "\n[[link]]\nname = \"l{i}\"\njoint = \"j{i}\"\ntype = \"revolute\"\nmass = -1.0\ncom = [0, 0, 0]\n\
             inertia = {{ xx = 0.01, yy = 0.01, zz = 0.01 }}\n"
        );
    }
    std::fs::write(&path, text).unwrap();
    let run = denoc(["dynamics", arg(&path), "--q", "0"]).expect_code(2);
    let lines = run.stderr.lines().count();
    assert!((2..=60).contains(&lines), "{lines} lines:\n{}", run.stderr);
    assert!(run.stderr.contains("more problem(s)") || lines < 50, "{}", run.stderr);
    // check lists them all on stdout
    let check = denoc(["check", arg(&path)]).expect_code(1);
    assert!(check.stdout.lines().filter(|l| l.starts_with("error: ")).count() >= 300);
}

/// Whether a JSON text (of numbers and plain names) holds a number token equal to zero with a
/// minus sign.
fn has_negative_zero(json: &str) -> bool {
    json.split(|c: char| ",:[]{} \n".contains(c)).any(|t| t.starts_with('-') && t.parse::<f64>() == Ok(0.0))
}

/// The first 200 characters, for a failure message.
fn head(text: &str) -> String {
    text.chars().take(200).collect()
}

/// A state of PUMA 560 at which the library's own results hold a negative zero.
fn puma_state_with_negative_zero() -> (Vec<f64>, Vec<f64>) {
    let robot = model::load("puma560", &Default::default()).unwrap();
    let mut ws = Workspace::new(&robot);
    let negative_zero = |v: &[f64]| v.iter().any(|x| *x == 0.0 && x.is_sign_negative());
    for q in [vec![0.0; 6], vec![0.0, 1.0, -1.0, 0.0, 0.5, 0.0], vec![-0.0, -0.5, 0.0, -0.0, -1.0, -0.0]] {
        let qdd = vec![0.0, -1.0, 0.0, -0.0, 0.0, -1.0];
        let gim = dynamics::gim(&robot, &mut ws, &q).unwrap().to_rows();
        let g = dynamics::gravity(&robot, &mut ws, &q).unwrap().to_vec();
        let tau = dynamics::inverse_dynamics(&robot, &mut ws, &q, &[0.0; 6], &qdd).unwrap().to_vec();
        if gim.iter().any(|r| negative_zero(r)) || negative_zero(&g) || negative_zero(&tau) {
            return (q, qdd);
        }
    }
    panic!("test setup: no state with a negative zero found");
}

#[test]
fn json_output_holds_no_negative_zero() {
    assert!(has_negative_zero("[1.5,-0.0]") && !has_negative_zero("[-0.05,0.0]"));
    let (q, qdd) = puma_state_with_negative_zero();
    let j = denoc(["dynamics", "puma560", &format!("--q={}", csv(&q)), &format!("--qdd={}", csv(&qdd)), "--json"])
        .expect_code(0);
    assert!(!has_negative_zero(&j.stdout), "{}", j.stdout);
    j.json();
}

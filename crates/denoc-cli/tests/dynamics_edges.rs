//! `denoc dynamics` at the edges (issue 14): a singular GIM loses only forward dynamics, a
//! result that overflowed is an error naming the quantity and the input, `--qdd` needs no
//! `--qd`, and `--quiet` silences the warnings.

mod common;

use common::{arg, denoc};
use denoc::dynamics::{self, Workspace};
use denoc::model;

/// A one-link arm whose mass is a point on its own joint axis: I(q) = 0 at every q.
const POINT_ON_AXIS: &str = r#"name = "point"

[[link]]
name = "l1"
joint = "j1"
type = "revolute"
mass = 1.0
com = [0, 0, 0]
inertia = { xx = 0, yy = 0, zz = 0 }
"#;

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_singular_gim_gives_everything_but_forward_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(&dir, "point.toml", POINT_ON_AXIS);
    let run = denoc(["dynamics", arg(&path), "--q", "0.3", "--qdd", "2", "--tau", "1", "--json"]).expect_code(0);
    let j = run.json();
    assert!(j["forward"].is_null(), "{j}");
    assert_eq!(j["gim"], serde_json::json!([[0.0]]));
    assert_eq!(j["inverse"].as_array().map(Vec::len), Some(1), "{j}");
    assert_eq!(j["gravity"].as_array().map(Vec::len), Some(1), "{j}");
    assert!(
        run.stderr.contains("warning: forward dynamics undefined: the GIM is singular at this q (pivot"),
        "{}",
        run.stderr
    );
    let text = denoc(["dynamics", arg(&path), "--q", "0.3", "--tau", "1"]).expect_code(0);
    assert!(text.stdout.contains("Generalized inertia matrix") && text.stdout.contains("GIM is singular"));
    let quiet = denoc(["dynamics", arg(&path), "--q", "0.3", "--tau", "1", "--quiet"]).expect_code(0);
    assert!(quiet.stderr.is_empty(), "{}", quiet.stderr);
}

/// A revolute joint about z carrying a prismatic joint along x: link 2's mass centre lies
/// at distance q2 from the first axis, so I₁₁ grows as m₂ q2².
const RP: &str = r#"name = "rp"

[[link]]
name = "arm"
joint = "turn"
type = "revolute"
mass = MASS
com = [0.1, 0, 0]
inertia = { xx = 0.01, yy = 0.01, zz = 0.01 }

[[link]]
name = "slider"
joint = "slide"
type = "prismatic"
axis = [1, 0, 0]
mass = 1.0
com = [0, 0, 0]
inertia = { xx = 0.01, yy = 0.01, zz = 0.01 }
"#;

#[test]
fn results_that_overflow_are_errors_naming_the_quantity_and_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let rp = write(&dir, "rp.toml", &RP.replace("MASS", "1.0"));
    let heavy = write(&dir, "heavy.toml", &RP.replace("MASS", "1e308").replace("[0.1, 0, 0]", "[10, 0, 0]"));
    // an arm whose numbers overflow is refused when it is loaded, naming link and field
    let run = denoc(["dynamics", arg(&heavy), "--q", "0,0"]).expect_code(2);
    assert!(run.stdout.is_empty() && run.stderr.contains("link 'arm', field mass"), "{}", run.stderr);
    let cases: [(&std::path::Path, &[&str], &[&str]); 4] = [
        (&rp, &["--q", "0,1e160"], &["generalized inertia matrix", "--q (largest: 1e160 at joint 2)"]),
        (&rp, &["--q", "0,1", "--qd", "1e200,1e200", "--qdd", "0,0"], &["inverse dynamics", "--qd (largest: 1e200"]),
        (&rp, &["--q", "0,1", "--qd", "1e200,1e200", "--tau", "0,0"], &["forward dynamics", "--qd (largest: 1e200"]),
        (&rp, &["--q", "0,0", "--tau", "1e308,-1e308"], &["forward dynamics", "--tau (largest"]),
    ];
    for (path, extra, says) in cases {
        for json in [false, true] {
            let mut args = vec!["dynamics", arg(path)];
            args.extend_from_slice(extra);
            if json {
                args.push("--json");
            }
            let run = denoc(&args).expect_code(2);
            assert!(run.stdout.is_empty(), "{args:?}: nothing printed: {}", run.stdout);
            assert!(run.stderr.starts_with("error: ") && run.stderr.contains("not finite"), "{args:?}: {}", run.stderr);
            for word in says {
                assert!(run.stderr.contains(word), "{args:?}: '{word}' not in {}", run.stderr);
            }
        }
    }
    // the same arm at a physical size computes
    denoc(["dynamics", arg(&rp), "--q", "0,1", "--qd", "1,1", "--qdd", "0,0", "--tau", "1,1", "--json"]).expect_code(0);
}

#[test]
fn inverse_dynamics_without_rates_uses_zero_rates() {
    let robot = model::load("saha2006-fig3", &Default::default()).unwrap();
    let (q, qdd) = ([0.3, -0.2, 0.5], [1.0, -2.0, 0.5]);
    let j = denoc(["dynamics", "saha2006-fig3", "--q", "0.3,-0.2,0.5", "--qdd", "1,-2,0.5", "--json"])
        .expect_code(0)
        .json();
    let mut ws = Workspace::new(&robot);
    let want = dynamics::inverse_dynamics(&robot, &mut ws, &q, &[0.0; 3], &qdd).unwrap().to_vec();
    let got: Vec<f64> = j["inverse"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() <= 1e-12 * w.abs().max(1.0), "{got:?} vs {want:?}");
    }
    assert!(denoc(["dynamics", "--help"]).expect_code(0).stdout.contains("zero rates"));
}

#[test]
fn quiet_silences_the_model_warnings_of_every_command() {
    // PUMA 560's link 3 violates the triangle inequality: a warning on every load
    let loud = denoc(["dynamics", "puma560", "--q", "0,0,0,0,0,0"]).expect_code(0);
    assert!(loud.stderr.contains("warning: ") && loud.stderr.contains("triangle inequality"), "{}", loud.stderr);
    for args in [
        vec!["--quiet", "dynamics", "puma560", "--q", "0,0,0,0,0,0"],
        vec!["dynamics", "puma560", "--q", "0,0,0,0,0,0", "-q"],
        vec!["-q", "info", "puma560"],
        vec!["-q", "convert", "puma560", "--to", "urdf"],
    ] {
        let run = denoc(&args).expect_code(0);
        assert!(run.stderr.is_empty(), "{args:?}: {}", run.stderr);
        assert!(!run.stdout.is_empty());
    }
    // errors are still printed
    let run = denoc(["-q", "dynamics", "puma560", "--q", "0"]).expect_code(2);
    assert!(run.stderr.starts_with("error: ") && run.stderr.contains("--q"), "{}", run.stderr);
}

//! `denoc analyze` on the real binary: numeric and symbolic modes, `--json` keys, `--latex`,
//! `--set`, exit codes.

mod common;

use common::denoc;
use serde_json::Value;

/// The element (row, col), 1-based, of an `analyze --json` object.
fn element(j: &Value, row: u64, col: u64) -> &Value {
    j["elements"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["row"].as_u64() == Some(row) && e["col"].as_u64() == Some(col))
        .unwrap_or_else(|| panic!("no element ({row}, {col})"))
}

#[test]
fn numeric_fig3_json_has_the_design_keys_and_zero_i21_i31() {
    let j = denoc(["analyze", "saha2006-fig3", "--json"]).expect_code(0).json();
    assert_eq!(j["dof"], 3);
    assert_eq!(j["elements"].as_array().unwrap().len(), 6);
    for key in ["row", "col", "class", "depends_on", "amplitude", "expression", "conditions"] {
        assert!(element(&j, 1, 1).get(key).is_some(), "missing element key {key}");
    }
    assert_eq!(element(&j, 2, 1)["class"], "zero");
    assert_eq!(element(&j, 3, 1)["class"], "zero");
    assert_eq!(element(&j, 3, 3)["class"], "constant");
    assert_eq!(element(&j, 3, 2)["class"], "varying");
    assert_eq!(element(&j, 3, 2)["depends_on"], serde_json::json!([3]));
    assert!(element(&j, 3, 2)["amplitude"].as_f64().unwrap() > 0.0);
    assert_eq!(j["coriolis_vanishes"], false);
    assert_eq!(j["gravity_vanishes"], false);
}

#[test]
fn numeric_text_report() {
    let run = denoc(["analyze", "saha2006-fig3"]).expect_code(0);
    assert!(run.stdout.contains("numeric analysis of the GIM"), "{}", run.stdout);
    assert!(run.stdout.contains("i21: zero"), "{}", run.stdout);
    assert!(run.stdout.contains("i32: varying in q3"), "{}", run.stdout);
}

#[test]
fn symbolic_fig3_prints_the_designer_conditions() {
    let run = denoc(["analyze", "saha2006-fig3-symbolic", "--symbolic"]).expect_code(0);
    let out = &run.stdout;
    assert!(out.contains("i32: constant ⇔ d3x = 0 and d3y = 0 (a2, m3 ≠ 0)"), "{out}");
    assert!(out.contains("i33: constant\n"), "{out}");
    assert!(out.contains("i31: varying in q2, q3"), "{out}");
    assert!(out.contains("constant diagonal GIM ⇔ never"), "{out}");
    // with the paper's geometry
    let mut args: Vec<String> = ["analyze", "saha2006-fig3-symbolic", "--symbolic"].map(String::from).to_vec();
    for s in ["a1", "d2y", "d2z", "d3y", "d3z", "I2xy", "I2xz", "I2yz", "I3xy", "I3xz", "I3yz"] {
        args.extend(["--set".to_string(), format!("{s}=0")]);
    }
    let out = denoc(&args).expect_code(0).stdout;
    assert!(out.contains("i21: zero") && out.contains("i31: zero"), "{out}");
    assert!(
        out.contains("constant GIM ⇔ d3x = 0 and a2^2*m3 + m2*d2x^2 + I2yy = I2xx and I3xx = I3yy (a2, m3 ≠ 0)"),
        "{out}"
    );
}

#[test]
fn symbolic_json_per_design_section_7() {
    let j = denoc(["analyze", "saha2006-fig3-symbolic", "--symbolic", "--json"]).expect_code(0).json();
    assert_eq!(j["dof"], 3);
    assert_eq!(j["route"], "symbolic");
    let i32 = element(&j, 3, 2);
    assert_eq!(i32["class"], "varying");
    assert_eq!(i32["depends_on"], serde_json::json!([3]));
    assert!(i32["amplitude"].is_null());
    assert_eq!(i32["expression"], "m3*(a2*d3x*C3 - a2*d3y*S3 + d3x^2 + d3y^2) + I3zz");
    assert_eq!(i32["conditions"], serde_json::json!(["d3x = 0", "d3y = 0"]));
    assert_eq!(element(&j, 3, 3)["class"], "constant");
    assert!(j["coriolis_vanishes"].is_boolean() && j["gravity_vanishes"].is_boolean());
}

#[test]
fn latex_is_an_align_block() {
    let out = denoc(["analyze", "saha2006-fig3-symbolic", "--symbolic", "--latex"]).expect_code(0).stdout;
    assert!(out.starts_with("\\begin{align*}\n") && out.ends_with("\\end{align*}\n"), "{out}");
    assert!(out.contains(r"i_{33} &= "), "{out}");
}

#[test]
fn a_model_without_symbols_gets_symbolic_inertial_parameters() {
    let out = denoc(["analyze", "planar-2r", "--symbolic"]).expect_code(0).stdout;
    assert!(out.contains("in 20 parameters"), "{out}");
    assert!(out.contains("i21: constant ⇔ d2x = 0 and d2y = 0 (m2 ≠ 0)"), "{out}");
    let out = denoc(["analyze", "planar-2r", "--symbolic", "--set", "d2y=0"]).expect_code(0).stdout;
    assert!(out.contains("i21: constant ⇔ d2x = 0 (m2 ≠ 0)"), "{out}");
}

#[test]
fn bad_input_exits_2() {
    let run = denoc(["analyze", "no-such-arm"]).expect_code(2);
    assert!(run.stderr.contains("error:"), "{}", run.stderr);
    let run = denoc(["analyze", "saha2006-fig3-symbolic", "--symbolic", "--set", "a9=1"]).expect_code(2);
    assert!(run.stderr.contains("'a9'") && run.stderr.contains("symbol"), "{}", run.stderr);
    denoc(["analyze", "saha2006-fig3-symbolic", "--set", "a2"]).expect_code(2);
    denoc(["analyze", "saha2006-fig3", "--json", "--latex"]).expect_code(2);
    let run = denoc(["analyze", "saha2006-fig3", "--set", "a2=0.4"]).expect_code(2);
    assert!(run.stderr.contains("no symbols"), "{}", run.stderr);
    let run = denoc(["analyze", "saha2006-fig3-symbolic", "--set", "m3=0"]).expect_code(2);
    assert!(run.stderr.contains("error"), "{}", run.stderr);
    denoc(["analyze", "saha2006-fig3-symbolic", "--symbolic", "--set", "m3=0"]).expect_code(2);
}

#[test]
fn numeric_run_on_a_symbolic_model_uses_its_defaults_and_set_values() {
    let j = denoc(["analyze", "saha2006-fig3-symbolic", "--json", "--set", "d3x=0"]).expect_code(0).json();
    assert_eq!(element(&j, 3, 2)["class"], "constant");
    assert_eq!(element(&j, 2, 2)["class"], "constant");
}

#[test]
fn symbolic_route_past_the_memory_limit_exits_2_naming_the_size_and_the_flag() {
    let run = denoc(["analyze", "puma560", "--symbolic", "--max-memory", "1M"]).expect_code(2);
    assert!(run.stderr.contains("bytes is more than the limit of 1048576 bytes"), "{}", run.stderr);
    assert!(run.stderr.contains("--max-memory"), "{}", run.stderr);
    assert!(run.stdout.is_empty(), "{}", run.stdout);
    // a limit that fits: the same analysis runs
    denoc(["analyze", "planar-2r", "--symbolic", "--max-memory", "512M"]).expect_code(0);
    for bad in ["12X", "0", "-1G", "lots"] {
        let run = denoc(["analyze", "planar-2r", "--symbolic", "--max-memory", bad]).expect_code(2);
        assert!(run.stderr.contains("--max-memory"), "{bad}: {}", run.stderr);
    }
}

#[test]
fn arm_whose_dynamics_overflow_exits_2_naming_link_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("heavy.toml");
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../denoc/models/saha2006-fig3.toml")).unwrap();
    assert!(text.contains("mass = 0.7252"));
    std::fs::write(&path, text.replace("mass = 0.7252", "mass = 1e308")).unwrap();
    let run = denoc(["analyze", path.to_str().unwrap()]).expect_code(2);
    // refused when the model is loaded (validation), before any analysis
    assert!(run.stderr.contains("field mass") && run.stderr.contains("beyond the 1e100"), "{}", run.stderr);
    assert!(!run.stdout.contains("zero"), "{}", run.stdout);
}

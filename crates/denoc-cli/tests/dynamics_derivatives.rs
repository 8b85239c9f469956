//! `denoc dynamics --derivatives`: the JSON keys hold the library's derivatives, the text
//! output prints them as tables, and keys whose inputs are missing are `null`.

mod common;

use common::denoc;
use denoc::dynamics::{self, DerivativeWorkspace};
use denoc::model;
use serde_json::Value;

fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect()
}

#[test]
fn derivatives_flag_adds_the_five_matrices() {
    let (q, qd, qdd, tau) =
        ([0.3, -0.5, 0.1, 0.4], [0.5, 1.0, -0.2, 0.3], [1.0, -2.0, 0.5, 0.0], [2.0, -1.0, 3.0, 0.5]);
    let list = |v: &[f64]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
    let (sq, sqd, sqdd, stau) = (list(&q), list(&qd), list(&qdd), list(&tau));
    let args = ["dynamics", "scara", "--q", &sq, "--qd", &sqd, "--qdd", &sqdd, "--tau", &stau, "--derivatives"];
    let json: Value = serde_json::from_str(&denoc(args.iter().chain(&["--json"])).expect_code(0).stdout).unwrap();
    let robot = model::bundled("scara").unwrap();
    let mut ws = DerivativeWorkspace::new(&robot);
    let (dq, dqd) = dynamics::inverse_derivatives(&robot, &mut ws, &q, &qd, &qdd).unwrap();
    assert_eq!(rows(&json["dtau_dq"]), dq.to_rows());
    assert_eq!(rows(&json["dtau_dqd"]), dqd.to_rows());
    let (_, dq, dqd, minv) = dynamics::forward_derivatives(&robot, &mut ws, &q, &qd, &tau).unwrap();
    assert_eq!(rows(&json["dqdd_dq"]), dq.to_rows());
    assert_eq!(rows(&json["dqdd_dqd"]), dqd.to_rows());
    assert_eq!(rows(&json["minv"]), minv.to_rows());

    let text = denoc(args).expect_code(0).stdout;
    for title in ["∂τ/∂q\n", "∂τ/∂q̇\n", "∂q̈/∂q\n", "∂q̈/∂q̇\n", "M⁻¹(q) = ∂q̈/∂τ\n"] {
        assert!(text.contains(title), "missing {title:?} in\n{text}");
    }
}

#[test]
fn derivatives_without_their_inputs_are_null_and_absent_without_the_flag() {
    let json: Value = serde_json::from_str(
        &denoc(["dynamics", "planar-2r", "--q", "0.3,-0.8", "--derivatives", "--json"]).expect_code(0).stdout,
    )
    .unwrap();
    for key in ["dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd"] {
        assert!(json[key].is_null(), "{key}: {}", json[key]);
    }
    assert_eq!(rows(&json["minv"]).len(), 2);
    let text = denoc(["dynamics", "planar-2r", "--q", "0.3,-0.8", "--derivatives"]).expect_code(0).stdout;
    assert!(text.contains("∂τ/∂q: (needs --qdd)") && text.contains("∂q̈/∂q̇: (needs --tau)"), "{text}");
    let plain: Value =
        serde_json::from_str(&denoc(["dynamics", "planar-2r", "--q", "0.3,-0.8", "--json"]).expect_code(0).stdout)
            .unwrap();
    assert!(plain.get("minv").is_none() && plain.get("dtau_dq").is_none());
}

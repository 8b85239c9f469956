//! `denoc simplify --envelope geometry` on the real binary: envelopes from a URDF's
//! collision boxes (a per-link `--envelope` winning), the warning of a mesh that is not
//! found (silenced by `-q`), and the refusal of a model without geometry (exit 2).

mod common;

use common::{arg, denoc};

/// A planar 2R arm (z axes, 1 m apart) whose links are boxes: link 1 from x = −0.2 to 1.2,
/// link 2 from −0.6 to 1.0 (room behind joint 2 for a counterweight), and on link 2 a mesh
/// that is not there.
fn boxed_arm(dir: &std::path::Path) -> std::path::PathBuf {
    let link = |name: &str, mass: f64, com: f64, centre: f64, length: f64, extra: &str| {
        format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"{com} 0 0\"/><mass value=\"{mass}\"/>\
             <inertia ixx=\"0.001\" iyy=\"0.05\" izz=\"0.05\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\
             <collision><origin xyz=\"{centre} 0 0\"/><geometry><box size=\"{length} 0.4 0.4\"/></geometry></collision>\
             {extra}</link>"
        )
    };
    let joint = |name: &str, parent: &str, child: &str, x: f64| {
        format!(
            "<joint name=\"{name}\" type=\"continuous\"><parent link=\"{parent}\"/><child link=\"{child}\"/>\
             <origin xyz=\"{x} 0 0\"/><axis xyz=\"0 0 1\"/></joint>"
        )
    };
    let missing = "<collision><geometry><mesh filename=\"meshes/gone.stl\"/></geometry></collision>";
    let urdf = format!(
        "<robot name=\"boxed\"><link name=\"base\"/>{}{}{}{}</robot>",
        joint("j1", "base", "l1", 0.0),
        link("l1", 2.0, 0.5, 0.5, 1.4, ""),
        joint("j2", "l1", "l2", 1.0),
        link("l2", 1.5, 0.4, 0.2, 1.6, missing),
    );
    let path = dir.join("boxed.urdf");
    std::fs::write(&path, urdf).unwrap();
    path
}

#[test]
fn envelopes_come_from_the_collision_boxes_and_a_given_one_wins() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = boxed_arm(dir.path());
    let run =
        denoc(["simplify", arg(&urdf), "--target", "constant", "--envelope", "geometry", "--json"]).expect_code(0);
    let j = run.json();
    let near = |v: &serde_json::Value, x: [f64; 3]| (0..3).all(|i| (v[i].as_f64().unwrap() - x[i]).abs() < 1e-15);
    let e = &j["envelopes"][0];
    assert!(e["kind"] == "box" && e.get("rotation").is_none(), "{e}");
    assert!(near(&e["min"], [-0.2, -0.2, -0.2]) && near(&e["max"], [1.2, 0.2, 0.2]), "{e}");
    assert_eq!(j["envelopes"][1]["kind"], "box");
    let sources = j["envelope_sources"].as_array().unwrap();
    assert_eq!(sources[1]["from"], "the collision box of 'l2'");
    let warning = sources[1]["warnings"][0].as_str().unwrap();
    assert!(warning.starts_with("link 2 ('l2'): collision mesh 'meshes/gone.stl' of 'l2' not read"), "{warning}");
    // the warning on stderr, once, unless -q
    assert_eq!(
        run.stderr.matches("warning: link 2 ('l2'): collision mesh 'meshes/gone.stl'").count(),
        1,
        "{}",
        run.stderr
    );
    // every part inside its box (blocks: every corner)
    for p in j["parts"].as_array().unwrap() {
        let e = &j["envelopes"][p["link"].as_u64().unwrap() as usize - 1];
        let half: Vec<f64> = p["size"].as_array().unwrap().iter().map(|x| 0.5 * x.as_f64().unwrap()).collect();
        let reach = half.iter().map(|h| h * h).sum::<f64>().sqrt();
        for i in 0..3 {
            let c = p["position"][i].as_f64().unwrap();
            // a sphere around the block holds its corners: inside the box means inside the envelope
            assert!(
                c - reach >= e["min"][i].as_f64().unwrap() - 1e-9 && c + reach <= e["max"][i].as_f64().unwrap() + 1e-9,
                "{p}"
            );
        }
    }
    assert!(!j["parts"].as_array().unwrap().is_empty());
    let text = denoc(["-q", "simplify", arg(&urdf), "--target", "constant", "--envelope", "geometry"]).expect_code(0);
    assert!(text.stderr.is_empty(), "{}", text.stderr);
    assert!(text.stdout.contains("link 2: box from (-0.6000, -0.2000, -0.2000) to (1.0000, 0.2000, 0.2000) m\n    from the collision box of 'l2'"), "{}", text.stdout);
    // a given envelope wins over the geometry, in either order
    for order in [["geometry", "1:capsule,0.3"], ["1:capsule,0.3", "geometry"]] {
        let j = denoc([
            "simplify",
            arg(&urdf),
            "--target",
            "constant",
            "--envelope",
            order[0],
            "--envelope",
            order[1],
            "--json",
        ])
        .expect_code(0)
        .json();
        assert_eq!(j["envelopes"][0]["kind"], "capsule");
        assert!(j["envelope_sources"][0]["from"].as_str().unwrap().starts_with("given for the link"));
    }
}

#[test]
fn a_model_without_geometry_or_a_misspelt_source_exits_2() {
    let run = denoc(["simplify", "saha2006-fig3", "--target", "constant", "--envelope", "geometry"]).expect_code(2);
    assert!(
        run.stderr.contains(
            "--envelope = geometry: model 'saha2006-fig3' (bundled:saha2006-fig3) has no collision or visual geometry"
        ),
        "{}",
        run.stderr
    );
    assert!(run.stdout.is_empty());
    let run = denoc(["simplify", "planar-2r", "--target", "constant", "--envelope", "geometri"]).expect_code(2);
    assert!(run.stderr.contains("write geometry"), "{}", run.stderr);
}

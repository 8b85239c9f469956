//! Every bundled model builds with its expected joints; identities and closed forms on them
//! (the paper's Fig. 3 arm with the corrected GIM expressions, the PUMA 560 gravity load by
//! hand, the SCARA's prismatic joint).

use denoc::dynamics::{self, Workspace};
use denoc::model::{self, Severity};
use denoc::spatial::JointKind::{self, Prismatic as P, Revolute as R};
use denoc::Robot;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Closed form against the kernels (values of order 1).
const TOL: f64 = 1e-12;
/// Gravity of every bundled model (m/s²).
const G0: f64 = 9.81;

fn random_q(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.gen_range(-3.0..3.0)).collect()
}

fn gim(robot: &Robot, q: &[f64]) -> nalgebra::DMatrix<f64> {
    let mut ws = Workspace::new(robot);
    dynamics::gim(robot, &mut ws, q).unwrap().to_dmatrix()
}

fn gravity(robot: &Robot, q: &[f64]) -> Vec<f64> {
    let mut ws = Workspace::new(robot);
    dynamics::gravity(robot, &mut ws, q).unwrap().to_vec()
}

#[test]
fn every_bundled_model_builds_with_its_joints() {
    let expected: &[(&str, &[JointKind])] = &[
        ("planar-2r", &[R, R]),
        ("planar-3r", &[R, R, R]),
        ("saha2006-fig3", &[R, R, R]),
        ("saha2006-fig3-symbolic", &[R, R, R]),
        ("puma560", &[R; 6]),
        ("stanford", &[R, R, P, R, R, R]),
        ("scara", &[R, R, P, R]),
        ("ur5", &[R; 6]),
        ("panda", &[R; 7]),
        ("iiwa", &[R; 7]),
    ];
    let names: Vec<&str> = expected.iter().map(|(n, _)| *n).collect();
    assert_eq!(model::samples::names(), names.as_slice(), "names() lists every bundled model");
    for (name, kinds) in expected {
        let robot = model::bundled(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(robot.dof(), kinds.len(), "{name}");
        let found: Vec<JointKind> = robot.joints().iter().map(|j| j.kind).collect();
        assert_eq!(found.as_slice(), *kinds, "{name}");
        assert_eq!(robot.source(), format!("bundled:{name}"));
        assert!(robot.total_mass() > 0.0);
        // load() finds bundled models by name too
        assert_eq!(model::load(name, &Default::default()).unwrap().dof(), kinds.len());
    }
    assert!(matches!(model::bundled("no-such-arm"), Err(denoc::Error::UnknownModel { .. })));
}

#[test]
fn published_inertias_that_break_the_triangle_inequality_are_warnings() {
    // PUMA 560 link 3 (0.066, 0.086, 0.0125) and Stanford link 5 (0.003, 0.0004, 0), as published
    for (name, link) in [("puma560", "link3"), ("stanford", "link5")] {
        let robot = model::bundled(name).unwrap();
        let w: Vec<_> = robot.warnings().iter().map(|p| (p.severity, p.name.as_str(), p.field.as_str())).collect();
        assert_eq!(w, vec![(Severity::Warning, link, "inertia")], "{name}");
    }
    for name in ["saha2006-fig3", "scara", "planar-2r", "planar-3r"] {
        assert!(model::bundled(name).unwrap().warnings().is_empty(), "{name}");
    }
}

#[test]
fn gim_is_symmetric_positive_definite_and_never_depends_on_q1() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for name in model::samples::names() {
        let robot = model::bundled(name).unwrap();
        for _ in 0..5 {
            let q = random_q(&mut rng, robot.dof());
            let m = gim(&robot, &q);
            let scale = m.amax();
            assert!((&m - m.transpose()).amax() <= TOL * scale, "{name}: symmetric");
            assert!(m.clone().cholesky().is_some(), "{name}: positive definite at {q:?}");
            let mut q_turned = q.clone();
            q_turned[0] += rng.gen_range(-2.0..2.0);
            let diff = (&m - gim(&robot, &q_turned)).amax();
            assert!(diff <= TOL * scale, "{name}: M depends on q1 ({diff:e})");
        }
    }
}

// ---- the paper's Fig. 3 arm -------------------------------------------------------------

/// The parameters written in crates/denoc/models/saha2006-fig3.toml (DH frame i = distal frame of link i).
struct Fig3 {
    a2: f64,
    d2: f64,
    d3: f64,
    m2: f64,
    m3: f64,
    i1yy: f64,
    i2: [f64; 3],
    i3: [f64; 3],
}

const FIG3: Fig3 = Fig3 {
    a2: 0.5,
    d2: 0.25,
    d3: 0.2,
    m2: 0.7252,
    m3: 0.4029,
    i1yy: 0.004558,
    i2: [0.0005907, 0.0154, 0.0154],
    i3: [0.0002279, 0.005486, 0.005486],
};

#[test]
fn fig3_model_holds_the_parameters_of_the_closed_forms() {
    let spec = model::bundled_spec("saha2006-fig3").unwrap();
    let dh = spec.dh.as_ref().unwrap();
    assert_eq!(dh.convention, model::DhConvention::Standard);
    let alpha: Vec<f64> = dh.rows.iter().map(|r| r.alpha.to_degrees()).collect();
    assert!((alpha[0] - 90.0).abs() < 1e-12 && alpha[1] == 0.0 && alpha[2] == 0.0);
    assert_eq!([dh.rows[0].a, dh.rows[1].a, dh.rows[2].a], [0.0, FIG3.a2, 0.4]);
    assert_eq!([dh.rows[1].d, dh.rows[2].d], [0.0, 0.0], "b2 = b3 = 0");
    let robot = model::bundled("saha2006-fig3").unwrap();
    let l = robot.links();
    assert_eq!([l[1].inertial.mass, l[2].inertial.mass], [FIG3.m2, FIG3.m3]);
    // compiled link frames sit on the proximal joint axis: the mass centres are at d_i along x
    assert_eq!(l[1].inertial.com.to_array(), [FIG3.d2, 0.0, 0.0]);
    assert_eq!(l[2].inertial.com.to_array(), [FIG3.d3, 0.0, 0.0]);
    assert_eq!([l[2].inertial.inertia.xx, l[2].inertial.inertia.yy, l[2].inertial.inertia.zz], FIG3.i3);
}

#[test]
fn fig3_gim_matches_the_corrected_closed_forms() {
    let robot = model::bundled("saha2006-fig3").unwrap();
    let p = &FIG3;
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..25 {
        let q = random_q(&mut rng, 3);
        let m = gim(&robot, &q);
        let (c2, s2, c3) = (q[1].cos(), q[1].sin(), q[2].cos());
        let (c23, s23) = ((q[1] + q[2]).cos(), (q[1] + q[2]).sin());
        let i33 = p.i3[2] + p.m3 * p.d3 * p.d3;
        let i32 = p.i3[2] + p.m3 * (p.d3 * p.d3 + p.a2 * p.d3 * c3);
        let i22 = p.i2[2] + p.m2 * p.d2 * p.d2 + p.i3[2] + p.m3 * (p.a2 * p.a2 + p.d3 * p.d3 + 2.0 * p.a2 * p.d3 * c3);
        // a1 = 0 and r1 = 0 (link 1's mass centre is on axis 1)
        let i11 = p.i1yy
            + p.i2[0] * s2 * s2
            + p.i2[1] * c2 * c2
            + p.m2 * (p.d2 * c2).powi(2)
            + p.i3[0] * s23 * s23
            + p.i3[1] * c23 * c23
            + p.m3 * (p.a2 * c2 + p.d3 * c23).powi(2);
        assert!(m[(1, 0)].abs() < TOL && m[(2, 0)].abs() < TOL, "i21 = {:e}, i31 = {:e}", m[(1, 0)], m[(2, 0)]);
        assert!((m[(2, 2)] - i33).abs() < TOL, "i33 {} vs {i33}", m[(2, 2)]);
        assert!((m[(2, 1)] - i32).abs() < TOL, "i32 {} vs {i32}", m[(2, 1)]);
        assert!((m[(1, 1)] - i22).abs() < TOL, "i22 {} vs {i22}", m[(1, 1)]);
        assert!((m[(0, 0)] - i11).abs() < TOL, "i11 {} vs {i11}", m[(0, 0)]);
        // the printed eq. (14b) (d2² in place of d3²) is not what the arm does
        let printed = p.i3[2] + p.m3 * (p.d2 * p.d2 + p.a2 * p.d3 * c3);
        assert!((m[(2, 1)] - printed).abs() > 1e-4);
        // gravity: heights of C2, C3 above joint 2 are d2 S2 and a2 S2 + d3 S23
        let g = gravity(&robot, &q);
        let g2 = G0 * (p.m2 * p.d2 * c2 + p.m3 * (p.a2 * c2 + p.d3 * c23));
        let g3 = G0 * p.m3 * p.d3 * c23;
        assert!(g[0].abs() < TOL && (g[1] - g2).abs() < TOL && (g[2] - g3).abs() < TOL, "{g:?} vs {g2} {g3}");
    }
}

// ---- PUMA 560 ---------------------------------------------------------------------------

#[test]
fn puma560_gravity_at_qz_matches_a_hand_computation() {
    let robot = model::bundled("puma560").unwrap();
    // At qz, axes 2 and 3 are horizontal (−y of the base) and τ_j = g0 Σ_{k≥j} m_k (x_k − x_j),
    // x_k the base-x coordinate of mass centre k, x_j that of axis j.
    // Mass centres at qz: link 2 at x = a2 + r2x = 0.4318 − 0.3638; link 3 at
    // x = a2 + a3 + r3x = 0.4318 + 0.0203 − 0.0203; links 4–6 at x = a2 + a3 (their r has no
    // x component in base axes at qz). Axis 2 is at x = 0, axis 3 at x = a2.
    let (a2, a3) = (0.4318, 0.0203);
    let (m2, m3, m_wrist) = (17.4, 4.8, 0.82 + 0.34 + 0.09);
    let x2 = a2 - 0.3638;
    let x3 = a2 + a3 - 0.0203;
    let x_wrist = a2 + a3;
    let g2 = G0 * (m2 * x2 + m3 * x3 + m_wrist * x_wrist);
    let g3 = G0 * (m3 * (x3 - a2) + m_wrist * (x_wrist - a2));
    let g = gravity(&robot, &[0.0; 6]);
    let expected = [0.0, g2, g3, 0.0, 0.0, 0.0];
    for (j, (x, y)) in g.iter().zip(expected).enumerate() {
        assert!((x - y).abs() < TOL, "joint {}: {x} vs {y} (all: {g:?})", j + 1);
    }
}

#[test]
fn puma560_wrist_elements_hold_known_identities() {
    let robot = model::bundled("puma560").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..10 {
        let q = random_q(&mut rng, 6);
        let m = gim(&robot, &q);
        // link 6's mass centre is on axis 6: i66 = I6zz at every q
        assert!((m[(5, 5)] - 0.04e-3).abs() < TOL, "i66 = {}", m[(5, 5)]);
        // M_IJ does not depend on q_1..q_I: row 6 is unchanged by q1..q5, i55 by q1..q4
        let mut q2 = q.clone();
        for k in 0..4 {
            q2[k] = rng.gen_range(-3.0..3.0);
        }
        let m2 = gim(&robot, &q2);
        assert!((m[(4, 4)] - m2[(4, 4)]).abs() < TOL && (m[(5, 4)] - m2[(5, 4)]).abs() < TOL);
    }
}

// ---- SCARA and Stanford (prismatic joints) ----------------------------------------------

#[test]
fn prismatic_joints_carry_the_mass_beyond_them() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for (name, joint) in [("scara", 2), ("stanford", 2)] {
        let robot = model::bundled(name).unwrap();
        let beyond: f64 = robot.links()[joint..].iter().map(|l| l.inertial.mass).sum();
        for _ in 0..10 {
            let q = random_q(&mut rng, robot.dof());
            let m = gim(&robot, &q);
            assert!((m[(joint, joint)] - beyond).abs() < TOL, "{name}: i33 = {} vs {beyond}", m[(joint, joint)]);
        }
    }
}

#[test]
fn scara_gravity_acts_on_the_quill_only_and_gim_depends_on_q2_only() {
    let robot = model::bundled("scara").unwrap();
    let (m3, m4) = (0.8632, 0.1145);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..10 {
        let q = random_q(&mut rng, 4);
        let g = gravity(&robot, &q);
        // z2 points down (alpha2 = 180°): lowering the quill lowers links 3 and 4
        let expected = [0.0, 0.0, -(m3 + m4) * G0, 0.0];
        for (x, y) in g.iter().zip(expected) {
            assert!((x - y).abs() < TOL, "{g:?}");
        }
        let mut q2 = random_q(&mut rng, 4);
        q2[1] = q[1];
        assert!((gim(&robot, &q) - gim(&robot, &q2)).amax() < TOL);
    }
    // ... and it does depend on q2
    assert!((gim(&robot, &[0.0; 4]) - gim(&robot, &[0.0, 1.0, 0.0, 0.0])).amax() > 1e-3);
}

// ---- URDF arms against the Pinocchio fixtures ----------------------------------------------

#[test]
fn bundled_urdf_arms_match_the_pinocchio_fixtures() {
    for (name, fixture) in [("ur5", "ur5"), ("panda", "panda"), ("iiwa", "iiwa")] {
        let robot = model::bundled(name).unwrap();
        let path = format!("{}/tests/data/pinocchio/{fixture}.json", env!("CARGO_MANIFEST_DIR"));
        let data: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let names: Vec<String> = serde_json::from_value(data["joint_names"].clone()).unwrap();
        assert_eq!(robot.joint_names(), names, "{name}");
        for sample in data["samples"].as_array().unwrap().iter().take(5) {
            let q: Vec<f64> = serde_json::from_value(sample["q"].clone()).unwrap();
            let expected: Vec<Vec<f64>> = serde_json::from_value(sample["M"].clone()).unwrap();
            let m = gim(&robot, &q);
            for (i, row) in expected.iter().enumerate() {
                for (j, x) in row.iter().enumerate() {
                    assert!((m[(i, j)] - x).abs() < 1e-9, "{name}: M[{i}][{j}] {} vs {x}", m[(i, j)]);
                }
            }
        }
    }
}

// ---------- which model a name means ----------

/// A fresh folder under the system's temporary folder.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("denoc-bundled-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_path_that_is_not_a_regular_file_says_what_it_is() {
    let dir = scratch("kinds");
    let folder = dir.join("arm.urdf");
    std::fs::create_dir(&folder).unwrap();
    let cases =
        [(folder.to_str().unwrap().to_string(), "a directory"), ("/dev/null".to_string(), "a character device")];
    for (path, kind) in cases {
        match model::load_spec(&path, &Default::default()) {
            Err(denoc::Error::Io { path: p, source }) => {
                assert_eq!(p.to_str(), Some(path.as_str()));
                assert_eq!(source.kind(), std::io::ErrorKind::InvalidInput);
                assert_eq!(source.to_string(), format!("{kind}, not a model file"));
            }
            other => panic!("{path}: {other:?}"),
        }
    }
    let missing = dir.join("absent.toml");
    match model::load_spec(missing.to_str().unwrap(), &Default::default()) {
        Err(denoc::Error::Io { source, .. }) => assert_eq!(source.kind(), std::io::ErrorKind::NotFound),
        other => panic!("{other:?}"),
    }
    let big = dir.join("big.toml");
    std::fs::File::create(&big).unwrap().set_len(model::MAX_MODEL_BYTES + 1).unwrap();
    match model::load_spec(big.to_str().unwrap(), &Default::default()) {
        Err(denoc::Error::TooLarge { size, limit, unit, .. }) => {
            assert_eq!((size, limit, unit), (model::MAX_MODEL_BYTES + 1, model::MAX_MODEL_BYTES, "bytes"))
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bare_name_is_a_bundled_model_and_anything_else_a_path() {
    assert!(matches!(model::load_spec("puma-560", &Default::default()), Err(denoc::Error::UnknownModel { .. })));
    // a name with a model extension is a path, even when it matches a bundled name
    let err = model::load_spec("puma560.toml", &Default::default()).unwrap_err();
    assert!(
        matches!(err, denoc::Error::Io { ref source, .. } if source.kind() == std::io::ErrorKind::NotFound),
        "{err:?}"
    );
    // a path without an extension is refused by format
    let dir = scratch("noext");
    let file = dir.join("puma560");
    std::fs::write(&file, models_text("puma560")).unwrap();
    let err = model::load_spec(file.to_str().unwrap(), &Default::default()).unwrap_err();
    assert!(matches!(err, denoc::Error::Parse { ref message, .. } if message.contains("no extension")), "{err:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The text of a bundled TOML model.
fn models_text(name: &str) -> &'static str {
    model::samples::toml_text(name).unwrap()
}

#[test]
fn a_tip_for_a_serial_model_is_a_conflict_unless_it_is_the_last_link() {
    let tip = |t: &str| model::LoadOptions { tip: Some(t.to_string()) };
    for name in ["puma560", "planar-2r", "saha2006-fig3-symbolic"] {
        let last = model::bundled(name).unwrap().links().last().unwrap().name.clone();
        match model::load_spec(name, &tip("link1")) {
            Err(denoc::Error::Conflict { what, reason }) => {
                assert!(what.contains("'link1'") && what.contains(&format!("bundled:{name}")), "{what}");
                assert!(reason.contains(&format!("'{last}'")), "{reason}");
            }
            other => panic!("{name}: {other:?}"),
        }
        assert_eq!(model::load_spec(name, &tip(&last)).unwrap(), model::load_spec(name, &Default::default()).unwrap());
        let symbolic = model::SymbolicModel::load(name, &tip("link1"));
        assert!(matches!(symbolic, Err(denoc::Error::Conflict { .. })), "{name}: symbolic load");
    }
    // a bundled URDF takes the tip: UR5 up to its third moving link
    let ur5 = model::load_spec("ur5", &Default::default()).unwrap();
    let third = ur5.links[2].name.clone();
    let short = model::load_spec("ur5", &tip(&third)).unwrap();
    assert_eq!(short.joints.len(), 3);
    assert_eq!(short.links[1], ur5.links[1]);
}

//! URDF import and export: the bundled Pinocchio fixtures (lumped masses and mass centres,
//! GIM, inverse dynamics and gravity against Pinocchio 4.1.0), the chain-building rules on
//! small synthetic files, error messages, and the export → import round trip.

use denoc::dynamics::{self, Workspace};
use denoc::model::{self, urdf, LoadOptions};
use denoc::spatial::{JointKind, Mat3, Sym3, Vec3};
use denoc::{Error, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;
use std::path::PathBuf;

/// Agreement with Pinocchio: relative to max(1, largest |entry|) of the compared quantity.
const PINOCCHIO_RTOL: f64 = 1e-9;
/// Export → import: only the joint rotations pass through roll-pitch-yaw angles.
const ROUND_TRIP_RTOL: f64 = 1e-12;
/// Hand-computed inertias of the synthetic models.
const HAND_TOL: f64 = 1e-14;

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/pinocchio")
}

/// (robot name, path of its URDF) for every line of robots.txt.
fn fixture_robots() -> Vec<(String, PathBuf)> {
    let list = std::fs::read_to_string(fixtures().join("robots.txt")).expect("robots.txt");
    let robots: Vec<(String, PathBuf)> = list
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let mut words = l.split_whitespace();
            let name = words.next().expect("name").to_string();
            let file = words.next().expect("urdf file");
            (name, fixtures().join("urdf").join(file))
        })
        .collect();
    assert_eq!(robots.len(), 11, "robots.txt lists the 11 fixture arms");
    robots
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("array").iter().map(numbers).collect()
}

/// max |a − b| / max(1, max |b|).
fn rel_dev(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    abs_dev(a, b) / scale
}

/// max |a − b| / max |b|, for quantities that are never all zero (masses, principal moments).
fn pure_rel_dev(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0, "reference quantity is zero");
    abs_dev(a, b) / scale
}

fn abs_dev(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

fn sym3(rows: &[Vec<f64>]) -> Sym3 {
    Sym3::new(rows[0][0], rows[1][1], rows[2][2], rows[0][1], rows[0][2], rows[1][2])
}

#[test]
fn pinocchio_fixtures_load_with_pinocchio_bodies_and_dynamics() {
    let mut failures = Vec::new();
    for (name, path) in fixture_robots() {
        let json: Value =
            serde_json::from_str(&std::fs::read_to_string(fixtures().join(format!("{name}.json"))).unwrap()).unwrap();
        let robot =
            model::load(path.to_str().unwrap(), &LoadOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let nv = json["nv"].as_u64().unwrap() as usize;
        assert_eq!(robot.dof(), nv, "{name}: dof");
        let names: Vec<String> =
            json["joint_names"].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect();
        assert_eq!(robot.joint_names(), names, "{name}: joint names");

        // Lumped bodies, compared in frame-independent terms: mass and principal moments
        // about the mass centre (relative to their own size), distance of the mass centre
        // from the joint origin (relative to max(1 m, |c|)).
        let bodies = json["model"]["joints"].as_array().unwrap();
        assert_eq!(bodies.len(), nv, "{name}: fixture bodies");
        let (mut dev_mass, mut dev_com, mut dev_inertia) = (0.0_f64, 0.0_f64, 0.0_f64);
        let mut total = 0.0;
        for (link, body) in robot.links().iter().zip(bodies) {
            let mass = body["body_mass"].as_f64().unwrap();
            total += mass;
            dev_mass = dev_mass.max(pure_rel_dev(&[link.inertial.mass], &[mass]));
            let c = numbers(&body["body_com_in_joint_frame"]);
            dev_com = dev_com.max(rel_dev(&[link.inertial.com.norm()], &[Vec3::new(c[0], c[1], c[2]).norm()]));
            let ours = link.inertial.inertia.eigenvalues();
            let theirs = sym3(&matrix(&body["body_inertia_about_com_in_joint_frame"])).eigenvalues();
            dev_inertia = dev_inertia.max(pure_rel_dev(&ours, &theirs));
        }
        let dev_total = pure_rel_dev(&[robot.total_mass()], &[total]);

        let (mut dev_m, mut dev_tau, mut dev_g) = (0.0_f64, 0.0_f64, 0.0_f64);
        let mut ws = Workspace::new(&robot);
        let samples = json["samples"].as_array().unwrap();
        assert_eq!(samples.len(), 20, "{name}: samples");
        for s in samples {
            let (q, v, a) = (numbers(&s["q"]), numbers(&s["v"]), numbers(&s["a"]));
            let m_ref: Vec<f64> = matrix(&s["M"]).concat();
            let gim = dynamics::gim(&robot, &mut ws, &q).unwrap();
            let m: Vec<f64> = gim.to_rows().concat();
            dev_m = dev_m.max(rel_dev(&m, &m_ref));
            let tau = dynamics::inverse_dynamics(&robot, &mut ws, &q, &v, &a).unwrap().to_vec();
            dev_tau = dev_tau.max(rel_dev(&tau, &numbers(&s["tau"])));
            let g = dynamics::gravity(&robot, &mut ws, &q).unwrap().to_vec();
            dev_g = dev_g.max(rel_dev(&g, &numbers(&s["g"])));
        }
        eprintln!(
            "{name:12} largest relative deviation from Pinocchio: M {dev_m:.1e}, tau {dev_tau:.1e}, g {dev_g:.1e}; \
             bodies: mass {dev_mass:.1e}, total mass {dev_total:.1e}, |com| {dev_com:.1e}, principal inertia {dev_inertia:.1e}"
        );
        for (what, dev) in [
            ("M", dev_m),
            ("tau", dev_tau),
            ("g", dev_g),
            ("body mass", dev_mass),
            ("total mass", dev_total),
            ("|com|", dev_com),
            ("principal inertia", dev_inertia),
        ] {
            if dev.is_nan() || dev > PINOCCHIO_RTOL {
                failures.push(format!("{name}: {what} deviates by {dev:e}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------- synthetic models ----------

/// A link with mass `m`, mass centre `com` and a diagonal inertia.
fn link(name: &str, m: f64, com: &str, diag: [f64; 3]) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{com}"/><mass value="{m}"/>
           <inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial></link>"#,
        diag[0], diag[1], diag[2]
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{extra}</joint>"#)
}

fn robot_xml(parts: &[String]) -> String {
    format!("<robot name=\"test\">\n{}\n</robot>", parts.join("\n"))
}

fn parse(text: &str, tip: Option<&str>) -> denoc::Result<model::RobotSpec> {
    urdf::parse_str(text, "test.urdf", tip)
}

/// 1-based line of the first line of `text` holding `needle`.
fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.lines().position(|l| l.contains(needle)).map(|k| k + 1)
}

/// The message of a parse error (panics on success or another error kind).
fn parse_message(text: &str, tip: Option<&str>) -> (Option<usize>, String) {
    match parse(text, tip) {
        Err(Error::Parse { file, line, message }) => {
            assert_eq!(file, "test.urdf");
            (line, message)
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

/// base → j1 → l1, which branches into j2a → a2 → j3a → a3 (+ a fixed flange) and j2b → b2.
fn branching() -> String {
    let axis = r#"<axis xyz="0 0 1"/><origin xyz="0 0 0.3"/>"#;
    robot_xml(&[
        r#"<link name="base"/>"#.to_string(),
        link("l1", 1.0, "0 0 0.1", [0.01, 0.01, 0.01]),
        link("a2", 2.0, "0 0 0.1", [0.02, 0.02, 0.01]),
        link("a3", 3.0, "0 0 0.1", [0.03, 0.03, 0.01]),
        link("flange", 0.5, "0 0 0", [0.001, 0.001, 0.001]),
        link("b2", 4.0, "0 0 0.1", [0.04, 0.04, 0.01]),
        joint("j1", "revolute", "base", "l1", &format!("{axis}<limit lower=\"-1\" upper=\"1\" velocity=\"2\"/>")),
        joint("j2a", "continuous", "l1", "a2", axis),
        joint("j3a", "continuous", "a2", "a3", axis),
        joint("flange_joint", "fixed", "a3", "flange", r#"<origin xyz="0 0 0.1"/>"#),
        joint("j2b", "prismatic", "l1", "b2", &format!("{axis}<limit lower=\"0\" upper=\"0.5\" velocity=\"1\"/>")),
    ])
}

#[test]
fn branching_tree_needs_a_tip_and_lists_every_tip() {
    match parse(&branching(), None) {
        Err(Error::BranchingTree { file, link, mut tips }) => {
            assert_eq!((file.as_str(), link.as_str()), ("test.urdf", "l1"));
            tips.sort();
            assert_eq!(tips, ["a3", "b2"], "a fixed flange is not a tip");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn tip_chooses_the_chain_and_locks_the_other_branch() {
    let spec = parse(&branching(), Some("a3")).unwrap();
    let names: Vec<&str> = spec.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j2a", "j3a"]);
    // b2 is locked at q = 0 and lumped into l1; the flange is welded to a3
    let masses: Vec<f64> = spec.links.iter().map(|l| l.inertial.mass).collect();
    assert_eq!(masses, [1.0 + 4.0, 2.0, 3.0 + 0.5]);
    // l1 + b2 (b2 at 0.3 + 0.1 above l1's origin): c = (1·0.1 + 4·0.4) / 5
    assert!((spec.links[0].inertial.com.z - (0.1 + 4.0 * 0.4) / 5.0).abs() < HAND_TOL);
    assert_eq!(Robot::new(spec).unwrap().dof(), 3);

    let spec = parse(&branching(), Some("b2")).unwrap();
    let names: Vec<&str> = spec.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["j1", "j2b"]);
    assert_eq!(spec.joints[1].kind, JointKind::Prismatic);
    assert_eq!(spec.links[0].inertial.mass, 1.0 + 2.0 + 3.0 + 0.5);
    assert_eq!(Robot::new(spec).unwrap().dof(), 2);

    // a tip in the middle of the chain: everything below it is locked
    let spec = parse(&branching(), Some("a2")).unwrap();
    assert_eq!(spec.joints.len(), 2);
    assert_eq!(spec.links[1].inertial.mass, 2.0 + 3.0 + 0.5);
}

#[test]
fn unknown_tip_lists_the_links() {
    let (_, message) = parse_message(&branching(), Some("hand"));
    assert!(message.contains("'hand'") && message.contains("'a3'") && message.contains("'base'"), "{message}");
}

#[test]
fn fixed_joint_merge_honours_origin_rpy_and_inertial_rpy() {
    use std::f64::consts::FRAC_PI_2;
    // A: 2 kg at (0.1, 0, 0), diag(0.01, 0.02, 0.03) in an inertia frame turned 90° about z,
    //    i.e. diag(0.02, 0.01, 0.03) in A's axes.
    // B: welded to A at (0, 0, 0.5) turned 90° about x; 1 kg at (0, 0.2, 0) of B, diag(0.004,
    //    0.005, 0.006) in B's axes, i.e. at (0, 0, 0.7) with diag(0.004, 0.006, 0.005) in A's.
    let text = robot_xml(&[
        r#"<link name="base"/>"#.to_string(),
        format!(
            r#"<link name="A"><inertial><origin xyz="0.1 0 0" rpy="0 0 {FRAC_PI_2}"/><mass value="2"/>
               <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>"#
        ),
        link("B", 1.0, "0 0.2 0", [0.004, 0.005, 0.006]),
        link("C", 1.0, "0 0 0", [0.001, 0.001, 0.001]),
        joint("jA", "revolute", "base", "A", r#"<axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1"/>"#),
        joint("weld", "fixed", "A", "B", &format!(r#"<origin xyz="0 0 0.5" rpy="{FRAC_PI_2} 0 0"/>"#)),
        joint("jC", "revolute", "B", "C", r#"<origin xyz="0.1 0 0"/><axis xyz="0 0 1"/>"#),
    ]);
    let spec = parse(&text, None).unwrap();
    assert_eq!(spec.joints.len(), 2);
    let a = &spec.links[0].inertial;
    assert_eq!(a.mass, 3.0);
    // c = (2 (0.1, 0, 0) + 1 (0, 0, 0.7)) / 3
    let c = Vec3::new(0.2 / 3.0, 0.0, 0.7 / 3.0);
    assert!((&a.com - &c).max_abs() < HAND_TOL, "{:?}", a.com);
    // d_A = (1, 0, −7)/30 (2 kg), d_B = (−2, 0, 14)/30 (1 kg): parallel-axis terms in 1/900
    let want = Sym3::new(
        0.02 + 0.004 + (2.0 * 49.0 + 196.0) / 900.0,
        0.01 + 0.006 + (2.0 * 50.0 + 200.0) / 900.0,
        0.03 + 0.005 + (2.0 * 1.0 + 4.0) / 900.0,
        0.0,
        (2.0 * 7.0 + 28.0) / 900.0,
        0.0,
    );
    let got = &a.inertia;
    for (x, y) in [
        (got.xx, want.xx),
        (got.yy, want.yy),
        (got.zz, want.zz),
        (got.xy, want.xy),
        (got.xz, want.xz),
        (got.yz, want.yz),
    ] {
        assert!((x - y).abs() < HAND_TOL, "inertia {got:?}, expected {want:?}");
    }
    // the next moving joint: (0, 0, 0.5) + Rx(90°) (0.1, 0, 0), turned 90° about x
    let p = &spec.joints[1].placement;
    assert_eq!(p.translation, Vec3::new(0.1, 0.0, 0.5));
    assert_eq!(p.rotation, Mat3::from_rpy(FRAC_PI_2, 0.0, 0.0));
    assert!(Robot::new(spec).is_ok());
}

#[test]
fn base_inertia_is_ignored_and_massless_links_are_welded() {
    let text = robot_xml(&[
        link("base", 50.0, "0 0 0.1", [1.0, 1.0, 1.0]),
        link("pedestal", 20.0, "0 0 0.1", [1.0, 1.0, 1.0]),
        r#"<link name="frame"/>"#.to_string(),
        link("arm", 2.0, "0.5 0 0", [0.01, 0.2, 0.2]),
        joint("mount", "fixed", "base", "pedestal", r#"<origin xyz="0 0 1"/>"#),
        joint("shoulder", "continuous", "pedestal", "arm", r#"<axis xyz="0 0 1"/>"#),
        joint("tool", "fixed", "arm", "frame", r#"<origin xyz="1 0 0"/>"#),
    ]);
    let spec = parse(&text, None).unwrap();
    assert_eq!(spec.base, "base");
    assert_eq!(spec.links.len(), 1);
    // a single massive contribution is kept exactly
    assert_eq!(spec.links[0].inertial.mass, 2.0);
    assert_eq!(spec.links[0].inertial.com, Vec3::new(0.5, 0.0, 0.0));
    assert_eq!(spec.joints[0].placement.translation, Vec3::new(0.0, 0.0, 1.0));
}

#[test]
fn joint_kinds_axes_and_limits() {
    let text = robot_xml(&[
        r#"<link name="base"/>"#.to_string(),
        link("l1", 1.0, "0 0 0", [0.01, 0.01, 0.01]),
        link("l2", 1.0, "0 0 0", [0.01, 0.01, 0.01]),
        link("l3", 1.0, "0 0 0", [0.01, 0.01, 0.01]),
        link("l4", 1.0, "0 0 0", [0.01, 0.01, 0.01]),
        joint("spin", "continuous", "base", "l1", r#"<axis xyz="0 0 2"/><limit effort="5" velocity="3"/>"#),
        joint(
            "bend",
            "revolute",
            "l1",
            "l2",
            r#"<axis xyz="0 1 0"/><limit lower="-1.5" upper="2.5" effort="40" velocity="1.25"/>"#,
        ),
        joint("slide", "prismatic", "l2", "l3", r#"<axis xyz="1 1 0"/><limit lower="0" upper="0.3" velocity="0.5"/>"#),
        joint("default_axis", "revolute", "l3", "l4", r#"<limit effort="1" velocity="1"/>"#),
    ]);
    let spec = parse(&text, None).unwrap();
    let j = &spec.joints;
    assert_eq!(j[0].kind, JointKind::Revolute);
    assert_eq!(j[0].limits, None, "continuous joints have no limits");
    assert_eq!(j[0].axis, Vec3::new(0.0, 0.0, 2.0), "axis kept as written");
    assert_eq!(j[1].kind, JointKind::Revolute);
    let l = j[1].limits.unwrap();
    assert_eq!((l.lower, l.upper, l.effort, l.velocity), (-1.5, 2.5, 40.0, 1.25));
    assert_eq!(j[2].kind, JointKind::Prismatic);
    assert_eq!(j[2].axis, Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(j[2].limits.map(|l| (l.lower, l.upper)), Some((0.0, 0.3)));
    assert_eq!(j[3].axis, Vec3::new(1.0, 0.0, 0.0), "URDF's default axis");
    assert_eq!(j[3].limits, None, "lower = upper = 0: no range given");
    assert_eq!(Robot::new(spec).unwrap().dof(), 4);
}

#[test]
fn zero_axis_and_massless_moving_link_are_left_to_validation() {
    let text = robot_xml(&[
        r#"<link name="base"/>"#.to_string(),
        r#"<link name="ghost"/>"#.to_string(),
        joint("j", "continuous", "base", "ghost", r#"<axis xyz="0 0 0"/>"#),
    ]);
    let spec = parse(&text, None).unwrap();
    assert_eq!(spec.links[0].inertial.mass, 0.0);
    match Robot::new(spec) {
        Err(Error::InvalidModel { problems, .. }) => {
            assert!(problems.iter().any(|p| p.name == "ghost" && p.field == "mass"), "{problems:?}");
            assert!(problems.iter().any(|p| p.name == "j" && p.field == "axis"), "{problems:?}");
        }
        other => panic!("expected InvalidModel, got {other:?}"),
    }
}

#[test]
fn unsupported_joints_on_the_chain_are_refused_by_name() {
    for (kind, extra, word) in [
        ("floating", "", "floating"),
        ("planar", "", "planar"),
        ("spherical", "", "spherical"),
        ("revolute", r#"<mimic joint="first"/><limit lower="-1" upper="1" velocity="1"/>"#, "mimics joint 'first'"),
    ] {
        let text = robot_xml(&[
            r#"<link name="base"/>"#.to_string(),
            link("l1", 1.0, "0 0 0", [0.01, 0.01, 0.01]),
            link("l2", 1.0, "0 0 0", [0.01, 0.01, 0.01]),
            joint("first", "continuous", "base", "l1", ""),
            joint("odd_joint", kind, "l1", "l2", extra),
        ]);
        let (line, message) = parse_message(&text, None);
        assert!(message.contains("joint 'odd_joint'") && message.contains(word), "{kind}: {message}");
        assert!(message.contains("fixed"), "the message says what to do: {message}");
        assert_eq!(line, line_of(&text, "name=\"odd_joint\""), "{kind}: line of the joint");
    }
}

#[test]
fn mimic_joint_off_the_chain_is_locked() {
    // the second finger mimics the first; choosing the hand as tip locks both
    let text = robot_xml(&[
        r#"<link name="base"/>"#.to_string(),
        link("hand", 1.0, "0 0 0", [0.01, 0.01, 0.01]),
        link("f1", 0.1, "0 0.05 0", [0.001, 0.001, 0.001]),
        link("f2", 0.1, "0 -0.05 0", [0.001, 0.001, 0.001]),
        joint("wrist", "continuous", "base", "hand", ""),
        joint("finger1", "prismatic", "hand", "f1", r#"<limit lower="0" upper="0.04" velocity="1"/>"#),
        joint(
            "finger2",
            "prismatic",
            "hand",
            "f2",
            r#"<mimic joint="finger1"/><limit lower="0" upper="0.04" velocity="1"/>"#,
        ),
    ]);
    let e = parse(&text, None).unwrap_err();
    assert!(matches!(e, Error::BranchingTree { ref tips, .. } if tips == &["f1", "f2"]), "{e:?}");
    let spec = parse(&text, Some("hand")).unwrap();
    assert_eq!(spec.joints.len(), 1);
    assert!((spec.links[0].inertial.mass - 1.2).abs() < HAND_TOL);
    assert_eq!(spec.links[0].inertial.com, Vec3::zero());
}

#[test]
fn broken_trees_are_refused_with_names() {
    let l = |n: &str| link(n, 1.0, "0 0 0", [0.01, 0.01, 0.01]);
    let cases: Vec<(String, Vec<&str>)> = vec![
        // a joint naming a link that does not exist
        (
            robot_xml(&[l("base"), l("a"), joint("j1", "continuous", "base", "arm", "")]),
            vec!["broken chain", "'j1'", "'arm'"],
        ),
        (
            robot_xml(&[l("base"), l("a"), joint("j1", "continuous", "root", "a", "")]),
            vec!["broken chain", "parent link 'root'"],
        ),
        // two roots
        (robot_xml(&[l("base"), l("a"), l("stray")]), vec!["several root links", "'base'", "'stray'"]),
        // a cycle besides the root
        (
            robot_xml(&[
                l("base"),
                l("a"),
                l("b"),
                joint("j1", "continuous", "a", "b", ""),
                joint("j2", "continuous", "b", "a", ""),
            ]),
            vec!["cycle", "'a'", "'b'"],
        ),
        // everything in a cycle
        (
            robot_xml(&[
                l("a"),
                l("b"),
                joint("j1", "continuous", "a", "b", ""),
                joint("j2", "continuous", "b", "a", ""),
            ]),
            vec!["no root link", "cycle"],
        ),
        // two parents
        (
            robot_xml(&[
                l("base"),
                l("a"),
                joint("j1", "continuous", "base", "a", ""),
                joint("j2", "continuous", "base", "a", ""),
            ]),
            vec!["'a'", "two joints", "'j1'", "'j2'"],
        ),
        (robot_xml(&[l("base"), l("base")]), vec!["link name 'base' is used twice"]),
        (
            robot_xml(&[
                l("base"),
                l("a"),
                l("b"),
                joint("j", "continuous", "base", "a", ""),
                joint("j", "continuous", "a", "b", ""),
            ]),
            vec!["joint name 'j' is used twice"],
        ),
        (r#"<robot name="empty"/>"#.to_string(), vec!["no <link>"]),
    ];
    for (text, words) in cases {
        let (_, message) = parse_message(&text, None);
        for w in words {
            assert!(message.contains(w), "'{w}' missing from: {message}");
        }
    }
    // the line of the joint at fault is given
    let text = robot_xml(&[l("base"), l("a"), joint("j1", "continuous", "base", "arm", "")]);
    assert_eq!(parse_message(&text, None).0, line_of(&text, "name=\"j1\""));
}

#[test]
fn malformed_files_give_located_messages() {
    let good_joint = joint("j", "continuous", "base", "a", "");
    let with_a = |a: &str| robot_xml(&[r#"<link name="base"/>"#.to_string(), a.to_string(), good_joint.clone()]);
    let inertial = |body: &str| with_a(&format!(r#"<link name="a"><inertial>{body}</inertial></link>"#));
    let full_inertia = r#"<inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/>"#;
    let cases: Vec<(String, Option<usize>, Vec<&str>)> = vec![
        ("<robot name=\"r\">\n  <link name=\"a\">\n</robot>".into(), Some(3), vec!["not well-formed"]),
        ("<robot name=\"r\">\n  <link name=\"a\">\n".into(), Some(2), vec!["<link>", "never closed"]),
        ("hello".into(), Some(1), vec!["no XML element"]),
        (String::new(), Some(1), vec!["no XML element"]),
        (
            inertial(&format!(r#"<mass value="abc"/>{full_inertia}"#)),
            Some(3),
            vec!["link 'a'", "mass", "'abc' is not a number"],
        ),
        (
            inertial(r#"<mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixz="0" iyz="0"/>"#),
            Some(3),
            vec!["link 'a'", "<inertia>", "'ixy'"],
        ),
        (inertial(full_inertia), Some(3), vec!["link 'a'", "<mass>"]),
        (
            robot_xml(&[
                r#"<link name="base"/>"#.into(),
                r#"<link name="a"/>"#.into(),
                joint("j", "continuous", "base", "a", r#"<origin xyz="1 2"/>"#),
            ]),
            Some(4),
            vec!["joint 'j'", "xyz", "expected 3 numbers, found 2"],
        ),
        (
            robot_xml(&[
                r#"<link name="base"/>"#.into(),
                r#"<link name="a"/>"#.into(),
                joint("j", "hinge", "base", "a", ""),
            ]),
            Some(4),
            vec!["joint 'j'", "unknown joint type 'hinge'"],
        ),
        (
            robot_xml(&[
                r#"<link name="base"/>"#.into(),
                r#"<link name="a"/>"#.into(),
                r#"<joint name="j" type="fixed"><parent link="base"/></joint>"#.into(),
            ]),
            Some(4),
            vec!["joint 'j'", "<child>"],
        ),
        // numbers Rust reads but that are not finite: refused after parsing, by name
        (
            robot_xml(&[
                r#"<link name="base"/>"#.into(),
                r#"<link name="a"/>"#.into(),
                joint("j", "continuous", "base", "a", r#"<origin xyz="0 NaN 0"/>"#),
            ]),
            Some(4),
            vec!["joint 'j'", "<origin xyz>", "not finite"],
        ),
        (
            inertial(&format!(r#"<mass value="1e999"/>{full_inertia}"#)),
            Some(3),
            vec!["link 'a'", "<mass value=\"1e999\">", "1e999 is out of range of f64"],
        ),
        (inertial(&format!(r#"<mass value="-1"/>{full_inertia}"#)), Some(3), vec!["link 'a'", "negative"]),
    ];
    for (text, line, words) in cases {
        let (got_line, message) = parse_message(&text, None);
        for w in words {
            assert!(message.contains(w), "'{w}' missing from: {message}\nin {text}");
        }
        assert_eq!(got_line, line, "line of: {message}");
    }
}

// ---------- export ----------

/// GIM and inverse dynamics of `a` and `b` at `count` random states agree within `rtol`.
fn assert_same_dynamics(a: &Robot, b: &Robot, count: usize, seed: u64, rtol: f64) {
    assert_eq!(a.dof(), b.dof());
    let n = a.dof();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut wa, mut wb) = (Workspace::new(a), Workspace::new(b));
    let mut worst = 0.0_f64;
    for _ in 0..count {
        let mut vector = || (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect::<Vec<f64>>();
        let (q, qd, qdd) = (vector(), vector(), vector());
        let ma = dynamics::gim(a, &mut wa, &q).unwrap().to_rows().concat();
        let mb = dynamics::gim(b, &mut wb, &q).unwrap().to_rows().concat();
        worst = worst.max(rel_dev(&mb, &ma));
        let ta = dynamics::inverse_dynamics(a, &mut wa, &q, &qd, &qdd).unwrap().to_vec();
        let tb = dynamics::inverse_dynamics(b, &mut wb, &q, &qd, &qdd).unwrap().to_vec();
        worst = worst.max(rel_dev(&tb, &ta));
    }
    eprintln!("{}: export → import, largest relative deviation of GIM and τ: {worst:.1e}", a.name());
    assert!(worst <= rtol, "{}: round trip deviates by {worst:e}", a.name());
}

fn round_trip(robot: &Robot) -> Robot {
    let text = urdf::to_string(robot);
    let spec = urdf::parse_str(&text, "exported.urdf", None).unwrap_or_else(|e| panic!("{e}\n{text}"));
    Robot::new(spec).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn export_then_import_keeps_the_dynamics() {
    for file in ["ur5_robot.urdf", "panda_arm.urdf", "lbr_iiwa.urdf"] {
        let path = fixtures().join("urdf").join(file);
        let robot = model::load(path.to_str().unwrap(), &LoadOptions::default()).unwrap();
        let back = round_trip(&robot);
        assert_eq!(back.joint_names(), robot.joint_names());
        assert_eq!(back.base(), robot.base());
        for (x, y) in back.links().iter().zip(robot.links()) {
            assert_eq!((&x.name, &x.inertial), (&y.name, &y.inertial), "{file}: link numbers are exact");
            // the writer does not carry the links' collision or visual geometry
            assert!(x.geometry.is_empty() && !y.geometry.is_empty(), "{file}");
        }
        for (x, y) in back.joints().iter().zip(robot.joints()) {
            assert_eq!(x.placement.translation, y.placement.translation, "{file}: origins are exact");
            assert_eq!(x.limits, y.limits, "{file}: limits");
            assert_eq!(x.kind, y.kind);
        }
        assert_same_dynamics(&robot, &back, 10, 7, ROUND_TRIP_RTOL);
    }
}

#[test]
fn export_of_prismatic_and_unlimited_joints() {
    let robot = Robot::new(model::samples::random_chain(7, 3, 0.4)).unwrap();
    assert!(robot.joints().iter().any(|j| j.kind == JointKind::Prismatic));
    let text = urdf::to_string(&robot);
    assert!(text.contains("type=\"prismatic\""), "{text}");
    let back = round_trip(&robot);
    assert_same_dynamics(&robot, &back, 10, 11, ROUND_TRIP_RTOL);
    for (x, y) in back.joints().iter().zip(robot.joints()) {
        assert_eq!(x.kind, y.kind);
        assert_eq!(x.limits, y.limits);
    }

    let planar = model::bundled("planar-2r").unwrap();
    let text = urdf::to_string(&planar);
    assert_eq!(text.matches("type=\"revolute\"").count(), 2, "limited joints stay revolute: {text}");
    let mut spec = planar.to_spec();
    spec.joints[1].limits = None;
    let text = urdf::to_string(&Robot::new(spec).unwrap());
    assert_eq!(text.matches("type=\"continuous\"").count(), 1, "{text}");
}

#[test]
fn export_escapes_names() {
    let mut spec = model::bundled_spec("planar-2r").unwrap();
    spec.name = "a<b>&\"c\"".into();
    spec.joints[0].name = "j&1".into();
    spec.links[0].name = "l'1".into();
    let robot = Robot::new(spec).unwrap();
    let back = round_trip(&robot);
    assert_eq!(back.name(), "a<b>&\"c\"");
    assert_eq!(back.joints()[0].name, "j&1");
    assert_eq!(back.links()[0].name, "l'1");
}

#[test]
fn export_writes_only_the_limits_it_knows() {
    // PUMA 560: position limits, no velocity or effort limits (0 = unknown in `Limits`)
    let puma = model::bundled("puma560").unwrap();
    assert!(puma.joints().iter().all(|j| j.limits.is_some_and(|l| l.velocity == 0.0 && l.effort == 0.0)));
    let text = urdf::to_string(&puma);
    assert_eq!(text.matches("<limit ").count(), 6, "{text}");
    assert!(!text.contains("effort=") && !text.contains("velocity="), "unknown limits written:\n{text}");
    let back = round_trip(&puma);
    for (x, y) in back.joints().iter().zip(puma.joints()) {
        assert_eq!(x.limits, y.limits, "joint {}", y.name);
    }
    // known ones are written
    let mut spec = puma.to_spec();
    spec.joints[0].limits = Some(model::Limits { lower: -1.0, upper: 1.0, velocity: 2.5, effort: 0.0 });
    let text = urdf::to_string(&Robot::new(spec).unwrap());
    assert!(text.contains(r#"<limit lower="-1" upper="1" velocity="2.5"/>"#), "{text}");
}

// ---------- hostile and broken input ----------

/// `<robot>` with a base, one moving link `l1` named `name` and `extra` inside robot.
fn one_joint(name: &str, limit: &str) -> String {
    robot_xml(&[
        r#"<link name="base"/>"#.into(),
        link(name, 1.0, "0 0 0", [0.1, 0.1, 0.1]),
        joint("j1", "revolute", "base", name, limit),
    ])
}

#[test]
fn deep_nesting_is_refused_before_any_recursive_reader_runs() {
    // 32 000 levels overflowed the stack inside urdf-rs (an abort); now a TooLarge error in
    // a test thread's 2 MB stack
    for depth in [300usize, 32_000, 200_000] {
        let text =
            format!("<robot name=\"x\"><link name=\"a\"/>{}{}</robot>", "<b>".repeat(depth), "</b>".repeat(depth));
        match parse(&text, None) {
            Err(Error::TooLarge { size, limit, unit, .. }) => {
                assert_eq!((size, limit, unit), (depth as u64 + 1, urdf::MAX_DEPTH, "levels"), "depth {depth}");
            }
            other => panic!("depth {depth}: {other:?}"),
        }
    }
    // the limit itself is read (by urdf-rs, recursively) in a 2 MB thread
    let depth = urdf::MAX_DEPTH as usize - 1;
    let text = format!(
        "<robot name=\"x\"><link name=\"base\"/>{}{}{}</robot>",
        "<b>".repeat(depth),
        "</b>".repeat(depth),
        link("l1", 1.0, "0 0 0", [0.1, 0.1, 0.1]) + &joint("j1", "continuous", "base", "l1", "")
    );
    assert_eq!(parse(&text, None).unwrap().joints.len(), 1);
}

#[test]
fn sizes_and_counts_are_bounded_up_front() {
    let too_large = |text: &str| match parse(text, None) {
        Err(Error::TooLarge { size, limit, unit, .. }) => (size, limit, unit),
        other => panic!("{other:?}"),
    };
    let big = format!("<robot name=\"x\">{}</robot>", " ".repeat(model::MAX_MODEL_BYTES as usize));
    assert_eq!(too_large(&big), (big.len() as u64, model::MAX_MODEL_BYTES, "bytes"));
    let n = urdf::MAX_ELEMENTS as usize;
    let many = format!("<robot name=\"x\"><link name=\"a\">{}</link></robot>", "<b/>".repeat(n));
    assert_eq!(too_large(&many), (n as u64 + 2, urdf::MAX_ELEMENTS, "XML elements"));
    let n = model::MAX_LINKS as usize + 1;
    let links: String = (0..n).map(|k| format!("<link name=\"l{k}\"/>")).collect();
    assert_eq!(too_large(&format!("<robot name=\"x\">{links}</robot>")), (n as u64, model::MAX_LINKS, "links"));
}

#[test]
fn many_joints_load_and_are_located_by_line() {
    // 8 000 joints took 12 s (a text search per joint for its line); one line index now
    let n = 8_000;
    let mut parts = vec![r#"<link name="l0"/>"#.to_string()];
    for k in 1..=n {
        parts.push(link(&format!("l{k}"), 1.0, "0 0 0.05", [0.01, 0.01, 0.01]));
        parts.push(joint(&format!("j{k}"), "continuous", &format!("l{}", k - 1), &format!("l{k}"), ""));
    }
    let text = robot_xml(&parts);
    assert_eq!(parse(&text, None).unwrap().joints.len(), n);
    // the last joint named twice: the message points at the second one
    parts.push(joint(&format!("j{n}"), "fixed", &format!("l{n}"), "l0", ""));
    let text = robot_xml(&parts);
    let (line, message) = parse_message(&text, None);
    assert!(message.contains(&format!("joint name 'j{n}' is used twice")), "{message}");
    assert_eq!(line, Some(text.lines().count() - 1));
}

#[test]
fn the_root_element_must_be_robot() {
    let text = one_joint("l1", "").replace("<robot ", "<model ").replace("</robot>", "</model>");
    let (line, message) = parse_message(&text, None);
    assert_eq!(line, Some(1));
    assert!(message.contains("<model>"), "{message}");
}

#[test]
fn negative_effort_and_velocity_limits_are_refused() {
    for (limit, field) in [
        (r#"<limit lower="-1" upper="1" effort="-5" velocity="1"/>"#, "effort"),
        (r#"<limit velocity="-0.5"/>"#, "velocity"),
    ] {
        let text = one_joint("l1", limit);
        let (line, message) = parse_message(&text, None);
        assert_eq!(line, line_of(&text, "<joint"), "{message}");
        assert!(message.contains("joint 'j1'") && message.contains(&format!("<limit {field}>")), "{message}");
    }
}

#[test]
fn control_characters_are_refused_at_their_place() {
    // raw bytes XML forbids: the line and column of the byte itself (urdf-rs said 1:49)
    for c in ['\0', '\u{1b}', '\u{7}'] {
        let text = one_joint(&format!("l{c}1"), "");
        let (line, message) = parse_message(&text, None);
        let want = line_of(&text, &format!("l{c}1")).unwrap();
        let column = text.lines().nth(want - 1).unwrap().find(c).unwrap() + 1;
        assert_eq!(line, Some(want), "{message}");
        assert!(message.starts_with(&format!("column {column}: ")), "{message}");
        assert!(message.contains(&format!("U+{:04X}", c as u32)), "{message}");
    }
    // in names, as character references or raw (DEL, C1): element and field named
    for (written, code) in [("&#27;", "U+001B"), ("&#x85;", "U+0085"), ("\u{7f}", "U+007F"), ("\u{9b}", "U+009B")] {
        let text = one_joint(&format!("l{written}1"), "");
        let (line, message) = parse_message(&text, None);
        assert_eq!(line, line_of(&text, "<link name=\"l"), "{message}");
        assert!(
            message.contains("<link name=") && message.contains("the name holds") && message.contains(code),
            "{message}"
        );
        assert!(!message.chars().any(char::is_control), "the message itself is terminal-safe: {message:?}");
    }
}

#[test]
fn a_number_beyond_f64_is_called_out_of_range() {
    let text = one_joint("l1", r#"<limit lower="-1e400" upper="1" velocity="1"/>"#);
    let (line, message) = parse_message(&text, None);
    assert_eq!(line, line_of(&text, "<limit"));
    assert!(message.contains("joint 'j1'") && message.contains("-1e400 is out of range of f64"), "{message}");
    // a written infinity is still "not finite", by field
    let text = one_joint("l1", r#"<limit lower="-inf" upper="1" velocity="1"/>"#);
    let (_, message) = parse_message(&text, None);
    assert!(message.contains("<limit>") && message.contains("not finite"), "{message}");
}

#[test]
fn messages_stay_short_for_huge_inputs() {
    // 9 000 roots: ten are named, the rest counted
    let links: String = (0..9_000).map(|k| format!("<link name=\"root{k}\"/>")).collect();
    let (_, message) = parse_message(&format!("<robot name=\"x\">{links}</robot>"), None);
    assert!(message.contains("'root9'") && message.contains("and 8990 more"), "{message}");
    assert!(message.len() < 500, "{} bytes", message.len());
    // a 200 000-character name used twice: quoted in part
    let long = "x".repeat(200_000);
    let text = robot_xml(&[format!("<link name=\"{long}\"/>"), format!("<link name=\"{long}\"/>")]);
    let (line, message) = parse_message(&text, None);
    assert_eq!(line, Some(3));
    assert!(message.contains("199920 more characters") && message.len() < 300, "{} bytes", message.len());
    // XML errors on one 200 kB line: the reader's message is cut
    let text = format!("<robot name=\"x\"><link name=\"{long}\"></robot>");
    let (_, message) = parse_message(&text, None);
    assert!(message.len() < 500, "{} bytes: {}", message.len(), &message[..200]);
}

#[test]
fn angles_within_1e_12_of_90_degrees_are_exact_as_docs_model_format_says() {
    let yaw = |rpy: &str| {
        let text = one_joint("l1", &format!(r#"<origin xyz="0 0 0" rpy="0 0 {rpy}"/>"#));
        parse(&text, None).unwrap().joints[0].placement.rotation.m[0][0]
    };
    assert_eq!(yaw("1.5707963267948966"), 0.0);
    assert_eq!(yaw("1.570796326795"), 0.0);
    assert_eq!(yaw("1.570796326794"), 0.0);
    assert_ne!(yaw("1.57079632679"), 0.0);
    assert_ne!(yaw("1.5708"), 0.0);
}

/// A side-branch link with a non-physical inertia cannot hide inside the physical sum it is
/// lumped into: it is refused by name.
#[test]
fn a_non_physical_link_lumped_into_the_chain_is_refused_by_name() {
    let link = |name: &str, ixx: f64| {
        format!(
            r#"<link name="{name}"><inertial><mass value="1"/><inertia ixx="{ixx}" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, x: f64| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="{x} 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
        )
    };
    let urdf = |right_ixx: f64| {
        format!(
            r#"<robot name="fork"><link name="base"/>{}{}{}{}{}{}</robot>"#,
            link("l1", 0.1),
            link("left", 0.1),
            link("right", right_ixx),
            joint("j1", "base", "l1", 0.0),
            joint("jl", "l1", "left", 0.3),
            joint("jr", "l1", "right", -0.3)
        )
    };
    // physical: the chain to "left" with "right" lumped into l1 loads
    assert!(denoc::model::urdf::parse_str(&urdf(0.1), "fork.urdf", Some("left")).is_ok());
    // right's inertia is not positive semidefinite; the lumped l1 + right would be
    match denoc::model::urdf::parse_str(&urdf(-0.1), "fork.urdf", Some("left")) {
        Err(denoc::Error::InvalidModel { file, problems }) => {
            assert_eq!(file, "fork.urdf");
            assert_eq!((problems[0].name.as_str(), problems[0].field.as_str()), ("right", "inertia"), "{problems:?}");
            assert!(problems[0].message.contains("lumped"), "{}", problems[0].message);
        }
        other => panic!("expected InvalidModel, got {other:?}"),
    }
}

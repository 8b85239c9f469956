//! Named symbolic parameters in models: the TOML `[symbols]` table, `SymbolicModel`
//! (its `Robot<Poly>` against the f64 kernels on `substitute(values)`), the paper's Fig. 3
//! expressions, `--set` values and the error messages.

use denoc::dynamics::{self, Workspace};
use denoc::model::written_parameter_names;
use denoc::model::{self, parse_set, samples, toml_format, SymbolicModel};
use denoc::spatial::JointPosition;
use denoc::spatial::{JointKind, Mat3};
use denoc::symbolic::{Atom, Poly};
use denoc::{Error, Robot, Scalar};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

/// Agreement of a symbolic element evaluated in f64 with the f64 kernel, relative to the
/// largest entry of the matrix (or vector) at that configuration.
const KERNEL_RTOL: f64 = 1e-12;
/// Agreement of two numeric builds of the same arm (different rounding of the same
/// frame changes), relative to the largest entry.
const BUILD_RTOL: f64 = 1e-12;

const FIG3: &str = "saha2006-fig3-symbolic";

fn fig3() -> SymbolicModel {
    SymbolicModel::load(FIG3, &Default::default()).unwrap()
}

fn p(model: &SymbolicModel, name: &str) -> Poly {
    Poly::atom(model.atom(name).unwrap_or_else(|| panic!("no symbol {name}")))
}

fn num(x: f64) -> Poly {
    Poly::from_f64(x)
}

fn c(i: usize) -> Poly {
    Poly::atom(Atom::Cos(i))
}

fn s(i: usize) -> Poly {
    Poly::atom(Atom::Sin(i))
}

fn parse_message(r: denoc::Result<impl std::fmt::Debug>) -> (Option<usize>, String) {
    match r {
        Err(Error::Parse { line, message, .. }) => (line, message),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

/// Physically valid random values for every symbol of `model`: per link k (standard names
/// of `written_parameter_names`) a mass 0.5–5 kg, a mass centre within 0.3 m and the central
/// inertia of a random box turned by a random rotation; any other symbol is a length in
/// (−0.6, 0.6) m.
fn random_values(model: &SymbolicModel, rng: &mut ChaCha8Rng) -> Vec<(String, f64)> {
    let mut by_name: HashMap<String, f64> = HashMap::new();
    for k in 0..model.robot.dof() {
        let mass = rng.gen_range(0.5..5.0);
        let com: Vec<f64> = (0..3).map(|_| rng.gen_range(-0.3..0.3)).collect();
        let (a, b, cc) = (rng.gen_range(0.05..0.6), rng.gen_range(0.05..0.6), rng.gen_range(0.05..0.6));
        let m = mass / 12.0;
        let principal = [m * (b * b + cc * cc), m * (a * a + cc * cc), m * (a * a + b * b)];
        let angle = |rng: &mut ChaCha8Rng| {
            let t: f64 = rng.gen_range(-3.1..3.1);
            (t.cos(), t.sin())
        };
        let ((c1, s1), (c2, s2), (c3, s3)) = (angle(rng), angle(rng), angle(rng));
        let r = Mat3::rot_z(c1, s1).mul_mat(&Mat3::rot_y(c2, s2)).mul_mat(&Mat3::rot_x(c3, s3));
        // I = R diag(principal) Rᵀ
        let entry = |i: usize, j: usize| (0..3).map(|k| r.m[i][k] * principal[k] * r.m[j][k]).sum::<f64>();
        let values = [
            mass,
            com[0],
            com[1],
            com[2],
            entry(0, 0),
            entry(1, 1),
            entry(2, 2),
            entry(0, 1),
            entry(0, 2),
            entry(1, 2),
        ];
        for (name, v) in written_parameter_names(k).into_iter().zip(values) {
            by_name.insert(name, v);
        }
    }
    model
        .symbols
        .iter()
        .map(|s| (s.name.clone(), by_name.get(&s.name).copied().unwrap_or_else(|| rng.gen_range(-0.6..0.6))))
        .collect()
}

/// Largest relative difference between the symbolic GIM and gravity of `model`, evaluated at
/// random angles and random symbol values, and the f64 kernels on `substitute(values)`.
fn symbolic_against_numeric(model: &SymbolicModel, seed: u64, trials: usize) -> f64 {
    let n = model.robot.dof();
    let mut ws = Workspace::new(&model.robot);
    let atoms = model.joint_atoms();
    let gim = dynamics::gim_from_positions(&model.robot, &mut ws, &atoms).unwrap().clone();
    let gravity = dynamics::gravity_from_positions(&model.robot, &mut ws, &atoms).unwrap().to_vec();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut worst: f64 = 0.0;
    for _ in 0..trials {
        let values = random_values(model, &mut rng);
        let robot = model.substitute(&values).unwrap_or_else(|e| panic!("{}: {e}", model.robot.name()));
        let q: Vec<f64> = (0..n).map(|_| rng.gen_range(-3.2..3.2)).collect();
        let value = |a: Atom| match a {
            Atom::Cos(i) => q[i].cos(),
            Atom::Sin(i) => q[i].sin(),
            Atom::Displacement(i) => q[i],
            Atom::Param(k) => values[k].1,
        };
        let mut wsf = Workspace::new(&robot);
        let m = dynamics::gim(&robot, &mut wsf, &q).unwrap().clone();
        let scale = m.max_abs();
        for i in 0..n {
            for j in 0..n {
                worst = worst.max((gim.at(i, j).eval(&value) - m.get(i, j)).abs() / scale);
            }
        }
        let g = dynamics::gravity(&robot, &mut wsf, &q).unwrap().to_vec();
        let scale = g.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
        for (sym, x) in gravity.iter().zip(&g) {
            worst = worst.max((sym.eval(&value) - x).abs() / scale);
        }
    }
    worst
}

/// Largest relative difference of the GIM and gravity of two numeric arms at random angles.
fn numeric_difference(a: &Robot, b: &Robot, seed: u64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut wa, mut wb) = (Workspace::new(a), Workspace::new(b));
    let mut worst: f64 = 0.0;
    for _ in 0..10 {
        let q: Vec<f64> = (0..a.dof()).map(|_| rng.gen_range(-3.2..3.2)).collect();
        let (ma, mb) = (dynamics::gim(a, &mut wa, &q).unwrap().clone(), dynamics::gim(b, &mut wb, &q).unwrap().clone());
        let scale = ma.max_abs();
        worst = worst.max(ma.as_slice().iter().zip(mb.as_slice()).fold(0.0, |w, (x, y)| w.max((x - y).abs() / scale)));
        let ga = dynamics::gravity(a, &mut wa, &q).unwrap().to_vec();
        let gb = dynamics::gravity(b, &mut wb, &q).unwrap().to_vec();
        let scale = ga.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
        worst = worst.max(ga.iter().zip(&gb).fold(0.0, |w, (x, y)| w.max((x - y).abs() / scale)));
    }
    worst
}

// ---- reading symbols ----------------------------------------------------------------

#[test]
fn fig3_symbolic_model_has_its_34_named_parameters_in_order_of_use() {
    let model = fig3();
    let names: Vec<&str> = model.symbols.iter().map(|s| s.name.as_str()).collect();
    let mut expected = vec!["a1".to_string(), "b1".to_string()];
    for k in 0..3 {
        if k > 0 {
            expected.push(format!("a{}", k + 1));
        }
        expected.extend(written_parameter_names(k));
    }
    assert_eq!(names, expected);
    for (k, s) in model.symbols.iter().enumerate() {
        assert_eq!(s.atom, Atom::Param(k));
        assert_eq!(model.names.text(s.atom), s.name);
        assert!(s.default.is_some(), "{} has a default", s.name);
    }
    assert!(model.missing().is_empty());
    assert_eq!(model.symbol("b1").unwrap().used_in, ["link 'link1', field 'd'"]);
    assert_eq!(model.symbol("d2y").unwrap().used_in, ["link 'link2', field 'com'"]);
    // the DH table keeps the lengths as symbols
    let dh = model.dh.as_ref().unwrap();
    assert_eq!(dh.rows[1].a, p(&model, "a2"));
    assert_eq!(dh.rows[0].d, p(&model, "b1"));
    assert_eq!(dh.rows[0].alpha, 90_f64.to_radians());
    // link 3's body-frame mass centre is d3 itself (com_from = "proximal", α3 = 0)
    let com = &model.robot.links()[2].inertial.com;
    assert_eq!((com.x.clone(), com.y.clone(), com.z.clone()), (p(&model, "d3x"), p(&model, "d3y"), p(&model, "d3z")));
}

#[test]
fn defaults_give_the_numeric_fig3_arm_and_every_numeric_loader_reads_them() {
    let numeric = model::bundled("saha2006-fig3").unwrap();
    let model = fig3();
    let at_defaults = model.substitute(&[]).unwrap();
    let diff = numeric_difference(&numeric, &at_defaults, 1);
    assert!(diff <= BUILD_RTOL, "substitute(defaults) differs from saha2006-fig3 by {diff:e}");
    // load_spec / load read a symbolic file with its defaults (so `denoc dynamics` works on it)
    let loaded = model::load(FIG3, &Default::default()).unwrap();
    assert!(numeric_difference(&numeric, &loaded, 2) <= BUILD_RTOL);
    assert_eq!(loaded.dh().unwrap().rows[0].d, 0.5);
    // and from a file on disk, with values
    let path = std::env::temp_dir().join(format!("denoc-symbolic-{}.toml", std::process::id()));
    std::fs::write(&path, samples::toml_text(FIG3).unwrap()).unwrap();
    let file = path.to_str().unwrap();
    let set = [parse_set("a2=0.7").unwrap(), parse_set("m3=1.5").unwrap()];
    let spec = model::load_spec_with_values(file, &Default::default(), &set).unwrap();
    assert_eq!((spec.dh.as_ref().unwrap().rows[1].a, spec.links[2].inertial.mass), (0.7, 1.5));
    let from_file = SymbolicModel::load(file, &Default::default()).unwrap();
    assert_eq!(from_file.symbols.len(), 34);
    let robot = from_file.substitute(&set).unwrap();
    assert!(numeric_difference(&robot, &Robot::new(spec).unwrap(), 3) <= BUILD_RTOL);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn com_from_proximal_is_the_distal_frame_com_shifted_by_a() {
    let arm = |com_from: &str, com2: &str| {
        format!(
            "name = \"x\"\nangles = \"deg\"\n[dh]\nconvention = \"standard\"\n{com_from}\n\
             [[link]]\ntype = \"revolute\"\na = 0.3\nalpha = 90\nd = 0.2\nmass = 2.0\ncom = [0.1, -0.05, 0.02]\n\
             inertia = {{ xx = 0.02, yy = 0.03, zz = 0.025, xy = 0.001 }}\n\
             [[link]]\ntype = \"revolute\"\na = 0.5\nalpha = -90\nmass = 1.0\ncom = {com2}\n\
             inertia = {{ xx = 0.01, yy = 0.02, zz = 0.02, yz = -0.002 }}\n"
        )
    };
    let proximal = arm("com_from = \"proximal\"", "[0.2, 0.01, 0.03]");
    // link 1: com − a x̂ = [0.1 − 0.3, ...]; link 2: [0.2 − 0.5, ...]
    let distal = arm("", "[-0.3, 0.01, 0.03]").replace("com = [0.1, -0.05", "com = [-0.2, -0.05");
    let a = Robot::new(toml_format::parse_str(&proximal, "p.toml").unwrap()).unwrap();
    let b = Robot::new(toml_format::parse_str(&distal, "d.toml").unwrap()).unwrap();
    let diff = numeric_difference(&a, &b, 4);
    assert!(diff <= BUILD_RTOL, "{diff:e}");
    let (line, msg) = parse_message(toml_format::parse_str(&arm("com_from = \"centre\"", "[0, 0, 0]"), "p.toml"));
    assert_eq!(line, Some(5));
    assert!(msg.starts_with("[dh] com_from 'centre' is unknown"), "{msg}");
}

#[test]
fn a_symbol_may_be_used_in_several_places_and_without_a_default() {
    let text = "name = \"shared\"\n[symbols]\nL = 0.4\n[dh]\nconvention = \"standard\"\n\
        [[link]]\ntype = \"revolute\"\na = \"L\"\nmass = \"m\"\ncom = [0, 0, 0]\ninertia = { xx = 0.1, yy = 0.1, zz = 0.1 }\n\
        [[link]]\ntype = \"revolute\"\na = \"L\"\nmass = \"m\"\ncom = [0, 0, 0]\ninertia = { xx = 0.1, yy = 0.1, zz = 0.1 }\n";
    let model = SymbolicModel::from_toml_str(text, "shared.toml").unwrap();
    assert_eq!(model.symbols.len(), 2);
    assert_eq!(model.symbols[0].used_in, ["link 'link1', field 'a'", "link 'link2', field 'a'"]);
    assert_eq!(model.missing(), ["m"]);
    // symbolic analysis needs no value: i22 = 0.1 + m L²... contains m
    let mut ws = Workspace::new(&model.robot);
    let gim = dynamics::gim_from_positions(&model.robot, &mut ws, &model.joint_atoms()).unwrap();
    assert!(gim.at(0, 0).atoms().contains(&model.atom("m").unwrap()));
    // a numeric build needs one
    let (line, msg) = parse_message(model.substitute(&[]));
    assert_eq!(line, Some(9));
    assert_eq!(
        msg,
        "symbol 'm' has no value (used by link 'link1', field 'mass'): give it a default in the [symbols] table (m = ...) or a value (--set m=...)"
    );
    let robot = model.substitute(&[("m".into(), 2.0)]).unwrap();
    assert_eq!(robot.links()[1].inertial.mass, 2.0);
    assert_eq!(robot.dh().unwrap().rows[1].a, 0.4);
}

// ---- symbolic kernels against f64 kernels -------------------------------------------------

#[test]
fn fig3_symbolic_gim_and_gravity_equal_the_f64_kernels_at_random_angles_and_values() {
    let worst = symbolic_against_numeric(&fig3(), 11, 20);
    assert!(worst <= KERNEL_RTOL, "{worst:e}");
}

#[test]
fn puma560_with_all_60_inertial_parameters_symbolic_equals_the_f64_kernels() {
    let mut model = SymbolicModel::load("puma560", &Default::default()).unwrap();
    assert!(model.symbols.is_empty());
    model.make_all_inertial_symbolic().unwrap();
    assert_eq!(model.symbols.len(), 60);
    assert_eq!(model.symbols[59].name, "I6yz");
    // the defaults are the published numbers: substitute(defaults) is the bundled arm
    let diff = numeric_difference(&model.substitute(&[]).unwrap(), &model::bundled("puma560").unwrap(), 5);
    assert!(diff <= BUILD_RTOL, "{diff:e}");
    let worst = symbolic_against_numeric(&model, 12, 4);
    assert!(worst <= KERNEL_RTOL, "{worst:e}");
}

#[test]
fn stanford_arm_with_a_prismatic_joint_and_symbolic_inertia_equals_the_f64_kernels() {
    let mut model = SymbolicModel::load("stanford", &Default::default()).unwrap();
    model.make_all_inertial_symbolic().unwrap();
    assert_eq!(model.robot.joints()[2].kind, JointKind::Prismatic);
    let worst = symbolic_against_numeric(&model, 13, 4);
    assert!(worst <= KERNEL_RTOL, "{worst:e}");
}

#[test]
fn robots_without_a_toml_source_get_inertial_symbols_in_their_compiled_frames() {
    // URDF (axes turned to z at compile), planar DH arm, random chains with general axes
    let mut models = vec![
        SymbolicModel::load("ur5", &Default::default()).unwrap(),
        SymbolicModel::load("planar-3r", &Default::default()).unwrap(),
    ];
    for seed in 0..3 {
        models.push(SymbolicModel::from_robot(&Robot::new(samples::random_chain(4, seed, 0.3)).unwrap()));
    }
    for (k, mut model) in models.into_iter().enumerate() {
        let robot = model.substitute(&[]).unwrap();
        model.make_all_inertial_symbolic().unwrap();
        assert_eq!(model.symbols.len(), 10 * robot.dof());
        let diff = numeric_difference(&model.substitute(&[]).unwrap(), &robot, 6);
        assert!(diff <= BUILD_RTOL, "{}: defaults {diff:e}", robot.name());
        let worst = symbolic_against_numeric(&model, 20 + k as u64, 4);
        assert!(worst <= KERNEL_RTOL, "{}: {worst:e}", robot.name());
    }
}

#[test]
fn frames_form_and_modified_dh_with_symbolic_lengths_equal_the_f64_kernels() {
    // frames form: symbolic origins, axes along −y and x (turned to z at compile)
    let frames = r#"
name = "frames-symbolic"
angles = "deg"
[symbols]
h = 0.4
[[link]]
type = "revolute"
origin = { xyz = [0, 0, "h"] }
mass = "m1"
com = ["d1x", "d1y", "d1z"]
inertia = { xx = "I1xx", yy = "I1yy", zz = "I1zz", xy = "I1xy", xz = "I1xz", yz = "I1yz" }
[[link]]
type = "revolute"
origin = { xyz = ["ox", 0.1, 0], rpy = [0, 0, 90] }
axis = [0, -1, 0]
mass = "m2"
com = ["d2x", "d2y", "d2z"]
inertia = { xx = "I2xx", yy = "I2yy", zz = "I2zz", xy = "I2xy", xz = "I2xz", yz = "I2yz" }
[[link]]
type = "prismatic"
origin = { xyz = ["L", "ly", 0.05], rpy = [30, 0, 0] }
axis = [1, 0, 0]
mass = "m3"
com = ["d3x", "d3y", "d3z"]
inertia = { xx = "I3xx", yy = "I3yy", zz = "I3zz", xy = "I3xy", xz = "I3xz", yz = "I3yz" }
"#;
    // modified DH with symbolic a and d (the rrp arm of docs/model-format.md, example 2)
    let modified = r#"
name = "rrp-modified-symbolic"
angles = "deg"
[dh]
convention = "modified"
com_from = "proximal"
[[link]]
type = "revolute"
d = "d1"
mass = "m1"
com = ["d1x", "d1y", "d1z"]
inertia = { xx = "I1xx", yy = "I1yy", zz = "I1zz", xy = "I1xy", xz = "I1xz", yz = "I1yz" }
[[link]]
type = "revolute"
a = "a1"
alpha = 90
mass = "m2"
com = ["d2x", "d2y", "d2z"]
inertia = { xx = "I2xx", yy = "I2yy", zz = "I2zz", xy = "I2xy", xz = "I2xz", yz = "I2yz" }
[[link]]
type = "prismatic"
a = "a2"
alpha = 180
d = "d3"
mass = "m3"
com = ["d3x", "d3y", "d3z"]
inertia = { xx = "I3xx", yy = "I3yy", zz = "I3zz", xy = "I3xy", xz = "I3xz", yz = "I3yz" }
"#;
    for (k, text) in [frames, modified].into_iter().enumerate() {
        let model = SymbolicModel::from_toml_str(text, "t.toml").unwrap();
        assert!(model.missing().len() >= 30, "{}", model.missing().len());
        let worst = symbolic_against_numeric(&model, 30 + k as u64, 8);
        assert!(worst <= KERNEL_RTOL, "{}: {worst:e}", model.robot.name());
    }
}

// ---- the paper's Fig. 3 arm ------------------------------------------------------------

/// The symbolic GIM of Fig. 3 with the named symbols set to 0.
fn fig3_gim_with_zeros(zeros: &[&str]) -> (SymbolicModel, Vec<Vec<Poly>>) {
    let model = fig3();
    let mut ws = Workspace::new(&model.robot);
    let gim = dynamics::gim_from_positions(&model.robot, &mut ws, &model.joint_atoms()).unwrap().to_rows();
    let gim = gim
        .into_iter()
        .map(|row| {
            row.into_iter()
                .map(|e| zeros.iter().fold(e, |e, name| e.substitute_value(model.atom(name).unwrap(), 0.0)))
                .collect()
        })
        .collect();
    (model, gim)
}

#[test]
fn fig3_with_the_paper_geometry_gives_the_corrected_closed_forms_exactly() {
    // paper geometry: mass centres of links 2, 3 on their x axes, central inertias diagonal;
    // a1 stays general (docs/theory.md#the-fig-3-arm keeps it), link 1 has diagonal inertia too
    let zeros = ["d2y", "d2z", "d3y", "d3z", "I1xy", "I1xz", "I1yz", "I2xy", "I2xz", "I2yz", "I3xy", "I3xz", "I3yz"];
    let (m, gim) = fig3_gim_with_zeros(&zeros);
    let v = |name| p(&m, name);
    let (c2, s2, c3) = (c(1), s(1), c(2));
    let c23 = c(1) * c(2) - s(1) * s(2);
    let s23 = s(1) * c(2) + c(1) * s(2);
    let (a1, a2, d2, d3, m1, m2, m3) = (v("a1"), v("a2"), v("d2x"), v("d3x"), v("m1"), v("m2"), v("m3"));
    let two = num(2.0);
    // i33 = I3zz + m3 d3²; i32 = I3zz + m3 (d3² + a2 d3 C3)   (corrected eq. 14b)
    assert_eq!(gim[2][2], v("I3zz") + m3.clone() * d3.pow(2));
    assert_eq!(gim[2][1], v("I3zz") + m3.clone() * (d3.pow(2) + a2.clone() * d3.clone() * c3.clone()));
    // i22 = I2zz + m2 d2² + I3zz + m3 (a2² + d3² + 2 a2 d3 C3)   (corrected eq. 14d)
    let i22 = v("I2zz")
        + m2.clone() * d2.pow(2)
        + v("I3zz")
        + m3.clone() * (a2.pow(2) + d3.pow(2) + two * a2.clone() * d3.clone() * c3);
    assert_eq!(gim[1][1], i22);
    // i21 = i31 = 0
    assert!(gim[1][0].is_zero() && gim[2][0].is_zero(), "i21 = {}, i31 = {}", gim[1][0], gim[2][0]);
    // i11 = I1yy + m1 r1² + I2xx S2² + I2yy C2² + m2 (a1 + d2 C2)² + I3xx S23² + I3yy C23²
    //       + m3 (a1 + a2 C2 + d3 C23)²,  r1² = d1x² + d1z² (axis 1 is y of frame 1)
    let i11 = v("I1yy")
        + m1 * (v("d1x").pow(2) + v("d1z").pow(2))
        + v("I2xx") * s2.pow(2)
        + v("I2yy") * c2.pow(2)
        + m2 * (a1.clone() + d2 * c2.clone()).pow(2)
        + v("I3xx") * s23.pow(2)
        + v("I3yy") * c23.pow(2)
        + m3 * (a1 + a2 * c2 + d3 * c23).pow(2);
    assert_eq!(gim[0][0], i11);
    // exact: every input was a short decimal or a multiple of 90°
    assert!(gim.iter().flatten().all(Poly::is_exact));
}

#[test]
fn fig3_with_general_parameters_has_i21_and_i31_without_constant_term() {
    let (model, gim) = fig3_gim_with_zeros(&[]);
    for (i, j) in [(1, 0), (2, 0)] {
        let e = &gim[i][j];
        assert!(!e.is_zero(), "i{}{} vanishes with general parameters", i + 1, j + 1);
        let fourier = e.fourier();
        assert!(fourier.mean().is_zero(), "i{}{} has mean {}", i + 1, j + 1, fourier.mean().to_text(&model.names));
        assert!(!fourier.is_constant());
        // the varying part brings products of inertia or off-axis mass centres
        let atoms = e.atoms();
        assert!(atoms.contains(&model.atom("I3yz").unwrap()) || atoms.contains(&model.atom("d3z").unwrap()));
    }
    // M never depends on θ1, and i33 depends on no joint
    for e in gim.iter().flatten() {
        assert!(!e.depends_on_joints().contains(&0));
    }
    assert!(gim[2][2].depends_on_joints().is_empty());
    assert!(gim[1][0].depends_on_joints().contains(&1));
}

// ---- values and errors -------------------------------------------------------------------

#[test]
fn parse_set_reads_name_value_and_rejects_bad_syntax() {
    assert_eq!(parse_set("a2=0.5").unwrap(), ("a2".to_string(), 0.5));
    assert_eq!(parse_set("  I3xx =1e-3 ").unwrap(), ("I3xx".to_string(), 1e-3));
    assert_eq!(parse_set("d_2=-0.25").unwrap(), ("d_2".to_string(), -0.25));
    let cases = [
        ("a2", "'a2' is not NAME=VALUE (e.g. --set a2=0.5)"),
        ("=0.5", "'=0.5': the name before '=' is missing (e.g. --set a2=0.5)"),
        ("a2=", "'a2=': '' is not a number (e.g. --set a2=0.5)"),
        ("a2=half", "'a2=half': 'half' is not a number (e.g. --set a2=0.5)"),
        ("a2=0.5=1", "'a2=0.5=1': '0.5=1' is not a number (e.g. --set a2=0.5)"),
        ("a2=inf", "'a2=inf': inf is not a finite number"),
        ("a2=NaN", "'a2=NaN': NaN is not a finite number"),
    ];
    for (arg, expected) in cases {
        match parse_set(arg) {
            Err(e @ Error::Parse { .. }) => assert_eq!(e.to_string(), format!("--set: {expected}"), "{arg}"),
            other => panic!("{arg}: {other:?}"),
        }
    }
    for arg in ["2a=1", "a 2=1", "a-2=1", "m₃=1"] {
        let (_, msg) = parse_message(parse_set(arg));
        assert!(msg.contains("is not a valid symbol name"), "{arg}: {msg}");
    }
    for arg in ["C1=1", "S2=1", "q3=1", "C23=1"] {
        let (_, msg) = parse_message(parse_set(arg));
        assert!(msg.contains("is reserved"), "{arg}: {msg}");
    }
    // names that only look like joint atoms are fine
    for arg in ["c1=1", "C=1", "Cx1=1", "q1x=1", "P1=1"] {
        assert!(parse_set(arg).is_ok(), "{arg}");
    }
}

#[test]
fn unknown_duplicate_and_non_finite_values_are_errors() {
    let model = fig3();
    match model.substitute(&[("a9".into(), 0.5)]) {
        Err(Error::UnknownSymbol { name, known }) => {
            assert_eq!(name, "a9");
            assert_eq!(known[..4], ["a1", "b1", "m1", "d1x"]);
        }
        other => panic!("expected UnknownSymbol, got {other:?}"),
    }
    let (_, msg) = parse_message(model.substitute(&[("a2".into(), 0.5), ("a2".into(), 0.6)]));
    assert_eq!(msg, "'a2' is set twice: give each symbol one value");
    let (_, msg) = parse_message(model.substitute(&[("a2".into(), f64::NAN)]));
    assert_eq!(msg, "cannot set 'a2' to NaN: not a finite number");
    // models without symbols
    let set = [("a2".to_string(), 0.5)];
    for name in ["ur5", "planar-2r", "puma560"] {
        let e = model::load_spec_with_values(name, &Default::default(), &set).unwrap_err();
        assert_eq!(e.to_string(), "unknown symbol 'a2': the model has no symbols", "{name}");
    }
    // the error names the symbol and the model's symbols
    match model::load_spec_with_values(FIG3, &Default::default(), &[("zz".into(), 1.0)]) {
        Err(e) => assert!(e.to_string().starts_with("unknown symbol 'zz': the model's symbols are a1, b1"), "{e}"),
        Ok(_) => panic!("unknown symbol accepted"),
    }
    // a value that makes the arm invalid is a validation error
    match model.substitute(&[("m2".into(), -1.0)]) {
        Err(Error::InvalidModel { problems, .. }) => assert_eq!(problems[0].field, "mass"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn missing_values_are_listed_for_numeric_loads() {
    let text = "name = \"m\"\n[symbols]\na1 = 0.3\n[dh]\nconvention = \"standard\"\n[[link]]\ntype = \"revolute\"\n\
        a = \"a1\"\nd = \"b1\"\nmass = \"m1\"\ncom = [\"d1x\", 0, 0]\ninertia = { xx = 0.1, yy = 0.1, zz = 0.1 }\n";
    let (line, msg) = parse_message(toml_format::parse_str(text, "m.toml"));
    assert_eq!(line, Some(9), "line of the first use of the first missing symbol");
    assert_eq!(
        msg,
        "3 symbols have no value: b1 (used by link 'link1', field 'd'), m1 (used by link 'link1', field 'mass'), \
         d1x (used by link 'link1', field 'com'): give each a default in the [symbols] table or a value (--set NAME=VALUE)"
    );
    let model = SymbolicModel::from_toml_str(text, "m.toml").unwrap();
    assert_eq!(model.missing(), ["b1", "m1", "d1x"]);
    let (_, msg) = parse_message(model.substitute(&[("m1".into(), 1.0)]));
    assert!(msg.starts_with("2 symbols have no value: b1"), "{msg}");
    let values = [("m1".into(), 1.0), ("b1".into(), 0.2), ("d1x".into(), 0.1)];
    let spec = toml_format::parse_str_with_values(text, "m.toml", &values).unwrap();
    assert_eq!(spec.links[0].inertial.mass, 1.0);
    assert_eq!(model.values(&values).unwrap(), [0.3, 0.2, 1.0, 0.1]);
}

/// A one-link file with `line` added to a good DH link (and `top` before the link).
fn one_link(top: &str, line: &str) -> String {
    format!(
        "name = \"m\"\n{top}[dh]\nconvention = \"standard\"\n[[link]]\nname = \"l1\"\ntype = \"revolute\"\n\
         mass = 1.0\ncom = [0, 0, 0]\ninertia = {{ xx = 0.1, yy = 0.1, zz = 0.1 }}\n{line}"
    )
}

#[test]
fn reserved_and_invalid_names_are_refused_in_files() {
    for name in ["C1", "S3", "q2", "C23"] {
        let text = one_link("", &format!("a = \"{name}\"\n"));
        let (line, msg) = parse_message(toml_format::parse_str(&text, "r.toml"));
        assert_eq!(line, Some(10));
        assert!(msg.starts_with(&format!("link 'l1', field 'a': the symbol name \"{name}\" is reserved")), "{msg}");
        assert!(SymbolicModel::from_toml_str(&text, "r.toml").is_err());
        // in [symbols] too
        let text = one_link(&format!("[symbols]\n{name} = 1\n"), "");
        let (line, msg) = parse_message(toml_format::parse_str(&text, "r.toml"));
        assert_eq!(line, Some(3));
        assert!(msg.starts_with(&format!("[symbols]: the symbol name \"{name}\" is reserved")), "{msg}");
    }
    let (_, msg) = parse_message(toml_format::parse_str(&one_link("", "a = \"a 2\"\n"), "r.toml"));
    assert!(msg.contains("\"a 2\" is not a valid symbol name"), "{msg}");
    // a quoted number is still a quoting mistake, not a symbol
    let (_, msg) = parse_message(toml_format::parse_str(&one_link("", "a = \"0.5\"\n"), "r.toml"));
    assert_eq!(msg, "link 'l1', field 'a': \"0.5\" is a string, not a number: write it without the quotes");
}

#[test]
fn angles_axes_gravity_and_limits_cannot_be_symbols() {
    let cases = [
        (one_link("", "alpha = \"alpha1\"\n"), "link 'l1', field 'alpha': angles cannot be symbols"),
        (one_link("", "theta = \"t1\"\n"), "link 'l1', field 'theta': angles cannot be symbols"),
        (
            one_link("", "limits = { lower = \"lo\", upper = 1 }\n"),
            "link 'l1', field 'limits.lower' cannot be a symbol",
        ),
        (one_link("gravity = [0, 0, \"g\"]\n", ""), "field 'gravity' cannot be a symbol"),
    ];
    for (text, start) in cases {
        let (_, msg) = parse_message(toml_format::parse_str(&text, "a.toml"));
        assert!(msg.starts_with(start), "{msg}");
    }
    let frames = |line: &str| {
        format!(
            "name = \"f\"\n[[link]]\nname = \"l1\"\ntype = \"revolute\"\n{line}\nmass = 1.0\ncom = [0, 0, 0]\n\
             inertia = {{ xx = 0.1, yy = 0.1, zz = 0.1 }}\n"
        )
    };
    let (line, msg) = parse_message(toml_format::parse_str(&frames("origin = { rpy = [0, \"p\", 0] }"), "f.toml"));
    assert_eq!(line, Some(5));
    assert!(msg.starts_with("link 'l1', field 'origin.rpy': angles cannot be symbols"), "{msg}");
    let (_, msg) = parse_message(toml_format::parse_str(&frames("axis = [0, 0, \"z\"]"), "f.toml"));
    assert!(msg.starts_with("link 'l1', field 'axis': a joint axis cannot be symbolic"), "{msg}");
    // origin.xyz can
    let text =
        frames("origin = { xyz = [0, 0, \"h\"] }").replace("name = \"f\"\n", "name = \"f\"\n[symbols]\nh = 0.3\n");
    let spec = toml_format::parse_str(&text, "f.toml").unwrap();
    assert_eq!(spec.joints[0].placement.translation.z, 0.3);
}

#[test]
fn symbols_table_entries_must_be_used_numbers() {
    let used = "a = \"a1\"\n";
    let (line, msg) = parse_message(toml_format::parse_str(&one_link("[symbols]\na1 = 0.5\nb7 = 2\n", used), "s.toml"));
    assert_eq!(line, Some(4));
    assert_eq!(msg, "[symbols]: 'b7' is not used by any link: remove it, or write \"b7\" in place of a number");
    let (_, msg) = parse_message(toml_format::parse_str(&one_link("[symbols]\na1 = \"x\"\n", used), "s.toml"));
    assert_eq!(msg, "[symbols]: the default of 'a1' must be a number, found a string");
    let (_, msg) = parse_message(toml_format::parse_str(&one_link("[symbols]\na1 = nan\n", used), "s.toml"));
    assert_eq!(msg, "[symbols]: the default of 'a1', NaN, is not a finite number");
    // an integer default is a number
    let spec = toml_format::parse_str(&one_link("[symbols]\na1 = 2\n", used), "s.toml").unwrap();
    assert_eq!(spec.dh.unwrap().rows[0].a, 2.0);
}

#[test]
fn symbolic_build_checks_the_numbers_it_cannot_leave_to_validation() {
    // a NaN mass property with a symbol lacking a default (no numeric instance to validate)
    let text = one_link("", "a = \"a1\"\n").replace("yy = 0.1", "yy = nan");
    match SymbolicModel::from_toml_str(&text, "n.toml") {
        Err(Error::InvalidModel { problems, .. }) => {
            assert_eq!((problems[0].name.as_str(), problems[0].field.as_str()), ("l1", "inertia.yy"))
        }
        other => panic!("{other:?}"),
    }
    // defaults that make an invalid arm are refused as Robot::new refuses them
    let text = one_link("[symbols]\na1 = 0.5\n", "a = \"a1\"\n").replace("mass = 1.0", "mass = -1.0");
    assert!(matches!(SymbolicModel::from_toml_str(&text, "n.toml"), Err(Error::InvalidModel { .. })));
}

#[test]
fn making_inertial_parameters_symbolic_refuses_clashing_names_and_missing_links() {
    // "m1" already names a length
    let text = one_link("[symbols]\nm1 = 0.5\n", "a = \"m1\"\n");
    let mut model = SymbolicModel::from_toml_str(&text, "c.toml").unwrap();
    match model.make_inertial_symbolic(0) {
        Err(Error::Conflict { what, reason }) => {
            assert!(what.contains("'l1'"), "{what}");
            assert!(reason.contains("'m1'") && reason.contains("link 'l1', field 'a'"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(model.symbols.len(), 1, "nothing changed");
    match model.make_inertial_symbolic(1) {
        Err(Error::OutOfRange { what: "link", index: 2, count: 1, .. }) => {}
        other => panic!("{other:?}"),
    }
    // on Fig. 3 every inertial parameter is a symbol already: nothing to add
    let mut model = fig3();
    model.make_all_inertial_symbolic().unwrap();
    assert_eq!(model.symbols.len(), 34);
}

#[test]
fn symbolic_joint_positions_are_the_joint_atoms() {
    let model = SymbolicModel::load("stanford", &Default::default()).unwrap();
    let atoms = model.joint_atoms();
    assert_eq!(atoms[0], JointPosition::Angle { cos: c(0), sin: s(0) });
    assert_eq!(atoms[2], JointPosition::Displacement(Poly::atom(Atom::Displacement(2))));
}

//! Symbolic analysis of the GIM (`denoc::analysis::symbolic`): exact classes, expressions and
//! conditions on the Fig. 3 arm (docs/theory.md#the-fig-3-arm) and others, checked against the numeric
//! route and by substituting parameters that meet the conditions.

use denoc::analysis::symbolic::{estimate_size, DEFAULT_MAX_MEMORY_BYTES};
use denoc::analysis::{analyze, analyze_symbolic, AnalyzeOptions, ElementClass, SymbolicAnalysis, SymbolicOptions};
use denoc::dynamics::{self, Workspace};
use denoc::model::{self, SymbolicModel};
use denoc::symbolic::Atom;

/// Relative agreement of a symbolic element evaluated in f64 with the f64 kernel.
const KERNEL_AGREEMENT: f64 = 1e-12;

fn fig3(set: &[(&str, f64)]) -> (SymbolicModel, SymbolicAnalysis) {
    let model = SymbolicModel::load("saha2006-fig3-symbolic", &Default::default()).unwrap();
    let set = set.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let a = analyze_symbolic(&model, &SymbolicOptions { set, ..Default::default() }).unwrap();
    (model, a)
}

/// The paper's geometry (docs/theory.md#the-fig-3-arm): mass centres on the link x axes, diagonal central
/// inertias, no shoulder offset.
const PAPER_GEOMETRY: [(&str, f64); 11] = [
    ("a1", 0.0),
    ("d2y", 0.0),
    ("d2z", 0.0),
    ("d3y", 0.0),
    ("d3z", 0.0),
    ("I2xy", 0.0),
    ("I2xz", 0.0),
    ("I2yz", 0.0),
    ("I3xy", 0.0),
    ("I3xz", 0.0),
    ("I3yz", 0.0),
];

fn clauses(c: &denoc::analysis::symbolic::Conditions) -> Vec<String> {
    c.clause_texts()
}

#[test]
fn fig3_general_i33_constant_i32_varying_in_joint_3_with_d3x_d3y_conditions() {
    let (model, a) = fig3(&[]);
    let i33 = a.element(2, 2).unwrap();
    assert_eq!(i33.class, ElementClass::Constant);
    assert!(i33.depends_on.is_empty());
    assert_eq!(i33.expression, "m3*(d3x^2 + d3y^2) + I3zz");
    let i32 = a.element(2, 1).unwrap();
    assert_eq!((i32.class, i32.depends_on.as_slice()), (ElementClass::Varying, &[3][..]));
    // products of inertia of link 3 do not enter i32 (axes 2 and 3 are parallel): the
    // conditions are the paper geometry's, with d3y beside d3x
    assert_eq!(clauses(&i32.constant), ["d3x = 0", "d3y = 0"]);
    assert_eq!(i32.constant.assumed_nonzero, ["a2", "m3"]);
    assert_eq!(i32.constant.text(), "d3x = 0 and d3y = 0 (a2, m3 ≠ 0)");
    // i32 = I3zz + m3 (d3x² + d3y² + a2 (d3x C3 − d3y S3)): its mean is i33
    assert_eq!(i32.mean, i33.poly);
    let zero = i32.zero.as_ref().unwrap();
    assert!(!zero.possible(), "parallel axes: never zero");
    assert!(i32.notes.iter().any(|n| n.contains("parallel axes")));
    assert_eq!(a.parallel_axes, [[2, 3]]);
    let m3 = model.atom("m3").unwrap();
    assert!(i32.poly.atoms().contains(&m3));
}

#[test]
fn fig3_general_i21_i31_have_no_constant_term_for_any_parameters() {
    let (_, a) = fig3(&[]);
    for (r, c) in [(1, 0), (2, 0)] {
        let e = a.element(r, c).unwrap();
        assert_eq!(e.class, ElementClass::Varying, "i{}{} with general parameters", r + 1, c + 1);
        assert!(e.mean.is_zero(), "i{}{}: mean {}", r + 1, c + 1, e.mean);
        assert!(e.notes.iter().any(|n| n.contains("no constant term")));
        // zero as soon as constant: the same equations
        assert_eq!(clauses(e.zero.as_ref().unwrap()), clauses(&e.constant));
    }
    // i31 = (I3yz − m3 d3y d3z) cos(θ2 + θ3) + (I3xz − m3 d3x d3z) sin(θ2 + θ3)
    assert_eq!(clauses(&a.element(2, 0).unwrap().constant), ["m3*d3y*d3z = I3yz", "m3*d3x*d3z = I3xz"]);
    assert_eq!(
        clauses(&a.element(1, 0).unwrap().constant),
        ["m2*d2y*d2z = I2yz", "a2*m3*d3z + m2*d2x*d2z = I2xz", "m3*d3y*d3z = I3yz", "m3*d3x*d3z = I3xz"]
    );
}

#[test]
fn fig3_paper_geometry_gives_the_corrected_conditions_of_paper_notes_4() {
    let (_, a) = fig3(&PAPER_GEOMETRY);
    assert_eq!(a.element(1, 0).unwrap().class, ElementClass::Zero);
    assert_eq!(a.element(2, 0).unwrap().class, ElementClass::Zero);
    assert_eq!(a.element(2, 1).unwrap().constant.text(), "d3x = 0 (a2, m3 ≠ 0)");
    // 1. d3x = 0; 2. I3xx = I3yy; 3. I2xx − I2yy = m2 d2x² + m3 a2²
    assert_eq!(clauses(&a.gim_constant), ["d3x = 0", "a2^2*m3 + m2*d2x^2 + I2yy = I2xx", "I3xx = I3yy"]);
    assert!(!a.gim_constant_diagonal.possible());
    assert_eq!(clauses(&a.gravity_conditions), ["d3x = 0", "a2*m3 + m2*d2x = 0"]);
    // 4. only if a1 ≠ 0: the mass centre of links 2 + 3 on axis 2
    let mut with_a1 = PAPER_GEOMETRY.to_vec();
    with_a1[0] = ("a1", 0.1);
    let (_, b) = fig3(&with_a1);
    assert_eq!(
        clauses(&b.gim_constant),
        ["d3x = 0", "a2^2*m3 + m2*d2x^2 + I2yy = I2xx", "I3xx = I3yy", "a2*m3 + m2*d2x = 0"]
    );
    // in general a1 stays an alternative (its default is 0)
    let (_, c) = fig3(&[]);
    assert!(clauses(&c.gim_constant).contains(&"a1 = 0 or a2*m3 + m2*d2x = 0".to_string()));
}

#[test]
fn parameters_meeting_the_conditions_make_the_gim_constant() {
    // paper geometry, d3x = 0, I3xx = I3yy, I2xx = I2yy + m2 d2x² + m3 a2² at the defaults
    // m2 = 0.7252, d2x = 0.25, m3 = 0.4029, a2 = 0.5, I2yy = 0.0154 (exact decimals)
    let mut set = PAPER_GEOMETRY.to_vec();
    set.extend([("m2", 0.7252), ("d2x", 0.25), ("m3", 0.4029), ("a2", 0.5), ("I2yy", 0.0154), ("I3yy", 0.005486)]);
    set.extend([("d3x", 0.0), ("I3xx", 0.005486), ("I2xx", 0.16145)]);
    let (_, a) = fig3(&set);
    assert!(a.gim_constant.always(), "{}", a.gim_constant.text());
    assert!(a.coriolis_vanishes);
    for e in &a.elements {
        assert_ne!(e.class, ElementClass::Varying, "i{}{} = {}", e.row, e.col, e.expression);
    }
    // one condition short: i11 varies again
    set.pop();
    let (_, b) = fig3(&set);
    assert_eq!(b.element(0, 0).unwrap().class, ElementClass::Varying);
    assert!(!b.coriolis_vanishes);
}

#[test]
fn symbolic_elements_equal_the_f64_kernel_at_the_defaults() {
    let (model, a) = fig3(&[]);
    let robot = model.substitute(&[]).unwrap();
    let defaults: Vec<f64> = model.symbols.iter().map(|s| s.default.unwrap()).collect();
    let mut ws = Workspace::new(&robot);
    for q in [[0.3, -1.1, 2.2], [-2.0, 0.7, -0.4]] {
        let gim = dynamics::gim(&robot, &mut ws, &q).unwrap().clone();
        let value = |atom: Atom| match atom {
            Atom::Param(k) => defaults[k],
            Atom::Cos(j) => q[j].cos(),
            Atom::Sin(j) => q[j].sin(),
            Atom::Displacement(j) => q[j],
        };
        let scale = (0..3).map(|i| gim.get(i, i)).fold(0.0, f64::max);
        for e in &a.elements {
            let (r, c) = (e.row - 1, e.col - 1);
            let s = e.poly.eval(&value);
            assert!(
                (s - gim.get(r, c)).abs() <= KERNEL_AGREEMENT * scale,
                "i{}{}: {s} vs {}",
                e.row,
                e.col,
                gim.get(r, c)
            );
        }
    }
}

#[test]
fn classes_agree_with_the_numeric_route_on_bundled_arms() {
    for name in ["planar-2r", "saha2006-fig3", "scara", "stanford", "puma560"] {
        let robot = model::bundled(name).unwrap();
        let numeric = analyze(&robot, &AnalyzeOptions::default()).unwrap();
        let symbolic = analyze_symbolic(&SymbolicModel::from_robot(&robot), &SymbolicOptions::default()).unwrap();
        for (n, s) in numeric.elements.iter().zip(&symbolic.elements) {
            assert_eq!((n.row, n.col), (s.row, s.col));
            assert_eq!(n.value.class, s.class, "{name} i{}{}", s.row, s.col);
            assert_eq!(n.value.depends_on, s.depends_on, "{name} i{}{}", s.row, s.col);
        }
        assert_eq!(numeric.gravity_vanishes, symbolic.gravity_vanishes, "{name}");
        assert_eq!(numeric.coriolis_vanishes, symbolic.coriolis_vanishes, "{name}");
        let pairs: Vec<[usize; 2]> = numeric.parallel_axes.iter().map(|p| p.joints).collect();
        assert_eq!(pairs, symbolic.parallel_axes, "{name}");
    }
}

#[test]
fn planar_2r_with_symbolic_inertia_and_a_prismatic_arm() {
    let mut m = SymbolicModel::from_robot(&model::bundled("planar-2r").unwrap());
    m.make_all_inertial_symbolic().unwrap();
    let a = analyze_symbolic(&m, &SymbolicOptions::default()).unwrap();
    // i21 = I2zz + m2 (d2x² + d2y² + a1 (d2x C2 − d2y S2)), a1 = 1 m a number
    let i21 = a.element(1, 0).unwrap();
    assert_eq!(i21.constant.text(), "d2x = 0 and d2y = 0 (m2 ≠ 0)");
    assert_eq!(a.element(1, 1).unwrap().class, ElementClass::Constant);
    assert!(!i21.zero.as_ref().unwrap().possible(), "parallel axes");
    // the SCARA quill (joint 3) is prismatic: elements are polynomials in q3, and still exact
    let scara =
        analyze_symbolic(&SymbolicModel::from_robot(&model::bundled("scara").unwrap()), &Default::default()).unwrap();
    assert_eq!(scara.dof, 4);
    assert!(scara.elements.iter().all(|e| !e.depends_on.contains(&1)));
}

#[test]
fn unknown_symbol_in_set_is_refused_with_the_known_names() {
    let model = SymbolicModel::load("saha2006-fig3-symbolic", &Default::default()).unwrap();
    let options = SymbolicOptions { set: vec![("a9".into(), 1.0)], ..Default::default() };
    let err = analyze_symbolic(&model, &options).unwrap_err();
    assert!(
        matches!(&err, denoc::Error::UnknownSymbol { name, known } if name == "a9" && known.iter().any(|k| k == "a2")),
        "{err:?}"
    );
    let options = SymbolicOptions { set: vec![("a2".into(), f64::NAN)], ..Default::default() };
    assert!(matches!(analyze_symbolic(&model, &options), Err(denoc::Error::NonFinite { .. })));
}

/// The symbolic model of a bundled arm or a random chain with its inertial parameters symbolic.
fn all_inertial_symbolic(robot: &denoc::Robot) -> SymbolicModel {
    let mut m = SymbolicModel::from_robot(robot);
    m.make_all_inertial_symbolic().unwrap();
    m
}

#[test]
fn size_estimate_bounds_the_terms_actually_computed() {
    let chain = |n, seed| denoc::Robot::new(model::samples::random_chain(n, seed, 0.3)).unwrap();
    let models = [
        SymbolicModel::load("saha2006-fig3-symbolic", &Default::default()).unwrap(),
        SymbolicModel::from_robot(&model::bundled("puma560").unwrap()),
        all_inertial_symbolic(&model::bundled("puma560").unwrap()),
        all_inertial_symbolic(&model::bundled("stanford").unwrap()),
        all_inertial_symbolic(&chain(4, 1)),
        all_inertial_symbolic(&chain(5, 2)),
    ];
    for m in &models {
        let estimate = estimate_size(&m.robot);
        let a = analyze_symbolic(m, &Default::default()).unwrap();
        let largest = a.elements.iter().map(|e| e.poly.len()).max().unwrap() as u64;
        let held: u64 = a.elements.iter().map(|e| e.poly.len() as u64).sum::<u64>()
            + a.gravity.iter().map(|g| g.poly.len() as u64).sum::<u64>();
        assert!(largest <= estimate.largest_element_terms, "{}: {largest} > {estimate:?}", m.robot.name());
        assert!(held <= estimate.terms, "{}: {held} > {estimate:?}", m.robot.name());
    }
    // a generic chain fills much of the bound (1057 of its 2496 terms in the largest element when measured)
    let m = all_inertial_symbolic(&chain(4, 1));
    let a = analyze_symbolic(&m, &Default::default()).unwrap();
    let largest = a.elements.iter().map(|e| e.poly.len()).max().unwrap() as u64;
    assert!(3 * largest > estimate_size(&m.robot).largest_element_terms, "{largest}");
}

#[test]
fn symbolic_problems_past_the_memory_limit_are_refused_before_computing() {
    // 12 joints with symbolic inertial parameters: tens of gigabytes, refused at once
    let chain = denoc::Robot::new(model::samples::random_chain(12, 3, 0.0)).unwrap();
    let m = all_inertial_symbolic(&chain);
    let estimate = estimate_size(&m.robot);
    assert!(estimate.bytes > 16 << 30, "{estimate:?}");
    match analyze_symbolic(&m, &Default::default()) {
        Err(denoc::Error::TooLarge { unit: "bytes", size, limit, hint: Some(_), .. }) => {
            assert_eq!((size, limit), (estimate.bytes, DEFAULT_MAX_MEMORY_BYTES))
        }
        other => panic!("{:?}", other.map(|a| a.dof)),
    }
    // every bundled arm fits the default limit
    for name in model::samples::names() {
        let m = all_inertial_symbolic(&model::bundled(name).unwrap());
        assert!(estimate_size(&m.robot).bytes < DEFAULT_MAX_MEMORY_BYTES, "{name}");
    }
    // the limit is an option: a small one refuses the PUMA, the default accepts it
    let puma = all_inertial_symbolic(&model::bundled("puma560").unwrap());
    let small = SymbolicOptions { max_memory_bytes: 1 << 20, ..Default::default() };
    assert!(matches!(analyze_symbolic(&puma, &small), Err(denoc::Error::TooLarge { limit: 1048576, .. })));
    // fixing symbols shrinks the problem: every mass centre and inertia of the 12-joint chain
    // set to its value leaves 12 masses
    let set: Vec<(String, f64)> =
        m.symbols.iter().filter(|s| !s.name.starts_with('m')).map(|s| (s.name.clone(), s.default.unwrap())).collect();
    let substituted =
        m.robot.map(|p| set.iter().fold(p.clone(), |acc, (name, v)| acc.substitute_value(m.atom(name).unwrap(), *v)));
    assert!(estimate_size(&substituted).bytes < estimate.bytes / 4);
}

#[test]
fn json_and_latex_forms() {
    let (_, a) = fig3(&[]);
    let j = a.to_json();
    assert_eq!(j["dof"], 3);
    assert_eq!(j["elements"].as_array().unwrap().len(), 6);
    let i32 = &j["elements"][4];
    assert_eq!((i32["row"].as_u64(), i32["col"].as_u64()), (Some(3), Some(2)));
    assert_eq!(i32["class"], "varying");
    assert_eq!(i32["depends_on"], serde_json::json!([3]));
    assert!(i32["amplitude"].is_null());
    assert_eq!(i32["conditions"], serde_json::json!(["d3x = 0", "d3y = 0"]));
    assert_eq!(j["coriolis_vanishes"], false);
    assert_eq!(j["gravity_vanishes"], false);
    let latex = a.to_latex();
    assert!(latex.starts_with("\\begin{align*}") && latex.trim_end().ends_with("\\end{align*}"));
    assert!(latex.contains(r"i_{32} &= "), "{latex}");
}

//! Numeric GIM analysis (issue 3): exact Fourier coefficients, classes, amplitudes, gravity,
//! parallel axes and the invariance system `A π = 0`, checked against closed forms, the
//! kernels and each other.

mod common;

use common::{general_link2, spatial_2r};
use denoc::analysis::{
    analyze, invariance_system, standard_parameters, Analysis, AnalyzeOptions, ElementClass, Target, Term, Wave,
};
use denoc::dynamics::{self, Workspace};
use denoc::model::dh::{DhConvention, DhLink, DhRow, DhTable};
use denoc::model::{self, samples, Inertial, Limits, RobotSpec};
use denoc::spatial::{JointKind, Sym3, Vec3};
use denoc::Robot;
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Fourier form vs kernel, relative to the element's scale sqrt(s_r s_c).
const REPRODUCE_RTOL: f64 = 1e-12;
/// Closed-form coefficients and amplitudes (a handful of roundings).
const CLOSED_FORM_TOL: f64 = 1e-12;
/// `A π` vs the arm's own coefficients, relative to the element's scale.
const CONSISTENCY_RTOL: f64 = 1e-10;

fn analysis(robot: &Robot) -> Analysis {
    analyze(robot, &AnalyzeOptions::default()).expect("numeric analysis")
}

fn class(a: &Analysis, row: usize, col: usize) -> ElementClass {
    a.element(row - 1, col - 1).unwrap().value.class
}

fn depends(a: &Analysis, row: usize, col: usize) -> Vec<usize> {
    a.element(row - 1, col - 1).unwrap().value.depends_on.clone()
}

/// The coefficient of the term with this index and wave (0 when absent).
fn coefficient(terms: &[Term], index: &[i32], wave: Wave) -> f64 {
    terms.iter().find(|t| t.index == index && t.wave == wave).map_or(0.0, |t| t.coefficient)
}

#[test]
fn planar_2r_classes_amplitudes_and_closed_form() {
    let robot = model::bundled("planar-2r").unwrap();
    let a = analysis(&robot);
    assert_eq!(a.dof, 2);
    assert_eq!(class(&a, 2, 2), ElementClass::Constant);
    assert_eq!(class(&a, 2, 1), ElementClass::Varying);
    assert_eq!(class(&a, 1, 1), ElementClass::Varying);
    assert_eq!(depends(&a, 1, 1), vec![2]);
    assert_eq!(depends(&a, 2, 1), vec![2]);
    assert!(a.elements.iter().all(|e| !e.value.depends_on.contains(&1)), "M depends on joint 1");

    // M11 = const + 2 m2 a1 l2 cos q2, M21 = const + m2 a1 l2 cos q2, M22 = I2 + m2 l2²,
    // with a1 the offset of joint 2, l2 = a2/2 the mass-centre distance of rod 2.
    let spec = model::bundled_spec("planar-2r").unwrap();
    let dh = spec.dh.as_ref().unwrap();
    let (a1, a2) = (dh.rows[0].a, dh.rows[1].a);
    let m2 = spec.links[1].inertial.mass;
    let l2 = robot.links()[1].inertial.com.norm();
    assert!((l2 - a2 / 2.0).abs() < CLOSED_FORM_TOL);
    let i2 = spec.links[1].inertial.inertia.zz; // about the mass centre, rod axis ⟂ z
    let m11 = &a.element(0, 0).unwrap().value;
    let m21 = &a.element(1, 0).unwrap().value;
    let m22 = &a.element(1, 1).unwrap().value;
    assert!((m11.amplitude.unwrap() - 4.0 * m2 * a1 * l2).abs() < CLOSED_FORM_TOL);
    assert!((m21.amplitude.unwrap() - 2.0 * m2 * a1 * l2).abs() < CLOSED_FORM_TOL);
    assert!(m11.amplitude_exact && m21.amplitude_exact);
    assert_eq!(m22.amplitude, Some(0.0));
    assert!((m22.mean - (i2 + m2 * l2 * l2)).abs() < CLOSED_FORM_TOL);
    assert!((coefficient(&m11.fourier.terms, &[0, 1], Wave::Cos) - 2.0 * m2 * a1 * l2).abs() < CLOSED_FORM_TOL);
    assert!(coefficient(&m11.fourier.terms, &[0, 1], Wave::Sin).abs() < CLOSED_FORM_TOL);
    // the bound 2 Σ|c| is attained by a single cosine
    assert!((m11.amplitude_bound.unwrap() - m11.amplitude.unwrap()).abs() < CLOSED_FORM_TOL);

    assert!(!a.coriolis_vanishes);
    assert!(!a.gravity_vanishes);
    assert_eq!(a.gravity_depends_on, vec![1, 2]);
    assert_eq!(a.gravity[1].value.depends_on, vec![1, 2]);

    // parallel axes 1, 2: the mean of M21 is the mean of M22, never zero
    assert_eq!(a.parallel_axes.len(), 1);
    let p = &a.parallel_axes[0];
    assert_eq!(p.joints, [1, 2]);
    assert_eq!(p.sign, 1.0);
    assert!((p.element_mean - p.diagonal_mean).abs() < CLOSED_FORM_TOL && p.element_mean > 0.0);
    assert_eq!(a.coupling.len(), 1);
    assert_eq!((a.coupling[0].joints, a.coupling[0].class), ([1, 2], ElementClass::Varying));
}

#[test]
fn expression_text_of_planar_2r() {
    let robot = model::bundled("planar-2r").unwrap();
    let a = analysis(&robot);
    // M11 = m1 a1²/3 + m2 (a1² + a2²/3) + I-terms ... + 2 m2 a1 l2 cos q2 (= 1.2 cos q2)
    let m11 = &a.element(0, 0).unwrap().value;
    assert!(m11.expression.ends_with(" + 1.2*cos(q2)"), "{}", m11.expression);
    assert_eq!(a.element(1, 0).unwrap().value.expression, "0.32 + 0.6*cos(q2)");
    assert_eq!(a.gravity[1].value.expression, "5.886*cos(q1 + q2)");
}

#[test]
fn saha2006_fig3_classes_and_corrected_expressions() {
    let robot = model::bundled("saha2006-fig3").unwrap();
    let a = analysis(&robot);
    assert_eq!(class(&a, 2, 1), ElementClass::Zero);
    assert_eq!(class(&a, 3, 1), ElementClass::Zero);
    assert_eq!(class(&a, 3, 3), ElementClass::Constant);
    assert_eq!(class(&a, 3, 2), ElementClass::Varying);
    assert_eq!(class(&a, 2, 2), ElementClass::Varying);
    assert_eq!(depends(&a, 3, 2), vec![3]);
    assert_eq!(depends(&a, 2, 2), vec![3]);
    assert_eq!(depends(&a, 1, 1), vec![2, 3]);
    assert!(!a.coriolis_vanishes);

    // corrected (14a, b): i33 = I3zz + m3 d3², i32 = I3zz + m3 (d3² + a2 d3 C3),
    // i22 = I2zz + m2 d2² + I3zz + m3 (a2² + d3² + 2 a2 d3 C3)   (docs/theory.md#the-fig-3-arm)
    let spec = model::bundled_spec("saha2006-fig3").unwrap();
    let dh = spec.dh.as_ref().unwrap();
    let (a2, a3) = (dh.rows[1].a, dh.rows[2].a);
    let (l2, l3) = (&spec.links[1].inertial, &spec.links[2].inertial);
    // the spec holds mass properties in the body frame of each link (origin on its joint
    // axis, x along the link): d_i is the x of the mass centre, here a_i / 2
    let (d2, d3) = (l2.com.x, l3.com.x);
    assert!((d2 - a2 / 2.0).abs() < CLOSED_FORM_TOL && (d3 - a3 / 2.0).abs() < CLOSED_FORM_TOL);
    let (m2, m3) = (l2.mass, l3.mass);
    let i33 = l3.inertia.zz + m3 * d3 * d3;
    let e33 = &a.element(2, 2).unwrap().value;
    let e32 = &a.element(2, 1).unwrap().value;
    let e22 = &a.element(1, 1).unwrap().value;
    assert!((e33.mean - i33).abs() < CLOSED_FORM_TOL);
    assert!((e32.mean - i33).abs() < CLOSED_FORM_TOL);
    assert!((coefficient(&e32.fourier.terms, &[0, 0, 1], Wave::Cos) - m3 * a2 * d3).abs() < CLOSED_FORM_TOL);
    let i22_mean = l2.inertia.zz + m2 * d2 * d2 + l3.inertia.zz + m3 * (a2 * a2 + d3 * d3);
    assert!((e22.mean - i22_mean).abs() < CLOSED_FORM_TOL);
    assert!((coefficient(&e22.fourier.terms, &[0, 0, 1], Wave::Cos) - 2.0 * m3 * a2 * d3).abs() < CLOSED_FORM_TOL);
    assert!((e22.amplitude.unwrap() - 4.0 * m3 * a2 * d3).abs() < CLOSED_FORM_TOL);

    // axes 2 and 3 are parallel, axis 1 is perpendicular to both
    assert_eq!(a.parallel_axes.iter().map(|p| p.joints).collect::<Vec<_>>(), vec![[2, 3]]);
    // gravity: axis 1 is vertical, so g1 vanishes; g2 and g3 depend on q2 (and q3)
    assert_eq!(a.gravity[0].value.class, ElementClass::Zero);
    assert_eq!(a.gravity[1].value.depends_on, vec![2, 3]);
    assert_eq!(a.gravity[2].value.depends_on, vec![2, 3]);
}

/// The structural bounds of docs/theory.md#degree-bounds on a term of element (r, c), 0-based.
fn within_bounds(kinds: &[JointKind], index: &[i32], r: usize, c: usize) -> bool {
    index.iter().enumerate().all(|(k, &h)| {
        let ok_kind = match kinds[k] {
            JointKind::Revolute => (-2..=2).contains(&h),
            JointKind::Prismatic => (0..=2).contains(&h),
        };
        ok_kind
            && if k <= c {
                h == 0
            } else if k <= r {
                h.abs() <= 1
            } else {
                true
            }
    })
}

/// Random joint values: angles on the circle, displacements in [−1, 1] m.
fn random_q(robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI),
            JointKind::Prismatic => rng.gen_range(-1.0..1.0),
        })
        .collect()
}

/// Random joint values in the analysis domain: angles on the circle, displacements within
/// the joint limits.
fn random_q_in_limits(robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    robot
        .joints()
        .iter()
        .map(|j| match (j.kind, j.limits) {
            (JointKind::Prismatic, Some(l)) => rng.gen_range(l.lower..=l.upper),
            _ => rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI),
        })
        .collect()
}

#[test]
fn fourier_form_reproduces_the_kernels_on_random_chains_with_prismatic_joints() {
    let mut rng = ChaCha8Rng::seed_from_u64(2006);
    let mut prismatic_seen = 0;
    for n in 1..=7 {
        let robot = Robot::new(samples::random_chain(n, 100 + n as u64, 0.3)).unwrap();
        prismatic_seen += robot.joints().iter().filter(|j| j.kind == JointKind::Prismatic).count();
        let a = analysis(&robot);
        assert!(a.structure_residual < a.tolerance, "n = {n}: residual {:e}", a.structure_residual);
        let kinds: Vec<JointKind> = robot.joints().iter().map(|j| j.kind).collect();
        for e in &a.elements {
            let (r, c) = (e.row - 1, e.col - 1);
            for t in &e.value.fourier.terms {
                assert!(within_bounds(&kinds, &t.index, r, c), "n = {n}: i{}{} term {:?}", e.row, e.col, t);
            }
            assert!(
                e.value.depends_on.iter().all(|&j| j > e.col),
                "i{}{} depends on {:?}",
                e.row,
                e.col,
                e.value.depends_on
            );
        }
        let mut ws = Workspace::new(&robot);
        for _ in 0..100 {
            let q = random_q(&robot, &mut rng);
            let gim = dynamics::gim(&robot, &mut ws, &q).unwrap().clone();
            for e in &a.elements {
                let (r, c) = (e.row - 1, e.col - 1);
                let err = (e.value.fourier.evaluate(&q) - gim.get(r, c)).abs();
                assert!(err <= REPRODUCE_RTOL * e.value.scale, "n = {n}, i{}{} at {q:?}: error {err:e}", e.row, e.col);
            }
            let g = dynamics::gravity(&robot, &mut ws, &q).unwrap().to_vec();
            for (i, ga) in a.gravity.iter().enumerate() {
                let err = (ga.value.fourier.evaluate(&q) - g[i]).abs();
                assert!(err <= REPRODUCE_RTOL * ga.value.scale, "n = {n}, g{} at {q:?}: error {err:e}", i + 1);
            }
        }
    }
    assert!(prismatic_seen >= 2, "the random chains must include prismatic joints");
}

#[test]
fn amplitudes_are_bracketed_by_samples_and_the_bound() {
    // the range found contains the values at 2000 random configurations of the domain
    // (prismatic joints within their limits), and the amplitude never exceeds the bound
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for name in ["puma560", "stanford", "saha2006-fig3"] {
        let robot = model::bundled(name).unwrap();
        let a = analysis(&robot);
        let mut ws = Workspace::new(&robot);
        let mut lo = vec![f64::INFINITY; a.elements.len()];
        let mut hi = vec![f64::NEG_INFINITY; a.elements.len()];
        for _ in 0..2000 {
            let q = random_q_in_limits(&robot, &mut rng);
            let gim = dynamics::gim(&robot, &mut ws, &q).unwrap();
            for (k, e) in a.elements.iter().enumerate() {
                let v = gim.get(e.row - 1, e.col - 1);
                lo[k] = lo[k].min(v);
                hi[k] = hi[k].max(v);
            }
        }
        for (k, e) in a.elements.iter().enumerate() {
            let v = &e.value;
            let (min, max) = (v.min.unwrap(), v.max.unwrap());
            let slack = 1e-12 * v.scale;
            assert!(
                min <= lo[k] + slack && max >= hi[k] - slack,
                "{name} i{}{}: [{min}, {max}] vs samples [{}, {}]",
                e.row,
                e.col,
                lo[k],
                hi[k]
            );
            assert!(v.amplitude.unwrap() <= v.amplitude_bound.unwrap() + slack, "{name} i{}{}", e.row, e.col);
        }
    }
}

#[test]
fn spatial_2r_classes_and_invariance_system() {
    let robot = spatial_2r(general_link2());
    let a = analysis(&robot);
    assert_eq!(class(&a, 2, 2), ElementClass::Constant);
    assert_eq!(class(&a, 2, 1), ElementClass::Varying);
    assert_eq!(class(&a, 1, 1), ElementClass::Varying);
    assert_eq!(depends(&a, 1, 1), vec![2]);
    assert_eq!(depends(&a, 2, 1), vec![2]);
    assert!(a.parallel_axes.is_empty());
    // M21 has first harmonics only (perpendicular axes): no constant term
    assert_eq!(a.element(1, 0).unwrap().value.mean, 0.0);

    // M11: cos q2, sin q2 ∝ h2x, h2y (through the offset a1), cos 2q2 ∝ IO2xx − IO2yy,
    // sin 2q2 ∝ IO2xy; M21: cos q2, sin q2 ∝ IO2yz, IO2xz — six independent rows.
    let constant = invariance_system(&robot, &Target::Constant).unwrap();
    assert_eq!(constant.involved(), vec!["h2x", "h2y", "IO2xx", "IO2yy", "IO2xy", "IO2xz", "IO2yz"]);
    assert_eq!((constant.rank, constant.nullity), (6, 14));
    // M21's constant term vanishes for every parameter choice: decoupling costs nothing more
    assert_eq!(constant.zero_mean_elements, vec![[2, 1]]);
    let decoupled = invariance_system(&robot, &Target::Decoupled).unwrap();
    assert_eq!((decoupled.rank, decoupled.nullity), (6, 14));

    // link 2 axisymmetric about axis 2 with its mass centre on the axis satisfies both: in
    // the distal DH frame 2 (α2 = 0) axis 2 is the z axis through (−a2, 0, 0)
    let balanced = spatial_2r(Inertial {
        mass: 2.0,
        com: Vec3::new(-0.5, 0.0, 0.0),
        inertia: Sym3::new(0.02, 0.02, 0.035, 0.0, 0.0, 0.0),
    });
    let pi = standard_parameters(&balanced);
    let residual = (&decoupled.a * &pi).amax();
    assert!(residual < 1e-12, "A π = {residual:e} for the balanced arm");
    let b = analysis(&balanced);
    assert!(b.coriolis_vanishes);
    assert_eq!(class(&b, 2, 1), ElementClass::Zero);
    // the general arm is not a solution
    assert!((&decoupled.a * standard_parameters(&robot)).amax() > 1e-3);
    // and the null-space basis is one
    assert!((&decoupled.a * &decoupled.null_space).amax() < 1e-9);
}

#[test]
fn planar_2r_invariance_system() {
    let robot = model::bundled("planar-2r").unwrap();
    // M constant ⇔ the mass centre of link 2 on axis 2: h2x = h2y = 0
    let constant = invariance_system(&robot, &Target::Constant).unwrap();
    assert_eq!(constant.involved(), vec!["h2x", "h2y"]);
    assert_eq!((constant.rank, constant.nullity), (2, 18));
    assert_eq!(constant.cols.len(), 20);
    assert!((&constant.a * &constant.null_space).amax() < 1e-9);
    // parameters that never enter the GIM of a planar arm about z: zero columns
    let absent: Vec<&str> = constant.absent.iter().map(|&j| constant.cols[j].name.as_str()).collect();
    for name in ["m1", "h1x", "h1y", "h1z", "IO1xx", "IO1yy", "h2z", "IO2xx", "IO2yy", "IO2xy", "IO2xz", "IO2yz"] {
        assert!(absent.contains(&name), "{name} should never enter the GIM: {absent:?}");
    }
    for name in ["IO1zz", "m2", "h2x", "h2y", "IO2zz"] {
        assert!(!absent.contains(&name), "{name} enters the GIM");
    }
    // decoupled adds the mean of M21, which is the mean of M22 = IO2zz about O2 (> 0 for a
    // physical link): the only extra row involves IO2zz alone
    let decoupled = invariance_system(&robot, &Target::Decoupled).unwrap();
    assert_eq!(decoupled.involved(), vec!["h2x", "h2y", "IO2zz"]);
    assert_eq!(decoupled.rank, 3);
    let mean_row = decoupled.rows.iter().position(|r| (r.row, r.col, r.basis.as_str()) == (2, 1, "1")).unwrap();
    let izz = decoupled.cols.iter().position(|c| c.name == "IO2zz").unwrap();
    for j in 0..decoupled.cols.len() {
        let expected = if j == izz { 1.0 } else { 0.0 };
        assert!((decoupled.a[(mean_row, j)] - expected).abs() < 1e-12);
    }
    // a partial target: M22 alone is constant for every parameter choice
    let m22 = invariance_system(&robot, &Target::Elements { elements: vec![(1, 1)], zero: false }).unwrap();
    assert_eq!((m22.rows.len(), m22.rank, m22.nullity), (0, 0, 20));
    // no element may depend on joint 2: the same two conditions
    let independent = invariance_system(&robot, &Target::IndependentOf { joints: vec![1] }).unwrap();
    assert_eq!(independent.involved(), vec!["h2x", "h2y"]);
    assert!(matches!(
        invariance_system(&robot, &Target::IndependentOf { joints: vec![5] }),
        Err(denoc::Error::OutOfRange { what: "joint", index: 6, count: 2, .. })
    ));
}

/// `A π_robot` must be the robot's own non-constant coefficients, row by row.
fn check_consistency(robot: &Robot) {
    let a = analysis(robot);
    let sys = invariance_system(robot, &Target::Constant).unwrap();
    let pi: DVector<f64> = standard_parameters(robot);
    let predicted = &sys.a * &pi;
    for (i, row) in sys.rows.iter().enumerate() {
        let e = &a.element(row.row - 1, row.col - 1).unwrap().value;
        let own = coefficient(&e.fourier.terms, &row.index, row.wave);
        let err = (predicted[i] - own).abs();
        assert!(
            err <= CONSISTENCY_RTOL * e.scale,
            "{}: i{}{} {}: A π = {} vs {own}",
            robot.name(),
            row.row,
            row.col,
            row.basis,
            predicted[i]
        );
    }
    // every varying term of the arm is a row of A
    for e in &a.elements {
        for t in e.value.fourier.terms.iter().filter(|t| !t.is_constant()) {
            assert!(
                sys.rows.iter().any(|r| (r.row, r.col) == (e.row, e.col) && r.index == t.index && r.wave == t.wave),
                "{}: term {:?} of i{}{} is not a row of A",
                robot.name(),
                t,
                e.row,
                e.col
            );
        }
    }
}

#[test]
fn invariance_system_is_consistent_with_the_analysis() {
    check_consistency(&model::bundled("planar-2r").unwrap());
    check_consistency(&model::bundled("saha2006-fig3").unwrap());
    check_consistency(&spatial_2r(general_link2()));
    check_consistency(&Robot::new(samples::random_chain(4, 11, 0.4)).unwrap());
}

#[test]
fn fig3_conditions_match_paper_notes() {
    // a1 = 0 in the bundled model, so the centre-of-mass condition on links 2+3 drops out;
    // the others (docs/theory.md#the-fig-3-arm) appear in the compiled frames' standard parameters
    let robot = model::bundled("saha2006-fig3").unwrap();
    let a = analyze(&robot, &AnalyzeOptions { conditions: true, ..Default::default() }).unwrap();
    let i32 = a.element(2, 1).unwrap();
    assert_eq!(i32.conditions, vec!["h3x = 0", "h3y = 0"]);
    // with h3 on the axis the mean of i32 is IO3zz about O3 = i33: zero only if IO3zz = 0
    assert_eq!(i32.zero_conditions, vec!["IO3zz = 0"]);
    let i11 = a.element(0, 0).unwrap();
    for c in ["h3x = 0", "h3y = 0", "IO3xx - IO3yy = 0", "IO3xy = 0", "IO2xy = 0"] {
        assert!(i11.conditions.iter().any(|x| x == c), "{c} missing from {:?}", i11.conditions);
    }
    // links 2+3 axisymmetric about axis 2: IO2xx − IO2yy balances m3 a2² (a2 = 0.5 m)
    assert!(i11.conditions.iter().any(|x| x == "IO2xx - IO2yy - 0.25*m3 = 0"), "{:?}", i11.conditions);
    assert!(a.element(2, 2).unwrap().conditions.is_empty());
}

#[test]
fn fig3_partial_target_on_the_parallel_block() {
    // the block of joints 2, 3 (0-based 1, 2): i22, i32, i33 constant ⇔ h3x = h3y = 0
    // (i32 = I3zz + m3 (d3² + a2 d3 C3) in general parameters: e3ᵀ I3 e3 + (e3 × h3)·(e2 × a23))
    let robot = model::bundled("saha2006-fig3").unwrap();
    let block = invariance_system(&robot, &Target::Block { joints: vec![1, 2], decoupled: false }).unwrap();
    assert_eq!(block.involved(), vec!["h3x", "h3y"]);
    assert_eq!(block.rank, 2);
    // diagonal as well: the mean of i32 is IO3zz about O3, which a physical link cannot zero
    let diagonal = invariance_system(&robot, &Target::Block { joints: vec![1, 2], decoupled: true }).unwrap();
    assert_eq!(diagonal.involved(), vec!["h3x", "h3y", "IO3zz"]);
    assert_eq!(diagonal.rank, 3);
}

#[test]
fn constant_gim_means_no_coriolis_terms() {
    // planar 2R with the mass centre of link 2 on axis 2: M constant, C ≡ 0
    let mut spec = model::bundled_spec("planar-2r").unwrap();
    // the spec holds link 2 in its body frame, origin on axis 2
    spec.links[1].inertial.com = Vec3::zero();
    let robot = Robot::new(spec).unwrap();
    let a = analysis(&robot);
    assert!(a.coriolis_vanishes);
    assert!(a.elements.iter().all(|e| e.value.class != ElementClass::Varying));
    let mut ws = Workspace::new(&robot);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..20 {
        let q = random_q(&robot, &mut rng);
        let qd = random_q(&robot, &mut rng);
        let c = dynamics::coriolis(&robot, &mut ws, &q, &qd).unwrap();
        assert!(c.max_abs() < 1e-12, "C = {c:?}");
    }
    // and the original arm has Coriolis terms
    assert!(!analysis(&model::bundled("planar-2r").unwrap()).coriolis_vanishes);
}

#[test]
fn gravity_along_the_first_axis_of_a_planar_arm_vanishes() {
    let mut spec: RobotSpec = model::bundled_spec("planar-3r").unwrap();
    spec.gravity = Vec3::new(0.0, 0.0, -9.81); // along the joint axes: a horizontal arm
    let a = analysis(&Robot::new(spec).unwrap());
    assert!(a.gravity_vanishes);
    assert!(a.gravity_depends_on.is_empty());
    assert!(a.gravity.iter().all(|g| g.value.class == ElementClass::Zero && g.value.expression == "0"));
}

/// Joint 1 revolute about z, joint 2 prismatic along the radial direction x1.
fn polar_arm(limits: Option<Limits>) -> Robot {
    let rows = vec![
        DhRow { a: 0.0, alpha: std::f64::consts::FRAC_PI_2, d: 0.0, theta: 0.0, kind: JointKind::Revolute },
        DhRow { a: 0.0, alpha: 0.0, d: 0.2, theta: std::f64::consts::FRAC_PI_2, kind: JointKind::Prismatic },
    ];
    let table = DhTable { convention: DhConvention::Standard, rows };
    let rod = |m: f64| Inertial {
        mass: m,
        com: Vec3::new(0.0, 0.0, -0.1),
        inertia: Sym3::new(0.01, 0.01, 0.002, 0.0, 0.0, 0.0),
    };
    let links = vec![
        DhLink { joint: "j1".into(), link: "l1".into(), inertial: rod(1.0), limits: None },
        DhLink { joint: "j2".into(), link: "l2".into(), inertial: rod(2.0), limits },
    ];
    Robot::new(table.to_spec("polar", "test", &links, Vec3::new(0.0, 0.0, -9.81))).unwrap()
}

#[test]
fn prismatic_joint_gives_a_polynomial_in_q() {
    let limits = Limits { lower: 0.0, upper: 0.5, velocity: 0.0, effort: 0.0 };
    let robot = polar_arm(Some(limits));
    let a = analysis(&robot);
    // M11 = I + m2 r(q2)², a quadratic in q2; M22 = m2; M21 = 0 (radial slide ⟂ rotation)
    let m11 = &a.element(0, 0).unwrap().value;
    assert_eq!(m11.class, ElementClass::Varying);
    assert_eq!(m11.depends_on, vec![2]);
    let m2 = robot.links()[1].inertial.mass;
    assert!((coefficient(&m11.fourier.terms, &[0, 2], Wave::Cos) - m2).abs() < CLOSED_FORM_TOL);
    assert_eq!(class(&a, 2, 2), ElementClass::Constant);
    assert!((a.element(1, 1).unwrap().value.mean - m2).abs() < CLOSED_FORM_TOL);
    assert_eq!(class(&a, 2, 1), ElementClass::Zero);
    assert!(m11.expression.contains("q2^2"), "{}", m11.expression);
    // exact range over the limits: M11 is monotonic on [0, 0.5] when r = q2 + offset ≥ 0
    let mut ws = Workspace::new(&robot);
    let at = |q2: f64, ws: &mut Workspace| dynamics::gim(&robot, ws, &[0.0, q2]).unwrap().get(0, 0);
    let expected = (at(0.5, &mut ws) - at(0.0, &mut ws)).abs();
    assert!(m11.amplitude_exact);
    assert!((m11.amplitude.unwrap() - expected).abs() < CLOSED_FORM_TOL, "{:?} vs {expected}", m11.amplitude);
    // without limits the variation is unbounded
    let free = analysis(&polar_arm(None));
    assert_eq!(free.element(0, 0).unwrap().value.amplitude, None);
}

#[test]
fn json_contract_of_analyze() {
    let robot = model::bundled("saha2006-fig3").unwrap();
    let json: serde_json::Value = serde_json::from_str(&analysis(&robot).to_json().unwrap()).unwrap();
    assert_eq!(json["dof"], 3);
    assert_eq!(json["coriolis_vanishes"], false);
    assert_eq!(json["gravity_vanishes"], false);
    let elements = json["elements"].as_array().unwrap();
    assert_eq!(elements.len(), 6);
    let e21 = elements.iter().find(|e| e["row"] == 2 && e["col"] == 1).unwrap();
    assert_eq!(e21["class"], "zero");
    assert_eq!(e21["expression"], "0");
    let e11 = elements.iter().find(|e| e["row"] == 1 && e["col"] == 1).unwrap();
    assert_eq!(e11["class"], "varying");
    assert_eq!(e11["depends_on"], serde_json::json!([2, 3]));
    assert!(e11["amplitude"].as_f64().unwrap() > 0.0);
    assert!(e11["conditions"].is_array());
    assert!(e11["terms"].as_array().unwrap().iter().all(|t| t["index"].is_array() && t["coefficient"].is_number()));
    for e in elements {
        assert!(e["row"].as_u64() >= e["col"].as_u64());
    }
}

#[test]
fn oversized_grid_is_refused_with_a_reason() {
    let robot = model::bundled("puma560").unwrap();
    let options = AnalyzeOptions { max_grid_points: 100, ..Default::default() };
    match analyze(&robot, &options) {
        // column 0's grid: 5 angles for each of joints 2..6
        Err(denoc::Error::TooLarge { unit: "grid points", size: 3125, limit: 100, .. }) => {}
        other => panic!("{:?}", other.map(|a| a.dof)),
    }
    for tolerance in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            analyze(&robot, &AnalyzeOptions { tolerance, ..Default::default() }),
            Err(denoc::Error::InvalidOption { ref what, .. }) if what == "analysis tolerance"
        ));
    }
}

/// An arm whose numbers overflow the dynamics is refused, naming the link and the field,
/// instead of having every element called zero (issue 14): by `Robot::new` for a model, and by
/// the analysis itself for a robot assembled without validation (`Robot::from_compiled`).
#[test]
fn arm_whose_dynamics_overflow_is_refused_naming_link_and_field() {
    type Change = fn(&mut RobotSpec);
    let cases: [(&str, Change); 3] = [
        ("mass", |s| s.links[1].inertial.mass = 1e308),
        ("com", |s| s.links[2].inertial.com = Vec3::new(1e200, 0.0, 0.0)),
        ("inertia", |s| {
            s.links[0].inertial.inertia = Sym3 { xx: 1e308, yy: 1e308, zz: 1e308, xy: 0.0, xz: 0.0, yz: 0.0 }
        }),
    ];
    let puma = model::bundled("puma560").unwrap();
    for (field, change) in cases {
        let mut spec = model::bundled_spec("puma560").unwrap();
        change(&mut spec);
        match Robot::new(spec.clone()) {
            Err(denoc::Error::InvalidModel { problems, .. }) => {
                assert!(
                    problems.iter().any(|p| p.field == field || (field == "com" && p.field == "mass")),
                    "{problems:?}"
                )
            }
            other => panic!("{field}: accepted ({:?})", other.map(|r| r.dof())),
        }
        // the same numbers in an unvalidated robot, on the same link
        let mut links = puma.links().to_vec();
        let k = match field {
            "mass" => 1,
            "com" => 2,
            _ => 0,
        };
        links[k].inertial = match field {
            "mass" => denoc::model::Inertial { mass: 1e308, ..links[k].inertial.clone() },
            "com" => denoc::model::Inertial { com: Vec3::new(1e200, 0.0, 0.0), ..links[k].inertial.clone() },
            _ => denoc::model::Inertial {
                inertia: Sym3 { xx: 1e308, yy: 1e308, zz: 1e308, xy: 0.0, xz: 0.0, yz: 0.0 },
                ..links[k].inertial.clone()
            },
        };
        let raw = Robot::from_compiled(
            "raw".into(),
            "test".into(),
            "base".into(),
            puma.joints().to_vec(),
            links,
            puma.gravity().clone(),
            None,
            vec![],
        );
        match analyze(&raw, &AnalyzeOptions::default()) {
            Err(denoc::Error::NotPhysical { what, .. }) => {
                assert!(what.starts_with("link '") && what.ends_with(field), "{what}")
            }
            other => panic!("{field}: {:?}", other.map(|a| a.elements[0].value.class)),
        }
    }
    // large but finite numbers are analysed: a 1e90 kg link
    let mut spec = model::bundled_spec("puma560").unwrap();
    spec.links[5].inertial.mass = 1e90;
    let a = analyze(&Robot::new(spec).unwrap(), &AnalyzeOptions::default()).unwrap();
    assert_eq!(a.element(0, 0).unwrap().value.class, ElementClass::Varying);
}

/// The one parallel-axes test and the analysis agree: PUMA's shoulder and elbow.
#[test]
fn parallel_axes_of_the_analysis_come_from_the_one_test() {
    let robot = model::bundled("puma560").unwrap();
    let a = analysis(&robot);
    let pairs = denoc::analysis::parallel_axes(&robot).unwrap();
    assert_eq!(a.parallel_axes.iter().map(|p| p.joints).collect::<Vec<_>>(), [[2, 3]]);
    assert_eq!(pairs.iter().map(|p| [p.joints[0] + 1, p.joints[1] + 1]).collect::<Vec<_>>(), [[2, 3]]);
    // its mean is the composite inertia about axis 3: the diagonal element's mean
    let p = &a.parallel_axes[0];
    assert!((p.element_mean - p.sign * p.diagonal_mean).abs() < 1e-12 * p.diagonal_mean);
}

/// The numeric conditions say what their names mean (issue 14: `I2xx` meant the inertia about
/// the origin here and about the mass centre in the symbolic output).
#[test]
fn conditions_come_with_the_meaning_of_their_names() {
    let robot = denoc::model::bundled("planar-2r").unwrap();
    let a = analyze(&robot, &AnalyzeOptions { conditions: true, ..AnalyzeOptions::default() }).unwrap();
    assert!(a.elements.iter().any(|e| e.zero_conditions.iter().any(|c| c.contains("IO2zz"))), "{:?}", a.elements);
    assert!(a.notes.iter().any(|n| n.contains("IO_kxx") && n.contains("about the frame origin")), "{:?}", a.notes);
    let plain = analyze(&robot, &AnalyzeOptions::default()).unwrap();
    assert!(!plain.notes.iter().any(|n| n.contains("IO_kxx")), "no conditions, no legend");
}

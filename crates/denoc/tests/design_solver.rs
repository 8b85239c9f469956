//! Known-answer tests of the design module: pseudo-inertia, the Dykstra solver, counter-masses.
//!
//! The solver's metric is recomputed here from its documented definition
//! (X = (w/m_s) S J S, S = diag(1/ℓ, 1/ℓ, 1/ℓ, 1), Frobenius distance), so the closed forms do
//! not reuse solver internals.

use denoc::design::{
    realize, robot_parameters, robot_with_parameters, solve, DesignProblem, LinkScale, Margin, PseudoInertia,
    SolverOptions, Status,
};
use denoc::dynamics::{self, Workspace};
use denoc::model::{self, samples};
use denoc::model::{spatial_inertia_of, standard_parameters_of, LinkParameters};
use denoc::spatial::{Sym3, Vec3};
use denoc::{Error, Robot};
use nalgebra::{DMatrix, DVector, Matrix3, Matrix4, SMatrix, SVector, SymmetricEigen, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Round trips of the parameter conversions (relative).
const ROUND_TRIP_RTOL: f64 = 1e-13;
/// Agreement of the solver with a closed form or an independent method (relative).
const CLOSED_FORM_RTOL: f64 = 1e-8;
/// Residual of the targets the solver must reach (relative).
const RESIDUAL_RTOL: f64 = 1e-9;
/// Reproduction of an added body by its counter-masses (relative to ‖ΔJ‖).
const REALIZE_RTOL: f64 = 1e-12;
/// Optimality / complementarity slack in scaled units.
const KKT_TOL: f64 = 1e-9;

type V10 = SVector<f64, 10>;

// ------------------------------------------------------------------------------------------
// helpers

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random physical link: mass, mass centre within `reach`, box-like central inertia.
fn random_link(r: &mut ChaCha8Rng, reach: f64) -> LinkParameters {
    let m = r.gen_range(0.5..5.0);
    let c = Vec3::new(r.gen_range(-reach..reach), r.gen_range(-reach..reach), r.gen_range(-reach..reach));
    let (a, b, cc) = (r.gen_range(0.05..0.5), r.gen_range(0.05..0.5), r.gen_range(0.05..0.5));
    let k = m / 12.0;
    let ic = Sym3::new(k * (b * b + cc * cc), k * (a * a + cc * cc), k * (a * a + b * b), 0.0, 0.0, 0.0);
    let rot = random_rotation(r);
    let ic = ic.rotated(&rot);
    PseudoInertia::from_mass_com(m, &c, &ic).parameters()
}

fn random_rotation(r: &mut ChaCha8Rng) -> denoc::spatial::Mat3 {
    use denoc::spatial::Mat3;
    let mut ang = || {
        let t: f64 = r.gen_range(-3.1..3.1);
        (t.cos(), t.sin())
    };
    let (c1, s1) = ang();
    let (c2, s2) = ang();
    let (c3, s3) = ang();
    Mat3::rot_z(c1, s1).mul_mat(&Mat3::rot_y(c2, s2)).mul_mat(&Mat3::rot_x(c3, s3))
}

fn stack(links: &[LinkParameters]) -> DVector<f64> {
    DVector::from_iterator(10 * links.len(), links.iter().flat_map(|p| p.iter().copied()))
}

fn block(v: &DVector<f64>, k: usize) -> LinkParameters {
    let mut p = [0.0; 10];
    p.copy_from_slice(&v.as_slice()[10 * k..10 * k + 10]);
    p
}

/// The documented scaled pseudo-inertia X = (w/m_s) S J S.
fn scaled(p: &LinkParameters, s: LinkScale, weight: f64) -> Matrix4<f64> {
    let l = 1.0 / s.length;
    let sm = Matrix4::from_diagonal(&Vector4::new(l, l, l, 1.0));
    sm * PseudoInertia::from_parameters(p).matrix() * sm * (weight / s.mass)
}

/// Weighted distance between two stacked parameter vectors under the problem's metric.
fn distance(problem: &DesignProblem, x: &DVector<f64>, y: &DVector<f64>) -> f64 {
    (0..problem.n_links())
        .map(|k| {
            let o = &problem.links[k];
            (scaled(&block(x, k), o.scale, o.weight) - scaled(&block(y, k), o.scale, o.weight)).norm_squared()
        })
        .sum::<f64>()
        .sqrt()
}

fn min_eig(m: &Matrix4<f64>) -> f64 {
    SymmetricEigen::new(*m).eigenvalues.min()
}

fn rel(a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    (a - b).norm() / a.norm().max(b.norm()).max(f64::MIN_POSITIVE)
}

/// x = vec(X): diagonal, then √2 × (12, 13, 23, 14, 24, 34) — the documented coordinates.
fn vec_of(x: &Matrix4<f64>) -> V10 {
    let s = std::f64::consts::SQRT_2;
    V10::from([
        x[(0, 0)],
        x[(1, 1)],
        x[(2, 2)],
        x[(3, 3)],
        s * x[(0, 1)],
        s * x[(0, 2)],
        s * x[(1, 2)],
        s * x[(0, 3)],
        s * x[(1, 3)],
        s * x[(2, 3)],
    ])
}

fn mat_of(v: &V10) -> Matrix4<f64> {
    let s = std::f64::consts::SQRT_2;
    Matrix4::new(
        v[0],
        v[4] / s,
        v[5] / s,
        v[7] / s,
        v[4] / s,
        v[1],
        v[6] / s,
        v[8] / s,
        v[5] / s,
        v[6] / s,
        v[2],
        v[9] / s,
        v[7] / s,
        v[8] / s,
        v[9] / s,
        v[3],
    )
}

/// The linear map π ↦ x of one link (10x10), from the documented definition.
fn q_matrix(s: LinkScale, weight: f64) -> SMatrix<f64, 10, 10> {
    let mut q = SMatrix::<f64, 10, 10>::zeros();
    for i in 0..10 {
        let mut e = [0.0; 10];
        e[i] = 1.0;
        q.set_column(i, &vec_of(&scaled(&e, s, weight)));
    }
    q
}

/// The positive part (A + |A|)/2 of a symmetric matrix, with |A| = V Σ Vᵀ from an SVD
/// A = U Σ Vᵀ: independent of the eigensolvers under test.
fn psd_part(m: &Matrix4<f64>) -> Matrix4<f64> {
    let svd = m.svd(false, true);
    let v_t = svd.v_t.unwrap();
    let abs = v_t.transpose() * Matrix4::from_diagonal(&svd.singular_values) * v_t;
    (m + abs) * 0.5
}

// ------------------------------------------------------------------------------------------
// pseudo-inertia

#[test]
fn pseudo_inertia_round_trips() {
    let mut r = rng(1);
    for _ in 0..50 {
        let p = random_link(&mut r, 0.4);
        let j = PseudoInertia::from_parameters(&p);
        let back = j.parameters();
        let scale = p.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        for i in 0..10 {
            assert!((back[i] - p[i]).abs() <= ROUND_TRIP_RTOL * scale, "π → J → π, entry {i}");
        }
        assert_eq!(standard_parameters_of(&spatial_inertia_of(&p)), p);
        let (m, c, ic) = j.mass_com_inertia().expect("positive mass");
        let again = PseudoInertia::from_mass_com(m, &c, &ic);
        assert!((again.matrix() - j.matrix()).norm() <= ROUND_TRIP_RTOL * j.matrix().norm());
        // Σ = ∫ r rᵀ dm: its trace is half the trace of I_O.
        assert!((j.second_moment().trace() - 0.5 * (p[4] + p[5] + p[6])).abs() <= ROUND_TRIP_RTOL * scale);
        assert!(j.min_eigenvalue() > 0.0, "a box-like body is strictly realizable");
    }
}

#[test]
fn pseudo_inertia_of_point_masses_is_their_sum() {
    // Three point masses: J = Σ m [p;1][p;1]ᵀ; the parameters are the textbook ones.
    let pts = [(1.0, Vec3::new(0.1, 0.2, -0.3)), (2.0, Vec3::new(-0.4, 0.0, 0.5)), (0.5, Vec3::new(0.0, 0.3, 0.0))];
    let j = pts
        .iter()
        .fold(PseudoInertia::from_matrix(&Matrix4::zeros()), |a, (m, p)| a + PseudoInertia::point_mass(*m, p));
    let p = j.parameters();
    let m: f64 = pts.iter().map(|(m, _)| m).sum();
    let ixx: f64 = pts.iter().map(|(m, q)| m * (q.y * q.y + q.z * q.z)).sum();
    let ixy: f64 = pts.iter().map(|(m, q)| -m * q.x * q.y).sum();
    let hz: f64 = pts.iter().map(|(m, q)| m * q.z).sum();
    assert!((p[0] - m).abs() < 1e-15 && (p[4] - ixx).abs() < 1e-15 && (p[7] - ixy).abs() < 1e-15);
    assert!((p[3] - hz).abs() < 1e-15);
}

#[test]
fn psd_iff_triangle_inequality() {
    // Principal central moments (1, 1, s): physical iff s ≤ 2 (triangle inequality).
    for (s, physical) in [(1.5, true), (1.99, true), (2.01, false), (3.0, false)] {
        let j = PseudoInertia::from_mass_com(1.0, &Vec3::new(0.3, -0.2, 0.1), &Sym3::new(1.0, 1.0, s, 0.0, 0.0, 0.0));
        assert_eq!(j.min_eigenvalue() >= 0.0, physical, "moments (1, 1, {s})");
        assert_eq!(j.is_physical(1e-12), physical);
    }
    // Negative mass is never physical.
    let j = PseudoInertia::from_mass_com(-1.0, &Vec3::zero(), &Sym3::new(1.0, 1.0, 1.0, 0.0, 0.0, 0.0));
    assert!(j.min_eigenvalue() < 0.0);
}

#[test]
fn projection_onto_shifted_cone_satisfies_kkt() {
    // P = proj of Y onto {X ⪰ F}: P − F ⪰ 0, P − Y ⪰ 0, ⟨P − F, P − Y⟩ = 0.
    let mut r = rng(2);
    for _ in 0..50 {
        let y = Matrix4::from_fn(|_, _| r.gen_range(-1.0..1.0));
        let y = (y + y.transpose()) * 0.5;
        let f = PseudoInertia::margin_matrix(0.05, 1.0, 0.5);
        let p = denoc::design::project_psd(&y, &f);
        assert!(min_eig(&(p - f)) >= -1e-14);
        assert!(min_eig(&(p - y)) >= -1e-14);
        assert!(((p - f).dot(&(p - y))).abs() <= 1e-14);
    }
}

#[test]
fn projection_is_exact_where_nalgebra_symmetric_eigen_fails() {
    // Regression: a nearly diagonal shifted pseudo-inertia with eigenvalues ±2.69 on which
    // nalgebra 0.33's SymmetricEigen pairs eigenvectors with the wrong eigenvalues
    // (dimforge/nalgebra#1109); the projection must still satisfy its KKT conditions.
    #[rustfmt::skip]
    let z = Matrix4::new(
        -1.7033188514913746, -1.2192749249466187e-15, 5.923245625029115e-16, 0.8618497484725592,
        -1.2192749249466187e-15, 2.6984786629313287, 7.518092270770562e-16, 4.1468140203929444e-16,
        5.923245625029115e-16, 7.518092270770562e-16, 0.004840188560046134, 7.611852005806998e-16,
        0.8618497484725592, 4.1468140203929444e-16, 7.611852005806998e-16, 1.0,
    );
    #[rustfmt::skip]
    let f = Matrix4::new(
        0.9903196228799084, 0.0, 0.0, 0.8618497484725592,
        0.0, 0.004840188560045949, 0.0, 0.0,
        0.0, 0.0, 0.004840188560045949, 0.0,
        0.8618497484725592, 0.0, 0.0, 1.0,
    );
    let p = denoc::design::project_psd(&z, &f);
    assert!(min_eig(&(p - f)) >= -1e-14);
    assert!(min_eig(&(p - z)) >= -1e-14);
    assert!((p - f).dot(&(p - z)).abs() <= 1e-14);
    let (lambda, v) = denoc::design::symmetric_eigen(&(z - f));
    assert!((v * Matrix4::from_diagonal(&lambda) * v.transpose() - (z - f)).norm() <= 1e-14);
}

// ------------------------------------------------------------------------------------------
// robot <-> π

#[test]
fn robot_parameters_round_trip_keeps_the_dynamics() {
    for name in ["planar-2r", "puma560", "saha2006-fig3"] {
        let robot = model::bundled(name).unwrap();
        let pi = robot_parameters(&robot);
        let again = robot_with_parameters(&robot, &pi).unwrap();
        let q: Vec<f64> = (0..robot.dof()).map(|i| 0.3 + 0.4 * i as f64).collect();
        let (mut w1, mut w2) = (Workspace::new(&robot), Workspace::new(&again));
        let g1 = dynamics::gim(&robot, &mut w1, &q).unwrap().to_dmatrix();
        let g2 = dynamics::gim(&again, &mut w2, &q).unwrap().to_dmatrix();
        assert!((&g1 - &g2).norm() <= ROUND_TRIP_RTOL * g1.norm(), "{name}");
        assert!(rel(&robot_parameters(&again), &pi) <= ROUND_TRIP_RTOL, "{name}");
    }
}

#[test]
fn robot_with_unphysical_parameters_is_refused_naming_the_link() {
    let robot = model::bundled("planar-2r").unwrap();
    let mut pi = robot_parameters(&robot);
    pi[10] = -1.0; // link 2 mass
    match robot_with_parameters(&robot, &pi) {
        Err(Error::InvalidModel { problems, .. }) => {
            assert!(problems.iter().any(|p| p.name == "link2" && p.field == "mass"), "{problems:?}")
        }
        other => panic!("expected InvalidModel, got {other:?}"),
    }
    assert!(matches!(robot_with_parameters(&robot, &DVector::zeros(19)), Err(Error::DimensionMismatch { .. })));
}

// ------------------------------------------------------------------------------------------
// (a) no targets: the nearest realizable point

#[test]
fn no_targets_leaves_a_physical_arm_unchanged() {
    let robot = Robot::new(samples::random_chain(5, 7, 0.0)).unwrap();
    let pi0 = robot_parameters(&robot);
    let problem = DesignProblem::new(DMatrix::zeros(0, 50), DVector::zeros(0), pi0.clone()).unwrap();
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged);
    assert!(rel(&sol.pi, &pi0) <= ROUND_TRIP_RTOL, "moved by {}", rel(&sol.pi, &pi0));
    assert!(sol.links.iter().all(|l| l.margin > 0.0 && l.active.is_empty()));
}

#[test]
fn no_targets_projects_unphysical_links_onto_the_margin_cone() {
    let mut r = rng(3);
    // Links 1 and 3 violate the triangle inequality / have negative mass; link 2 is fine.
    let bad1 =
        PseudoInertia::from_mass_com(2.0, &Vec3::new(0.2, 0.0, 0.1), &Sym3::new(0.01, 0.01, 0.05, 0.0, 0.0, 0.0));
    let good = random_link(&mut r, 0.3);
    let mut bad3 = random_link(&mut r, 0.3);
    bad3[0] = -0.2;
    let pi0 = stack(&[bad1.parameters(), good, bad3]);
    let mut problem = DesignProblem::new(DMatrix::zeros(0, 30), DVector::zeros(0), pi0.clone()).unwrap();
    problem.links[2].scale = LinkScale { mass: 1.0, length: 0.3 };
    for l in &mut problem.links {
        l.margin = Margin::Relative(1e-3);
    }
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged);
    for k in 0..3 {
        let o = &problem.links[k];
        let x = scaled(&sol.link(k), o.scale, o.weight);
        let x0 = scaled(&problem.original(k), o.scale, o.weight);
        let e = Matrix4::identity() * (1e-3 * o.weight); // scaled margin floor ε w 1
                                                         // KKT of the projection onto {X ⪰ E}, independently of the solver's code.
        assert!(min_eig(&(x - e)) >= -KKT_TOL, "link {k} inside");
        assert!(min_eig(&(x - x0)) >= -KKT_TOL, "link {k}: the change is the negative part");
        assert!((x - e).dot(&(x - x0)).abs() <= KKT_TOL, "link {k} complementarity");
    }
    let untouched = DVector::from_row_slice(&block(&sol.pi, 1));
    assert!(rel(&untouched, &DVector::from_row_slice(&good)) <= ROUND_TRIP_RTOL, "the physical link is untouched");
    assert!(sol.links[0].active.contains(&denoc::design::Constraint::Margin));
}

// ------------------------------------------------------------------------------------------
// (b) one linear target, realizability inactive: closed forms

#[test]
fn first_moment_target_moves_the_mass_centre_onto_the_axis() {
    let mut r = rng(4);
    // A compact link 2 (mass centre off every axis): zeroing h_x keeps it well inside the cone.
    let link2 = PseudoInertia::from_mass_com(
        2.0,
        &Vec3::new(0.15, 0.05, -0.03),
        &Sym3::new(0.05, 0.06, 0.07, 0.004, -0.003, 0.002),
    );
    let links = [random_link(&mut r, 0.2), link2.parameters()];
    let pi0 = stack(&links);
    let mut a = DMatrix::zeros(1, 20);
    a[(0, 11)] = 1.0; // link 2 h_x = 0
    let problem = DesignProblem::new(a, DVector::zeros(1), pi0.clone()).unwrap();
    // Closed form in the documented metric: h_x enters one entry of X only (X₁₄ = w h_x/(m_s ℓ)),
    // so the nearest point sets h_x = 0 and keeps every other parameter.
    let mut expected = pi0.clone();
    expected[11] = 0.0;
    let o = &problem.links[1];
    let e = PseudoInertia::margin_matrix(denoc::design::DEFAULT_MARGIN, o.scale.mass, o.scale.length);
    assert!(min_eig(&(PseudoInertia::from_parameters(&block(&expected, 1)).matrix() - e)) > 0.0, "PSD inactive");
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged);
    assert!(rel(&sol.pi, &expected) <= CLOSED_FORM_RTOL, "{}", rel(&sol.pi, &expected));
    let (_, c, _) = PseudoInertia::from_parameters(&sol.link(1)).mass_com_inertia().unwrap();
    assert!(c.x.abs() < 1e-12);
    assert!(sol.residual.relative < RESIDUAL_RTOL);
}

#[test]
fn mass_centre_position_target_matches_the_weighted_closed_form() {
    // c_x = −0.1 ⇔ h_x + 0.1 m = 0: mixes mass and first moment, so the metric decides the split.
    let p0 = PseudoInertia::from_mass_com(
        1.2,
        &Vec3::new(0.08, -0.04, 0.02),
        &Sym3::new(0.03, 0.035, 0.04, 0.002, 0.001, -0.002),
    )
    .parameters();
    let pi0 = stack(&[p0]);
    let mut a = DMatrix::zeros(1, 10);
    a[(0, 0)] = 0.1;
    a[(0, 1)] = 1.0;
    let mut problem = DesignProblem::new(a.clone(), DVector::zeros(1), pi0.clone()).unwrap();
    problem.links[0].scale = LinkScale { mass: 1.7, length: 0.25 };
    problem.links[0].weight = 2.0;
    let (s, w) = (problem.links[0].scale, problem.links[0].weight);
    // Nearest point of the hyperplane aᵀπ = 0 in the metric G = QᵀQ: π = π₀ − G⁻¹a (aᵀπ₀)/(aᵀG⁻¹a).
    let q = q_matrix(s, w);
    let g_inv = (q.transpose() * q).try_inverse().unwrap();
    let av = V10::from_iterator(a.row(0).iter().copied());
    let p0v = V10::from(p0);
    let expected = p0v - g_inv * av * (av.dot(&p0v) / av.dot(&(g_inv * av)));
    let exp_arr: LinkParameters = expected.into();
    let e = PseudoInertia::margin_matrix(denoc::design::DEFAULT_MARGIN, s.mass, s.length);
    assert!(min_eig(&(PseudoInertia::from_parameters(&exp_arr).matrix() - e)) > 0.0, "PSD inactive");
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged);
    let got = DVector::from_row_slice(&sol.link(0));
    let want = DVector::from_row_slice(&exp_arr);
    assert!(rel(&got, &want) <= CLOSED_FORM_RTOL, "{}", rel(&got, &want));
    let (_, c, _) = PseudoInertia::from_parameters(&sol.link(0)).mass_com_inertia().unwrap();
    assert!((c.x + 0.1).abs() < 1e-12, "c_x = {}", c.x);
    // Only m and h_x change (the row touches X₄₄ and X₁₄ only).
    for i in 2..10 {
        assert!((sol.link(0)[i] - p0[i]).abs() <= ROUND_TRIP_RTOL * p0[0], "parameter {i}");
    }
}

// ------------------------------------------------------------------------------------------
// (c) a target that forces a link degenerate

#[test]
fn zero_mass_target_is_infeasible_and_names_the_link() {
    let mut r = rng(6);
    let pi0 = stack(&[random_link(&mut r, 0.2), random_link(&mut r, 0.2), random_link(&mut r, 0.2)]);
    let mut a = DMatrix::zeros(2, 30);
    a[(0, 10)] = 1.0; // link 2: m = 0
    a[(1, 1)] = 1.0; // link 1: h_x = 0 (feasible on its own)
    let mut problem = DesignProblem::new(a, DVector::zeros(2), pi0).unwrap();
    for l in &mut problem.links {
        l.margin = Margin::Relative(1e-3);
    }
    problem.links[1].name = "forearm".into();
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Infeasible, "{}", sol.explain());
    assert_eq!(sol.forced_degenerate(), vec![1], "{}", sol.explain());
    assert!(sol.explain().contains("forearm"), "{}", sol.explain());
    // The reported design meets the targets; its link 2 violates the margin (mass 0)...
    assert!(sol.residual.relative < RESIDUAL_RTOL);
    assert!(sol.links[1].margin < 0.0);
    // ...and the realizable alternative keeps link 2 on its margin at the cost of a residual.
    assert!(sol.links[1].realizable_margin >= 0.0);
    assert!(sol.realizable_residual.absolute > 0.0);
    assert!(sol.pi_realizable[10] > 0.0);
    // The other links are fine in both points.
    for k in [0, 2] {
        assert!(!sol.links[k].forced_degenerate && sol.links[k].margin >= 0.0, "link {k}");
    }
}

#[test]
fn conflicting_fixed_parameters_are_inconsistent() {
    let mut r = rng(7);
    let p0 = random_link(&mut r, 0.2);
    let mut a = DMatrix::zeros(1, 10);
    a[(0, 0)] = 1.0;
    let b = DVector::from_element(1, p0[0] + 1.0); // m = m₀ + 1 ...
    let mut problem = DesignProblem::new(a, b, stack(&[p0])).unwrap();
    problem.links[0] = problem.links[0].clone().fix_mass(); // ... and m held at m₀
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::InconsistentConstraints);
    assert!(sol.residual.absolute > 0.1);
}

// ------------------------------------------------------------------------------------------
// (d) only gaining material: a counter-mass on the other side

#[test]
fn gain_only_balance_adds_a_counter_mass_on_the_other_side() {
    let (m0, cx) = (2.0, 0.2);
    let p0 = PseudoInertia::from_mass_com(m0, &Vec3::new(cx, 0.0, 0.0), &Sym3::new(0.01, 0.02, 0.025, 0.0, 0.0, 0.0));
    let mut a = DMatrix::zeros(1, 10);
    a[(0, 1)] = 1.0; // h_x = 0
    let mut problem = DesignProblem::new(a, DVector::zeros(1), stack(&[p0.parameters()])).unwrap();
    let ell = 0.3;
    problem.links[0].scale = LinkScale { mass: m0, length: ell };
    problem.links[0].gain_only = true;
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged, "{}", sol.explain());
    let added = PseudoInertia::from_parameters(&sol.link(0)) - p0;
    let size = added.matrix().norm();
    assert!(added.min_eigenvalue() >= -REALIZE_RTOL * size * 10.0, "ΔJ ⪰ 0: {}", added.min_eigenvalue());
    let (dm, dc, _) = added.mass_com_inertia().unwrap();
    assert!(dc.x < 0.0, "the counter-mass sits on the other side of the axis");
    // Closed form: minimize ‖D‖_F over D ⪰ 0 with D₁₄ = −η fixed gives D = η (e₁ − e₄)(e₁ − e₄)ᵀ,
    // a point mass m₀ c_x / ℓ at x = −ℓ.
    assert!((dm - m0 * cx / ell).abs() <= CLOSED_FORM_RTOL * dm, "added mass {dm}");
    assert!((dc.x + ell).abs() <= CLOSED_FORM_RTOL, "at x = {}", dc.x);
    assert!(dc.y.abs() < 1e-9 && dc.z.abs() < 1e-9);
    // Realized as concrete masses: one point mass reproducing ΔJ.
    let cm = realize(&added).unwrap();
    assert!(cm.points.iter().all(|p| p.mass > 0.0));
    assert!((cm.pseudo_inertia().matrix() - added.matrix()).norm() <= 1e-9 * size);
    let heaviest = cm.points.iter().map(|p| p.mass).fold(0.0, f64::max);
    assert!(heaviest >= 0.999 * dm, "essentially one point mass: {:?}", cm.points);
    assert!(sol.links[0].gain_margin.unwrap() >= -sol.tolerance);
}

/// The sphere of radius `r` about the link origin as an envelope ellipsoid.
fn sphere(r: f64) -> denoc::design::Ellipsoid {
    denoc::design::Ellipsoid { centre: Vec3::zero(), axes: Matrix3::identity(), semi_axes: [r; 3] }
}

#[test]
fn gain_only_respects_mass_and_reach_bounds() {
    // the reach bound is the envelope of a sphere about the link origin: tr(ΔΣ) ≤ R² Δm
    // Same balancing, but the counter-mass may weigh at most 1 kg and sit within 0.5 m.
    let (m0, cx) = (2.0, 0.2);
    let p0 = PseudoInertia::from_mass_com(m0, &Vec3::new(cx, 0.0, 0.0), &Sym3::new(0.01, 0.02, 0.025, 0.0, 0.0, 0.0));
    let mut a = DMatrix::zeros(1, 10);
    a[(0, 1)] = 1.0;
    let mut problem = DesignProblem::new(a, DVector::zeros(1), stack(&[p0.parameters()])).unwrap();
    problem.links[0].scale = LinkScale { mass: m0, length: 0.1 }; // unbounded optimum: 4 kg at 0.1 m
    problem.links[0].gain_only = true;
    problem.links[0].max_added_mass = Some(1.0);
    problem.links[0].envelope = Some(sphere(0.5));
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged, "{}", sol.explain());
    let added = PseudoInertia::from_parameters(&sol.link(0)) - p0;
    let dm = added.mass();
    assert!(dm <= 1.0 + 1e-9, "added mass {dm}");
    assert!(added.second_moment().trace() <= 0.25 * dm + 1e-9, "reach");
    assert!(sol.links[0].active.contains(&denoc::design::Constraint::MaxAddedMass));
    assert!(sol.links[0].bound_violation <= 0.0);
    assert!(sol.link(0)[1].abs() < 1e-12);
    // At most 1 kg within an RMS reach of 0.5 m must balance 0.4 kg·m: h = −0.4 needs the
    // mass near 1 kg (0.8 kg at 0.5 m would be the least).
    assert!(dm >= 0.8 - 1e-9);
    let cm = realize(&added).unwrap();
    assert!((cm.pseudo_inertia().matrix() - added.matrix()).norm() <= 1e-9 * added.matrix().norm());
}

#[test]
fn mass_centre_box_is_respected() {
    let p0 = PseudoInertia::from_mass_com(1.5, &Vec3::new(0.3, 0.1, 0.0), &Sym3::new(0.02, 0.02, 0.02, 0.0, 0.0, 0.0));
    // Target: I_zz about the origin reduced by 20 %; the mass centre must stay in x ∈ [0.25, 0.35].
    let mut a = DMatrix::zeros(1, 10);
    a[(0, 6)] = 1.0;
    let b = DVector::from_element(1, 0.8 * p0.parameters()[6]);
    let mut problem = DesignProblem::new(a, b, stack(&[p0.parameters()])).unwrap();
    problem.links[0].com_box = Some([[0.25, 0.35], [-1.0, 1.0], [-1.0, 1.0]]);
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged, "{}", sol.explain());
    let (_, c, _) = PseudoInertia::from_parameters(&sol.link(0)).mass_com_inertia().unwrap();
    assert!((0.25..=0.35).contains(&c.x), "c_x = {}", c.x);
    assert!(sol.links[0].margin >= 0.0);
}

// ------------------------------------------------------------------------------------------
// (e) random feasible problems

#[test]
fn random_feasible_problems_are_solved() {
    for seed in 0..6u64 {
        let mut r = rng(100 + seed);
        let n = 3;
        let star: Vec<LinkParameters> = (0..n).map(|_| random_link(&mut r, 0.3)).collect();
        let pi_star = stack(&star);
        let rows = 8 + (seed as usize % 3) * 4;
        let a = DMatrix::from_fn(rows, 10 * n, |_, _| r.gen_range(-1.0..1.0));
        let b = &a * &pi_star;
        // π₀: π* perturbed by 30 % of each parameter's size, often unphysical.
        let pi0 =
            DVector::from_fn(10 * n, |i, _| pi_star[i] + 0.3 * r.gen_range(-1.0..1.0) * pi_star[i].abs().max(0.05));
        let mut problem = DesignProblem::new(a, b, pi0.clone()).unwrap();
        for (k, l) in problem.links.iter_mut().enumerate() {
            l.scale = LinkScale::natural(&star[k]).unwrap();
        }
        let sol = solve(&problem, &SolverOptions::default()).unwrap();
        assert_eq!(sol.status, Status::Converged, "seed {seed}: {}", sol.explain());
        assert!(sol.residual.relative < RESIDUAL_RTOL, "seed {seed}: residual {:?}", sol.residual);
        for (k, l) in sol.links.iter().enumerate() {
            assert!(l.margin >= 0.0, "seed {seed} link {k}: margin {}", l.margin);
        }
        // π* is feasible, so the projection cannot be farther from π₀ than π*.
        let d_sol = distance(&problem, &sol.pi, &pi0);
        let d_star = distance(&problem, &pi_star, &pi0);
        assert!(d_sol <= d_star * (1.0 + 1e-12), "seed {seed}: {d_sol} > {d_star}");
        assert!((d_sol - sol.distance).abs() <= 1e-9 * d_sol.max(1.0), "reported distance");
        // Weak duality certifies optimality: no feasible point is nearer than the dual bound,
        // and at convergence the bound meets the distance found.
        assert!(sol.distance_lower_bound <= d_star * (1.0 + 1e-12), "seed {seed}: bound above a feasible point");
        assert!(
            d_sol - sol.distance_lower_bound <= 1e-6 * d_sol,
            "seed {seed}: duality gap {}",
            d_sol - sol.distance_lower_bound
        );
    }
}

#[test]
fn random_feasible_gain_only_problems_are_solved() {
    for seed in 0..4u64 {
        let mut r = rng(200 + seed);
        let n = 3;
        let orig: Vec<LinkParameters> = (0..n).map(|_| random_link(&mut r, 0.3)).collect();
        // π* = π₀ + a random added body per link: feasible for "only gain material".
        let star: Vec<LinkParameters> = orig
            .iter()
            .map(|p| {
                let add = PseudoInertia::from_parameters(&random_link(&mut r, 0.5));
                let add = PseudoInertia::from_matrix(&(add.matrix() * 0.3));
                (PseudoInertia::from_parameters(p) + add).parameters()
            })
            .collect();
        let pi_star = stack(&star);
        let a = DMatrix::from_fn(10, 10 * n, |_, _| r.gen_range(-1.0..1.0));
        let b = &a * &pi_star;
        let pi0 = stack(&orig);
        let mut problem = DesignProblem::new(a, b, pi0.clone()).unwrap();
        problem.links.iter_mut().for_each(|l| l.gain_only = true);
        let sol = solve(&problem, &SolverOptions::default()).unwrap();
        assert_eq!(sol.status, Status::Converged, "seed {seed}: {}", sol.explain());
        assert!(sol.residual.relative < RESIDUAL_RTOL);
        for k in 0..n {
            let added = PseudoInertia::from_parameters(&sol.link(k)) - PseudoInertia::from_parameters(&orig[k]);
            assert!(added.min_eigenvalue() >= -1e-10 * added.matrix().norm().max(1e-3), "seed {seed} link {k}");
        }
        assert!(distance(&problem, &sol.pi, &pi0) <= distance(&problem, &pi_star, &pi0) * (1.0 + 1e-12));
    }
}

// ------------------------------------------------------------------------------------------
// (f) Dykstra against brute force on a 1-link, 2-constraint problem

/// Maximize the concave dual g(λ) = ½‖X(λ) − Y‖² − ½‖Y‖² + ½‖x₀‖² + λᵀb over a 2-D grid that
/// is zoomed around its best point, Y = x₀ + Ãᵀλ, X(λ) = E + (Y − E)₊.
fn dual_brute_force(x0: &V10, rows: &[V10; 2], b: &[f64; 2], floor: &Matrix4<f64>) -> V10 {
    let primal = |l: [f64; 2]| -> (V10, f64) {
        let y = x0 + rows[0] * l[0] + rows[1] * l[1];
        let x = vec_of(&(floor + psd_part(&(mat_of(&y) - floor))));
        let g =
            0.5 * (x - y).norm_squared() - 0.5 * y.norm_squared() + 0.5 * x0.norm_squared() + l[0] * b[0] + l[1] * b[1];
        (x, g)
    };
    let (mut centre, mut half) = ([0.0, 0.0], 10.0 * x0.norm().max(1.0));
    let steps = 20;
    for _ in 0..60 {
        let h = 2.0 * half / steps as f64;
        let mut best = (f64::NEG_INFINITY, centre);
        for i in 0..=steps {
            for j in 0..=steps {
                let l = [centre[0] - half + i as f64 * h, centre[1] - half + j as f64 * h];
                let g = primal(l).1;
                if g > best.0 {
                    best = (g, l);
                }
            }
        }
        centre = best.1;
        half = 4.0 * h;
    }
    primal(centre).0
}

#[test]
fn dykstra_matches_a_brute_force_dual_search() {
    let mut r = rng(9);
    let p0 = random_link(&mut r, 0.2);
    // Two targets that push the link hard against its realizability cone:
    // c_x = 0.6 (far out, so Σ_C must shrink) and I_xx about the origin = 0.3 × I_xx₀.
    let mut a = DMatrix::zeros(2, 10);
    a[(0, 0)] = -0.6;
    a[(0, 1)] = 1.0;
    a[(1, 4)] = 1.0;
    let b = DVector::from_row_slice(&[0.0, 0.3 * p0[4]]);
    let mut problem = DesignProblem::new(a.clone(), b.clone(), stack(&[p0])).unwrap();
    problem.links[0].margin = Margin::Relative(1e-3);
    let (s, w) = (problem.links[0].scale, problem.links[0].weight);
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged, "{}", sol.explain());
    assert!(sol.links[0].active.contains(&denoc::design::Constraint::Margin), "the cone must be active here");

    // The same problem in x coordinates, solved by the dual grid search.
    let q = q_matrix(s, w);
    let q_inv = q.try_inverse().unwrap();
    let x0 = q * V10::from(p0);
    let row = |i: usize| q_inv.transpose() * V10::from_iterator(a.row(i).iter().copied());
    let floor = Matrix4::identity() * (1e-3 * w);
    let x_dual = dual_brute_force(&x0, &[row(0), row(1)], &[b[0], b[1]], &floor);
    // The dual point certifies itself: it is in the cone and (nearly) meets both targets.
    let p_dual = q_inv * x_dual;
    for i in 0..2 {
        let ai = V10::from_iterator(a.row(i).iter().copied());
        assert!((ai.dot(&p_dual) - b[i]).abs() <= 1e-7 * (1.0 + b[i].abs()), "dual point meets target {i}");
    }
    let x_sol = q * V10::from(sol.link(0));
    assert!((x_sol - x_dual).norm() <= 1e-6 * x0.norm(), "Dykstra {x_sol:?} vs dual {x_dual:?}");

    // Primal check: x_sol is the projection of x₀ onto the convex feasible set C iff
    // ⟨x₀ − x_sol, x_f − x_sol⟩ ≤ 0 for every x_f ∈ C. Feasible points come from solving the
    // same targets from other starting points, and are checked to be feasible here.
    let mut checked = 0;
    for _ in 0..12 {
        let start = stack(&[random_link(&mut r, 0.6)]);
        let mut other = problem.clone();
        other.pi0 = start;
        let f = solve(&other, &SolverOptions::default()).unwrap();
        if f.status != Status::Converged {
            continue;
        }
        let p = V10::from(f.link(0));
        let j = PseudoInertia::from_parameters(&f.link(0));
        assert!(min_eig(&(j.matrix() - PseudoInertia::margin_matrix(1e-3, s.mass, s.length))) >= 0.0);
        assert!((0..2).all(|i| (V10::from_iterator(a.row(i).iter().copied()).dot(&p) - b[i]).abs() < 1e-12));
        let x_f = q * p;
        let inner = (x0 - x_sol).dot(&(x_f - x_sol));
        assert!(inner <= 1e-9 * (x0 - x_sol).norm() * (x_f - x_sol).norm(), "variational inequality: {inner}");
        checked += 1;
    }
    assert!(checked >= 10, "enough feasible points ({checked})");
}

// ------------------------------------------------------------------------------------------
// counter-masses

#[test]
fn counter_masses_reproduce_random_added_bodies() {
    let mut r = rng(10);
    for trial in 0..40 {
        // Added bodies of every rank: 1..4 point masses, or a box-like body.
        let delta = if trial % 5 == 4 {
            PseudoInertia::from_parameters(&random_link(&mut r, 0.5))
        } else {
            (0..=trial % 4).fold(PseudoInertia::from_matrix(&Matrix4::zeros()), |acc, _| {
                let p = Vec3::new(r.gen_range(-0.5..0.5), r.gen_range(-0.5..0.5), r.gen_range(-0.5..0.5));
                acc + PseudoInertia::point_mass(r.gen_range(0.1..2.0), &p)
            })
        };
        let cm = realize(&delta).unwrap();
        let size = delta.matrix().norm();
        assert!((cm.pseudo_inertia().matrix() - delta.matrix()).norm() <= REALIZE_RTOL * size, "trial {trial}");
        assert!(cm.points.iter().all(|p| p.mass > 0.0), "trial {trial}");
        assert!(matches!(cm.points.len(), 1 | 2 | 4 | 6));
        assert!((cm.mass - delta.mass()).abs() <= REALIZE_RTOL * size);
        // Bars carry the same mass, centre and second moment as their pairs.
        if !cm.bars.is_empty() {
            let bar_mass: f64 = cm.bars.iter().map(|b| b.mass).sum();
            assert!((bar_mass - cm.mass).abs() <= REALIZE_RTOL * size);
            let sigma: nalgebra::Matrix3<f64> = cm.bars.iter().fold(nalgebra::Matrix3::zeros(), |acc, b| {
                let u = nalgebra::Vector3::new(b.direction.x, b.direction.y, b.direction.z);
                acc + u * u.transpose() * (b.mass * b.length * b.length / 12.0)
            });
            let central = delta.central_second_moment().unwrap();
            assert!((sigma - central).norm() <= 1e-10 * central.norm().max(1e-12), "trial {trial}");
        }
    }
    // One point mass is realized as exactly one point mass.
    let one = PseudoInertia::point_mass(0.7, &Vec3::new(-0.3, 0.1, 0.2));
    let cm = realize(&one).unwrap();
    assert_eq!(cm.points.len(), 1);
    assert!((cm.points[0].position.x + 0.3).abs() < 1e-14 && (cm.points[0].mass - 0.7).abs() < 1e-15);
}

#[test]
fn unbuildable_added_bodies_are_refused() {
    // Material removed (not PSD).
    let minus =
        PseudoInertia::from_matrix(&(PseudoInertia::point_mass(1.0, &Vec3::new(0.1, 0.0, 0.0)).matrix() * -1.0));
    assert!(matches!(realize(&minus), Err(Error::NotPhysical { ref what, .. }) if what == "the added material"));
    // Inertia without mass.
    let massless = PseudoInertia::from_matrix(&Matrix4::from_diagonal(&Vector4::new(0.1, 0.0, 0.0, 0.0)));
    match realize(&massless) {
        Err(Error::NotPhysical { reason, .. }) => assert!(reason.contains("no mass"), "{reason}"),
        other => panic!("expected an error, got {other:?}"),
    }
    // Nothing added: no masses.
    assert!(realize(&PseudoInertia::from_matrix(&Matrix4::zeros())).unwrap().points.is_empty());
}

// ------------------------------------------------------------------------------------------
// input errors

#[test]
fn bad_inputs_are_errors_naming_the_field() {
    let pi0 = stack(&[random_link(&mut rng(11), 0.2)]);
    assert!(matches!(
        DesignProblem::new(DMatrix::zeros(1, 9), DVector::zeros(1), pi0.clone()),
        Err(Error::DimensionMismatch { .. })
    ));
    assert!(matches!(
        DesignProblem::new(DMatrix::zeros(2, 10), DVector::zeros(1), pi0.clone()),
        Err(Error::DimensionMismatch { .. })
    ));
    let mut p = DesignProblem::new(DMatrix::zeros(1, 10), DVector::zeros(1), pi0.clone()).unwrap();
    p.a[(0, 3)] = f64::NAN;
    assert!(matches!(solve(&p, &SolverOptions::default()), Err(Error::NonFinite { index: 3, .. })));
    let mut p = DesignProblem::new(DMatrix::zeros(0, 10), DVector::zeros(0), pi0).unwrap();
    p.links[0].name = "wrist".into();
    p.links[0].com_box = Some([[0.1, -0.1], [0.0, 0.0], [0.0, 0.0]]);
    match solve(&p, &SolverOptions::default()) {
        Err(Error::InvalidOption { what, .. }) => assert_eq!(what, "design options of link 1 ('wrist'), field com_box"),
        other => panic!("expected an error, got {other:?}"),
    }
}

// ------------------------------------------------------------------------------------------
// end to end on bundled arms, with a GIM-sampled invariance system built here

/// The robot with parameters π, without validation (π may be any vector with positive masses).
fn unchecked_robot(robot: &Robot, pi: &DVector<f64>) -> Robot {
    let links = robot
        .links()
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let si = spatial_inertia_of(&block(pi, k));
            let inertial = model::Inertial { mass: si.mass, com: si.com(), inertia: si.inertia_about_com() };
            model::Link { name: l.name.clone(), inertial, geometry: Vec::new() }
        })
        .collect();
    Robot::from_compiled(
        robot.name().into(),
        robot.source().into(),
        robot.base().into(),
        robot.joints().to_vec(),
        links,
        robot.gravity().clone(),
        None,
        vec![],
    )
}

/// Rows `GIM(q_s)_rc − GIM(q_0)_rc` (lower triangle, s = 1..) as linear functions of π: the GIM
/// is linear in π, so each column is the change for a unit change of one parameter.
fn sampled_invariance_rows(robot: &Robot, configs: &[Vec<f64>]) -> DMatrix<f64> {
    let n = robot.dof();
    let pi0 = robot_parameters(robot);
    let variations = |pi: &DVector<f64>| -> Vec<f64> {
        let r = unchecked_robot(robot, pi);
        let mut ws = Workspace::new(&r);
        let g0 = dynamics::gim(&r, &mut ws, &configs[0]).unwrap().to_dmatrix();
        let mut out = Vec::new();
        for q in &configs[1..] {
            let g = dynamics::gim(&r, &mut ws, q).unwrap().to_dmatrix();
            out.extend((0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).map(|(i, j)| g[(i, j)] - g0[(i, j)]));
        }
        out
    };
    let base = variations(&pi0);
    let mut a = DMatrix::zeros(base.len(), 10 * n);
    for col in 0..10 * n {
        let mut pi = pi0.clone();
        pi[col] += 1.0;
        for (row, v) in variations(&pi).iter().enumerate() {
            a[(row, col)] = v - base[row];
        }
    }
    a
}

fn random_configs(n: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut r = rng(seed);
    (0..count).map(|_| (0..n).map(|_| r.gen_range(-3.1..3.1)).collect()).collect()
}

/// Largest change of the GIM over the configurations, relative to its size.
fn gim_variation(robot: &Robot, configs: &[Vec<f64>]) -> f64 {
    let mut ws = Workspace::new(robot);
    let g0 = dynamics::gim(robot, &mut ws, &configs[0]).unwrap().to_dmatrix();
    configs.iter().map(|q| (dynamics::gim(robot, &mut ws, q).unwrap().to_dmatrix() - &g0).norm()).fold(0.0, f64::max)
        / g0.norm()
}

#[test]
fn constant_gim_designs_of_planar_2r_and_fig3_verify_with_the_kernels() {
    for name in ["planar-2r", "saha2006-fig3"] {
        let robot = model::bundled(name).unwrap();
        let a = sampled_invariance_rows(&robot, &random_configs(robot.dof(), 12, 20));
        for gain_only in [false, true] {
            let mut problem =
                DesignProblem::new(a.clone(), DVector::zeros(a.nrows()), robot_parameters(&robot)).unwrap();
            for l in problem.links.iter_mut() {
                l.gain_only = gain_only;
                // Without a reach bound the nearest added body may be inertia without mass
                // (the cheapest change in the metric), which no counter-mass can build.
                l.envelope = gain_only.then(|| sphere(1.0));
            }
            let sol = solve(&problem, &SolverOptions::default()).unwrap();
            assert_eq!(sol.status, Status::Converged, "{name} gain-only {gain_only}: {}", sol.explain());
            // Validated as any model, and constant at fresh configurations by the f64 kernel.
            let designed = robot_with_parameters(&robot, &sol.pi).unwrap();
            let variation = gim_variation(&designed, &random_configs(robot.dof(), 1000, 21));
            assert!(variation <= 1e-9, "{name} gain-only {gain_only}: variation {variation:e}");
            assert!(gim_variation(&robot, &random_configs(robot.dof(), 50, 22)) > 1e-2, "{name} was not constant");
            if gain_only {
                for k in 0..robot.dof() {
                    let added = PseudoInertia::from_parameters(&sol.link(k))
                        - PseudoInertia::from_parameters(&problem.original(k));
                    if added.matrix().norm() > 1e-9 {
                        let cm = realize(&added).unwrap();
                        assert!(cm.points.iter().all(|p| p.mass > 0.0));
                        let err = (cm.pseudo_inertia().matrix() - added.matrix()).norm();
                        assert!(err <= 1e-9 * added.matrix().norm(), "{name} link {k}: {err:e}");
                    }
                }
            }
        }
    }
}

#[test]
fn constant_gim_of_puma560_forces_the_wrist_links_degenerate() {
    let robot = model::bundled("puma560").unwrap();
    let a = sampled_invariance_rows(&robot, &random_configs(6, 12, 23));
    let problem = DesignProblem::new(a.clone(), DVector::zeros(a.nrows()), robot_parameters(&robot)).unwrap();
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Infeasible, "{}", sol.explain());
    assert_eq!(sol.forced_degenerate(), vec![3, 4, 5], "links 4-6: {}", sol.explain());
    assert!(sol.residual.relative < RESIDUAL_RTOL);
}

#[test]
fn inequalities_across_links_hold_at_the_solution_and_only_when_active() {
    // Planar 2R: the sum of the two links' first moments along x at most 0.3 kg·m (it is
    // 2·0.5 + 1.5·0.4 = 1.6 kg·m), nothing else asked.
    let robot = denoc::model::bundled("planar-2r").unwrap();
    let pi0 = robot_parameters(&robot);
    let mut a = DVector::zeros(20);
    a[1] = 1.0;
    a[11] = 1.0;
    let mut problem = DesignProblem::new(DMatrix::zeros(0, 20), DVector::zeros(0), pi0.clone()).unwrap();
    problem.inequalities.push((a.clone(), 0.3));
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert_eq!(sol.status, Status::Converged, "{}", sol.explain());
    let hx = sol.pi[1] + sol.pi[11];
    assert!((0.3 - 1e-6..=0.3 + 1e-9).contains(&hx), "active: {hx}");
    assert!(sol.inequality_violation <= sol.tolerance);
    // an inactive inequality changes nothing
    problem.inequalities[0].1 = 5.0;
    let sol = solve(&problem, &SolverOptions::default()).unwrap();
    assert!((sol.pi.clone() - &pi0).amax() <= 1e-9 * pi0.amax());
    // a malformed one is refused
    problem.inequalities[0] = (DVector::zeros(3), 0.0);
    assert!(solve(&problem, &SolverOptions::default()).is_err());
}

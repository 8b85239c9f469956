//! The Coriolis matrix and the forward-dynamics kernels against independent routes
//! (inverse dynamics, finite differences of the GIM, Christoffel symmetry) on seeded random
//! chains, and against Pinocchio 4.1.0 fixtures.

mod pinocchio_data;
use denoc::dynamics::{self, JointMatrix, Workspace};
use denoc::model::{self, samples::random_chain, Inertial, JointSpec, LinkSpec, RobotSpec};
use denoc::spatial::{JointKind, Mat3, Sym3, TwistPropagation, Vec3};
use denoc::Robot;
use pinocchio_data::{numbers, pinocchio_dir, rel_dev, PINOCCHIO_RTOL};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::PathBuf;

/// Agreement of two analytic routes, relative to max(1, largest entry).
const EXACT_RTOL: f64 = 1e-10;
/// Central finite differences with step `FD_STEP`, relative to max(1, largest entry).
const FD_RTOL: f64 = 1e-6;
const FD_STEP: f64 = 1e-6;
/// forward(inverse(q̈)) = q̈ and forward routes against each other.
const FORWARD_RTOL: f64 = 1e-9;

const SEEDS: [u64; 4] = [1, 7, 42, 2024];
/// Share of prismatic joints in the random chains.
const PRISMATIC_SHARE: f64 = 0.3;

fn chain(n: usize, seed: u64) -> Robot {
    Robot::new(random_chain(n, seed, PRISMATIC_SHARE)).unwrap()
}

/// Every (n, seed) chain of the tests, n = 1..=12.
fn chains() -> impl Iterator<Item = (usize, u64, Robot)> {
    (1..=12).flat_map(|n| SEEDS.iter().map(move |&seed| (n, seed, chain(n, seed))))
}

fn random_vector(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|_| rng.gen_range(-scale..scale)).collect()
}

fn mat_vec(m: &JointMatrix, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; x.len()];
    m.mul_vec_into(x, &mut y);
    y
}

#[test]
fn coriolis_times_velocity_is_inverse_dynamics_minus_gravity() {
    for (n, seed, robot) in chains() {
        let mut ws = Workspace::new(&robot);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 100);
        for _ in 0..3 {
            let q = random_vector(&mut rng, n, 3.0);
            let qd = random_vector(&mut rng, n, 2.0);
            let cqd = mat_vec(dynamics::coriolis(&robot, &mut ws, &q, &qd).unwrap(), &qd);
            let tau = dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &vec![0.0; n]).unwrap().to_vec();
            let g = dynamics::gravity(&robot, &mut ws, &q).unwrap();
            let expected: Vec<f64> = tau.iter().zip(g).map(|(t, g)| t - g).collect();
            let dev = rel_dev(&cqd, &expected);
            assert!(dev < EXACT_RTOL, "n={n} seed={seed}: C q̇ off by {dev:e}\n{cqd:?}\n{expected:?}");
        }
    }
}

#[test]
fn gim_rate_is_coriolis_plus_transpose() {
    for (n, seed, robot) in chains() {
        let mut ws = Workspace::new(&robot);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 200);
        let q = random_vector(&mut rng, n, 3.0);
        let qd = random_vector(&mut rng, n, 2.0);
        // İ = (I(q + h q̇) − I(q − h q̇)) / 2h
        let shifted = |k: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + k * FD_STEP * b).collect() };
        let plus = dynamics::gim(&robot, &mut ws, &shifted(1.0)).unwrap().as_slice().to_vec();
        let minus = dynamics::gim(&robot, &mut ws, &shifted(-1.0)).unwrap().as_slice().to_vec();
        let gim_rate: Vec<f64> = plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * FD_STEP)).collect();
        let c = dynamics::coriolis(&robot, &mut ws, &q, &qd).unwrap();
        let sum: Vec<f64> = (0..n * n).map(|e| c.get(e / n, e % n) + c.get(e % n, e / n)).collect();
        let dev = rel_dev(&gim_rate, &sum);
        assert!(dev < FD_RTOL, "n={n} seed={seed}: İ − (C + Cᵀ) off by {dev:e}");
    }
}

#[test]
fn coriolis_is_linear_in_velocity_with_symmetric_christoffel_symbols() {
    for (n, seed, robot) in chains() {
        let mut ws = Workspace::new(&robot);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 300);
        let q = random_vector(&mut rng, n, 3.0);
        let qd = random_vector(&mut rng, n, 2.0);
        // Γ_ijk = C(q, e_k)_ij
        let gamma: Vec<JointMatrix> = (0..n)
            .map(|k| {
                let mut e = vec![0.0; n];
                e[k] = 1.0;
                dynamics::coriolis(&robot, &mut ws, &q, &e).unwrap().clone()
            })
            .collect();
        let scale = 1f64.max(gamma.iter().map(|g| g.max_abs()).fold(0.0, f64::max));
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let (a, b) = (gamma[k].get(i, j), gamma[j].get(i, k));
                    assert!(
                        (a - b).abs() < EXACT_RTOL * scale,
                        "n={n} seed={seed}: Γ_{i}{j}{k} = {a} ≠ Γ_{i}{k}{j} = {b}"
                    );
                }
            }
        }
        let c = dynamics::coriolis(&robot, &mut ws, &q, &qd).unwrap().clone();
        let combined: Vec<f64> =
            (0..n * n).map(|e| (0..n).map(|k| qd[k] * gamma[k].get(e / n, e % n)).sum::<f64>()).collect();
        let dev = rel_dev(c.as_slice(), &combined);
        assert!(dev < EXACT_RTOL, "n={n} seed={seed}: C(q, q̇) ≠ Σ_k q̇_k C(q, e_k), off by {dev:e}");
    }
}

#[test]
fn coriolis_of_planar_2r_matches_textbook_closed_form() {
    // uniform rods: h = −m2 a1 l2 sin θ2; C = [[h θ̇2, h (θ̇1 + θ̇2)], [−h θ̇1, 0]]
    let robot = model::bundled("planar-2r").unwrap();
    let mut ws = Workspace::new(&robot);
    let (m2, a1, l2) = (1.5, 1.0, 0.4);
    for &(q, qd) in &[([0.3, -1.1], [0.7, -1.3]), ([2.0, 0.7], [-0.2, 2.5]), ([0.0, 0.0], [1.0, 1.0])] {
        let h = -m2 * a1 * l2 * f64::sin(q[1]);
        let expected = [h * qd[1], h * (qd[0] + qd[1]), -h * qd[0], 0.0];
        let c = dynamics::coriolis(&robot, &mut ws, &q, &qd).unwrap();
        let dev = rel_dev(c.as_slice(), &expected);
        assert!(dev < EXACT_RTOL, "{:?} vs {expected:?}", c.as_slice());
    }
}

#[test]
fn coriolis_rejects_bad_arguments() {
    let robot = model::bundled("planar-3r").unwrap();
    let mut ws = Workspace::new(&robot);
    let e = dynamics::coriolis(&robot, &mut ws, &[0.0; 3], &[0.0; 2]).unwrap_err();
    assert!(matches!(e, denoc::Error::DimensionMismatch { expected: 3, found: 2, .. }), "{e}");
    let e = dynamics::coriolis(&robot, &mut ws, &[0.0, f64::NAN, 0.0], &[0.0; 3]).unwrap_err();
    assert!(matches!(e, denoc::Error::NonFinite { index: 1, .. }), "{e}");
    let e = dynamics::coriolis(&robot, &mut ws, &[0.0; 3], &[0.0, 0.0, f64::INFINITY]).unwrap_err();
    assert!(matches!(e, denoc::Error::NonFinite { index: 2, .. }), "{e}");
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    for (n, seed, robot) in chains() {
        let mut ws = Workspace::new(&robot);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 400);
        for _ in 0..3 {
            let q = random_vector(&mut rng, n, 3.0);
            let qd = random_vector(&mut rng, n, 2.0);
            let qdd = random_vector(&mut rng, n, 5.0);
            let tau = dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
            let by_aba = dynamics::forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap().to_vec();
            let dev = rel_dev(&by_aba, &qdd);
            assert!(dev < FORWARD_RTOL, "n={n} seed={seed}: ABA(RNEA(q̈)) off by {dev:e}");
            let by_ldl = dynamics::forward_dynamics_cholesky(&robot, &mut ws, &q, &qd, &tau).unwrap();
            let dev = rel_dev(by_ldl, &qdd);
            assert!(dev < FORWARD_RTOL, "n={n} seed={seed}: LDLᵀ route off by {dev:e}");
        }
    }
}

#[test]
fn cholesky_route_equals_articulated_body_route() {
    for (n, seed, robot) in chains() {
        let mut ws = Workspace::new(&robot);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 500);
        let q = random_vector(&mut rng, n, 3.0);
        let qd = random_vector(&mut rng, n, 2.0);
        let tau = random_vector(&mut rng, n, 20.0);
        let by_aba = dynamics::forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap().to_vec();
        let by_ldl = dynamics::forward_dynamics_cholesky(&robot, &mut ws, &q, &qd, &tau).unwrap();
        let dev = rel_dev(&by_aba, by_ldl);
        assert!(dev < FORWARD_RTOL, "n={n} seed={seed}: ABA and LDLᵀ differ by {dev:e}");
        // and θ̈ solves I θ̈ = τ − n
        let nle = dynamics::nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap().to_vec();
        let lhs = mat_vec(dynamics::gim(&robot, &mut ws, &q).unwrap(), &by_aba);
        let rhs: Vec<f64> = tau.iter().zip(&nle).map(|(t, b)| t - b).collect();
        let dev = rel_dev(&lhs, &rhs);
        assert!(dev < FORWARD_RTOL, "n={n} seed={seed}: I θ̈ ≠ τ − n by {dev:e}");
    }
}

#[test]
fn nonlinear_effects_are_coriolis_times_velocity_plus_gravity() {
    for (n, seed, robot) in chains() {
        let mut ws = Workspace::new(&robot);
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 600);
        let q = random_vector(&mut rng, n, 3.0);
        let qd = random_vector(&mut rng, n, 2.0);
        let cqd = mat_vec(dynamics::coriolis(&robot, &mut ws, &q, &qd).unwrap(), &qd);
        let g = dynamics::gravity(&robot, &mut ws, &q).unwrap().to_vec();
        let expected: Vec<f64> = cqd.iter().zip(&g).map(|(a, b)| a + b).collect();
        let nle = dynamics::nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap();
        let dev = rel_dev(nle, &expected);
        assert!(dev < EXACT_RTOL, "n={n} seed={seed}: n(θ, θ̇) ≠ C θ̇ + g by {dev:e}");
    }
}

/// Two joints; the second link has no mass, so the GIM is singular (built without validation).
fn massless_tip() -> Robot {
    let spec = random_chain(2, 3, 0.0);
    let valid = Robot::new(spec).unwrap();
    let mut links = valid.links().to_vec();
    links[1].inertial = Inertial { mass: 0.0, com: Vec3::zero(), inertia: Sym3::zero() };
    Robot::from_compiled(
        "massless-tip".into(),
        "test".into(),
        "base".into(),
        valid.joints().to_vec(),
        links,
        valid.gravity().clone(),
        None,
        vec![],
    )
}

#[test]
fn singular_inertia_is_an_error_not_a_nan() {
    let robot = massless_tip();
    let mut ws = Workspace::new(&robot);
    let (q, qd, tau) = ([0.3, 0.2], [0.1, 0.4], [1.0, 2.0]);
    let e = dynamics::forward_dynamics_cholesky(&robot, &mut ws, &q, &qd, &tau).unwrap_err();
    assert!(matches!(e, denoc::Error::SingularInertia { joint: 2, pivot: 1, .. }), "{e}");
    let e = dynamics::forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap_err();
    assert!(matches!(e, denoc::Error::SingularInertia { joint: 2, pivot: 1, .. }), "{e}");
}

#[test]
fn forward_dynamics_rejects_bad_arguments() {
    let robot = model::bundled("planar-2r").unwrap();
    let mut ws = Workspace::new(&robot);
    for fd in [dynamics::forward_dynamics, dynamics::forward_dynamics_cholesky] {
        let e = fd(&robot, &mut ws, &[0.0; 2], &[0.0; 2], &[0.0; 3]).unwrap_err();
        assert!(matches!(e, denoc::Error::DimensionMismatch { expected: 2, found: 3, .. }), "{e}");
        let e = fd(&robot, &mut ws, &[0.0; 2], &[f64::NAN, 0.0], &[0.0; 2]).unwrap_err();
        assert!(matches!(e, denoc::Error::NonFinite { index: 0, .. }), "{e}");
        let e = fd(&robot, &mut ws, &[0.0; 2], &[0.0; 2], &[0.0, f64::NEG_INFINITY]).unwrap_err();
        assert!(matches!(e, denoc::Error::NonFinite { index: 1, .. }), "{e}");
    }
    let e = dynamics::nonlinear_effects(&robot, &mut ws, &[0.0; 1], &[0.0; 2]).unwrap_err();
    assert!(matches!(e, denoc::Error::DimensionMismatch { expected: 2, found: 1, .. }), "{e}");
}

// ---------------------------------------------------------------- Pinocchio fixtures

/// Every fixture file, sorted by name.
fn fixtures() -> Vec<(String, serde_json::Value)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(pinocchio_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    assert!(files.len() >= 11, "expected the 11 Pinocchio fixtures, found {}", files.len());
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.file_stem().unwrap().to_string_lossy().into_owned(), serde_json::from_str(&text).unwrap())
        })
        .collect()
}

fn vec3(v: &serde_json::Value) -> Vec3 {
    let x = numbers(v);
    Vec3::new(x[0], x[1], x[2])
}

/// The arm as Pinocchio's model describes it (`model.joints[]`: placements, axes and the
/// lumped body inertias), independent of any URDF parser.
fn spec_from_fixture(name: &str, data: &serde_json::Value) -> RobotSpec {
    let joints = data["model"]["joints"].as_array().unwrap();
    let mut spec = RobotSpec {
        name: name.into(),
        source: format!("{name}.json model"),
        base: "universe".into(),
        gravity: vec3(&data["gravity"]),
        joints: vec![],
        links: vec![],
        dh: None,
    };
    for (k, j) in joints.iter().enumerate() {
        assert_eq!(j["parent"].as_u64().unwrap() as usize, k, "{name}: not a serial chain");
        let ty = j["pinocchio_type"].as_str().unwrap();
        let kind = if ty.starts_with("JointModelR") {
            JointKind::Revolute
        } else if ty.starts_with("JointModelP") {
            JointKind::Prismatic
        } else {
            panic!("{name}: joint type {ty} not handled by this test")
        };
        let r = numbers(&j["placement_rotation"]);
        let rotation = Mat3::from_rows([[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]]);
        let i = numbers(&j["body_inertia_about_com_in_joint_frame"]);
        spec.joints.push(JointSpec {
            name: j["name"].as_str().unwrap().into(),
            kind,
            placement: TwistPropagation::new(rotation, vec3(&j["placement_translation"])),
            axis: vec3(&j["axis_in_joint_frame"]),
            limits: None,
        });
        spec.links.push(LinkSpec {
            name: format!("body{}", k + 1),
            inertial: Inertial {
                mass: j["body_mass"].as_f64().unwrap(),
                com: vec3(&j["body_com_in_joint_frame"]),
                inertia: Sym3::new(i[0], i[4], i[8], i[1], i[2], i[5]),
            },
            geometry: Vec::new(),
        });
    }
    spec
}

/// Largest relative deviations of C, the ABA and LDLᵀ forward dynamics and the nonlinear
/// effects from Pinocchio's, over all samples of a fixture.
fn deviations_from_pinocchio(robot: &Robot, data: &serde_json::Value) -> [f64; 4] {
    let mut ws = Workspace::new(robot);
    let mut dev = [0.0_f64; 4];
    for s in data["samples"].as_array().unwrap() {
        let (q, v, tau) = (numbers(&s["q"]), numbers(&s["v"]), numbers(&s["tau_aba"]));
        let c = dynamics::coriolis(robot, &mut ws, &q, &v).unwrap();
        dev[0] = dev[0].max(rel_dev(c.as_slice(), &numbers(&s["C"])));
        let ddq = numbers(&s["ddq"]);
        dev[1] = dev[1].max(rel_dev(dynamics::forward_dynamics(robot, &mut ws, &q, &v, &tau).unwrap(), &ddq));
        dev[2] = dev[2].max(rel_dev(dynamics::forward_dynamics_cholesky(robot, &mut ws, &q, &v, &tau).unwrap(), &ddq));
        dev[3] = dev[3].max(rel_dev(dynamics::nonlinear_effects(robot, &mut ws, &q, &v).unwrap(), &numbers(&s["nle"])));
    }
    dev
}

fn check_against_pinocchio(label: &str, robot: &Robot, data: &serde_json::Value) -> Vec<String> {
    let names: Vec<String> = numbers_free_names(&data["joint_names"]);
    assert_eq!(robot.joint_names(), names, "{label}: joint order differs from Pinocchio's");
    let [c, aba, ldl, nle] = deviations_from_pinocchio(robot, data);
    eprintln!("{label}: max rel. deviation C {c:.1e}, ABA {aba:.1e}, LDLᵀ {ldl:.1e}, nle {nle:.1e}");
    [("C", c), ("forward_dynamics", aba), ("forward_dynamics_cholesky", ldl), ("nonlinear_effects", nle)]
        .into_iter()
        .filter(|&(_, d)| d >= PINOCCHIO_RTOL || d.is_nan())
        .map(|(what, d)| format!("{label}: {what} deviates from Pinocchio by {d:e}"))
        .collect()
}

fn numbers_free_names(v: &serde_json::Value) -> Vec<String> {
    v.as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect()
}

#[test]
fn pinocchio_fixtures_through_their_model_description() {
    let mut failures = vec![];
    for (name, data) in fixtures() {
        let robot = Robot::new(spec_from_fixture(&name, &data)).unwrap();
        failures.extend(check_against_pinocchio(&format!("{name} (JSON model)"), &robot, &data));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn pinocchio_fixtures_through_their_urdf() {
    let mut failures = vec![];
    for (name, data) in fixtures() {
        let urdf = pinocchio_dir().join(data["urdf"].as_str().unwrap());
        match model::load(&urdf.to_string_lossy(), &Default::default()) {
            Ok(robot) => failures.extend(check_against_pinocchio(&format!("{name} (URDF)"), &robot, &data)),
            Err(e) => failures.push(format!("{name}: {} does not load: {e}", urdf.display())),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

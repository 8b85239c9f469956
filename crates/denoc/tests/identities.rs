//! Identities between independent routes on seeded random chains of 1–12 joints mixing
//! revolute and prismatic joints (two independent routes agreeing: the most trusted kind of test).

use denoc::dynamics::{self, reference::DenocMatrices, Gravity, Workspace};
use denoc::model::samples::random_chain;
use denoc::spatial::JointPosition;
use denoc::Robot;
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Relative tolerance between two exact routes that differ only by rounding.
const EXACT_RTOL: f64 = 1e-11;

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).abs().max() / a.abs().max().max(b.abs().max()).max(1.0)
}

fn state(rng: &mut ChaCha8Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut v = || (0..n).map(|_| rng.gen_range(-2.0..2.0)).collect::<Vec<f64>>();
    (v(), v(), v())
}

fn chains() -> impl Iterator<Item = (Robot, ChaCha8Rng)> {
    (1..=12).flat_map(|n| {
        (0..3u64).map(move |seed| {
            let robot = Robot::new(random_chain(n, 100 * n as u64 + seed, 0.35)).unwrap();
            (robot, ChaCha8Rng::seed_from_u64(seed + 7))
        })
    })
}

#[test]
fn gim_equals_explicit_denoc_product_and_is_symmetric_positive_definite() {
    let mut checked = 0;
    for (robot, mut rng) in chains() {
        let mut ws = Workspace::new(&robot);
        for _ in 0..3 {
            let (q, qd, _) = state(&mut rng, robot.dof());
            let fast = dynamics::gim(&robot, &mut ws, &q).unwrap().to_dmatrix();
            let oracle = DenocMatrices::at(&robot, &q, &qd).unwrap().gim();
            assert!(rel(&fast, &oracle) < EXACT_RTOL, "{}: {}", robot.name(), rel(&fast, &oracle));
            assert_eq!(fast, fast.transpose(), "GIM not exactly symmetric");
            assert!(fast.clone().cholesky().is_some(), "GIM not positive definite");
            checked += 1;
        }
    }
    assert_eq!(checked, 108);
}

#[test]
fn gim_columns_are_inverse_dynamics_of_unit_accelerations_without_gravity() {
    for (robot, mut rng) in chains() {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        let (q, _, _) = state(&mut rng, n);
        let gim = dynamics::gim(&robot, &mut ws, &q).unwrap().to_dmatrix();
        let position = ws.positions().to_vec();
        let mut columns = DMatrix::zeros(n, n);
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let tau = dynamics::inverse_dynamics_from_positions(
                &robot,
                &mut ws,
                &position,
                &vec![0.0; n],
                &e,
                Gravity::Omitted,
            )
            .unwrap();
            columns.set_column(j, &DVector::from_row_slice(tau));
        }
        assert!(rel(&gim, &columns) < EXACT_RTOL, "{}", robot.name());
    }
}

#[test]
fn inverse_dynamics_equals_denoc_equations_of_motion() {
    // τ = I θ̈ + C_denoc θ̇ + g with every term from the explicit matrices of eq. (2a)
    for (robot, mut rng) in chains() {
        let mut ws = Workspace::new(&robot);
        let (q, qd, qdd) = state(&mut rng, robot.dof());
        let fast = DVector::from_row_slice(dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap());
        let oracle = DenocMatrices::at(&robot, &q, &qd).unwrap().inverse_dynamics(&qd, &qdd);
        let err = (&fast - &oracle).abs().max() / oracle.abs().max().max(1.0);
        assert!(err < EXACT_RTOL, "{}: {err}", robot.name());
        let g = DVector::from_row_slice(dynamics::gravity(&robot, &mut ws, &q).unwrap());
        let g_oracle = DenocMatrices::at(&robot, &q, &qd).unwrap().gravity();
        assert!((&g - &g_oracle).abs().max() / g_oracle.abs().max().max(1.0) < EXACT_RTOL);
        let at_rest = DVector::from_row_slice(
            dynamics::inverse_dynamics(&robot, &mut ws, &q, &vec![0.0; q.len()], &vec![0.0; q.len()]).unwrap(),
        );
        assert!((&g - &at_rest).abs().max() / g.abs().max().max(1.0) < EXACT_RTOL);
    }
}

#[test]
fn kinetic_energy_from_gim_equals_sum_of_link_energies() {
    for (robot, mut rng) in chains() {
        let mut ws = Workspace::new(&robot);
        let (q, qd, _) = state(&mut rng, robot.dof());
        let gim = dynamics::gim(&robot, &mut ws, &q).unwrap().to_dmatrix();
        let qd_v = DVector::from_row_slice(&qd);
        let from_gim = 0.5 * qd_v.dot(&(&gim * &qd_v));
        let from_links = DenocMatrices::at(&robot, &q, &qd).unwrap().kinetic_energy();
        assert!((from_gim - from_links).abs() < EXACT_RTOL * from_links.max(1.0), "{from_gim} vs {from_links}");
    }
}

#[test]
fn gim_never_depends_on_the_first_joint() {
    for (robot, mut rng) in chains() {
        let mut ws = Workspace::new(&robot);
        let (mut q, _, _) = state(&mut rng, robot.dof());
        let a = dynamics::gim(&robot, &mut ws, &q).unwrap().to_dmatrix();
        q[0] += 1.234;
        let b = dynamics::gim(&robot, &mut ws, &q).unwrap().to_dmatrix();
        assert!(rel(&a, &b) < EXACT_RTOL, "{}", robot.name());
    }
}

#[test]
fn gim_finite_differences_match_denoc_convective_matrix() {
    // d/dt I(θ(t)) = Σ_k ∂_k I θ̇_k; the explicit convective matrix satisfies
    // θ̇ᵀ (İ − 2 C_denoc) θ̇ = 0 (power balance), an identity independent of the Christoffel form.
    for (robot, mut rng) in chains() {
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        let (q, qd, _) = state(&mut rng, n);
        let h = 1e-6;
        let shifted = |s: f64| q.iter().zip(&qd).map(|(a, b)| a + s * b).collect::<Vec<_>>();
        let plus = dynamics::gim(&robot, &mut ws, &shifted(h)).unwrap().to_dmatrix();
        let minus = dynamics::gim(&robot, &mut ws, &shifted(-h)).unwrap().to_dmatrix();
        let i_dot = (plus - minus) / (2.0 * h);
        let c = DenocMatrices::at(&robot, &q, &qd).unwrap().convective();
        let v = DVector::from_row_slice(&qd);
        let power = v.dot(&((&i_dot - 2.0 * &c) * &v));
        let scale = v.dot(&(i_dot.abs() * v.abs())).max(1.0);
        assert!(power.abs() < 1e-6 * scale, "{}: {power}", robot.name());
    }
}

#[test]
fn generic_kernels_on_cos_sin_pairs_equal_the_f64_entry_points() {
    for (robot, mut rng) in chains() {
        let mut ws = Workspace::new(&robot);
        let (q, qd, qdd) = state(&mut rng, robot.dof());
        let position: Vec<JointPosition<f64>> = robot
            .joints()
            .iter()
            .zip(&q)
            .map(|(j, &x)| match j.kind {
                denoc::spatial::JointKind::Revolute => {
                    // the same sincos as the f64 entry points, so the results agree to the bit
                    let (sin, cos) = libm::sincos(x);
                    JointPosition::Angle { cos, sin }
                }
                denoc::spatial::JointKind::Prismatic => JointPosition::Displacement(x),
            })
            .collect();
        let a = dynamics::gim(&robot, &mut ws, &q).unwrap().clone();
        let b = dynamics::gim_from_positions(&robot, &mut ws, &position).unwrap().clone();
        assert_eq!(a, b);
        let a = dynamics::inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
        let b = dynamics::inverse_dynamics_from_positions(&robot, &mut ws, &position, &qd, &qdd, Gravity::Included)
            .unwrap()
            .to_vec();
        assert_eq!(a, b);
        let a = dynamics::gravity(&robot, &mut ws, &q).unwrap().to_vec();
        let b = dynamics::gravity_from_positions(&robot, &mut ws, &position).unwrap().to_vec();
        assert_eq!(a, b);
    }
}

#[test]
fn bad_vectors_are_errors_not_panics() {
    let robot = Robot::new(random_chain(4, 1, 0.5)).unwrap();
    let mut ws = Workspace::new(&robot);
    let err = dynamics::gim(&robot, &mut ws, &[0.0; 3]).unwrap_err().to_string();
    assert!(err.contains("q") && err.contains("expected 4"), "{err}");
    let err = dynamics::inverse_dynamics(&robot, &mut ws, &[0.0; 4], &[0.0, f64::NAN, 0.0, 0.0], &[0.0; 4])
        .unwrap_err()
        .to_string();
    assert!(err.contains("qd[1]"), "{err}");
    assert!(dynamics::gravity(&robot, &mut ws, &[0.0, 0.0, f64::INFINITY, 0.0]).is_err());
}

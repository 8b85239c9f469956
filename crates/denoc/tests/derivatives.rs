//! The derivative kernels (dual route) against Pinocchio 4.1.0's analytical derivatives
//! (fixtures under tests/data/pinocchio/derivatives) and against central finite differences
//! on seeded random chains mixing revolute and prismatic joints.

mod pinocchio_data;
use denoc::dynamics::{self, DerivativeWorkspace, JointMatrix, Workspace};
use denoc::model::{self, samples::random_chain, LoadOptions};
use denoc::Robot;
use pinocchio_data::{numbers, pinocchio_dir, rel_dev, PINOCCHIO_RTOL};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;
use std::path::PathBuf;

/// Central finite differences with step `FD_STEP`, relative to max(1, largest entry).
const FD_RTOL: f64 = 1e-6;
const FD_STEP: f64 = 1e-6;
const SEEDS: [u64; 4] = [1, 7, 42, 2024];
const PRISMATIC_SHARE: f64 = 0.4;

// ---------------------------------------------------------------- Pinocchio fixtures

/// (robot name, URDF path) for every line of robots.txt.
fn fixture_robots() -> Vec<(String, PathBuf)> {
    let list = std::fs::read_to_string(pinocchio_dir().join("robots.txt")).unwrap();
    let robots: Vec<_> = list
        .lines()
        .map(|l| l.split('#').next().unwrap().split_whitespace().collect::<Vec<_>>())
        .filter(|w| w.len() >= 2)
        .map(|w| (w[0].to_string(), pinocchio_dir().join("urdf").join(w[1])))
        .collect();
    assert_eq!(robots.len(), 11, "robots.txt lists the 11 fixture arms");
    robots
}

#[test]
fn derivatives_match_pinocchio_on_the_11_arms() {
    let keys = ["dtau_dq", "dtau_dv", "dddq_dq", "dddq_dv", "Minv", "ddq"];
    let mut worst = [0.0_f64; 6];
    for (name, urdf) in fixture_robots() {
        let path = pinocchio_dir().join("derivatives").join(format!("{name}.json"));
        let data: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let robot = model::load(urdf.to_str().unwrap(), &LoadOptions::default()).unwrap();
        let names: Vec<String> =
            data["joint_names"].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect();
        // the same joints in the same order: Pinocchio's v = q̇ for these 1-dof joints
        assert_eq!(robot.joint_names(), names, "{name}: joint order");
        let mut dws = DerivativeWorkspace::new(&robot);
        let mut arm_worst = [0.0_f64; 6];
        for sample in data["samples"].as_array().unwrap() {
            let [q, v, a, tau] = ["q", "v", "a", "tau"].map(|k| numbers(&sample[k]));
            let (dq, dv) = dynamics::inverse_derivatives(&robot, &mut dws, &q, &v, &a).unwrap();
            let ours_inverse = [dq.as_slice().to_vec(), dv.as_slice().to_vec()];
            let (qdd, dq, dv, minv) = dynamics::forward_derivatives(&robot, &mut dws, &q, &v, &tau).unwrap();
            let ours = [
                ours_inverse[0].clone(),
                ours_inverse[1].clone(),
                dq.as_slice().to_vec(),
                dv.as_slice().to_vec(),
                minv.as_slice().to_vec(),
                qdd.to_vec(),
            ];
            for (k, key) in keys.iter().enumerate() {
                let dev = rel_dev(&ours[k], &numbers(&sample[*key]));
                arm_worst[k] = arm_worst[k].max(dev);
            }
        }
        eprintln!(
            "{name:12} {}",
            keys.iter().zip(arm_worst).map(|(k, d)| format!("{k} {d:.1e}")).collect::<Vec<_>>().join("  ")
        );
        for k in 0..6 {
            worst[k] = worst[k].max(arm_worst[k]);
        }
    }
    eprintln!(
        "largest over the 11 arms: {}",
        keys.iter().zip(worst).map(|(k, d)| format!("{k} {d:.1e}")).collect::<Vec<_>>().join("  ")
    );
    for (key, dev) in keys.iter().zip(worst) {
        assert!(dev < PINOCCHIO_RTOL, "{key}: relative deviation {dev:e} from Pinocchio");
    }
}

// ---------------------------------------------------------------- finite differences

fn chains() -> impl Iterator<Item = (usize, u64, Robot)> {
    (1..=12).flat_map(|n| {
        SEEDS.iter().map(move |&seed| (n, seed, Robot::new(random_chain(n, seed, PRISMATIC_SHARE)).unwrap()))
    })
}

fn random_vector(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> Vec<f64> {
    (0..n).map(|_| rng.gen_range(-scale..scale)).collect()
}

/// Column j of the central difference (f(x + h e_j) − f(x − h e_j)) / 2h, as an n × n
/// row-major matrix.
fn central(n: usize, x: &[f64], mut f: impl FnMut(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let mut out = vec![0.0; n * n];
    for j in 0..n {
        let (mut plus, mut minus) = (x.to_vec(), x.to_vec());
        plus[j] += FD_STEP;
        minus[j] -= FD_STEP;
        let (fp, fm) = (f(&plus), f(&minus));
        for i in 0..n {
            out[i * n + j] = (fp[i] - fm[i]) / (2.0 * FD_STEP);
        }
    }
    out
}

fn slice(m: &JointMatrix) -> Vec<f64> {
    m.as_slice().to_vec()
}

#[test]
fn derivatives_match_central_differences_on_random_chains() {
    let mut worst = [0.0_f64; 5];
    let mut prismatic = 0;
    for (n, seed, robot) in chains() {
        prismatic += robot.joints().iter().filter(|j| j.kind == denoc::spatial::JointKind::Prismatic).count();
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 500);
        let (q, qd, qdd, tau) = (
            random_vector(&mut rng, n, 2.0),
            random_vector(&mut rng, n, 1.5),
            random_vector(&mut rng, n, 1.0),
            random_vector(&mut rng, n, 5.0),
        );
        let mut ws = Workspace::new(&robot);
        let mut dws = DerivativeWorkspace::new(&robot);
        let (dq, dv) = dynamics::inverse_derivatives(&robot, &mut dws, &q, &qd, &qdd).unwrap();
        let (dq, dv) = (slice(dq), slice(dv));
        let id_q = central(n, &q, |x| dynamics::inverse_dynamics(&robot, &mut ws, x, &qd, &qdd).unwrap().to_vec());
        let id_v = central(n, &qd, |x| dynamics::inverse_dynamics(&robot, &mut ws, &q, x, &qdd).unwrap().to_vec());
        let (_, aq, av, _) = dynamics::forward_derivatives(&robot, &mut dws, &q, &qd, &tau).unwrap();
        let (aq, av) = (slice(aq), slice(av));
        let fd_q = central(n, &q, |x| dynamics::forward_dynamics(&robot, &mut ws, x, &qd, &tau).unwrap().to_vec());
        let fd_v = central(n, &qd, |x| dynamics::forward_dynamics(&robot, &mut ws, &q, x, &tau).unwrap().to_vec());
        let dg = slice(dynamics::gravity_derivatives(&robot, &mut dws, &q).unwrap());
        let g_q = central(n, &q, |x| dynamics::gravity(&robot, &mut ws, x).unwrap().to_vec());
        let devs =
            [rel_dev(&dq, &id_q), rel_dev(&dv, &id_v), rel_dev(&aq, &fd_q), rel_dev(&av, &fd_v), rel_dev(&dg, &g_q)];
        for (k, d) in devs.iter().enumerate() {
            assert!(*d < FD_RTOL, "n={n} seed={seed}: quantity {k} off by {d:e}");
            worst[k] = worst[k].max(*d);
        }
    }
    assert!(prismatic > 20, "the chains mix in prismatic joints ({prismatic})");
    eprintln!(
        "finite differences (h = {FD_STEP:e}), largest over 48 chains of 1..12 joints: dtau_dq {:.1e}  dtau_dqd {:.1e}  dqdd_dq {:.1e}  dqdd_dqd {:.1e}  dg_dq {:.1e}",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
}

#[test]
fn minv_inverts_the_gim_and_dtau_dqd_vanishes_at_rest() {
    for (n, seed, robot) in chains().filter(|(n, _, _)| n % 3 == 0) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed + 900);
        let q = random_vector(&mut rng, n, 2.0);
        let mut dws = DerivativeWorkspace::new(&robot);
        let minv = slice(dynamics::minverse(&robot, &mut dws, &q).unwrap());
        let mut ws = Workspace::new(&robot);
        let m = dynamics::gim(&robot, &mut ws, &q).unwrap().clone();
        let mut product = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                product[i * n + j] = (0..n).map(|k| m.get(i, k) * minv[k * n + j]).sum();
            }
        }
        let identity: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
        assert!(rel_dev(&product, &identity) < 1e-9, "n={n} seed={seed}: M M⁻¹ ≠ I");
        // at q̇ = 0 the velocity terms vanish to first order: ∂τ/∂q̇ = 0
        let (_, dv) = dynamics::inverse_derivatives(&robot, &mut dws, &q, &vec![0.0; n], &vec![0.3; n]).unwrap();
        assert!(dv.max_abs() < 1e-12, "n={n} seed={seed}: ∂τ/∂q̇ at rest {}", dv.max_abs());
    }
}

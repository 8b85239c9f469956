//! `Robot::lumped`: an arm with its distal joints locked is the full arm's dynamics restricted
//! to the proximal joints. Every check compares the lumped arm against the full arm through a
//! different route (the full arm's kernels at (q, at), its world-frame mass centres).

use denoc::dynamics::{self, Workspace};
use denoc::model::{self, Joint};
use denoc::spatial::Vec3;
use denoc::{Error, Robot};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Relative tolerance between the lumped and full arms (the routes differ only by rounding).
const RTOL: f64 = 1e-12;
/// Arms checked.
const ARMS: [&str; 4] = ["puma560", "panda", "ur5", "stanford"];
/// Proximal configurations per locked configuration.
const PROXIMAL_SAMPLES: usize = 5;
/// Locked configurations per (arm, keep).
const LOCKED_SAMPLES: usize = 3;

fn sample(rng: &mut ChaCha8Rng, joints: &[Joint]) -> Vec<f64> {
    joints
        .iter()
        .map(|j| {
            let (lo, hi) = j.sampling_range();
            rng.gen_range(lo..hi)
        })
        .collect()
}

/// Largest |a − b| relative to the largest |b| (at least 1e-300 to avoid 0/0).
fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter().zip(b).fold(0.0_f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// The upper-left k×k block of the full GIM at `q_full`, row-major.
fn gim_block(robot: &Robot, ws: &mut Workspace, q_full: &[f64], k: usize) -> Vec<f64> {
    let gim = dynamics::gim(robot, ws, q_full).unwrap();
    (0..k).flat_map(|i| (0..k).map(move |j| (i, j))).map(|(i, j)| gim.get(i, j)).collect()
}

/// Every (arm, keep, at, q) case: the full arm, the lumped arm, the locked values and the
/// proximal configuration.
fn for_each_case(mut check: impl FnMut(&Robot, &Robot, usize, &[f64], &[f64], &mut ChaCha8Rng)) -> usize {
    let mut cases = 0;
    for (seed, name) in ARMS.iter().enumerate() {
        let full = model::bundled(name).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed as u64 + 11);
        for keep in 1..full.dof() {
            for _ in 0..LOCKED_SAMPLES {
                let at = sample(&mut rng, &full.joints()[keep..]);
                let lumped = full.lumped(keep, &at).unwrap();
                for _ in 0..PROXIMAL_SAMPLES {
                    let q = sample(&mut rng, &full.joints()[..keep]);
                    check(&full, &lumped, keep, &at, &q, &mut rng);
                    cases += 1;
                }
            }
        }
    }
    cases
}

#[test]
fn gim_is_the_upper_left_block_of_the_full_gim() {
    let cases = for_each_case(|full, lumped, keep, at, q, _| {
        let mut ws_full = Workspace::new(full);
        let mut ws = Workspace::new(lumped);
        let q_full = [q, at].concat();
        let block = gim_block(full, &mut ws_full, &q_full, keep);
        let gim = dynamics::gim(lumped, &mut ws, q).unwrap().as_slice().to_vec();
        let e = rel(&gim, &block);
        assert!(e < RTOL, "{} keep {keep} at {at:?} q {q:?}: GIM off by {e:e}", full.name());
    });
    // (5 + 6 + 5 + 5) keeps × 3 locked × 5 proximal
    assert_eq!(cases, 21 * LOCKED_SAMPLES * PROXIMAL_SAMPLES);
}

#[test]
fn gravity_is_the_first_entries_of_the_full_gravity() {
    for_each_case(|full, lumped, keep, at, q, _| {
        let q_full = [q, at].concat();
        let g_full = dynamics::gravity(full, &mut Workspace::new(full), &q_full).unwrap()[..keep].to_vec();
        let g = dynamics::gravity(lumped, &mut Workspace::new(lumped), q).unwrap().to_vec();
        let e = rel(&g, &g_full);
        assert!(e < RTOL, "{} keep {keep} at {at:?} q {q:?}: gravity off by {e:e}", full.name());
    });
}

#[test]
fn inverse_dynamics_with_distal_joints_at_rest_is_the_first_entries() {
    for_each_case(|full, lumped, keep, at, q, rng| {
        let n = full.dof();
        let qd: Vec<f64> = (0..keep).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let qdd: Vec<f64> = (0..keep).map(|_| rng.gen_range(-2.0..2.0)).collect();
        let q_full = [q, at].concat();
        let rest = vec![0.0; n - keep];
        let (qd_full, qdd_full) = ([&qd[..], &rest].concat(), [&qdd[..], &rest].concat());
        let mut ws_full = Workspace::new(full);
        let tau_full = dynamics::inverse_dynamics(full, &mut ws_full, &q_full, &qd_full, &qdd_full).unwrap();
        let tau_full = tau_full[..keep].to_vec();
        let tau = dynamics::inverse_dynamics(lumped, &mut Workspace::new(lumped), q, &qd, &qdd).unwrap().to_vec();
        let e = rel(&tau, &tau_full);
        assert!(e < RTOL, "{} keep {keep} at {at:?} q {q:?}: τ off by {e:e}", full.name());
    });
}

#[test]
fn mass_and_mass_centre_of_the_payload_are_those_of_the_distal_links() {
    for_each_case(|full, lumped, keep, at, q, _| {
        let total = full.total_mass();
        assert!((lumped.total_mass() - total).abs() <= RTOL * total, "{}: mass", full.name());
        // the lumped link's mass centre in the base frame is the mass-weighted mean of the
        // full arm's link mass centres keep−1 … n−1 (world-frame route, no spatial algebra)
        let q_full = [q, at].concat();
        let mut c_full = vec![Vec3::zero(); full.dof()];
        dynamics::mass_centres(full, &mut Workspace::new(full), &q_full, &mut c_full).unwrap();
        let mut c = vec![Vec3::zero(); keep];
        dynamics::mass_centres(lumped, &mut Workspace::new(lumped), q, &mut c).unwrap();
        let mut moment = Vec3::zero();
        let mut mass = 0.0;
        for (ci, link) in c_full.iter().zip(full.links()).skip(keep - 1) {
            moment = &moment + &ci.scale(&link.inertial.mass);
            mass += link.inertial.mass;
        }
        let expected = moment.scale(&(1.0 / mass));
        let e = (&c[keep - 1] - &expected).max_abs();
        assert!(e < RTOL * expected.norm().max(1.0), "{} keep {keep}: mass centre off by {e:e}", full.name());
        assert!((lumped.links()[keep - 1].inertial.mass - mass).abs() <= RTOL * mass);
    });
}

#[test]
fn proximal_joints_and_links_are_unchanged() {
    for name in ARMS {
        let full = model::bundled(name).unwrap();
        let n = full.dof();
        for keep in 1..n {
            let lumped = full.lumped(keep, &vec![0.2; n - keep]).unwrap();
            assert_eq!(lumped.dof(), keep);
            assert_eq!(lumped.joints(), &full.joints()[..keep]);
            assert_eq!(lumped.links()[..keep - 1], full.links()[..keep - 1]);
            assert_eq!(lumped.links()[keep - 1].name, full.links()[keep - 1].name);
            assert_eq!(lumped.name(), format!("{}-lumped", full.name()));
            assert_eq!(
                (lumped.gravity(), lumped.base(), lumped.source()),
                (full.gravity(), full.base(), full.source())
            );
            if let Some(dh) = full.dh() {
                assert_eq!(lumped.dh().unwrap().rows[..], dh.rows[..keep]);
            }
        }
    }
}

#[test]
fn the_payload_depends_on_the_locked_configuration() {
    // guards against a lumping that ignores `at`: PUMA 560 with the wrist turned differently
    let puma = model::bundled("puma560").unwrap();
    let (a, b) = (puma.lumped(3, &[0.0, 0.0, 0.0]).unwrap(), puma.lumped(3, &[0.0, 1.5, 0.0]).unwrap());
    let q = [0.1, -0.7, 0.4];
    let ga = dynamics::gim(&a, &mut Workspace::new(&a), &q).unwrap().as_slice().to_vec();
    let gb = dynamics::gim(&b, &mut Workspace::new(&b), &q).unwrap().as_slice().to_vec();
    assert!(rel(&ga, &gb) > 1e-6, "GIM unchanged by bending the wrist: {:e}", rel(&ga, &gb));
}

#[test]
fn lumped_puma_round_trips_through_toml() {
    let puma = model::bundled("puma560").unwrap();
    let lumped = puma.lumped(3, &[0.3, -0.5, 1.2]).unwrap();
    let text = model::toml_format::to_string(&lumped);
    let again = Robot::new(model::toml_format::parse_str(&text, "lumped.toml").unwrap()).unwrap();
    assert_eq!(again.dof(), 3);
    for (x, y) in again.spatial_inertias().iter().zip(lumped.spatial_inertias()) {
        assert!((x.mass - y.mass).abs() < 1e-9 && (&x.h - &y.h).max_abs() < 1e-9);
        assert!((&x.inertia + &y.inertia.map(|v| -v)).max_abs() < 1e-9);
    }
}

#[test]
fn bad_arguments_are_errors() {
    let puma = model::bundled("puma560").unwrap();
    let e = puma.lumped(0, &[0.0; 6]).unwrap_err();
    assert!(matches!(&e, Error::InvalidOption { value, .. } if value == "0"), "{e}");
    let e = puma.lumped(6, &[]).unwrap_err();
    assert!(matches!(&e, Error::InvalidOption { value, .. } if value == "6"), "{e}");
    assert!(matches!(puma.lumped(7, &[]), Err(Error::InvalidOption { .. })));
    let e = puma.lumped(3, &[0.0; 2]).unwrap_err();
    assert!(matches!(e, Error::DimensionMismatch { expected: 3, found: 2, .. }), "{e}");
    assert!(e.to_string().contains("joints 4–6"), "{e}");
    assert!(matches!(puma.lumped(3, &[0.0; 4]), Err(Error::DimensionMismatch { expected: 3, found: 4, .. })));
    let e = puma.lumped(3, &[0.0, f64::NAN, 0.0]).unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 1, .. }), "{e}");
    assert!(matches!(puma.lumped(4, &[0.0, f64::INFINITY]), Err(Error::NonFinite { index: 1, .. })));
}

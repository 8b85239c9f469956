//! Simulation: integrator accuracy (energy conservation, RK4 order), controllers against
//! closed-form closed loops, reference profiles, limit reports and the record's formats.

use denoc::model::{self, samples, Limits};
use denoc::simulate::{
    self, coupling_share, demo, energy_drift, gim_diagonal, mean_gim_diagonal, setting, simulate, tracking,
    ComputedTorque, ControllerKind, EventKind, GravityCompensatedPd, Method, Pd, PdGains, Pid, PidGains, PointToPoint,
    ProfilePoint, Quintic, Reference, ReferenceTrajectory, Scenario, Setpoint, SimulationOptions, StopCause,
    Tolerances, Trajectory, Trapezoidal, ZeroTorque, MAX_RECORD_BYTES, MAX_RK4_STEPS,
};
use denoc::spatial::Vec3;
use denoc::{Error, Robot};

/// Energy drift allowed in free motion over 10 s, relative to the peak kinetic energy.
const ENERGY_RTOL: f64 = 1e-8;
/// Tolerance of the tight Dormand–Prince runs (relative and absolute).
const TIGHT: f64 = 1e-12;
/// Rounding allowance of a closed-form evaluation.
const ROUNDING: f64 = 1e-12;
/// Allowed spread of the RK4 error ratio around 2⁴ = 16 when the step is halved.
const ORDER_RATIO_TOL: f64 = 1.5;

fn tight() -> Method {
    Method::DormandPrince(Tolerances::new(TIGHT, TIGHT))
}

/// A bundled arm with its gravity set to `gravity`.
fn with_gravity(name: &str, gravity: Vec3) -> Robot {
    let mut spec = model::bundled_spec(name).unwrap();
    spec.gravity = gravity;
    Robot::new(spec).unwrap()
}

/// One uniform rod (planar-2r's first link: 1 m, 2 kg) turning about a vertical axis.
fn single_rod() -> Robot {
    let mut spec = model::bundled_spec("planar-2r").unwrap();
    spec.joints.truncate(1);
    spec.links.truncate(1);
    spec.dh = None;
    spec.gravity = Vec3::zero();
    Robot::new(spec).unwrap()
}

fn free_motion(robot: &Robot, q0: &[f64], qd0: &[f64], duration: f64, method: Method) -> Trajectory {
    let options = SimulationOptions { duration, method, output_step: 0.01, torque_limits: None };
    simulate(robot, &mut ZeroTorque, &Setpoint::new(q0.to_vec()), q0, qd0, &options).unwrap()
}

/// Initial states of the free-motion tests: (arm, q0, q̇0).
const FREE: [(&str, &[f64], &[f64]); 2] =
    [("saha2006-fig3", &[0.3, 0.5, -0.4], &[1.0, -1.5, 2.0]), ("planar-3r", &[0.2, -0.3, 0.5], &[1.0, -2.0, 1.5])];

#[test]
fn free_motion_without_gravity_conserves_energy() {
    for (name, q0, qd0) in FREE {
        let robot = with_gravity(name, Vec3::zero());
        let run = free_motion(&robot, q0, qd0, 10.0, tight());
        let drift = energy_drift(&robot, &run).unwrap();
        // without gravity E is all kinetic: relative to E(0) as well
        let relative_to_initial = drift.max_abs / drift.initial.abs();
        println!(
            "{name}, no gravity: E0 = {:.6} J, max |E − E0| = {:.3e} J, relative {:.3e} ({} steps, {} rejected)",
            drift.initial, drift.max_abs, relative_to_initial, run.stats.steps, run.stats.rejected
        );
        assert!(drift.initial > 0.1, "{name}: the arm must move ({} J)", drift.initial);
        assert!(relative_to_initial < ENERGY_RTOL, "{name}: energy drift {relative_to_initial:e}");
        assert!(drift.relative < ENERGY_RTOL, "{name}: energy drift {:e}", drift.relative);
        // and it did move through the joint space
        let travel = run.q.last().unwrap().iter().zip(q0.iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(travel > 1.0, "{name}: the arm barely moved ({travel} rad)");
    }
}

#[test]
fn free_motion_under_gravity_conserves_kinetic_plus_potential_energy() {
    for (name, q0, qd0) in FREE {
        let robot = model::bundled(name).unwrap();
        let run = free_motion(&robot, q0, qd0, 10.0, tight());
        let drift = energy_drift(&robot, &run).unwrap();
        println!(
            "{name}, gravity: E0 = {:.6} J, peak T = {:.3} J, max |E − E0| = {:.3e} J, relative {:.3e}",
            drift.initial, drift.peak_kinetic, drift.max_abs, drift.relative
        );
        assert!(drift.relative < ENERGY_RTOL, "{name}: energy drift {:e}", drift.relative);
        // the potential energy really exchanged with the kinetic one
        let mut meter = simulate::EnergyMeter::new(&robot);
        let potentials: Vec<f64> =
            (0..run.len()).map(|k| meter.energy(&robot, run.q.row(k), run.qd.row(k)).unwrap().potential).collect();
        let swing = potentials.iter().fold(f64::NEG_INFINITY, |a, b| a.max(*b))
            - potentials.iter().fold(f64::INFINITY, |a, b| a.min(*b));
        assert!(swing > 0.1 * drift.peak_kinetic, "{name}: potential energy swing {swing} J");
    }
}

#[test]
fn energy_is_not_conserved_by_a_loose_integration() {
    // the drift measure can fail: RK4 with a coarse step drifts far beyond the tolerance
    let robot = with_gravity("planar-3r", Vec3::zero());
    let (_, q0, qd0) = FREE[1];
    let run = free_motion(&robot, q0, qd0, 10.0, Method::Rk4 { step: 0.05 });
    let drift = energy_drift(&robot, &run).unwrap();
    assert!(drift.relative > 1e3 * ENERGY_RTOL, "coarse RK4 drift only {:e}", drift.relative);
}

/// Energy drift allowed for free motion under RK4 with a 1 ms step over 5 s, relative to the
/// peak kinetic energy.
const RK4_ENERGY_RTOL: f64 = 1e-8;

#[test]
fn free_motion_under_rk4_keeps_its_energy_and_drifts_more_with_a_longer_step() {
    // `--controller none`: let go at rest at the demo's start, gravity only
    for name in ["planar-2r", "saha2006-fig3"] {
        let robot = model::bundled(name).unwrap();
        let drift = |step: f64| {
            let free = Scenario {
                controller: ControllerKind::Free,
                method: Method::Rk4 { step },
                duration: Some(5.0),
                ..Default::default()
            };
            simulate::run(&robot, &robot, &free, &mut |_| {}).unwrap().energy_drift.unwrap()
        };
        let drifts: Vec<_> = [1e-3, 4e-3, 1.6e-2].into_iter().map(drift).collect();
        let relative: Vec<f64> = drifts.iter().map(|d| d.relative).collect();
        eprintln!(
            "{name}, free motion under RK4, h = 1, 4, 16 ms: drift {relative:?} (peak T {:.3} J)",
            drifts[0].peak_kinetic
        );
        assert!(drifts[0].peak_kinetic > 0.1, "{name}: the arm must swing ({} J)", drifts[0].peak_kinetic);
        assert!(relative[0] < RK4_ENERGY_RTOL, "{name}: drift {:e} at 1 ms", relative[0]);
        // a fourth-order method: 4× the step, at least 4³× the drift (measured: 200× to 720×)
        for w in relative.windows(2) {
            assert!(w[1] > 64.0 * w[0], "{name}: drift {:e} → {:e} when the step grew 4×", w[0], w[1]);
        }
    }
}

#[test]
fn rk4_converges_at_fourth_order() {
    let robot = model::bundled("planar-3r").unwrap();
    let (_, q0, qd0) = FREE[1];
    let final_state = |method| {
        let run = free_motion(&robot, q0, qd0, 1.0, method);
        [run.q.last().unwrap().to_vec(), run.qd.last().unwrap().to_vec()].concat()
    };
    let exact = final_state(Method::DormandPrince(Tolerances::new(1e-13, 1e-13)));
    let errors: Vec<f64> = [0.005, 0.0025, 0.00125]
        .iter()
        .map(|&step| {
            let x = final_state(Method::Rk4 { step });
            x.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
        })
        .collect();
    println!("RK4 errors at h = 5, 2.5, 1.25 ms: {errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((ratio - 16.0).abs() < ORDER_RATIO_TOL, "halving the step divided the error by {ratio}");
    }
    assert!(errors[2] > 1e3 * 1e-13, "the reference is not accurate enough to measure the order");
}

#[test]
fn pd_step_response_of_a_single_rod_is_the_second_order_closed_form() {
    let robot = single_rod();
    let inertia = gim_diagonal(&robot, &[0.0]).unwrap();
    assert!((inertia[0] - 2.0 / 3.0).abs() < ROUNDING, "rod about its end: m a²/3, got {}", inertia[0]);
    let (omega, zeta, target) = (4.0, 0.3, 0.5);
    let mut pd = Pd::new(PdGains::from_inertia(&inertia, omega, zeta).unwrap(), 1).unwrap();
    let options = SimulationOptions { duration: 4.0, method: tight(), output_step: 0.01, torque_limits: None };
    let run = simulate(&robot, &mut pd, &Setpoint::new(vec![target]), &[0.0], &[0.0], &options).unwrap();
    // ë + 2ζω ė + ω² e = 0, e(0) = −target, ė(0) = 0
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let mut worst = 0.0f64;
    for (k, &t) in run.time.iter().enumerate() {
        let e = -target * (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin());
        worst = worst.max((run.q.row(k)[0] - (target + e)).abs());
    }
    println!("single rod PD step: largest deviation from the closed form {worst:.2e} rad");
    assert!(worst < 1e-9, "PD step response deviates by {worst:e} rad from the closed form");
    // the overshoot of a ζ = 0.3 loop: exp(−πζ/√(1−ζ²)) = 37 %
    let peak = run.q.column(0).fold(0.0, f64::max);
    let overshoot = (peak - target) / target;
    let expected = (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((overshoot - expected).abs() < 1e-3, "overshoot {overshoot}, expected {expected}");
}

#[test]
fn pd_with_gravity_compensation_settles_on_the_coupled_arms() {
    for name in ["saha2006-fig3", "planar-3r"] {
        let robot = model::bundled(name).unwrap();
        let gains = PdGains::from_inertia(&mean_gim_diagonal(&robot, 500, 3).unwrap(), 8.0, 1.0).unwrap();
        let mut pd = GravityCompensatedPd::new(robot.clone(), gains).unwrap();
        let start = vec![0.0; robot.dof()];
        let goal: Vec<f64> = (0..robot.dof()).map(|i| 0.4 - 0.3 * i as f64).collect();
        let options = SimulationOptions { duration: 6.0, ..Default::default() };
        let run = simulate(&robot, &mut pd, &Setpoint::new(goal.clone()), &start, &start, &options).unwrap();
        let last = run.q.last().unwrap();
        let error = last.iter().zip(&goal).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        println!("{name}: PD + gravity step, error after 6 s {error:.2e} rad");
        assert!(error < 1e-6, "{name}: PD with gravity compensation left {error:e} rad");
    }
}

#[test]
fn pid_removes_the_steady_state_error_that_pd_leaves_under_gravity() {
    let robot = model::bundled("planar-2r").unwrap();
    let inertia = mean_gim_diagonal(&robot, 500, 5).unwrap();
    let goal = vec![0.3, -0.4];
    let options = SimulationOptions { duration: 12.0, ..Default::default() };
    let final_error =
        |run: &Trajectory| run.q.last().unwrap().iter().zip(&goal).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    let mut pd = Pd::new(PdGains::from_inertia(&inertia, 6.0, 1.0).unwrap(), 2).unwrap();
    let pd_run = simulate(&robot, &mut pd, &Setpoint::new(goal.clone()), &goal, &[0.0; 2], &options).unwrap();
    let mut pid = Pid::new(PidGains::from_inertia(&inertia, 6.0, 1.0).unwrap(), 2).unwrap();
    let pid_run = simulate(&robot, &mut pid, &Setpoint::new(goal.clone()), &goal, &[0.0; 2], &options).unwrap();
    let (pd_error, pid_error) = (final_error(&pd_run), final_error(&pid_run));
    println!(
        "planar-2r under gravity, held at a set-point: PD error {pd_error:.3e} rad, PID error {pid_error:.3e} rad"
    );
    assert!(pd_error > 1e-2, "PD alone should sag under gravity, error {pd_error}");
    assert!(pid_error < 1e-6, "PID should remove the sag, error {pid_error}");
}

#[test]
fn computed_torque_tracks_the_quintic_on_a_matched_model() {
    for name in ["saha2006-fig3", "puma560", "planar-3r"] {
        let robot = model::bundled(name).unwrap();
        let reference = demo(&robot).unwrap();
        let mut ct = ComputedTorque::new(robot.clone(), 20.0, 1.0).unwrap();
        let options = SimulationOptions {
            duration: 3.0,
            method: Method::DormandPrince(Tolerances::new(1e-10, 1e-12)),
            ..Default::default()
        };
        let zeros = vec![0.0; robot.dof()];
        let run = simulate(&robot, &mut ct, &reference, reference.start(), &zeros, &options).unwrap();
        let peak = tracking(&run).peak_error.iter().fold(0.0, |a: f64, b| a.max(*b));
        println!("{name}: computed torque, matched model, peak error {peak:.2e} rad");
        assert!(peak < 1e-7, "{name}: matched computed torque peak error {peak:e}");
        // it got there
        let arrived = run.q.last().unwrap().iter().zip(reference.goal()).all(|(a, b)| (a - b).abs() < 1e-7);
        assert!(arrived, "{name}: did not arrive at the goal");
    }
}

#[test]
fn computed_torque_on_a_wrong_model_does_not_track_exactly() {
    // the same run with the controller's masses 20 % too heavy: the error is no longer zero
    let robot = model::bundled("saha2006-fig3").unwrap();
    let mut wrong = model::bundled_spec("saha2006-fig3").unwrap();
    wrong.links.iter_mut().for_each(|l| l.inertial.mass *= 1.2);
    let reference = demo(&robot).unwrap();
    let mut ct = ComputedTorque::new(Robot::new(wrong).unwrap(), 20.0, 1.0).unwrap();
    let options = SimulationOptions { duration: 3.0, ..Default::default() };
    let run = simulate(&robot, &mut ct, &reference, reference.start(), &[0.0; 3], &options).unwrap();
    let peak = tracking(&run).peak_error.iter().fold(0.0, |a: f64, b| a.max(*b));
    println!("saha2006-fig3: computed torque with masses +20 %, peak error {peak:.2e} rad");
    assert!(peak > 1e-4, "a mismatched model tracked too well: {peak:e}");
}

#[test]
fn quintic_boundary_conditions_are_exact() {
    let start = ProfilePoint { q: 0.3, qd: -0.8, qdd: 2.5 };
    let end = ProfilePoint { q: -1.2, qd: 0.4, qdd: -1.0 };
    let duration = 1.7;
    let p = Quintic::new(start, end, duration).unwrap();
    for (got, want) in [(p.sample(0.0), start), (p.sample(duration), end)] {
        assert!((got.q - want.q).abs() < ROUNDING, "q {} vs {}", got.q, want.q);
        assert!((got.qd - want.qd).abs() < ROUNDING, "q̇ {} vs {}", got.qd, want.qd);
        assert!((got.qdd - want.qdd).abs() < ROUNDING, "q̈ {} vs {}", got.qdd, want.qdd);
    }
    // velocity and acceleration are the derivatives of position (central differences)
    let h = 1e-5;
    for k in 1..10 {
        let t = duration * k as f64 / 10.0;
        let (a, b, c) = (p.sample(t - h), p.sample(t), p.sample(t + h));
        assert!(((c.q - a.q) / (2.0 * h) - b.qd).abs() < 1e-8, "q̇ at {t}");
        assert!(((c.qd - a.qd) / (2.0 * h) - b.qdd).abs() < 1e-8, "q̈ at {t}");
    }
    // rest to rest: peak velocity 15Δ/(8T) at mid-time; the end points are held outside [0, T]
    let r = Quintic::rest_to_rest(1.0, 3.0, 2.0).unwrap();
    assert!((r.sample(1.0).qd - 15.0 * 2.0 / 16.0).abs() < ROUNDING);
    assert_eq!(r.sample(2.5), ProfilePoint::at_rest(3.0));
    assert_eq!(r.sample(-1.0), ProfilePoint::at_rest(1.0));
    // the shortest quintic within limits touches one of them
    let t = Quintic::min_duration(2.0, 1.5, 4.0);
    let fastest = Quintic::rest_to_rest(0.0, 2.0, t).unwrap();
    let (vmax, amax) = (0..=1000)
        .map(|k| fastest.sample(t * k as f64 / 1000.0))
        .fold((0.0f64, 0.0f64), |(v, a), s| (v.max(s.qd.abs()), a.max(s.qdd.abs())));
    assert!(vmax <= 1.5 + ROUNDING && amax <= 4.0 + 1e-9, "v {vmax}, a {amax}");
    assert!((vmax - 1.5).abs() < 1e-9 || (amax - 4.0).abs() < 1e-4, "neither limit reached: v {vmax}, a {amax}");
}

/// Largest |q̇| and |q̈| of a profile sampled finely, and whether q integrates q̇.
fn check_trapezoid(p: &Trapezoidal, q0: f64, q1: f64) -> (f64, f64) {
    let n = 20_000;
    let dt = p.duration() / n as f64;
    let (mut vmax, mut amax) = (0.0f64, 0.0f64);
    let mut integral = q0;
    for k in 0..=n {
        let s = p.sample(k as f64 * dt);
        vmax = vmax.max(s.qd.abs());
        amax = amax.max(s.qdd.abs());
        if k < n {
            integral += 0.5 * (s.qd + p.sample((k + 1) as f64 * dt).qd) * dt;
        }
    }
    assert!((integral - q1).abs() < 1e-6 * (q1 - q0).abs().max(1.0), "∫q̇ = {integral}, end {q1}");
    assert_eq!(p.sample(0.0), ProfilePoint::at_rest(q0));
    assert_eq!(p.sample(p.duration()), ProfilePoint::at_rest(q1));
    (vmax, amax)
}

#[test]
fn trapezoidal_profile_respects_its_velocity_limit() {
    let (v_limit, a_limit) = (1.2, 3.0);
    // long move (cruises at the limit), short move (triangle), backwards, slowed down
    for (q0, q1, duration) in [(0.0, 3.0, None), (0.5, 0.7, None), (2.0, -1.0, None), (0.0, 1.0, Some(4.0))] {
        let p = Trapezoidal::new(q0, q1, v_limit, a_limit, duration).unwrap();
        let (v, a) = check_trapezoid(&p, q0, q1);
        assert!(v <= v_limit * (1.0 + ROUNDING), "{q0}→{q1}: speed {v} above {v_limit}");
        assert!(a <= a_limit * (1.0 + ROUNDING), "{q0}→{q1}: acceleration {a} above {a_limit}");
        if duration.is_none() && (q1 - q0).abs() >= v_limit * v_limit / a_limit {
            assert!((v - v_limit).abs() < ROUNDING, "{q0}→{q1}: the fastest move should cruise at the limit, {v}");
        }
        if let Some(t) = duration {
            assert!((p.duration() - t).abs() < ROUNDING && v < v_limit);
        }
    }
    // too short a duration is refused
    assert!(Trapezoidal::new(0.0, 3.0, v_limit, a_limit, Some(1.0)).is_err());
}

#[test]
fn synchronised_trapezoidal_moves_arrive_together_within_each_joints_limits() {
    let (start, goal) = ([0.0, 1.0, -0.5], [2.0, 0.8, 1.5]);
    let (vmax, amax) = ([1.0, 0.5, 2.0], [2.0, 1.0, 0.5]);
    let m = PointToPoint::trapezoidal(&start, &goal, &vmax, &amax, None).unwrap();
    let slowest = (0..3).map(|i| Trapezoidal::min_duration(goal[i] - start[i], vmax[i], amax[i])).fold(0.0, f64::max);
    assert!((m.duration() - slowest).abs() < ROUNDING);
    let mut r = Reference::zeros(3);
    for k in 0..=2000 {
        m.sample(m.duration() * k as f64 / 2000.0, &mut r);
        for i in 0..3 {
            assert!(r.qd[i].abs() <= vmax[i] * (1.0 + ROUNDING), "joint {}: speed {}", i + 1, r.qd[i]);
            assert!(r.qdd[i].abs() <= amax[i] * (1.0 + ROUNDING), "joint {}: acceleration {}", i + 1, r.qdd[i]);
        }
    }
    m.sample(m.duration(), &mut r);
    assert_eq!(r.q, goal.to_vec());
    assert_eq!(r.qd, vec![0.0; 3]);
}

#[test]
fn every_bundled_arm_has_a_demo_move_inside_its_limits() {
    for &name in samples::names() {
        let robot = model::bundled(name).unwrap();
        let m = demo(&robot).unwrap();
        assert_eq!(m.dof(), robot.dof(), "{name}");
        let span = m.start().iter().zip(m.goal()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(span > 0.3, "{name}: the demo barely moves ({span})");
        let mut r = Reference::zeros(robot.dof());
        for k in 0..=100 {
            m.sample(m.duration() * k as f64 / 100.0, &mut r);
            for (j, joint) in robot.joints().iter().enumerate() {
                if let Some(Limits { lower, upper, velocity, .. }) = joint.limits {
                    let margin = 0.05 * (upper - lower);
                    assert!(
                        r.q[j] >= lower + margin && r.q[j] <= upper - margin,
                        "{name}: joint {} at {} outside [{lower}, {upper}] with margin",
                        j + 1,
                        r.q[j]
                    );
                    if velocity > 0.0 {
                        assert!(r.qd[j].abs() <= velocity, "{name}: joint {} too fast ({})", j + 1, r.qd[j]);
                    }
                }
            }
        }
    }
}

#[test]
fn joint_limit_crossing_is_reported_not_enforced() {
    // planar 2R with a narrow range on joint 1, falling from rest under gravity
    let mut spec = model::bundled_spec("planar-2r").unwrap();
    spec.joints[0].limits = Some(Limits { lower: -0.5, upper: 0.5, velocity: 0.0, effort: 0.0 });
    let robot = Robot::new(spec).unwrap();
    let options = SimulationOptions { duration: 1.0, method: tight(), output_step: 1e-4, torque_limits: None };
    let run = simulate(&robot, &mut ZeroTorque, &Setpoint::new(vec![0.0; 2]), &[0.0; 2], &[0.0; 2], &options).unwrap();
    let events: Vec<_> = run.events.iter().filter(|e| e.joint == 0).collect();
    assert_eq!(events.len(), 1, "{:?}", run.events);
    let event = events[0];
    assert_eq!(event.kind, EventKind::LowerLimit);
    assert_eq!(event.limit, -0.5);
    // the crossing between the two fine samples around it, linearly interpolated
    let q1: Vec<f64> = run.q.column(0).collect();
    let k = q1.iter().position(|q| *q < -0.5).expect("joint 1 falls past its limit");
    let t_cross = run.time[k - 1] + (run.time[k] - run.time[k - 1]) * (-0.5 - q1[k - 1]) / (q1[k] - q1[k - 1]);
    println!("joint 1 passed −0.5 rad at t = {:.9} s (sampled crossing {t_cross:.9} s)", event.time);
    assert!((event.time - t_cross).abs() < 1e-6, "event at {}, samples cross at {t_cross}", event.time);
    // not enforced: the joint keeps falling
    assert!(q1.last().unwrap() < &-0.6);
    assert!(event.describe(&run.joint_names).contains("joint 1 (joint1) passed its lower limit -0.5"));
}

#[test]
fn torque_limits_clip_the_command_and_are_reported() {
    let robot = with_gravity("planar-2r", Vec3::zero());
    let gains = PdGains::from_inertia(&[1.0, 1.0], 30.0, 1.0).unwrap();
    let mut pd = Pd::new(gains, 2).unwrap();
    let limits = vec![2.0, 0.5];
    let options = SimulationOptions { duration: 2.0, torque_limits: Some(limits.clone()), ..Default::default() };
    let run = simulate(&robot, &mut pd, &Setpoint::new(vec![1.0, -1.0]), &[0.0; 2], &[0.0; 2], &options).unwrap();
    let peak = tracking(&run).peak_torque;
    for j in 0..2 {
        assert!(peak[j] <= limits[j] && peak[j] > 0.99 * limits[j], "joint {}: peak torque {}", j + 1, peak[j]);
        let e = run.events.iter().find(|e| e.joint == j && e.kind == EventKind::TorqueSaturation);
        assert_eq!(e.map(|e| (e.time, e.limit)), Some((0.0, limits[j])), "joint {} saturates from the start", j + 1);
    }
    // without limits the same command is far larger
    let mut pd = Pd::new(PdGains::from_inertia(&[1.0, 1.0], 30.0, 1.0).unwrap(), 2).unwrap();
    let free = SimulationOptions { torque_limits: None, ..options };
    let run = simulate(&robot, &mut pd, &Setpoint::new(vec![1.0, -1.0]), &[0.0; 2], &[0.0; 2], &free).unwrap();
    assert!(tracking(&run).peak_torque[0] > 100.0 && run.events.is_empty());
}

#[test]
fn coupling_share_is_zero_for_one_joint_and_positive_for_a_coupled_arm() {
    let rod = single_rod();
    let reference = PointToPoint::quintic(&[0.0], &[1.0], 1.0).unwrap();
    let mut ct = ComputedTorque::new(rod.clone(), 10.0, 1.0).unwrap();
    let options = SimulationOptions { duration: 1.0, ..Default::default() };
    let run = simulate(&rod, &mut ct, &reference, &[0.0], &[0.0], &options).unwrap();
    assert_eq!(coupling_share(&rod, &run).unwrap(), vec![0.0]);

    let robot = model::bundled("saha2006-fig3").unwrap();
    let reference = demo(&robot).unwrap();
    let mut ct = ComputedTorque::new(robot.clone(), 20.0, 1.0).unwrap();
    let options = SimulationOptions { duration: 2.0, ..Default::default() };
    let run = simulate(&robot, &mut ct, &reference, reference.start(), &[0.0; 3], &options).unwrap();
    let share = coupling_share(&robot, &run).unwrap();
    println!("saha2006-fig3 demo, computed torque: coupling share per joint {share:.4?}");
    assert!(share.iter().all(|s| (0.0..=1.0).contains(s)));
    // joint 1 turns about the vertical: no gravity, and its GIM row is decoupled (i21 = i31 = 0),
    // but Coriolis terms from the other joints' motion load it
    assert!(share[0] > 0.01 && share[1] > 0.01 && share[2] > 0.01, "{share:?}");
}

#[test]
fn mean_gim_averages_the_configuration_dependent_terms() {
    // planar 2R: i11 = I1 + I2 + m2 a1² + 2 m2 a1 (a2/2) cos q2 about the joints; the mean of cos q2
    // over [−π, π] is zero. The sample mean differs by about σ/√N.
    let robot = model::bundled("planar-2r").unwrap();
    let samples = 20_000;
    let d = mean_gim_diagonal(&robot, samples, 11).unwrap();
    let (m1, a1, m2, a2) = (2.0, 1.0, 1.5, 0.8);
    let mean = m1 * a1 * a1 / 3.0 + m2 * a2 * a2 / 3.0 + m2 * a1 * a1;
    let amplitude = m2 * a1 * a2; // coefficient of cos q2
    let sigma = amplitude / 2f64.sqrt();
    let tolerance = 4.0 * sigma / (samples as f64).sqrt();
    assert!((d[0] - mean).abs() < tolerance, "mean i11 {} vs {mean} ± {tolerance}", d[0]);
}

#[test]
fn csv_has_a_header_with_joint_names_and_round_trips_the_numbers() {
    let robot = model::bundled("saha2006-fig3").unwrap();
    let reference = demo(&robot).unwrap();
    let mut ct = ComputedTorque::new(robot.clone(), 20.0, 1.0).unwrap();
    let options = SimulationOptions { duration: 0.5, output_step: 0.1, ..Default::default() };
    let run = simulate(&robot, &mut ct, &reference, reference.start(), &[0.0; 3], &options).unwrap();
    let mut bytes = Vec::new();
    run.write_csv(&mut bytes).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 7 * 3);
    assert_eq!(&header[..4], &["t", "q_joint1", "q_joint2", "q_joint3"]);
    assert_eq!(header[10], "tau_joint1");
    assert_eq!(header[21], "qdd_ref_joint3");
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 6);
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row[0], run.time[k]);
        assert_eq!(&row[1..4], run.q.row(k));
        assert_eq!(&row[10..13], run.tau.row(k));
        assert_eq!(&row[19..22], run.qdd_ref.row(k));
    }
    assert_eq!(run.time, vec![0.0, 0.1, 0.2, 0.30000000000000004, 0.4, 0.5]);
}

#[test]
fn json_record_reads_back() {
    let mut spec = model::bundled_spec("planar-2r").unwrap();
    spec.joints[1].limits = Some(Limits { lower: -0.1, upper: 0.1, velocity: 0.0, effort: 0.0 });
    let limited = Robot::new(spec).unwrap();
    let options = SimulationOptions { duration: 0.5, output_step: 0.05, ..Default::default() };
    let run =
        simulate(&limited, &mut ZeroTorque, &Setpoint::new(vec![0.0; 2]), &[0.0; 2], &[0.0, 3.0], &options).unwrap();
    assert!(!run.events.is_empty());
    let json = run.to_json();
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(value["joint_names"], serde_json::json!(["joint1", "joint2"]));
    assert_eq!(value["q"].as_array().unwrap().len(), run.len());
    assert_eq!(value["events"][0]["kind"], "upper-limit");
    let back: Trajectory = serde_json::from_str(&json).unwrap();
    assert_eq!((back.events.clone(), back.stats, back.time.len()), (run.events.clone(), run.stats, run.time.len()));
}

#[test]
fn options_with_infinite_limits_read_back_from_json() {
    let panda = model::bundled("panda").unwrap();
    let mut limits = simulate::torque_limits(&panda).unwrap();
    limits[6] = f64::INFINITY;
    let options = SimulationOptions { torque_limits: Some(limits), ..Default::default() };
    let json = serde_json::to_string(&options).unwrap();
    assert!(json.contains("\"max_step\":null") && json.contains("null]"), "{json}");
    let back: SimulationOptions = serde_json::from_str(&json).unwrap();
    assert_eq!(back, options);
    let rk4: SimulationOptions =
        serde_json::from_str(r#"{"duration": 1.0, "method": {"method": "rk4", "step": 0.001}, "output_step": 0.01}"#)
            .unwrap();
    assert_eq!((rk4.method, rk4.torque_limits), (Method::Rk4 { step: 0.001 }, None));
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let robot = model::bundled("planar-2r").unwrap();
    let set = Setpoint::new(vec![0.0; 2]);
    let ok = SimulationOptions::default();
    let run = |q0: &[f64], reference: &dyn ReferenceTrajectory, options: &SimulationOptions| {
        simulate(&robot, &mut ZeroTorque, reference, q0, &[0.0; 2], options)
    };
    assert!(run(&[0.0], &set, &ok).is_err());
    assert!(run(&[f64::NAN, 0.0], &set, &ok).is_err());
    assert!(run(&[0.0; 2], &Setpoint::new(vec![0.0; 3]), &ok).is_err());
    assert!(run(&[0.0; 2], &set, &SimulationOptions { duration: -1.0, ..ok.clone() }).is_err());
    assert!(run(&[0.0; 2], &set, &SimulationOptions { output_step: 0.0, ..ok.clone() }).is_err());
    assert!(run(&[0.0; 2], &set, &SimulationOptions { torque_limits: Some(vec![1.0]), ..ok.clone() }).is_err());
    // a controller built for another arm
    let mut other = Pd::new(PdGains::from_inertia(&[1.0; 3], 1.0, 1.0).unwrap(), 3).unwrap();
    let err = simulate(&robot, &mut other, &set, &[0.0; 2], &[0.0; 2], &ok).unwrap_err();
    assert!(err.to_string().contains("expected 3"), "{err}");
    assert!(matches!(err, Error::SimulationStopped { cause: StopCause::Dynamics(_), time } if time == 0.0), "{err}");
    // gains and profiles
    let option =
        |r: Result<(), Error>, name: &str| matches!(r, Err(Error::InvalidOption { ref what, .. }) if what == name);
    assert!(option(PdGains::from_inertia(&[1.0], -1.0, 1.0).map(drop), setting::OMEGA));
    assert!(option(PdGains::from_inertia(&[1.0], 1.0, f64::NAN).map(drop), setting::ZETA));
    assert!(matches!(Quintic::rest_to_rest(0.0, 1.0, 0.0), Err(Error::InvalidOption { .. })));
    assert!(matches!(PointToPoint::quintic(&[0.0], &[1.0, 2.0], 1.0), Err(Error::DimensionMismatch { .. })));
    // settings, each by name
    let check = |options: SimulationOptions| run(&[0.0; 2], &set, &options).map(drop);
    assert!(option(check(SimulationOptions { duration: -1.0, ..ok.clone() }), setting::DURATION));
    assert!(option(check(SimulationOptions { output_step: f64::INFINITY, ..ok.clone() }), setting::OUTPUT_STEP));
    assert!(option(check(SimulationOptions { method: Method::Rk4 { step: 0.0 }, ..ok.clone() }), setting::RK4_STEP));
    let loose = Method::DormandPrince(Tolerances::new(1e-6, -1.0));
    assert!(option(check(SimulationOptions { method: loose, ..ok.clone() }), setting::ABSOLUTE_TOLERANCE));
}

#[test]
fn runs_too_long_or_too_large_are_refused_before_they_start() {
    let robot = model::bundled("puma560").unwrap();
    let hold = Setpoint::new(vec![0.0; 6]);
    let attempt = |options: &SimulationOptions| simulate(&robot, &mut ZeroTorque, &hold, &[0.0; 6], &[0.0; 6], options);
    // an RK4 step longer than the run would give one step and a wrong answer
    let long = SimulationOptions { duration: 0.5, method: Method::Rk4 { step: 1.0 }, ..Default::default() };
    assert!(matches!(attempt(&long), Err(Error::InvalidOption { ref what, .. }) if what == setting::RK4_STEP));
    // an hour in nanosecond RK4 steps: 3.6e12 steps
    let tiny = SimulationOptions {
        duration: 3600.0,
        method: Method::Rk4 { step: 1e-9 },
        output_step: 10.0,
        ..Default::default()
    };
    let started = std::time::Instant::now();
    let err = attempt(&tiny).unwrap_err();
    assert!(started.elapsed().as_secs_f64() < 1.0, "refused only after {:?}", started.elapsed());
    assert!(
        matches!(err, Error::TooLarge { size, limit, unit: "steps", .. } if size == 3_600_000_000_000 && limit == MAX_RK4_STEPS),
        "{err}"
    );
    // 100 s sampled every 10 µs: 10⁷ samples of 43 channels (3.4 GB)
    let dense = SimulationOptions { duration: 100.0, output_step: 1e-5, ..Default::default() };
    let err = attempt(&dense).unwrap_err();
    assert!(
        matches!(err, Error::TooLarge { size, limit, unit: "bytes", .. } if size > 3_000_000_000 && size < 4_000_000_000 && limit == MAX_RECORD_BYTES),
        "{err}"
    );
    // the message says the size and the limit, and no flag of the CLI
    let text = err.to_string();
    assert!(text.contains(&MAX_RECORD_BYTES.to_string()) && !text.contains("--"), "{text}");
    // a run of ordinary size goes ahead
    let fine = SimulationOptions { duration: 0.2, output_step: 1e-3, ..Default::default() };
    assert_eq!(attempt(&fine).unwrap().len(), 201);
}

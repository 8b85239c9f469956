//! The step-response test: does an arm answer a small joint step the same way wherever it
//! stands? For an arm with a constant GIM under fixed independent-joint PD gains and exact
//! gravity compensation the closed loop is the linear, time-invariant system
//! M ë + K_d ė + K_p e = 0 (a constant M has no Coriolis terms) in every configuration, so the
//! responses coincide; a configuration-dependent arm answers differently at each pose.

use crate::simulate::{self, Controller, GravityCompensatedPd, Method, Pd, PdGains, Setpoint, SimulationOptions};
use crate::spatial::JointKind;
use crate::text::round_trip;
use crate::{Error, Result, Robot};

/// Settings of [`step_spread`].
#[derive(Clone, Debug, PartialEq)]
pub struct StepTest {
    /// Step of a revolute joint's set-point (rad).
    pub step_revolute: f64,
    /// Step of a prismatic joint's set-point (m).
    pub step_prismatic: f64,
    /// Simulated time after the step (s).
    pub duration: f64,
    /// Time between compared samples (s).
    pub output_step: f64,
    /// Integrator. A fixed step makes every run take the same steps, so the comparison
    /// between configurations is not blurred by adaptive step choices.
    pub method: Method,
    /// Add the arm's own gravity to the PD torque (PD + g), so that the test sees inertia and
    /// Coriolis coupling only; plain PD when false.
    pub gravity_compensation: bool,
}

impl Default for StepTest {
    /// 0.1 rad (0.01 m) steps over 1.5 s, compared every 5 ms, RK4 at 1 ms, PD + gravity.
    fn default() -> Self {
        StepTest {
            step_revolute: 0.1,
            step_prismatic: 0.01,
            duration: 1.5,
            output_step: 0.005,
            method: Method::Rk4 { step: 1e-3 },
            gravity_compensation: true,
        }
    }
}

/// The responses to a step of each joint from each configuration, and their spread.
#[derive(Clone, Debug, PartialEq)]
pub struct StepSpread {
    /// The starting configurations (at rest).
    pub configurations: Vec<Vec<f64>>,
    /// Sample times (s).
    pub time: Vec<f64>,
    /// `responses[j][c][k]`: stepped joint j's own displacement q_j(t_k) − q_c,j after its
    /// step from configuration c (rad, m).
    pub responses: Vec<Vec<Vec<f64>>>,
    /// `coupled[j][c]`: the largest displacement of the OTHER joints, max over t and i ≠ j of
    /// |q_i(t) − q_c,i|, after joint j's step from configuration c (rad, m) — 0 for an arm
    /// whose joints do not move each other.
    pub coupled: Vec<Vec<f64>>,
    /// `per_joint[j]`: the spread of the responses to a step of joint j,
    /// max over t, over every joint i and over pairs of configurations of
    /// |(q_i − q_c,i)(t) − (q_i − q_c',i)(t)| (rad, m) — 0 for a configuration-invariant arm.
    pub per_joint: Vec<f64>,
}

impl StepSpread {
    /// The largest spread over the stepped joints.
    pub fn max(&self) -> f64 {
        self.per_joint.iter().copied().fold(0.0, f64::max)
    }
}

/// Step each joint in turn by a small amount from each of `configurations` (at rest, the
/// other set-points held), under independent-joint PD with the fixed `gains` (plus the arm's
/// gravity when [`StepTest::gravity_compensation`]), and measure how much the responses
/// differ between configurations.
///
/// The response from configuration c is the displacement of every joint, q(t) − q_c; the
/// spread of joint j's step is the largest difference between two configurations' responses
/// at the same time, over all joints and times ([`StepSpread::per_joint`]).
///
/// # Errors
/// [`Error::InvalidOption`] for fewer than two configurations or a bad step,
/// [`Error::TooLarge`] for more than [`super::MAX_STEP_CONFIGURATIONS`]; the errors of
/// [`crate::simulate::simulate`] (wrong lengths, a failed integration).
///
/// ```
/// use denoc::report::{sample_configurations, step_spread, StepTest};
/// use denoc::simulate::{mean_gim_diagonal, PdGains};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let gains = PdGains::from_inertia(&mean_gim_diagonal(&robot, 200, 1).unwrap(), 10.0, 1.0).unwrap();
/// let test = StepTest { duration: 0.5, ..Default::default() };
/// let spread = step_spread(&robot, &gains, &sample_configurations(&robot, 3, 0.2, 1), &test).unwrap();
/// assert!(spread.max() > 1e-4); // the 2R arm's i11 changes with θ2: not the same response
/// ```
pub fn step_spread(robot: &Robot, gains: &PdGains, configurations: &[Vec<f64>], test: &StepTest) -> Result<StepSpread> {
    let n = robot.dof();
    if configurations.len() < 2 {
        return Err(Error::InvalidOption {
            what: "configurations of the step-response test".into(),
            value: configurations.len().to_string(),
            reason: "at least 2 are needed to compare".into(),
        });
    }
    if configurations.len() > super::MAX_STEP_CONFIGURATIONS {
        return Err(Error::TooLarge {
            what: "configurations of the step-response test".into(),
            size: configurations.len() as u64,
            limit: super::MAX_STEP_CONFIGURATIONS as u64,
            unit: "configurations",
            hint: None,
        });
    }
    for (what, step) in [("revolute step", test.step_revolute), ("prismatic step", test.step_prismatic)] {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::InvalidOption {
                what: format!("{what} of the step-response test"),
                value: round_trip(step),
                reason: "must be a positive number (rad or m)".into(),
            });
        }
    }
    let options = SimulationOptions {
        duration: test.duration,
        method: test.method,
        output_step: test.output_step,
        torque_limits: None,
    };
    let mut controller: Box<dyn Controller> = if test.gravity_compensation {
        Box::new(GravityCompensatedPd::new(robot.clone(), gains.clone())?)
    } else {
        Box::new(Pd::new(gains.clone(), n)?)
    };
    let mut time = Vec::new();
    let (mut responses, mut coupled, mut per_joint) =
        (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for j in 0..n {
        let step = match robot.joints()[j].kind {
            JointKind::Revolute => test.step_revolute,
            JointKind::Prismatic => test.step_prismatic,
        };
        // displacements[c][k * n + i] = q_i(t_k) − q_c,i
        let mut displacements: Vec<Vec<f64>> = Vec::with_capacity(configurations.len());
        for q0 in configurations {
            let mut target = q0.clone();
            if let Some(t) = target.get_mut(j) {
                *t += step;
            }
            let run =
                simulate::simulate(robot, controller.as_mut(), &Setpoint::new(target), q0, &vec![0.0; n], &options)?;
            displacements.push(run.q.rows().flat_map(|q| q.iter().zip(q0).map(|(x, x0)| x - x0)).collect());
            if time.is_empty() {
                time = run.time;
            }
        }
        // (max − min) over configurations, then the largest over samples and joints
        let spread = (0..displacements[0].len())
            .map(|s| {
                let (lo, hi) = displacements
                    .iter()
                    .map(|d| d[s])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
                hi - lo
            })
            .fold(0.0, f64::max);
        per_joint.push(spread);
        let others =
            |d: &Vec<f64>| d.iter().enumerate().filter(|(s, _)| s % n != j).fold(0.0_f64, |m, (_, x)| m.max(x.abs()));
        coupled.push(displacements.iter().map(others).collect());
        responses.push(displacements.iter().map(|d| d.iter().skip(j).step_by(n).copied().collect()).collect());
    }
    Ok(StepSpread { configurations: configurations.to_vec(), time, responses, coupled, per_joint })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::sample_configurations;
    use crate::simulate::mean_gim_diagonal;

    /// The issue's bound for "the same response" at 10 configurations.
    const SAME_RESPONSE: f64 = 1e-6;

    fn gains(robot: &Robot) -> PdGains {
        PdGains::from_inertia(&mean_gim_diagonal(robot, 500, 1).unwrap(), 10.0, 1.0).unwrap()
    }

    #[test]
    fn constant_fig3_answers_the_same_at_ten_configurations_and_the_original_does_not() {
        let original = crate::model::bundled("saha2006-fig3").unwrap();
        let constant = crate::report::tests::constant_fig3();
        // the same gains (from the original's mean GIM) and configurations for both
        let g = gains(&original);
        let configurations = sample_configurations(&original, 10, 0.2, 11);
        let test = StepTest::default();
        let same = step_spread(&constant, &g, &configurations, &test).unwrap();
        let differs = step_spread(&original, &g, &configurations, &test).unwrap();
        eprintln!("step spread: constant-GIM {:?}, original {:?}", same.per_joint, differs.per_joint);
        assert!(same.max() < SAME_RESPONSE, "constant-GIM arm: spread {}", same.max());
        assert!(differs.max() > 1e3 * SAME_RESPONSE, "original: spread {}", differs.max());
        // the responses are real steps: joint 1 reaches ≈ the 0.1 rad step by 1.5 s
        let last = *same.responses[0][0].last().unwrap();
        assert!((last - 0.1).abs() < 1e-3, "joint 1 ends at {last}");
        assert_eq!(same.responses.len(), 3);
        assert_eq!(same.responses[0].len(), 10);
        assert_eq!(same.responses[0][0].len(), same.time.len());
        // joint 1 of the constant-GIM arm is decoupled (i21 = i31 = 0): its step moves no other
        // joint; joint 3's step moves joint 2 through i32 on both arms
        assert!(same.coupled[0].iter().all(|x| *x < 1e-12), "{:?}", same.coupled[0]);
        assert!(same.coupled[2].iter().all(|x| *x > 1e-4) && differs.coupled[2].iter().all(|x| *x > 1e-4));
    }

    #[test]
    fn gravity_breaks_the_invariance_of_plain_pd_on_a_gravity_loaded_arm() {
        // the original arm under plain PD: gravity sag differs with the pose
        let original = crate::model::bundled("saha2006-fig3").unwrap();
        let configurations = sample_configurations(&original, 4, 0.2, 2);
        let test = StepTest { duration: 0.3, gravity_compensation: false, ..Default::default() };
        let plain = step_spread(&original, &gains(&original), &configurations, &test).unwrap();
        let compensated = step_spread(
            &original,
            &gains(&original),
            &configurations,
            &StepTest { gravity_compensation: true, ..test.clone() },
        )
        .unwrap();
        assert!(plain.per_joint[1] > compensated.per_joint[1]);
    }

    #[test]
    fn bad_settings_are_refused() {
        let robot = crate::model::bundled("planar-2r").unwrap();
        let g = gains(&robot);
        let one = sample_configurations(&robot, 1, 0.0, 1);
        assert!(step_spread(&robot, &g, &one, &StepTest::default()).is_err());
        let two = sample_configurations(&robot, 2, 0.0, 1);
        let bad = StepTest { step_revolute: 0.0, ..Default::default() };
        assert!(step_spread(&robot, &g, &two, &bad).is_err());
        let wrong = vec![vec![0.0; 3], vec![0.0; 3]];
        assert!(step_spread(&robot, &g, &wrong, &StepTest::default()).is_err());
    }
}

//! Each arm under independent-joint PD (+ gravity) tuned to its OWN GIM for the same
//! closed-loop bandwidth, stepped from the report's configurations: does it meet the designed
//! response, and at every configuration?
//!
//! The gains of joint i are K_p,i = ω² m_i, K_d,i = 2ζω m_i ([`PdGains::from_inertia`]) with m_i
//! the diagonal of the arm's own mean GIM ([`mean_gim_diagonal`], [`GAIN_SAMPLES`] seeded
//! configurations): for a constant GIM that is its constant diagonal. A joint alone with
//! inertia m_i then answers a step as the designed second-order loop
//! ë + 2ζω ė + ω² e = 0 ([`designed_step`]). An arm meets it on joint i when M(q) has no
//! other entry coupling joint i and M_ii(q) = m_i at every configuration; a constant GIM gives
//! the same response everywhere, designed or not (its off-diagonal entries still couple).
//!
//! Each step response r(t) = (q_i(t) − q_c,i) / step of the stepped joint is measured as
//! [`StepFigures`]: an equivalent natural frequency (from the time to half the step), the
//! overshoot, the settling time into ±[`SETTLING_BAND`] and how far the other joints moved.

use super::step::{step_spread, StepSpread, StepTest};
use crate::simulate::{mean_gim_diagonal, Bandwidth, PdGains, GAIN_SAMPLES, GAIN_SEED};
use crate::spatial::JointKind;
use crate::{Result, Robot};

/// The band (fraction of the step) a response must stay in to count as settled: 2 %.
pub const SETTLING_BAND: f64 = 0.02;

/// Relative difference within which two step figures count as the same (0.1 %): relative to
/// the designed value for the natural frequency and the settling time, in units of the step
/// for the overshoot and the other joints' motion.
pub const SAME_RESPONSE_RTOL: f64 = 1e-3;

/// The figures of one step response, normalized by the step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepFigures {
    /// Equivalent natural frequency (rad/s): ω × t½(designed) / t½, with t½ the time the
    /// response first reaches half the step (linear interpolation between samples) — the ω at
    /// which the designed loop rises as fast; `None` when it never reaches half the step.
    pub omega: Option<f64>,
    /// Overshoot: the largest response above the step, as a fraction of the step (0 if none).
    pub overshoot: f64,
    /// Settling time (s): when the response enters ±[`SETTLING_BAND`] of the step for good
    /// (interpolated); `None` when it is still outside at the end of the test.
    pub settling_time: Option<f64>,
    /// The other joints' largest displacement, as a fraction of the step (0 for a joint the
    /// others do not feel).
    pub coupling: f64,
}

/// The unit step response of the designed loop ë + 2ζω ė + ω² e = 0 (e = 1 − y) at `t`:
/// y(t) = 1 − e^{−ζωt} (C + ζωt S), with C = cos ω_d t, S = sin(ω_d t)/(ω_d t) for ζ < 1
/// (ω_d = ω√(1 − ζ²)), C = cosh, S = sinh(x)/x for ζ > 1 (x = ω√(ζ² − 1) t), C = S = 1 at
/// ζ = 1 — written so that no term overflows at any ζ.
///
/// ```
/// use denoc::report::designed_step;
/// use denoc::simulate::Bandwidth;
/// let critical = Bandwidth::default(); // ω = 10 rad/s, ζ = 1: 1 − (1 + ωt) e^{−ωt}
/// let y = designed_step(critical, 0.2);
/// assert!((y - (1.0 - 3.0 * (-2.0f64).exp())).abs() < 1e-15);
/// // under-damped: overshoots; over-damped: slower than critical
/// assert!(designed_step(denoc::simulate::Bandwidth { omega: 10.0, zeta: 0.3 }, 0.35) > 1.0);
/// assert!(designed_step(denoc::simulate::Bandwidth { omega: 10.0, zeta: 2.0 }, 0.2) < y);
/// ```
pub fn designed_step(bandwidth: Bandwidth, t: f64) -> f64 {
    let Bandwidth { omega, zeta } = bandwidth;
    let a = zeta * omega * t;
    let (c, s) = if zeta < 1.0 {
        let x = omega * (1.0 - zeta * zeta).sqrt() * t;
        let sinc = if x.abs() > 1e-8 { x.sin() / x } else { 1.0 };
        ((-a).exp() * x.cos(), (-a).exp() * sinc)
    } else {
        let x = omega * (zeta * zeta - 1.0).sqrt() * t;
        let (up, down) = ((x - a).exp(), (-x - a).exp());
        let sinhc = if x > 1e-4 { 0.5 * (up - down) / x } else { (-a).exp() * (1.0 + x * x / 6.0) };
        (0.5 * (up + down), sinhc)
    };
    1.0 - (c + a * s)
}

/// The first time the sampled `response` reaches `level`, linearly interpolated; `None` if
/// it never does.
fn first_reach(time: &[f64], response: &[f64], level: f64) -> Option<f64> {
    let k = response.iter().position(|r| *r >= level)?;
    if k == 0 {
        return time.first().copied();
    }
    let (r0, r1) = (response[k - 1], response[k]);
    Some(time[k - 1] + (level - r0) / (r1 - r0) * (time[k] - time[k - 1]))
}

/// When the sampled `response` enters ±`band` around 1 for good (interpolated); `None` when
/// its last sample is outside.
fn settling(time: &[f64], response: &[f64], band: f64) -> Option<f64> {
    let outside = |r: f64| (r - 1.0).abs() > band;
    let Some(k) = response.iter().rposition(|r| outside(*r)) else {
        return time.first().copied();
    };
    if k + 1 == response.len() {
        return None;
    }
    let (r0, r1) = (response[k], response[k + 1]);
    let edge = if r0 > 1.0 { 1.0 + band } else { 1.0 - band };
    Some(time[k] + (edge - r0) / (r1 - r0) * (time[k + 1] - time[k]))
}

impl StepFigures {
    /// Measure the normalized step response `response` (r(0) = 0, target 1) sampled at
    /// `time`, with `coupling` the other joints' largest displacement over the step and
    /// `designed_half` the designed loop's time to half the step on the same samples.
    pub fn measure(time: &[f64], response: &[f64], coupling: f64, bandwidth: Bandwidth, designed_half: f64) -> Self {
        let top = response.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        StepFigures {
            omega: first_reach(time, response, 0.5).filter(|t| *t > 0.0).map(|t| bandwidth.omega * designed_half / t),
            overshoot: (top - 1.0).max(0.0),
            settling_time: settling(time, response, SETTLING_BAND),
            coupling,
        }
    }
}

/// One arm's responses under its own gains.
#[derive(Clone, Debug, PartialEq)]
pub struct OwnGainArm {
    /// The arm's name.
    pub name: String,
    /// m_i, the diagonal of its mean GIM (kg·m², kg).
    pub inertia: Vec<f64>,
    /// Its gains at the common bandwidth.
    pub gains: PdGains,
    /// The step test under those gains ([`step_spread`]).
    pub steps: StepSpread,
    /// `figures[j][c]`: the step of joint j from configuration c.
    pub figures: Vec<Vec<StepFigures>>,
}

/// The figures of a joint over the configurations: least and largest of each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FigureRange {
    /// Equivalent natural frequency (rad/s), `None` where a response never reached half the step.
    pub omega: (Option<f64>, Option<f64>),
    /// Overshoot (fraction of the step).
    pub overshoot: (f64, f64),
    /// Settling time (s), `None` for a response not settled within the test.
    pub settling_time: (Option<f64>, Option<f64>),
    /// The other joints' largest displacement (fraction of the step).
    pub coupling: (f64, f64),
}

/// Least and largest of optional values: `None` at the end that an unsettled (or never
/// rising) response holds, so that a missing value counts as the extreme.
fn optional_range(
    values: impl Iterator<Item = Option<f64>> + Clone,
    none_is_large: bool,
) -> (Option<f64>, Option<f64>) {
    let any_none = values.clone().any(|v| v.is_none());
    let (lo, hi) = values.flatten().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = (lo.is_finite().then_some(lo), hi.is_finite().then_some(hi));
    match (any_none, none_is_large) {
        (false, _) => (lo, hi),
        (true, true) => (lo, None),
        (true, false) => (None, hi),
    }
}

/// |a − b| / scale for two optional figures; infinite when only one exists.
fn optional_difference(a: Option<f64>, b: Option<f64>, scale: f64) -> f64 {
    match (a, b) {
        (Some(a), Some(b)) => (a - b).abs() / scale,
        (None, None) => 0.0,
        _ => f64::INFINITY,
    }
}

impl OwnGainArm {
    /// The range of joint `joint`'s figures over the configurations.
    pub fn range(&self, joint: usize) -> FigureRange {
        let f = &self.figures[joint];
        let span = |pick: &dyn Fn(&StepFigures) -> f64| {
            f.iter().map(pick).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
        };
        FigureRange {
            omega: optional_range(f.iter().map(|x| x.omega), false),
            overshoot: span(&|x| x.overshoot),
            settling_time: optional_range(f.iter().map(|x| x.settling_time), true),
            coupling: span(&|x| x.coupling),
        }
    }

    /// The largest difference between two configurations' figures of joint `joint`, in the
    /// units of [`SAME_RESPONSE_RTOL`] (relative to `designed`'s frequency and settling time,
    /// in steps for the overshoot and the coupling); infinite when a figure exists at one
    /// configuration and not at another.
    pub fn variation(&self, joint: usize, designed: &StepFigures) -> f64 {
        let f = &self.figures[joint];
        let mut worst = 0.0_f64;
        for a in f {
            for b in f {
                worst = worst.max(difference(a, b, designed));
            }
        }
        worst
    }

    /// The largest difference between joint `joint`'s figures and `designed`'s, over the
    /// configurations (units as [`OwnGainArm::variation`]).
    pub fn deviation(&self, joint: usize, designed: &StepFigures) -> f64 {
        self.figures[joint].iter().map(|a| difference(a, designed, designed)).fold(0.0, f64::max)
    }
}

/// The difference of two responses' figures in the units of [`SAME_RESPONSE_RTOL`].
fn difference(a: &StepFigures, b: &StepFigures, designed: &StepFigures) -> f64 {
    let omega = designed.omega.unwrap_or(1.0).abs().max(f64::MIN_POSITIVE);
    let settle = designed.settling_time.unwrap_or(1.0).abs().max(f64::MIN_POSITIVE);
    optional_difference(a.omega, b.omega, omega)
        .max(optional_difference(a.settling_time, b.settling_time, settle))
        .max((a.overshoot - b.overshoot).abs())
        .max((a.coupling - b.coupling).abs())
}

/// Every arm under its own gains, with the designed response they are compared with.
#[derive(Clone, Debug, PartialEq)]
pub struct OwnGains {
    /// The common closed-loop bandwidth.
    pub bandwidth: Bandwidth,
    /// The designed response ([`designed_step`]) at the test's sample times.
    pub designed_response: Vec<f64>,
    /// Its figures, measured as the arms' are (the same for every joint).
    pub designed: StepFigures,
    /// One entry per arm, in the order given.
    pub arms: Vec<OwnGainArm>,
}

/// Step every joint of every arm from `configurations` (as [`step_spread`], with `test`)
/// under PD (+ gravity, [`StepTest::gravity_compensation`]) tuned to that arm's own mean GIM
/// diagonal at `bandwidth`, and measure each response against the designed one.
///
/// `known`: gains and a step test already run with them on the FIRST arm (the report's
/// shared-gain test, whose gains are the first arm's own), reused instead of run again when
/// the gains are the same.
///
/// # Errors
/// As [`mean_gim_diagonal`], [`PdGains::from_inertia`] (a bad bandwidth) and [`step_spread`].
///
/// ```
/// use denoc::report::{own_gain_steps, sample_configurations, StepTest};
/// use denoc::simulate::Bandwidth;
/// let planar = denoc::model::bundled("planar-2r").unwrap();
/// let configurations = sample_configurations(&planar, 3, 0.2, 1);
/// let test = StepTest { duration: 1.0, output_step: 0.01, ..StepTest::default() };
/// let own = own_gain_steps(&[&planar], Bandwidth::default(), &configurations, &test, None).unwrap();
/// // i22 is constant and its loop alone is the designed one, but i21 = i12 couples joint 2 to
/// // joint 1, whose inertia changes with θ2: joint 2 answers differently at each configuration
/// assert!(own.arms[0].variation(1, &own.designed) > denoc::report::SAME_RESPONSE_RTOL);
/// assert_eq!(own.designed.omega, Some(10.0));
/// ```
pub fn own_gain_steps(
    arms: &[&Robot],
    bandwidth: Bandwidth,
    configurations: &[Vec<f64>],
    test: &StepTest,
    known: Option<(&PdGains, &StepSpread)>,
) -> Result<OwnGains> {
    let mut out = Vec::with_capacity(arms.len());
    for (a, arm) in arms.iter().enumerate() {
        let inertia = mean_gim_diagonal(arm, GAIN_SAMPLES, GAIN_SEED)?;
        let gains = PdGains::from_inertia(&inertia, bandwidth.omega, bandwidth.zeta)?;
        let steps = match known {
            Some((g, s)) if a == 0 && *g == gains && s.configurations == configurations => s.clone(),
            _ => step_spread(arm, &gains, configurations, test)?,
        };
        out.push((arm, inertia, gains, steps));
    }
    let time = out.first().map(|o| o.3.time.clone()).unwrap_or_default();
    let designed_response: Vec<f64> = time.iter().map(|t| designed_step(bandwidth, *t)).collect();
    let designed_half = first_reach(&time, &designed_response, 0.5).unwrap_or(f64::NAN);
    let designed = StepFigures::measure(&time, &designed_response, 0.0, bandwidth, designed_half);
    let arms = out
        .into_iter()
        .map(|(arm, inertia, gains, steps)| {
            let figures = (0..arm.dof())
                .map(|j| {
                    let step = match arm.joints()[j].kind {
                        JointKind::Revolute => test.step_revolute,
                        JointKind::Prismatic => test.step_prismatic,
                    };
                    steps.responses[j]
                        .iter()
                        .zip(&steps.coupled[j])
                        .map(|(response, coupled)| {
                            let r: Vec<f64> = response.iter().map(|x| x / step).collect();
                            StepFigures::measure(&steps.time, &r, coupled / step, bandwidth, designed_half)
                        })
                        .collect()
                })
                .collect();
            OwnGainArm { name: arm.name().to_string(), inertia, gains, steps, figures }
        })
        .collect();
    Ok(OwnGains { bandwidth, designed_response, designed, arms })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::sample_configurations;

    #[test]
    fn the_designed_response_has_the_textbook_figures() {
        // critically damped, ω = 10: no overshoot, 2 % settling at ωt = 5.8335 (1 − (1 + x)e^{−x} = 0.98)
        let b = Bandwidth::default();
        let time: Vec<f64> = (0..=300).map(|k| k as f64 * 0.005).collect();
        let r: Vec<f64> = time.iter().map(|t| designed_step(b, *t)).collect();
        let half = first_reach(&time, &r, 0.5).unwrap();
        assert!((half - 0.167835).abs() < 1e-4, "{half}"); // 1 − (1 + x)e^{−x} = ½ at x = 1.67835
        let f = StepFigures::measure(&time, &r, 0.0, b, half);
        assert_eq!(f.omega, Some(10.0));
        assert_eq!(f.overshoot, 0.0);
        assert!((f.settling_time.unwrap() - 0.58335).abs() < 1e-4, "{:?}", f.settling_time);
        // ζ = 0.5: overshoot e^{−πζ/√(1−ζ²)} = 16.3 %
        let under = Bandwidth { omega: 10.0, zeta: 0.5 };
        let r: Vec<f64> = time.iter().map(|t| designed_step(under, *t)).collect();
        let f = StepFigures::measure(&time, &r, 0.0, under, first_reach(&time, &r, 0.5).unwrap());
        assert!((f.overshoot - 0.1630).abs() < 1e-3, "{}", f.overshoot);
        // a response still outside the band at the end has no settling time
        assert_eq!(settling(&time[..20], &r[..20], SETTLING_BAND), None);
        // the closed forms agree across ζ = 1 (no cancellation near critical damping)
        for zeta in [1.0 - 1e-9, 1.0 + 1e-9] {
            let y = designed_step(Bandwidth { omega: 10.0, zeta }, 0.2);
            assert!((y - designed_step(b, 0.2)).abs() < 1e-8, "ζ = {zeta}: {y}");
        }
        // heavy damping at a long time: no overflow
        assert!(designed_step(Bandwidth { omega: 10.0, zeta: 100.0 }, 1000.0).is_finite());
    }

    #[test]
    fn constant_fig3_answers_alike_everywhere_and_the_original_does_not() {
        let original = crate::model::bundled("saha2006-fig3").unwrap();
        let constant = crate::report::tests::constant_fig3();
        let configurations = sample_configurations(&original, 4, 0.2, 3);
        let test = StepTest { duration: 1.0, output_step: 0.01, ..StepTest::default() };
        let own = own_gain_steps(&[&original, &constant], Bandwidth::default(), &configurations, &test, None).unwrap();
        let (o, c) = (&own.arms[0], &own.arms[1]);
        // the constant arm's gains come from its constant diagonal
        let diagonal = crate::simulate::gim_diagonal(&constant, &[0.3, -1.0, 2.0]).unwrap();
        assert!(c.inertia.iter().zip(&diagonal).all(|(m, d)| (m - d).abs() < 1e-12 * d));
        for j in 0..3 {
            let (vo, vc) = (o.variation(j, &own.designed), c.variation(j, &own.designed));
            eprintln!("joint {}: variation original {vo:.3e}, constant {vc:.3e}", j + 1);
            assert!(vc < 1e-9, "joint {}: {vc}", j + 1);
            assert!(c.steps.per_joint[j] < 1e-12, "joint {}: spread {}", j + 1, c.steps.per_joint[j]);
        }
        // the original's joint 1 inertia changes with θ2, θ3: its natural frequency with them
        assert!(o.variation(0, &own.designed) > 10.0 * SAME_RESPONSE_RTOL);
        let r = o.range(0);
        assert!(r.omega.1.unwrap() - r.omega.0.unwrap() > 0.1, "{r:?}");
        // the constant arm's joint 1 is decoupled (i21 = i31 = 0): the designed response
        assert!(c.deviation(0, &own.designed) < 1e-6, "{}", c.deviation(0, &own.designed));
        // its joint 3 is not: i32 = i33 moves joint 2 when joint 3 steps
        assert!(c.deviation(2, &own.designed) > SAME_RESPONSE_RTOL);
        eprintln!("joint 3 of the constant arm: {:?}, deviation {}", c.range(2), c.deviation(2, &own.designed));
        assert!(c.range(2).coupling.0 > SAME_RESPONSE_RTOL);
    }

    #[test]
    fn a_known_run_with_the_same_gains_is_reused() {
        let planar = crate::model::bundled("planar-2r").unwrap();
        let configurations = sample_configurations(&planar, 2, 0.2, 1);
        let test = StepTest { duration: 0.3, output_step: 0.01, ..StepTest::default() };
        let fresh = own_gain_steps(&[&planar], Bandwidth::default(), &configurations, &test, None).unwrap();
        let gains = fresh.arms[0].gains.clone();
        let mut marked = fresh.arms[0].steps.clone();
        marked.per_joint[0] = -1.0; // a run that did not happen here
        let reused =
            own_gain_steps(&[&planar], Bandwidth::default(), &configurations, &test, Some((&gains, &marked))).unwrap();
        assert_eq!(reused.arms[0].steps.per_joint[0], -1.0);
        let other = PdGains { kp: vec![1.0, 1.0], kd: vec![1.0, 1.0] };
        let rerun =
            own_gain_steps(&[&planar], Bandwidth::default(), &configurations, &test, Some((&other, &marked))).unwrap();
        assert_eq!(rerun.arms[0].steps, fresh.arms[0].steps);
    }
}

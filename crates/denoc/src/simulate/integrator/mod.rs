//! Time integration of ẋ = f(t, x): fixed-step classical Runge–Kutta (RK4) and the adaptive
//! embedded Dormand–Prince 5(4) pair with step-size control and dense output.
//!
//! Both are written here rather than taken from a crate. The maintained candidate,
//! `ode_solvers` (Dopri5, Rk4), evaluates the right-hand side through
//! `System::system(&self, …)`: a dynamics kernel that writes into a [`crate::dynamics::Workspace`]
//! needs `&mut`, which would force a `RefCell` into the simulator (the style forbids scratch state
//! behind interior mutability), and its nalgebra-vector arithmetic (`y + k * h`) builds a new
//! vector for every stage of every step when the dimension comes from a file. The two methods
//! below run on slices into buffers allocated once per run: after the set-up, a step allocates
//! nothing.
//!
//! References: E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993: §II.1 (RK4), §II.4 (automatic step-size control, starting step
//! size), §II.5 (the Dormand–Prince pair, Table 5.2) and §II.6 (its continuous extension);
//! J. R. Dormand, P. J. Prince, *A family of embedded Runge–Kutta formulae*, J. Comput. Appl.
//! Math. 6 (1980) 19–26.

mod dormand_prince;

use super::setting;
use super::StopCause;
use crate::text::round_trip;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Most steps one RK4 integration may take (checked before it starts: RK4 has no step budget
/// of its own).
pub const MAX_RK4_STEPS: u64 = 10_000_000;

/// A system of first-order ordinary differential equations ẋ = f(t, x).
///
/// `&mut self` so that an implementation can evaluate f on preallocated buffers (a dynamics
/// workspace, a controller's scratch vectors). An evaluation must not change what later
/// evaluations return: adaptive steps evaluate trial stages that may be rejected.
pub trait OdeSystem {
    /// Dimension of x.
    fn dim(&self) -> usize;
    /// Write f(t, x) into `dx` (both of length [`OdeSystem::dim`]).
    ///
    /// # Errors
    /// Whatever stops the evaluation (e.g. a state that is no longer finite); the
    /// integration stops with it.
    fn derivative(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<()>;
}

/// Error control of the adaptive Dormand–Prince integrator.
///
/// A step is accepted when the scaled root-mean-square norm of the embedded error estimate
/// e = x₅ − x₄ is at most one:
///
/// ```text
/// ‖e‖ = sqrt( (1/N) Σ_i ( e_i / (atol + rtol · max(|x_i(t)|, |x_i(t+h)|)) )² ) ≤ 1
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Relative tolerance (dimensionless).
    pub rtol: f64,
    /// Absolute tolerance (in the units of each state: rad, rad/s, m, m/s).
    pub atol: f64,
    /// First step to try (s); `None` picks one from the derivative at the start (Hairer's
    /// starting-step heuristic, one extra evaluation).
    #[serde(default)]
    pub initial_step: Option<f64>,
    /// Largest step (s); `f64::INFINITY` for none (`null` in JSON).
    #[serde(default = "infinite", with = "super::serde_infinity::number")]
    pub max_step: f64,
    /// Most steps (accepted and rejected) before giving up.
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
}

fn infinite() -> f64 {
    f64::INFINITY
}

fn default_max_steps() -> usize {
    1_000_000
}

impl Default for Tolerances {
    /// `rtol = 1e-8`, `atol = 1e-10`, automatic first step, no largest step, 10⁶ steps.
    fn default() -> Self {
        Tolerances { rtol: 1e-8, atol: 1e-10, initial_step: None, max_step: f64::INFINITY, max_steps: 1_000_000 }
    }
}

impl Tolerances {
    /// Tolerances `rtol` and `atol`, the other settings at their defaults.
    ///
    /// ```
    /// let tight = denoc::simulate::Tolerances::new(1e-12, 1e-12);
    /// assert_eq!(tight.rtol, 1e-12);
    /// ```
    pub fn new(rtol: f64, atol: f64) -> Self {
        Tolerances { rtol, atol, ..Tolerances::default() }
    }
}

/// The integration method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum Method {
    /// Classical fourth-order Runge–Kutta with a fixed step (s). The step is shortened to
    /// the nearest divisor of the run's duration, so that the last step ends on it exactly.
    Rk4 {
        /// Step h (s).
        step: f64,
    },
    /// Dormand–Prince 5(4): fifth-order solution, embedded fourth-order error estimate,
    /// step-size control and a fourth-order continuous extension for output between steps.
    DormandPrince(Tolerances),
}

impl Default for Method {
    /// Dormand–Prince with [`Tolerances::default`].
    fn default() -> Self {
        Method::DormandPrince(Tolerances::default())
    }
}

impl Method {
    /// Reject non-positive or non-finite settings.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] naming the setting ([`setting`]) and the value.
    ///
    /// ```
    /// use denoc::simulate::{setting, Method};
    /// let err = Method::Rk4 { step: -0.01 }.check().unwrap_err();
    /// assert!(matches!(err, denoc::Error::InvalidOption { ref what, .. } if what == setting::RK4_STEP));
    /// ```
    pub fn check(&self) -> Result<()> {
        let bad = |what: &str, v: f64| {
            Err(Error::InvalidOption {
                what: what.into(),
                value: round_trip(v),
                reason: "must be a positive number".into(),
            })
        };
        match self {
            Method::Rk4 { step } if !(step.is_finite() && *step > 0.0) => bad(setting::RK4_STEP, *step),
            Method::DormandPrince(tol) => {
                if !(tol.rtol.is_finite() && tol.rtol > 0.0) {
                    return bad(setting::RELATIVE_TOLERANCE, tol.rtol);
                }
                if !(tol.atol.is_finite() && tol.atol > 0.0) {
                    return bad(setting::ABSOLUTE_TOLERANCE, tol.atol);
                }
                if let Some(h) = tol.initial_step.filter(|h| !(h.is_finite() && *h > 0.0)) {
                    return bad(setting::INITIAL_STEP, h);
                }
                if tol.max_step.is_nan() || tol.max_step <= 0.0 {
                    return bad(setting::LARGEST_STEP, tol.max_step);
                }
                Ok(())
            }
            Method::Rk4 { .. } => Ok(()),
        }
    }

    /// [`Method::check`], and for RK4 a step no longer than the run's `span` (s) and at most
    /// [`MAX_RK4_STEPS`] steps to cover it.
    ///
    /// # Errors
    /// As [`Method::check`]; [`Error::InvalidOption`] for an RK4 step longer than a run that
    /// is not empty; [`Error::TooLarge`] (unit `"steps"`) for too many RK4 steps.
    ///
    /// ```
    /// use denoc::simulate::{Method, MAX_RK4_STEPS};
    /// assert!(Method::Rk4 { step: 1e-3 }.check_run(2.0).is_ok());
    /// // one step of 5 s cannot sample a 2 s run
    /// assert!(matches!(Method::Rk4 { step: 5.0 }.check_run(2.0), Err(denoc::Error::InvalidOption { .. })));
    /// let err = Method::Rk4 { step: 1e-9 }.check_run(100.0).unwrap_err();
    /// assert!(matches!(err, denoc::Error::TooLarge { size, limit, unit: "steps", .. } if size == 100_000_000_000 && limit == MAX_RK4_STEPS));
    /// ```
    pub fn check_run(&self, span: f64) -> Result<()> {
        self.check()?;
        let Method::Rk4 { step } = *self else { return Ok(()) };
        if span > 0.0 && step > span {
            return Err(Error::InvalidOption {
                what: setting::RK4_STEP.into(),
                value: round_trip(step),
                reason: format!(
                    "longer than the run ({} s); a fixed step must divide the run into at least one step",
                    round_trip(span)
                ),
            });
        }
        let steps = rk4_steps(span, step);
        if steps > MAX_RK4_STEPS as f64 {
            return Err(Error::TooLarge {
                what: format!("RK4 integration of {} s in steps of {} s", round_trip(span), round_trip(step)),
                size: steps.min(u64::MAX as f64) as u64,
                limit: MAX_RK4_STEPS,
                unit: "steps",
                hint: Some("a longer RK4 step, or the adaptive Dormand–Prince integrator".into()),
            });
        }
        Ok(())
    }
}

/// The number of RK4 steps of length ≤ `step` that cover `span` (at least one); a ratio
/// within rounding (10⁻¹² relative) of a whole number is that number.
fn rk4_steps(span: f64, step: f64) -> f64 {
    let ratio = span / step;
    let whole = ratio.round();
    let steps = if (ratio - whole).abs() <= 1e-12 * whole { whole } else { ratio.ceil() };
    steps.max(1.0)
}

/// Work done by one integration.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct IntegrationStats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (always 0 for RK4).
    pub rejected: usize,
    /// Evaluations of f.
    pub evaluations: usize,
}

/// How the state between the two ends of a step is reconstructed.
#[derive(Clone, Copy, Debug)]
enum Dense<'a> {
    /// Cubic Hermite interpolation from x and ẋ at both ends (third order; RK4).
    Hermite { f0: &'a [f64], f1: &'a [f64] },
    /// Dormand–Prince continuous extension (fourth order): coefficients r₃, r₄, r₅.
    DormandPrince { r3: &'a [f64], r4: &'a [f64], r5: &'a [f64] },
}

/// One accepted step from `t0` to `t1`, handed to the observer of [`integrate`].
#[derive(Clone, Copy, Debug)]
pub struct Step<'a> {
    /// Start time (s).
    pub t0: f64,
    /// End time (s).
    pub t1: f64,
    /// State at `t0`.
    pub x0: &'a [f64],
    /// State at `t1`.
    pub x1: &'a [f64],
    dense: Dense<'a>,
}

impl Step<'_> {
    /// The state at time `t` in [t0, t1] (clamped into it), written into `out`: the
    /// Dormand–Prince continuous extension (fourth order) or, for RK4, cubic Hermite
    /// interpolation of x and ẋ at the ends (third order). Exact at both ends.
    ///
    /// ```text
    /// Hermite:  x(θ) = (1 − θ)² (1 + 2θ) x₀ + θ² (3 − 2θ) x₁ + h θ (1 − θ)² ẋ₀ − h θ² (1 − θ) ẋ₁
    /// DoPri:    x(θ) = x₀ + θ (r₂ + (1 − θ) (r₃ + θ (r₄ + (1 − θ) r₅))),  r₂ = x₁ − x₀
    /// ```
    /// with θ = (t − t₀)/h (Hairer, Nørsett & Wanner, §II.6).
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let h = self.t1 - self.t0;
        let theta = if h > 0.0 { ((t - self.t0) / h).clamp(0.0, 1.0) } else { 1.0 };
        let u = 1.0 - theta;
        match self.dense {
            Dense::Hermite { f0, f1 } => {
                let (a0, a1) = (u * u * (1.0 + 2.0 * theta), theta * theta * (3.0 - 2.0 * theta));
                let (b0, b1) = (h * theta * u * u, -h * theta * theta * u);
                for i in 0..out.len() {
                    out[i] = a0 * self.x0[i] + a1 * self.x1[i] + b0 * f0[i] + b1 * f1[i];
                }
            }
            Dense::DormandPrince { r3, r4, r5 } => {
                for i in 0..out.len() {
                    let r2 = self.x1[i] - self.x0[i];
                    out[i] = self.x0[i] + theta * (r2 + u * (r3[i] + theta * (r4[i] + u * r5[i])));
                }
            }
        }
    }
}

/// Integrate ẋ = f(t, x) from `t0` to `t1`, starting from `x` and leaving the final state in it.
///
/// `observe(system, step)` is called after every accepted step (in time order, the last one
/// ending exactly at `t1`); it may evaluate the system (e.g. to record outputs) and stop the
/// run by returning an error. Buffers are allocated once here; the steps allocate nothing.
///
/// # Errors
/// [`Error::DimensionMismatch`] when `x` does not have the system's dimension,
/// [`Error::InvalidOption`] for a bad method setting or `t1 < t0`, as [`Method::check_run`]
/// for the RK4 step, [`Error::SimulationStopped`] when the adaptive step size underflows or
/// the step budget runs out ([`StopCause`]), and any error of the system or the observer.
///
/// ```
/// use denoc::simulate::{integrate, Method, OdeSystem, Tolerances};
/// // ẋ = −x, x(0) = 1
/// struct Decay;
/// impl OdeSystem for Decay {
///     fn dim(&self) -> usize { 1 }
///     fn derivative(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> denoc::Result<()> {
///         dx[0] = -x[0];
///         Ok(())
///     }
/// }
/// let mut x = [1.0];
/// let method = Method::DormandPrince(Tolerances::new(1e-10, 1e-12));
/// integrate(&mut Decay, &method, 0.0, 2.0, &mut x, |_, _| Ok(())).unwrap();
/// assert!((x[0] - (-2.0f64).exp()).abs() < 1e-9);
/// ```
pub fn integrate<S, O>(
    system: &mut S,
    method: &Method,
    t0: f64,
    t1: f64,
    x: &mut [f64],
    observe: O,
) -> Result<IntegrationStats>
where
    S: OdeSystem + ?Sized,
    O: FnMut(&mut S, &Step<'_>) -> Result<()>,
{
    method.check()?;
    if x.len() != system.dim() {
        return Err(Error::DimensionMismatch { what: "state".into(), expected: system.dim(), found: x.len() });
    }
    if !(t0.is_finite() && t1.is_finite() && t1 >= t0) {
        return Err(Error::InvalidOption {
            what: "integration interval".into(),
            value: format!("[{t0}, {t1}]"),
            reason: "must be a forward interval of finite times".into(),
        });
    }
    method.check_run(t1 - t0)?;
    match method {
        Method::Rk4 { step } => rk4(system, *step, t0, t1, x, observe),
        Method::DormandPrince(tol) => dormand_prince::integrate(system, tol, t0, t1, x, observe),
    }
}

/// `out = x + h Σ_j a_j k_j`.
#[inline(always)]
fn combine(out: &mut [f64], x: &[f64], h: f64, terms: &[(f64, &[f64])]) {
    out.copy_from_slice(x);
    for &(a, k) in terms {
        if a != 0.0 {
            let ha = h * a;
            for (o, ki) in out.iter_mut().zip(k) {
                *o += ha * ki;
            }
        }
    }
}

/// Classical RK4 (Hairer et al. §II.1, Table 1.2):
/// k₁ = f(t, x), k₂ = f(t + h/2, x + h/2 k₁), k₃ = f(t + h/2, x + h/2 k₂), k₄ = f(t + h, x + h k₃),
/// x(t + h) = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄). f at the new point is the next step's k₁ and the
/// end slope of the Hermite output.
fn rk4<S, O>(system: &mut S, step: f64, t0: f64, t1: f64, x: &mut [f64], mut observe: O) -> Result<IntegrationStats>
where
    S: OdeSystem + ?Sized,
    O: FnMut(&mut S, &Step<'_>) -> Result<()>,
{
    let n = x.len();
    let mut stats = IntegrationStats::default();
    let span = t1 - t0;
    let count = rk4_steps(span, step) as usize;
    let h = span / count as f64;
    let [mut k1, mut k2, mut k3, mut k4, mut tmp] = std::array::from_fn(|_| vec![0.0; n]);
    let (mut x0, mut x1) = (x.to_vec(), vec![0.0; n]);
    system.derivative(t0, &x0, &mut k1)?;
    stats.evaluations += 1;
    if span == 0.0 {
        return Ok(stats);
    }
    for s in 0..count {
        let ta = t0 + s as f64 * h;
        let tb = if s + 1 == count { t1 } else { t0 + (s + 1) as f64 * h };
        let hs = tb - ta;
        combine(&mut tmp, &x0, hs, &[(0.5, &k1)]);
        system.derivative(ta + 0.5 * hs, &tmp, &mut k2)?;
        combine(&mut tmp, &x0, hs, &[(0.5, &k2)]);
        system.derivative(ta + 0.5 * hs, &tmp, &mut k3)?;
        combine(&mut tmp, &x0, hs, &[(1.0, &k3)]);
        system.derivative(tb, &tmp, &mut k4)?;
        combine(&mut x1, &x0, hs, &[(1.0 / 6.0, &k1), (1.0 / 3.0, &k2), (1.0 / 3.0, &k3), (1.0 / 6.0, &k4)]);
        // f(t + h, x(t + h)): end slope of this step, k₁ of the next
        system.derivative(tb, &x1, &mut k2)?;
        stats.evaluations += 4;
        stats.steps += 1;
        let view = Step { t0: ta, t1: tb, x0: &x0, x1: &x1, dense: Dense::Hermite { f0: &k1, f1: &k2 } };
        observe(system, &view)?;
        std::mem::swap(&mut x0, &mut x1);
        std::mem::swap(&mut k1, &mut k2);
    }
    x.copy_from_slice(&x0);
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator ẍ = −x as a first-order system.
    struct Oscillator;
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<()> {
            dx[0] = x[1];
            dx[1] = -x[0];
            Ok(())
        }
    }

    #[test]
    fn dense_output_is_fourth_order_between_steps() {
        // largest interpolation error inside the steps, at two tolerance levels; the
        // continuous extension's error scales with the local error (≈ tol)
        let worst = |rtol: f64| {
            let mut x = [1.0, 0.0];
            let mut probe = [0.0; 2];
            let mut worst = 0.0f64;
            let method = Method::DormandPrince(Tolerances::new(rtol, rtol));
            integrate(&mut Oscillator, &method, 0.0, 10.0, &mut x, |_, s| {
                for k in 1..8 {
                    let t = s.t0 + (s.t1 - s.t0) * k as f64 / 8.0;
                    s.interpolate(t, &mut probe);
                    worst = worst.max((probe[0] - t.cos()).abs()).max((probe[1] + t.sin()).abs());
                }
                Ok(())
            })
            .unwrap();
            worst
        };
        let (coarse, fine) = (worst(1e-6), worst(1e-9));
        assert!(coarse < 1e-4, "interpolation error {coarse:e} at rtol 1e-6");
        assert!(fine < 1e-7, "interpolation error {fine:e} at rtol 1e-9");
        assert!(fine < coarse / 100.0, "interpolation error does not follow the tolerance: {coarse:e} → {fine:e}");
    }

    #[test]
    fn steps_cover_the_interval_in_order() {
        for method in [Method::Rk4 { step: 0.3 }, Method::DormandPrince(Tolerances::new(1e-6, 1e-9))] {
            let mut x = [1.0, 0.0];
            let mut t_prev = 0.0;
            let stats = integrate(&mut Oscillator, &method, 0.0, 2.0, &mut x, |_, s| {
                assert_eq!(s.t0, t_prev);
                assert!(s.t1 > s.t0);
                t_prev = s.t1;
                Ok(())
            })
            .unwrap();
            assert_eq!(t_prev, 2.0);
            assert!(stats.steps > 0);
        }
    }

    #[test]
    fn bad_settings_are_refused() {
        let mut x = [1.0, 0.0];
        let run = |method: &Method, x: &mut [f64]| integrate(&mut Oscillator, method, 0.0, 1.0, x, |_, _| Ok(()));
        let is_option = |r: Result<IntegrationStats>, name: &str| matches!(r, Err(Error::InvalidOption { ref what, .. }) if what == name);
        assert!(is_option(run(&Method::Rk4 { step: 0.0 }, &mut x), setting::RK4_STEP));
        let nan = Method::DormandPrince(Tolerances::new(f64::NAN, 1e-9));
        assert!(is_option(run(&nan, &mut x), setting::RELATIVE_TOLERANCE));
        // a fixed step longer than the run, and more fixed steps than the limit, before any work
        assert!(is_option(run(&Method::Rk4 { step: 1.5 }, &mut x), setting::RK4_STEP));
        let tiny = Method::Rk4 { step: 1e-8 };
        assert!(matches!(run(&tiny, &mut x), Err(Error::TooLarge { size: 100_000_000, unit: "steps", .. })));
        assert!(run(&Method::Rk4 { step: 1.0 }, &mut x).is_ok());
        let mut short = [1.0];
        assert!(matches!(
            integrate(&mut Oscillator, &Method::default(), 0.0, 1.0, &mut short, |_, _| Ok(())),
            Err(Error::DimensionMismatch { .. })
        ));
    }

    #[test]
    fn step_budget_is_reported_with_the_time() {
        let mut x = [1.0, 0.0];
        let tol = Tolerances { max_steps: 5, ..Tolerances::new(1e-12, 1e-12) };
        let err =
            integrate(&mut Oscillator, &Method::DormandPrince(tol), 0.0, 10.0, &mut x, |_, _| Ok(())).unwrap_err();
        assert!(
            matches!(err, Error::SimulationStopped { time, cause: StopCause::StepBudget { steps: 5, end } } if time > 0.0 && time < 10.0 && end == 10.0),
            "{err}"
        );
        // the library's message names no option of a program built on it
        assert!(!err.to_string().contains("--") && !err.to_string().contains("budget"), "{err}");
    }
}

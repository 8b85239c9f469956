//! The adaptive Dormand–Prince 5(4) integrator with FSAL, step-size control and its
//! continuous extension (Hairer, Nørsett & Wanner §II.4–II.6; Dormand & Prince 1980).

use super::{combine, Dense, IntegrationStats, OdeSystem, Step, StopCause, Tolerances};
use crate::{Error, Result};

// Dormand–Prince 5(4), Hairer et al. Table II.5.2: nodes c, stage matrix a, fifth-order weights
// b (= the last stage row: FSAL), error weights e = b − b̂, and the dense-output weights d of
// the continuous extension (§II.6, eq. 6.12 and the coefficients after it).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-size controller: h_new = h · clamp(SAFETY · ‖e‖^(−1/5), FAC_MIN, FAC_MAX).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 10.0;

/// The scaled RMS norm of `e` (see [`Tolerances`]).
fn error_norm(e: &[f64], x0: &[f64], x1: &[f64], tol: &Tolerances) -> f64 {
    let n = e.len().max(1) as f64;
    let sum: f64 = e
        .iter()
        .zip(x0.iter().zip(x1))
        .map(|(ei, (a, b))| {
            let sc = tol.atol + tol.rtol * a.abs().max(b.abs());
            (ei / sc) * (ei / sc)
        })
        .sum();
    (sum / n).sqrt()
}

/// Hairer's starting step (§II.4): h₀ = 0.01 ‖x₀‖/‖f₀‖, one Euler step to estimate the second
/// derivative, then h = min(100 h₀, (0.01 / max(‖f₀‖, ‖ẍ‖))^(1/5)).
fn starting_step<S: OdeSystem + ?Sized>(
    system: &mut S,
    tol: &Tolerances,
    t0: f64,
    x0: &[f64],
    f0: &[f64],
    tmp: &mut [f64],
    f1: &mut [f64],
) -> Result<f64> {
    let zeros = |v: &[f64]| error_norm(v, x0, x0, tol);
    let (d0, d1) = (zeros(x0), zeros(f0));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    combine(tmp, x0, h0, &[(1.0, f0)]);
    system.derivative(t0 + h0, tmp, f1)?;
    for (a, b) in tmp.iter_mut().zip(f1.iter().zip(f0)) {
        *a = b.0 - b.1;
    }
    let d2 = zeros(tmp) / h0;
    let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
    Ok((100.0 * h0).min(h1))
}

/// Adaptive Dormand–Prince 5(4) with FSAL (the seventh stage is f at the new point, the next
/// step's first) and the continuous extension for [`Step::interpolate`].
pub(super) fn integrate<S, O>(
    system: &mut S,
    tol: &Tolerances,
    t0: f64,
    t1: f64,
    x: &mut [f64],
    mut observe: O,
) -> Result<IntegrationStats>
where
    S: OdeSystem + ?Sized,
    O: FnMut(&mut S, &Step<'_>) -> Result<()>,
{
    let n = x.len();
    let mut stats = IntegrationStats::default();
    let [mut k1, mut k2, mut k3, mut k4, mut k5, mut k6, mut k7, mut tmp, mut r3, mut r4, mut r5] =
        std::array::from_fn(|_| vec![0.0; n]);
    let (mut x0, mut x1) = (x.to_vec(), vec![0.0; n]);
    system.derivative(t0, &x0, &mut k1)?;
    stats.evaluations += 1;
    if t1 == t0 {
        return Ok(stats);
    }
    let mut h = match tol.initial_step {
        Some(h) => h,
        None => {
            stats.evaluations += 1;
            starting_step(system, tol, t0, &x0, &k1, &mut tmp, &mut k2)?
        }
    };
    let mut t = t0;
    let mut last_rejected = false;
    while t < t1 {
        if stats.steps + stats.rejected >= tol.max_steps {
            return Err(Error::SimulationStopped {
                time: t,
                cause: StopCause::StepBudget { steps: tol.max_steps, end: t1 },
            });
        }
        h = h.min(tol.max_step);
        let remaining = t1 - t;
        // land on t1 exactly, and never leave a sliver shorter than a hundredth of a step
        let last = h >= remaining * 0.99;
        if last {
            h = remaining;
        }
        if h <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
            return Err(Error::SimulationStopped { time: t, cause: StopCause::StepUnderflow { step: h } });
        }
        combine(&mut tmp, &x0, h, &[(A21, &k1)]);
        system.derivative(t + C2 * h, &tmp, &mut k2)?;
        combine(&mut tmp, &x0, h, &[(A31, &k1), (A32, &k2)]);
        system.derivative(t + C3 * h, &tmp, &mut k3)?;
        combine(&mut tmp, &x0, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]);
        system.derivative(t + C4 * h, &tmp, &mut k4)?;
        combine(&mut tmp, &x0, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]);
        system.derivative(t + C5 * h, &tmp, &mut k5)?;
        combine(&mut tmp, &x0, h, &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]);
        let t_new = if last { t1 } else { t + h };
        system.derivative(t_new, &tmp, &mut k6)?;
        combine(&mut x1, &x0, h, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
        system.derivative(t_new, &x1, &mut k7)?;
        stats.evaluations += 6;
        // e = h Σ e_j k_j (in tmp)
        for i in 0..n {
            tmp[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        let err = error_norm(&tmp, &x0, &x1, tol);
        let err = if err.is_nan() { f64::INFINITY } else { err };
        if err <= 1.0 {
            // continuous extension: r₃ = h k₁ − r₂, r₄ = r₂ − h k₇ − r₃, r₅ = h Σ d_j k_j
            for i in 0..n {
                let r2 = x1[i] - x0[i];
                r3[i] = h * k1[i] - r2;
                r4[i] = r2 - h * k7[i] - r3[i];
                r5[i] = h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            }
            stats.steps += 1;
            let view =
                Step { t0: t, t1: t_new, x0: &x0, x1: &x1, dense: Dense::DormandPrince { r3: &r3, r4: &r4, r5: &r5 } };
            observe(system, &view)?;
            t = t_new;
            std::mem::swap(&mut x0, &mut x1);
            std::mem::swap(&mut k1, &mut k7);
            let cap = if last_rejected { 1.0 } else { FAC_MAX };
            h *= (SAFETY * err.powf(-0.2)).clamp(FAC_MIN, cap);
            last_rejected = false;
        } else {
            stats.rejected += 1;
            h *= (SAFETY * err.powf(-0.2)).clamp(FAC_MIN, 1.0);
            last_rejected = true;
        }
    }
    x.copy_from_slice(&x0);
    Ok(stats)
}

//! The stopping rules of the Dykstra run (module documentation of [`super`]), one function
//! each, so that each can be read and tested alone. All quantities are in the solver's scaled
//! units; `tol` is the absolute tolerance `tolerance · max(‖x₀‖, 1)`.

use super::SolverOptions;

/// Converged: after a cycle, the gap (how far the affine projection moved the point) and the
/// movement of the per-link projections are both within the tolerance.
pub(super) fn converged(gap: f64, moved: f64, tol: f64) -> bool {
    gap <= tol && moved <= tol
}

/// Certified: the sets meet at the iterate (gap and every link's constraint violation within
/// the tolerance) and the iterate is as near x₀ as weak duality allows (its distance exceeds
/// the lower bound √(2D) by at most the tolerance) — converged even if the per-link
/// projections keep trading rounding-level steps (a limit cycle of one link's sets).
pub(super) fn certified(gap: f64, worst_violation: f64, distance: f64, lower_bound: f64, tol: f64) -> bool {
    gap <= tol && worst_violation <= tol && distance - lower_bound <= tol
}

/// Unwinding: some set's Dykstra increment (its norm, `now` against `before` one window
/// earlier) shrinks at a rate that spends it within the `remaining` cycles. A constraint
/// active early in the run is then being unwound, which holds the iterate still with a
/// constant gap until the increment is spent: not a stall.
pub(super) fn unwinding(now: &[f64], before: &[f64], tol: f64, window: usize, remaining: usize) -> bool {
    now.iter()
        .zip(before)
        .any(|(&now, &before)| now < before - tol && now * window as f64 / (before - now) <= remaining as f64)
}

/// The state of the run at a stall check, against the previous check one window earlier.
#[derive(Clone, Copy, Debug)]
pub(super) struct Window {
    /// Cycles run so far.
    pub cycles: usize,
    /// The gap now.
    pub gap: f64,
    /// The gap at the previous check.
    pub gap_before: f64,
    /// Growth of Dykstra's dual objective since the previous check.
    pub dual_growth: f64,
}

/// Stalled (the sets look apart): from the second window on, the gap, above the tolerance,
/// shrank by less than the factor `stall_ratio` over the window while the dual objective grew
/// by about gap² per cycle (at least a quarter of that; a feasible problem cannot keep that
/// up, its dual being bounded by the optimum) — and no increment is [`unwinding`].
pub(super) fn stalled(w: &Window, options: &SolverOptions, tol: f64, unwinding: bool) -> bool {
    let window = options.stall_window;
    w.cycles >= 2 * window
        && w.gap > tol
        && w.gap > options.stall_ratio * w.gap_before
        && w.dual_growth >= 0.25 * window as f64 * w.gap * w.gap
        && !unwinding
}

/// The sublinear-convergence signature: over the last two doubling segments of cycles the
/// gap's decay rate (ln of the gap ratio per cycle) fell by more than 1.5x, and at the
/// current rate the tolerance would not be reached within the cycle cap. A gap shrinking like
/// a power of the cycle count (rate ∝ 1/cycles) is what Dykstra shows when the target set
/// meets the realizable set only at degenerate links (no strictly feasible point), which
/// with a positive margin means it does not meet it at all.
pub(super) fn sublinear(checkpoints: &[(usize, f64)], tol: f64, max_cycles: usize) -> bool {
    let [.., (k0, g0), (k1, g1), (k2, g2)] = checkpoints else {
        return false;
    };
    if *g2 <= tol || *g0 <= 0.0 || *g1 <= 0.0 {
        return false;
    }
    let rate_before = (g0 / g1).ln() / (k1 - k0) as f64;
    let rate_now = (g1 / g2).ln() / (k2 - k1) as f64;
    let remaining = max_cycles.saturating_sub(*k2) as f64;
    rate_now < rate_before / 1.5 && (rate_now <= 0.0 || (g2 / tol).ln() / rate_now > remaining)
}
#[cfg(test)]
mod tests {
    use super::*;

    const TOL: f64 = 1e-12;

    #[test]
    fn converged_needs_both_the_gap_and_the_movement_within_the_tolerance() {
        assert!(converged(TOL, 0.5 * TOL, TOL));
        assert!(!converged(2.0 * TOL, 0.0, TOL));
        assert!(!converged(0.0, 2.0 * TOL, TOL));
    }

    #[test]
    fn certified_needs_a_meeting_point_at_the_dual_bound() {
        // distance 1, lower bound 1 − tol/2: nearest to the tolerance
        assert!(certified(0.0, 0.0, 1.0, 1.0 - 0.5 * TOL, TOL));
        // a point of the intersection, but farther than the bound allows
        assert!(!certified(0.0, 0.0, 1.0, 1.0 - 1e-6, TOL));
        // near enough, but a link violates its set or the sets do not meet there
        assert!(!certified(0.0, 10.0 * TOL, 1.0, 1.0, TOL));
        assert!(!certified(10.0 * TOL, 0.0, 1.0, 1.0, TOL));
    }

    #[test]
    fn unwinding_is_an_increment_spent_within_the_remaining_cycles() {
        // from 1.0 to 0.75 over a window of 500: the remaining 0.75 takes 1500 cycles
        assert!(unwinding(&[0.75], &[1.0], TOL, 500, 1500));
        assert!(!unwinding(&[0.75], &[1.0], TOL, 500, 1499));
        // a growing or constant increment is not being unwound; any one set suffices
        assert!(!unwinding(&[1.0, 1.1], &[1.0, 1.0], TOL, 500, 1_000_000));
        assert!(unwinding(&[1.0, 0.5], &[1.0, 1.0], TOL, 500, 1_000_000));
    }

    #[test]
    fn stalled_is_a_constant_gap_with_a_growing_dual() {
        let options = SolverOptions::default(); // window 500, ratio 0.999
        let gap = 1e-3;
        let w = Window { cycles: 1000, gap, gap_before: gap, dual_growth: 0.25 * 500.0 * gap * gap };
        assert!(stalled(&w, &options, TOL, false));
        // not while an increment is being unwound, nor in the first window
        assert!(!stalled(&w, &options, TOL, true));
        assert!(!stalled(&Window { cycles: 999, ..w }, &options, TOL, false));
        // a gap that shrank by more than the ratio, a dual that grows too slowly, a gap
        // within the tolerance: not stalled
        assert!(!stalled(&Window { gap_before: gap / 0.998, ..w }, &options, TOL, false));
        assert!(!stalled(&Window { dual_growth: 0.2 * 500.0 * gap * gap, ..w }, &options, TOL, false));
        assert!(!stalled(&Window { gap: TOL, gap_before: TOL, dual_growth: 1.0, ..w }, &options, TOL, false));
    }

    #[test]
    fn sublinear_is_a_falling_decay_rate_that_misses_the_cap() {
        // a power law gap = 1/k: the rate per cycle halves from segment to segment, and at the
        // rate of the last segment (ln 2 / 1000) 1e-12 is reached after about 28 900 more cycles
        let power: Vec<(usize, f64)> = [500, 1000, 2000].iter().map(|&k| (k, 1.0 / k as f64)).collect();
        assert!(sublinear(&power, TOL, 10_000));
        // the same with a cap that leaves room for those cycles
        assert!(!sublinear(&power, TOL, 1_000_000));
        // linear convergence (gap = 0.99^k): the rate stays the same
        let linear: Vec<(usize, f64)> = [500, 1000, 2000].iter().map(|&k| (k, 0.99f64.powi(k as i32))).collect();
        assert!(!sublinear(&linear, 1e-300, 10_000));
        // fewer than three checkpoints, or a gap already within the tolerance
        assert!(!sublinear(&power[1..], TOL, 10_000));
        let done: Vec<(usize, f64)> = power.iter().map(|&(k, g)| (k, g * 1e-12)).collect();
        assert!(!sublinear(&done, TOL, 10_000));
    }
}

//! Dykstra's cyclic projections: one cycle over the per-link sets, the run with its stopping
//! rules ([`super::stopping`]), and the polished result.

use super::sets::{project_link, LinkSet, Setup};
use super::stopping::{certified, converged, stalled, sublinear, unwinding, Window};
use super::{residual, DesignProblem, Solution, SolverOptions, Status, PIN_FACTOR, V10};
use nalgebra::DVector;

/// One pass over the per-link sets, each with its Dykstra increment: `z = y_k + incr_j`,
/// `p = P_j(z)`, `incr_j ← z − p`, `y_k ← p`. Returns the movement `‖Δy‖` of the pass.
pub(super) fn dykstra_cycle(sets: &[LinkSet], y: &mut DVector<f64>, incr: &mut [V10]) -> f64 {
    let mut moved = 0.0;
    for (j, set) in sets.iter().enumerate() {
        let r = 10 * set.link;
        let y_k: V10 = y.fixed_rows::<10>(r).into_owned();
        let z = y_k + incr[j];
        let p = set.project(&z);
        incr[j] = z - p;
        moved += (p - y_k).norm_squared();
        y.fixed_rows_mut::<10>(r).copy_from(&p);
    }
    moved.sqrt()
}

impl Setup {
    /// Cycles of per-link sets then the affine set (no increment needed: the increment of an
    /// affine set lies in its normal space and is annihilated by the projection), until a
    /// stopping rule ends the run or the cycle cap is reached.
    pub(super) fn run(&self, problem: &DesignProblem, options: &SolverOptions) -> Solution {
        let n_params = self.x0.len();
        let mut y = self.x0.clone();
        let mut incr = vec![V10::zeros(); self.sets.len()];
        let mut lambda = vec![0.0; self.global.len()];
        let mut y_links = DVector::zeros(n_params);
        let (mut d, mut t) = (DVector::zeros(n_params), DVector::zeros(self.v.ncols()));
        let mut status = Status::IterationLimit;
        let (mut gap, mut gap_at_check, mut dual_at_check) = (f64::INFINITY, f64::INFINITY, 0.0);
        let mut incr_at_check = vec![0.0; self.sets.len() + self.global.len()];
        // Gap at cycles W·2^i, to tell linear from sublinear convergence.
        let mut checkpoints: Vec<(usize, f64)> = Vec::new();
        let mut next_checkpoint = options.stall_window;
        let mut cycles = 0;
        while cycles < options.max_cycles {
            cycles += 1;
            let moved = dykstra_cycle(&self.sets, &mut y, &mut incr);
            y_links.copy_from(&y);
            // the inequalities across links and the affine set are the "target side": how far
            // they move the per-link point is the gap
            let global = self.global_cycle(&mut y, &mut lambda);
            self.affine_project(&mut y, &mut d, &mut t);
            gap = (t.norm_squared() + global).sqrt(); // ‖V t‖ = ‖t‖: V is orthonormal
            if converged(gap, moved, self.tol) {
                status = Status::Converged;
                break;
            }
            if cycles % options.stall_window == 0 {
                let dual = self.dual_value(&y, &incr, &lambda);
                if gap <= self.tol {
                    let worst =
                        (0..problem.n_links()).map(|k| self.violation(k, &y)).fold(self.global_violation(&y), f64::max);
                    let lower_bound = (2.0 * dual.max(0.0)).sqrt();
                    if certified(gap, worst, (&y - &self.x0).norm(), lower_bound, self.tol) {
                        status = Status::Converged;
                        break;
                    }
                }
                let now: Vec<f64> = incr.iter().map(|p| p.norm()).chain(lambda.iter().copied()).collect();
                let remaining = options.max_cycles.saturating_sub(cycles);
                let unwound = unwinding(&now, &incr_at_check, self.tol, options.stall_window, remaining);
                let window = Window { cycles, gap, gap_before: gap_at_check, dual_growth: dual - dual_at_check };
                if stalled(&window, options, self.tol, unwound) {
                    status = Status::Infeasible;
                    break;
                }
                (gap_at_check, dual_at_check, incr_at_check) = (gap, dual, now);
            }
            if cycles == next_checkpoint {
                checkpoints.push((cycles, gap));
                next_checkpoint *= 2;
                if sublinear(&checkpoints, self.tol, options.max_cycles) {
                    status = Status::Infeasible;
                    break;
                }
            }
        }
        if !self.consistent {
            status = Status::InconsistentConstraints;
        }
        self.finish(problem, Run { status, y, y_links, incr, lambda, cycles, gap })
    }

    /// Polish and report: project onto the affine set once more (from the affine point:
    /// idempotent up to rounding) and the per-link side exactly onto each link's set.
    fn finish(&self, problem: &DesignProblem, run: Run) -> Solution {
        let Run { mut status, mut y, y_links, incr, lambda, cycles, gap } = run;
        let (mut d, mut t) = (DVector::zeros(y.len()), DVector::zeros(self.v.ncols()));
        self.affine_project(&mut y, &mut d, &mut t);
        let mut y_real = y_links.clone();
        for k in 0..problem.n_links() {
            let sets: Vec<&LinkSet> = self.sets.iter().filter(|s| s.link == k).collect();
            let p = project_link(&sets, &y_links.fixed_rows::<10>(10 * k).into_owned(), self.tol * 1e-2);
            y_real.fixed_rows_mut::<10>(10 * k).copy_from(&p);
        }
        if status == Status::Converged {
            // A converged run that still violates a link set beyond the tolerance is not done.
            let worst = (0..problem.n_links()).map(|k| self.violation(k, &y)).fold(self.global_violation(&y), f64::max);
            if worst > PIN_FACTOR * self.tol {
                status = Status::IterationLimit;
            }
        }
        let dual = self.dual_value(&y, &incr, &lambda);
        let inequality_violation = self.global_violation(&y);
        let pi = self.to_pi(&y);
        let pi_realizable = self.to_pi(&y_real);
        let links =
            (0..problem.n_links()).map(|k| self.report(problem, k, &y, &y_real, status != Status::Converged)).collect();
        Solution {
            status,
            residual: residual(&problem.a, &problem.b, &pi),
            realizable_residual: residual(&problem.a, &problem.b, &pi_realizable),
            distance: (&y - &self.x0).norm(),
            distance_lower_bound: (2.0 * dual.max(0.0)).sqrt(),
            pi,
            pi_realizable,
            links,
            cycles,
            gap,
            tolerance: self.tol,
            rank: self.v.ncols(),
            inequality_violation,
        }
    }
}

/// Where the loop of [`Setup::run`] ended.
struct Run {
    status: Status,
    /// The affine point.
    y: DVector<f64>,
    /// The per-link point of the last cycle.
    y_links: DVector<f64>,
    incr: Vec<V10>,
    /// The multiples of the inequalities' increments.
    lambda: Vec<f64>,
    cycles: usize,
    gap: f64,
}

#[cfg(test)]
mod tests {
    use super::super::sets::SetKind;
    use super::*;

    /// Dykstra, not plain alternating projections: from x₀ = (−1, 2) onto
    /// {x₁ + x₂ ≤ 0} ∩ {x₂ ≤ 0}, in that order, alternating projections stop at (−1.5, 0);
    /// the increments carry the iterate to the nearest point (−1, 0).
    #[test]
    fn dykstra_cycles_reach_the_nearest_point_of_the_intersection() {
        let mut g1 = V10::zeros();
        g1[0] = std::f64::consts::FRAC_1_SQRT_2;
        g1[1] = std::f64::consts::FRAC_1_SQRT_2;
        let mut g2 = V10::zeros();
        g2[1] = 1.0;
        let sets = [
            LinkSet { link: 0, kind: SetKind::HalfSpace { g: g1, beta: 0.0 } },
            LinkSet { link: 0, kind: SetKind::HalfSpace { g: g2, beta: 0.0 } },
        ];
        let mut y = DVector::zeros(10);
        y[0] = -1.0;
        y[1] = 2.0;
        let mut incr = vec![V10::zeros(); 2];
        let first = dykstra_cycle(&sets, &mut y, &mut incr);
        assert!((y[0] + 1.5).abs() < 1e-15 && y[1].abs() < 1e-15, "first cycle: {y}");
        assert!(first > 0.0);
        let mut last = first;
        for _ in 0..200 {
            last = dykstra_cycle(&sets, &mut y, &mut incr);
        }
        assert!((y[0] + 1.0).abs() < 1e-12 && y[1].abs() < 1e-12, "after 200 cycles: {y}");
        assert!(last < 1e-12);
    }
}

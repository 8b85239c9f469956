//! The solver's scaled coordinates, its per-link convex sets and affine set, and the per-link
//! report at the end of a run.

use super::super::pseudo_inertia::{project_psd, sorted_eigenvalues, PseudoInertia};
use super::options::{check_dims, check_finite, check_link, half_spaces_in_pi, DesignProblem, Margin, SolverOptions};
use super::{residual, Constraint, LinkOptions, LinkParameters, LinkReport, M10, PIN_FACTOR, V10};
use crate::{Error, Result};
use nalgebra::{DMatrix, DVector, Matrix4};

// Scaled coordinates

/// The congruence of one link: `X = factor · S J S`, `S = diag(1/ℓ, 1/ℓ, 1/ℓ, 1)`.
#[derive(Clone, Copy, Debug)]
struct Congruence {
    factor: f64,
    inv_length: f64,
}

impl Congruence {
    fn new(o: &LinkOptions) -> Self {
        Congruence { factor: o.weight / o.scale.mass, inv_length: 1.0 / o.scale.length }
    }
    fn s(&self) -> Matrix4<f64> {
        let l = self.inv_length;
        Matrix4::from_diagonal(&nalgebra::Vector4::new(l, l, l, 1.0))
    }
    fn scale(&self, j: &Matrix4<f64>) -> Matrix4<f64> {
        let s = self.s();
        s * j * s * self.factor
    }
    fn unscale(&self, x: &Matrix4<f64>) -> Matrix4<f64> {
        let l = 1.0 / self.inv_length;
        let s_inv = Matrix4::from_diagonal(&nalgebra::Vector4::new(l, l, l, 1.0));
        s_inv * x * s_inv / self.factor
    }
    fn x_of(&self, p: &LinkParameters) -> V10 {
        vec_of(&self.scale(PseudoInertia::from_parameters(p).matrix()))
    }
    fn pi_of(&self, x: &V10) -> LinkParameters {
        PseudoInertia::from_matrix(&self.unscale(&mat_of(x))).parameters()
    }
    /// Q (π → x) and Q⁻¹ as 10x10 matrices, column by column.
    fn matrices(&self) -> (M10, M10) {
        let mut q = M10::zeros();
        let mut q_inv = M10::zeros();
        for i in 0..10 {
            let mut e = [0.0; 10];
            e[i] = 1.0;
            q.set_column(i, &self.x_of(&e));
            q_inv.set_column(i, &V10::from(self.pi_of(&V10::from(e))));
        }
        (q, q_inv)
    }
}

const SQRT2: f64 = std::f64::consts::SQRT_2;
/// Upper-triangle positions in x order after the diagonal.
const OFF_DIAGONAL: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 2), (0, 3), (1, 3), (2, 3)];

/// x = (X₁₁, X₂₂, X₃₃, X₄₄, √2 X₁₂, √2 X₁₃, √2 X₂₃, √2 X₁₄, √2 X₂₄, √2 X₃₄): ‖x‖₂ = ‖X‖_F.
pub(super) fn vec_of(x: &Matrix4<f64>) -> V10 {
    let mut v = V10::zeros();
    for i in 0..4 {
        v[i] = x[(i, i)];
    }
    for (k, &(i, j)) in OFF_DIAGONAL.iter().enumerate() {
        v[4 + k] = SQRT2 * 0.5 * (x[(i, j)] + x[(j, i)]);
    }
    v
}

pub(super) fn mat_of(v: &V10) -> Matrix4<f64> {
    let mut x = Matrix4::zeros();
    for i in 0..4 {
        x[(i, i)] = v[i];
    }
    for (k, &(i, j)) in OFF_DIAGONAL.iter().enumerate() {
        x[(i, j)] = v[4 + k] / SQRT2;
        x[(j, i)] = x[(i, j)];
    }
    x
}

// ---------------------------------------------------------------------------------------
// Per-link convex sets

#[derive(Clone, Debug)]
pub(super) enum SetKind {
    /// `{x : mat(x) − floor ⪰ 0}`.
    Cone { floor: Matrix4<f64> },
    /// `{x : gᵀx ≤ beta}` with ‖g‖ = 1.
    HalfSpace { g: V10, beta: f64 },
}

#[derive(Clone, Debug)]
pub(super) struct LinkSet {
    pub(super) link: usize,
    pub(super) kind: SetKind,
}

impl LinkSet {
    pub(super) fn project(&self, z: &V10) -> V10 {
        match &self.kind {
            SetKind::Cone { floor } => {
                let m = mat_of(z);
                let p = project_psd(&m, floor);
                if p == m {
                    *z
                } else {
                    vec_of(&p)
                }
            }
            SetKind::HalfSpace { g, beta } => {
                let excess = g.dot(z) - beta;
                if excess > 0.0 {
                    z - g * excess
                } else {
                    *z
                }
            }
        }
    }
}

/// Exact projection onto the intersection of one link's sets: the set itself when there is
/// one, otherwise an inner Dykstra run on the 10 numbers.
pub(super) fn project_link(sets: &[&LinkSet], x: &V10, tol: f64) -> V10 {
    match sets {
        [] => *x,
        [one] => one.project(x),
        _ => {
            let mut incr = vec![V10::zeros(); sets.len()];
            let mut y = *x;
            for _ in 0..100_000 {
                let mut moved = 0.0;
                for (j, s) in sets.iter().enumerate() {
                    let z = y + incr[j];
                    let p = s.project(&z);
                    incr[j] = z - p;
                    moved += (p - y).norm_squared();
                    y = p;
                }
                if moved.sqrt() <= tol {
                    break;
                }
            }
            y
        }
    }
}

// ---------------------------------------------------------------------------------------
// Set-up and the Dykstra loop

pub(super) struct Setup {
    pub(super) q_inv: Vec<M10>,
    pub(super) x0: DVector<f64>,
    /// Orthonormal basis of the scaled constraints' row space (N × rank).
    pub(super) v: DMatrix<f64>,
    /// Minimum-norm (least-squares) solution of the scaled constraints.
    pub(super) x_p: DVector<f64>,
    pub(super) consistent: bool,
    /// Guarded sets (what the iteration uses).
    pub(super) sets: Vec<LinkSet>,
    /// Unguarded margin floors and gain floors, scaled.
    pub(super) floors: Vec<Matrix4<f64>>,
    pub(super) gain_floors: Vec<Option<Matrix4<f64>>>,
    /// Unguarded half-spaces per link, scaled.
    pub(super) half_spaces: Vec<Vec<(Constraint, V10, f64)>>,
    /// The inequalities across links in x coordinates: unit normal g, guarded and unguarded β.
    pub(super) global: Vec<(DVector<f64>, f64, f64)>,
    pub(super) tol: f64,
}

impl Setup {
    pub(super) fn new(problem: &DesignProblem, options: &SolverOptions) -> Result<Setup> {
        let n = problem.links.len();
        let n_params = 10 * n;
        if problem.pi0.len() != n_params {
            return Err(Error::DimensionMismatch {
                what: "original parameters π₀ (10 per link option)".into(),
                expected: n_params,
                found: problem.pi0.len(),
            });
        }
        check_dims(&problem.a, &problem.b, n_params)?;
        check_finite("original parameters π₀", problem.pi0.as_slice())?;
        check_finite("constraint matrix A (column-major)", problem.a.as_slice())?;
        check_finite("right-hand side b", problem.b.as_slice())?;
        for (k, o) in problem.links.iter().enumerate() {
            check_link(k, o)?;
        }
        if !(options.tolerance > 0.0 && options.rank_rtol > 0.0 && options.stall_window > 0) {
            return Err(Error::InvalidOption {
                what: "solver options".into(),
                value: format!(
                    "tolerance {}, rank_rtol {}, stall_window {}",
                    options.tolerance, options.rank_rtol, options.stall_window
                ),
                reason: "the tolerance, rank_rtol and stall_window must be positive".into(),
            });
        }

        let maps: Vec<Congruence> = problem.links.iter().map(Congruence::new).collect();
        let (q, q_inv): (Vec<M10>, Vec<M10>) = maps.iter().map(Congruence::matrices).unzip();
        let mut x0 = DVector::zeros(n_params);
        for k in 0..n {
            x0.fixed_rows_mut::<10>(10 * k).copy_from(&(q[k] * V10::from(problem.original(k))));
        }
        let tol = options.tolerance * x0.norm().max(1.0);
        let guard = 4.0 * tol;
        if let Some(c) = &problem.cost {
            if c.len() != n_params {
                return Err(Error::DimensionMismatch {
                    what: "cost (10 per link)".into(),
                    expected: n_params,
                    found: c.len(),
                });
            }
            check_finite("cost", c.as_slice())?;
            // cᵀπ = (Q⁻ᵀc)ᵀx: the anchor moves against that gradient (DesignProblem::cost)
            let mut g = DVector::zeros(n_params);
            for k in 0..n {
                let ck = V10::from_iterator(c.rows(10 * k, 10).iter().copied());
                g.fixed_rows_mut::<10>(10 * k).copy_from(&(q_inv[k].transpose() * ck));
            }
            let norm = g.norm();
            if norm > 0.0 {
                x0.axpy(-super::options::COST_PULL * x0.norm().max(1.0) / norm, &g, 1.0);
            }
        }

        // Constraint rows in x coordinates: Ã = A · diag(Q⁻¹), then the fixed parameters.
        let n_fixed: usize = problem.links.iter().map(|o| o.fixed.iter().filter(|&&f| f).count()).sum();
        let mut rows = DMatrix::zeros(problem.a.nrows() + n_fixed, n_params);
        let mut rhs = DVector::zeros(problem.a.nrows() + n_fixed);
        for k in 0..n {
            let cols = problem.a.columns(10 * k, 10) * q_inv[k];
            rows.view_mut((0, 10 * k), (problem.a.nrows(), 10)).copy_from(&cols);
        }
        rhs.rows_mut(0, problem.b.len()).copy_from(&problem.b);
        let mut r = problem.a.nrows();
        for (k, o) in problem.links.iter().enumerate() {
            for i in (0..10).filter(|&i| o.fixed[i]) {
                rows.view_mut((r, 10 * k), (1, 10)).copy_from(&q_inv[k].row(i));
                rhs[r] = problem.pi0[10 * k + i];
                r += 1;
            }
        }
        // Row normalization (scale-free rank decision); zero rows only matter if b ≠ 0.
        for i in 0..rows.nrows() {
            let norm = rows.row(i).norm();
            if norm > 0.0 {
                rows.row_mut(i).unscale_mut(norm);
                rhs[i] /= norm;
            }
        }
        let (v, x_p, consistent) = affine_basis(&rows, &rhs, options.rank_rtol);

        // Per-link sets, scaled; the iteration uses guarded copies.
        let mut sets = Vec::new();
        let mut floors = Vec::with_capacity(n);
        let mut gain_floors = Vec::with_capacity(n);
        let mut half_spaces = Vec::with_capacity(n);
        for (k, o) in problem.links.iter().enumerate() {
            let p0 = problem.original(k);
            let e = match &o.margin {
                Margin::Relative(eps) => PseudoInertia::margin_matrix(*eps, o.scale.mass, o.scale.length),
                Margin::Matrix(m) => (m + m.transpose()) * 0.5,
            };
            let floor = maps[k].scale(&e);
            let guarded = floor + Matrix4::identity() * guard;
            let x0_k = mat_of(&maps[k].x_of(&p0));
            let spread =
                Matrix4::from_diagonal(&nalgebra::Vector4::new(o.added_spread, o.added_spread, o.added_spread, 0.0));
            let gain = o.gain_only.then(|| x0_k + maps[k].scale(&spread));
            if let Some(g) = gain {
                sets.push(LinkSet { link: k, kind: SetKind::Cone { floor: g } });
            }
            // With gain-only and an original already inside the guarded margin, the margin
            // holds automatically (J ⪰ J₀ ⪰ E): skip its set.
            let implied = gain.is_some() && (x0_k - guarded).cholesky().is_some();
            if !implied {
                sets.push(LinkSet { link: k, kind: SetKind::Cone { floor: guarded } });
            }
            let mut hs = Vec::new();
            for (what, a, beta) in half_spaces_in_pi(o, &p0) {
                // aᵀπ = aᵀQ⁻¹x: g = Q⁻ᵀa, normalized.
                let g = q_inv[k].transpose() * V10::from(a);
                let norm = g.norm();
                if norm == 0.0 {
                    continue;
                }
                let (g, beta) = (g / norm, beta / norm);
                sets.push(LinkSet { link: k, kind: SetKind::HalfSpace { g, beta: beta - guard } });
                hs.push((what, g, beta));
            }
            floors.push(floor);
            gain_floors.push(gain);
            half_spaces.push(hs);
        }
        let mut global = Vec::with_capacity(problem.inequalities.len());
        for (i, (a, beta)) in problem.inequalities.iter().enumerate() {
            if a.len() != n_params || !beta.is_finite() || a.iter().any(|x| !x.is_finite()) {
                return Err(Error::InvalidOption {
                    what: format!("inequality {} of the design problem", i + 1),
                    value: format!("{} coefficients, bound {beta}", a.len()),
                    reason: format!("needs {n_params} finite coefficients (10 per link) and a finite bound"),
                });
            }
            // aᵀπ = Σₖ aₖᵀ Q⁻¹ₖ xₖ: g = (Q⁻ᵀₖ aₖ)ₖ, normalized
            let mut g = DVector::zeros(n_params);
            for k in 0..n {
                let gk = q_inv[k].transpose() * a.fixed_rows::<10>(10 * k);
                g.fixed_rows_mut::<10>(10 * k).copy_from(&gk);
            }
            let norm = g.norm();
            if norm > 0.0 {
                global.push((g / norm, beta / norm - guard, beta / norm));
            }
        }
        Ok(Setup { q_inv, x0, v, x_p, consistent, sets, floors, gain_floors, half_spaces, global, tol })
    }

    pub(super) fn affine_project(&self, y: &mut DVector<f64>, d: &mut DVector<f64>, t: &mut DVector<f64>) {
        if self.v.ncols() == 0 {
            return;
        }
        // y ← y − V Vᵀ (y − x_p)
        d.copy_from(y);
        *d -= &self.x_p;
        t.gemv_tr(1.0, &self.v, d, 0.0);
        y.gemv(-1.0, &self.v, t, 1.0);
    }

    /// Dykstra's dual objective (it is exact block-coordinate ascent on it, so this never
    /// decreases): with s = x₀ − y = Σ increments (the affine one implicit),
    /// `D = ½‖x₀‖² − ½‖y‖² − Σⱼ σⱼ(pⱼ)` where σⱼ is the support function of set j at its
    /// increment (`⟨p, floor⟩` for a cone, `β⟨p, g⟩` for a half-space, `⟨p_A, x_p⟩` for the
    /// affine set). Weak duality: every point of the (guarded) intersection is at least
    /// √(2D) from x₀.
    pub(super) fn dual_value(&self, y: &DVector<f64>, incr: &[V10], lambda: &[f64]) -> f64 {
        let mut p_affine = &self.x0 - y;
        let mut support = 0.0;
        for ((g, beta, _), &l) in self.global.iter().zip(lambda) {
            p_affine.axpy(-l, g, 1.0);
            support += beta * l;
        }
        for (set, p) in self.sets.iter().zip(incr) {
            let r = 10 * set.link;
            let mut block = p_affine.fixed_rows_mut::<10>(r);
            block -= p;
            support += match &set.kind {
                SetKind::Cone { floor } => p.dot(&vec_of(floor)),
                SetKind::HalfSpace { g, beta } => beta * p.dot(g),
            };
        }
        support += p_affine.dot(&self.x_p);
        0.5 * self.x0.norm_squared() - 0.5 * y.norm_squared() - support
    }

    pub(super) fn to_pi(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut pi = DVector::zeros(x.len());
        for k in 0..self.q_inv.len() {
            let p = self.q_inv[k] * x.fixed_rows::<10>(10 * k);
            pi.fixed_rows_mut::<10>(10 * k).copy_from(&p);
        }
        pi
    }

    fn block_x(x: &DVector<f64>, k: usize) -> V10 {
        x.fixed_rows::<10>(10 * k).into_owned()
    }

    /// Largest violation of the (unguarded) inequalities across links at x (0 when all hold).
    pub(super) fn global_violation(&self, x: &DVector<f64>) -> f64 {
        self.global.iter().map(|(g, _, beta)| g.dot(x) - beta).fold(0.0, f64::max)
    }

    /// One pass over the inequalities across links, after the per-link sets: each increment
    /// is a multiple λ ≥ 0 of its unit normal, so `z = y + λ g`, `λ ← max(gᵀz − β, 0)`,
    /// `y ← z − λ g`. Returns the squared movement.
    pub(super) fn global_cycle(&self, y: &mut DVector<f64>, lambda: &mut [f64]) -> f64 {
        let mut moved = 0.0;
        for ((g, beta, _), l) in self.global.iter().zip(lambda.iter_mut()) {
            let excess = g.dot(y) + *l - beta;
            let new = excess.max(0.0);
            let step = *l - new;
            if step != 0.0 {
                y.axpy(step, g, 1.0);
                moved += step * step;
            }
            *l = new;
        }
        moved
    }

    /// Largest violation of link k's (unguarded) constraints at x.
    pub(super) fn violation(&self, k: usize, x: &DVector<f64>) -> f64 {
        let xk = Self::block_x(x, k);
        let m = mat_of(&xk);
        let mut worst = (-sorted_eigenvalues(&(m - self.floors[k]))[0]).max(0.0);
        if let Some(g) = &self.gain_floors[k] {
            worst = worst.max(-sorted_eigenvalues(&(m - g))[0]);
        }
        for (_, g, beta) in &self.half_spaces[k] {
            worst = worst.max(g.dot(&xk) - beta);
        }
        worst
    }

    pub(super) fn report(
        &self,
        problem: &DesignProblem,
        k: usize,
        y: &DVector<f64>,
        y_real: &DVector<f64>,
        failed: bool,
    ) -> LinkReport {
        let (xk, rk) = (Self::block_x(y, k), Self::block_x(y_real, k));
        let (mx, mr) = (mat_of(&xk), mat_of(&rk));
        let margin = sorted_eigenvalues(&(mx - self.floors[k]))[0];
        let realizable_margin = sorted_eigenvalues(&(mr - self.floors[k]))[0];
        let gain_margin = self.gain_floors[k].map(|g| sorted_eigenvalues(&(mx - g))[0]);
        let bound_violation = self.half_spaces[k].iter().map(|(_, g, beta)| g.dot(&xk) - beta).fold(0.0, f64::max);
        let pin = PIN_FACTOR * self.tol;
        let mut active = Vec::new();
        if realizable_margin <= pin {
            active.push(Constraint::Margin);
        }
        if let Some(g) = &self.gain_floors[k] {
            if sorted_eigenvalues(&(mr - g))[0] <= pin {
                active.push(Constraint::GainOnly);
            }
        }
        for (what, g, beta) in &self.half_spaces[k] {
            if g.dot(&rk) >= beta - pin && !active.contains(what) {
                active.push(*what);
            }
        }
        let gap = (xk - rk).norm();
        let violation = (-margin).max(-gain_margin.unwrap_or(0.0)).max(bound_violation).max(0.0);
        // Short of the margin floor by more than half the margin itself: degenerate to within
        // half the margin (a threshold above the noise of an unfinished run).
        let half_margin = 0.5 * sorted_eigenvalues(&self.floors[k])[0];
        let forced_degenerate = failed && margin < -half_margin.max(pin) && active.contains(&Constraint::Margin);
        LinkReport {
            name: problem.links[k].name.clone(),
            margin,
            realizable_margin,
            gain_margin,
            bound_violation,
            violation,
            gap,
            forced_degenerate,
            active,
        }
    }
}

/// Orthonormal row-space basis V, minimum-norm least-squares solution x_p of `rows x = rhs`,
/// and whether the system is consistent, from one SVD.
fn affine_basis(rows: &DMatrix<f64>, rhs: &DVector<f64>, rank_rtol: f64) -> (DMatrix<f64>, DVector<f64>, bool) {
    let n = rows.ncols();
    if rows.nrows() == 0 {
        return (DMatrix::zeros(n, 0), DVector::zeros(n), true);
    }
    // crate::linalg, not nalgebra's svd, which fails on some sparse inputs (see there)
    let svd = crate::linalg::svd(rows);
    let (u, v_t) = (&svd.u, &svd.v_t);
    let sigma_max = svd.singular_values.first().copied().unwrap_or(0.0);
    let kept: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| sigma_max > 0.0 && svd.singular_values[i] > rank_rtol * sigma_max)
        .collect();
    let mut v = DMatrix::zeros(n, kept.len());
    let mut x_p = DVector::zeros(n);
    for (c, &i) in kept.iter().enumerate() {
        let vi = v_t.row(i).transpose();
        x_p += &vi * (u.column(i).dot(rhs) / svd.singular_values[i]);
        v.set_column(c, &vi);
    }
    let consistent = residual(rows, rhs, &x_p).relative <= 1e-9;
    (v, x_p, consistent)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::LinkScale;

    #[test]
    fn vec_mat_round_trip_and_norm() {
        let x = Matrix4::new(1.0, 2.0, 3.0, 4.0, 2.0, 5.0, 6.0, 7.0, 3.0, 6.0, 8.0, 9.0, 4.0, 7.0, 9.0, 10.0);
        let v = vec_of(&x);
        assert!((mat_of(&v) - x).norm() <= 1e-15 * x.norm());
        assert!((v.norm() - x.norm()).abs() < 1e-13);
    }

    #[test]
    fn congruence_matrices_are_inverse() {
        let o = LinkOptions::new("l", LinkScale { mass: 2.5, length: 0.3 });
        let (q, q_inv) = Congruence::new(&o).matrices();
        assert!((q * q_inv - M10::identity()).norm() < 1e-13);
    }
}

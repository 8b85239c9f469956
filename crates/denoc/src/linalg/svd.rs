//! Dense singular value decomposition by one-sided Jacobi rotations.
//!
//! Why not nalgebra's `svd`: in nalgebra 0.33 it returns factors that do not reproduce the
//! matrix for some sparse inputs with repeated rows — exactly the shape of the invariance and
//! design systems (rows of Fourier coefficients, many zero entries, rows that repeat). A
//! seeded search found 10 such matrices in 2000 random sparse ones, with `‖U Σ Vᵀ − A‖` up to
//! 8e-2 (upstream issue dimforge/nalgebra#1172 reports the same symptom); the regression
//! test below keeps one. One-sided Jacobi (Hestenes 1958; Demmel & Veselić 1992) is short,
//! converges for every input and computes small singular values to high relative accuracy.
//!
//! Method: a matrix with more rows than columns is first reduced by nalgebra's Householder
//! QR to its square triangular factor R (same V and Σ); R's columns are then orthogonalized
//! pairwise by plane rotations until every pair is orthogonal to machine precision,
//! `R V = U_R Σ` (U_R completed to orthonormal columns where σ is at rounding level), and
//! `U = Q U_R`. A matrix with fewer rows than columns is decomposed through its transpose.

use nalgebra::DMatrix;

/// `A = U diag(σ) Vᵀ` with k = min(m, n): U m×k and V n×k with orthonormal columns, σ
/// non-negative and descending.
#[derive(Clone, Debug, PartialEq)]
pub struct Svd {
    /// Left singular vectors, m × k.
    pub u: DMatrix<f64>,
    /// Singular values, descending.
    pub singular_values: Vec<f64>,
    /// Right singular vectors transposed, k × n.
    pub v_t: DMatrix<f64>,
}

impl Svd {
    /// `U diag(σ) Vᵀ`.
    ///
    /// ```
    /// use denoc::analysis::{invariance_system, Target};
    /// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
    /// let a = invariance_system(&robot, &Target::Constant).unwrap().a;
    /// let svd = denoc::linalg::svd(&a);
    /// assert!((svd.recompose() - &a).amax() <= 1e-13 * a.amax());
    /// ```
    pub fn recompose(&self) -> DMatrix<f64> {
        let mut us = self.u.clone();
        for (j, s) in self.singular_values.iter().enumerate() {
            us.column_mut(j).scale_mut(*s);
        }
        us * &self.v_t
    }
}

/// Largest number of Jacobi sweeps (convergence is quadratic; well under 20 are used on
/// the systems of this crate).
const MAX_SWEEPS: usize = 80;

/// The SVD of `a` (module documentation). An empty matrix gives empty factors.
///
/// ```
/// use nalgebra::DMatrix;
/// let a = DMatrix::from_row_slice(2, 3, &[3.0, 0.0, 0.0, 0.0, 0.0, 2.0]);
/// let svd = denoc::linalg::svd(&a);
/// assert!((svd.singular_values[0] - 3.0).abs() < 1e-15 && (svd.singular_values[1] - 2.0).abs() < 1e-15);
/// assert!((svd.recompose() - a).amax() < 1e-15);
///
/// // the rank of planar 2R's constant-GIM system: 2 (h2x = h2y = 0)
/// use denoc::analysis::{invariance_system, Target};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let sys = invariance_system(&robot, &Target::Constant).unwrap().a;
/// let s = denoc::linalg::svd(&sys).singular_values;
/// assert_eq!(s.iter().filter(|&&x| x > 1e-10 * s[0]).count(), 2);
/// ```
pub fn svd(a: &DMatrix<f64>) -> Svd {
    let (m, n) = a.shape();
    if m < n {
        let t = svd(&a.transpose());
        return Svd { u: t.v_t.transpose(), singular_values: t.singular_values, v_t: t.u.transpose() };
    }
    if n == 0 {
        return Svd { u: DMatrix::zeros(m, 0), singular_values: Vec::new(), v_t: DMatrix::zeros(0, 0) };
    }
    // m ≥ n: A = Q R, R = U_r Σ Vᵀ, U = Q U_r
    let (q, r) = if m > n {
        // nalgebra's Householder QR (checked here on rank-deficient sparse inputs too)
        let qr = a.clone().qr();
        (Some(qr.q()), qr.r())
    } else {
        (None, a.clone())
    };
    let (u_r, sigma, v) = jacobi(r);
    let u = match q {
        Some(q) => q * u_r,
        None => u_r,
    };
    Svd { u, singular_values: sigma, v_t: v.transpose() }
}

/// One-sided Jacobi on a square matrix: `(U, σ, V)` with `w V = U diag(σ)`, sorted.
fn jacobi(mut w: DMatrix<f64>) -> (DMatrix<f64>, Vec<f64>, DMatrix<f64>) {
    let n = w.ncols();
    let mut v = DMatrix::<f64>::identity(n, n);
    for _ in 0..MAX_SWEEPS {
        let mut rotated = false;
        for p in 0..n {
            for q in (p + 1)..n {
                let alpha = w.column(p).norm_squared();
                let beta = w.column(q).norm_squared();
                let gamma = w.column(p).dot(&w.column(q));
                if gamma == 0.0 || gamma.abs() <= f64::EPSILON * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                rotate(&mut w, p, q, c, s);
                rotate(&mut v, p, q, c, s);
            }
        }
        if !rotated {
            break;
        }
    }
    let mut order: Vec<(f64, usize)> = (0..n).map(|j| (w.column(j).norm(), j)).collect();
    order.sort_by(|x, y| y.0.total_cmp(&x.0));
    let mut u = DMatrix::zeros(w.nrows(), n);
    let mut vs = DMatrix::zeros(n, n);
    let mut sigma = Vec::with_capacity(n);
    // below this a column of w is rounding noise: its direction is not a singular vector
    let tiny = order.first().map(|o| o.0).unwrap_or(0.0) * (w.nrows().max(n) as f64) * f64::EPSILON;
    let mut valid = vec![false; n];
    for (k, &(s, j)) in order.iter().enumerate() {
        sigma.push(s);
        vs.set_column(k, &v.column(j));
        if s > tiny {
            u.set_column(k, &(w.column(j) / s));
            valid[k] = true;
        }
    }
    complete_orthonormal(&mut u, &mut valid);
    (u, sigma, vs)
}

/// Columns p, q of `m` ← (c·p − s·q, s·p + c·q).
fn rotate(m: &mut DMatrix<f64>, p: usize, q: usize, c: f64, s: f64) {
    for i in 0..m.nrows() {
        let (x, y) = (m[(i, p)], m[(i, q)]);
        m[(i, p)] = c * x - s * y;
        m[(i, q)] = s * x + c * y;
    }
}

/// Fill the columns of U not marked valid (zero or negligible singular values) with an
/// orthonormal completion (Gram–Schmidt on unit vectors), so that U always has orthonormal
/// columns.
fn complete_orthonormal(u: &mut DMatrix<f64>, valid: &mut [bool]) {
    let m = u.nrows();
    for k in 0..valid.len() {
        if valid[k] {
            continue;
        }
        // the unit vector with the largest part outside the span so far (at least
        // sqrt((m − r)/m) of it, r the number of columns already valid)
        let mut best: Option<nalgebra::DVector<f64>> = None;
        for i in 0..m {
            let mut e = nalgebra::DVector::<f64>::zeros(m);
            e[i] = 1.0;
            // twice, for orthogonality to rounding
            for _ in 0..2 {
                for j in (0..valid.len()).filter(|&j| valid[j]) {
                    let d = u.column(j).dot(&e);
                    e -= u.column(j) * d;
                }
            }
            if best.as_ref().is_none_or(|b| e.norm() > b.norm()) {
                best = Some(e);
            }
        }
        if let Some(e) = best.filter(|e| e.norm() > 0.0) {
            let norm = e.norm();
            u.set_column(k, &(e / norm));
            valid[k] = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn check(a: &DMatrix<f64>) {
        let s = svd(a);
        let k = a.nrows().min(a.ncols());
        assert_eq!((s.u.shape(), s.v_t.shape(), s.singular_values.len()), ((a.nrows(), k), (k, a.ncols()), k));
        let scale = a.amax().max(1.0);
        assert!((s.recompose() - a).amax() <= 1e-13 * scale, "recompose {a}");
        let eye = DMatrix::<f64>::identity(k, k);
        assert!((s.u.transpose() * &s.u - &eye).amax() <= 1e-13, "U orthonormal");
        assert!((&s.v_t * s.v_t.transpose() - &eye).amax() <= 1e-13, "V orthonormal");
        assert!(s.singular_values.windows(2).all(|w| w[0] >= w[1]) && s.singular_values.iter().all(|&x| x >= 0.0));
    }

    /// Seeded random matrices up to 29×29, 70 % zeros, half of them with rows 1 and 2 equal.
    fn sparse_matrices(count: usize) -> Vec<DMatrix<f64>> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        (0..count)
            .map(|_| {
                let (r, c) = (rng.gen_range(1..30), rng.gen_range(1..30));
                let mut x =
                    DMatrix::from_fn(r, c, |_, _| if rng.gen_bool(0.7) { 0.0 } else { rng.gen_range(-1.0..1.0) });
                if rng.gen_bool(0.5) && r > 2 {
                    let row = x.row(0).clone_owned();
                    x.set_row(1, &row);
                }
                x
            })
            .collect()
    }

    #[test]
    fn random_sparse_matrices_with_repeated_rows() {
        for x in sparse_matrices(2000) {
            check(&x);
        }
    }

    #[test]
    fn a_matrix_nalgebra_gets_wrong() {
        // found by the seeded search of the module documentation: nalgebra 0.33's svd of
        // this 3x15 matrix does not reproduce it
        let found = sparse_matrices(2000)
            .into_iter()
            .find(|x| (x.clone().svd(true, true).recompose().unwrap() - x).amax() > 1e-6);
        let x = found.expect("nalgebra's svd fails on one of these (if it no longer does, this module may go)");
        check(&x);
    }

    #[test]
    fn rank_deficient_and_zero() {
        check(&DMatrix::zeros(4, 3));
        check(&DMatrix::zeros(3, 5));
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 1.0, 0.0, 1.0]);
        check(&a);
        assert!(svd(&a).singular_values[2] < 1e-15);
        assert_eq!(svd(&DMatrix::zeros(0, 3)).singular_values.len(), 0);
    }
}

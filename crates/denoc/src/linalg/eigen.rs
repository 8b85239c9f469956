//! Eigenvalues and eigenvectors of a small symmetric matrix by the cyclic Jacobi method.
//!
//! Why not nalgebra's `SymmetricEigen`: in nalgebra 0.33 it can pair eigenvectors with the
//! wrong eigenvalues for some 4x4 matrices (upstream issue dimforge/nalgebra#1109, still open).
//! A seeded search over 200 000 random 4x4 matrices found it on two shapes this crate meets:
//! nearly diagonal matrices with eigenvalues ±λ (the pseudo-inertias met by the design
//! projections; a reconstruction error of about half of ‖A‖) and badly scaled ones (row
//! scales 1 to 10³; errors up to 5e-5 relative). The canary test below keeps one of the first
//! kind. Jacobi is short, converges for every symmetric input and is accurate to rounding.

use nalgebra::{SMatrix, SVector};

/// Largest number of Jacobi sweeps (convergence is quadratic: a handful for 3x3 and 4x4).
const MAX_SWEEPS: usize = 64;

/// Eigenvalues λ and orthonormal eigenvectors V (columns) of the symmetric part of a small
/// matrix, `A = V diag(λ) Vᵀ`, by the cyclic Jacobi method (Golub & Van Loan, *Matrix
/// Computations*, 4th ed., §8.5.2): sweeps of plane rotations, each zeroing one off-diagonal
/// pair, until the off-diagonal part is below rounding of ‖A‖. Eigenvalues come unsorted.
/// Cost: a few sweeps of D(D−1)/2 rotations, each O(D).
///
/// ```
/// use denoc::linalg::symmetric_eigen;
/// use nalgebra::Matrix4;
/// let a = Matrix4::new(-2.7, 1e-15, 0.0, 0.0, 1e-15, 2.7, 0.0, 0.0, 0.0, 0.0, 1e-16, 0.0, 0.0, 0.0, 0.0, 0.0);
/// let (lambda, v) = symmetric_eigen(&a);
/// let back = v * Matrix4::from_diagonal(&lambda) * v.transpose();
/// assert!((back - a).norm() < 1e-14);
///
/// // PUMA 560's link 2: the principal moments of its inertia about the link origin, positive
/// let robot = denoc::model::bundled("puma560").unwrap();
/// let rows = robot.spatial_inertias()[1].inertia.to_rows();
/// let (mut l, _) = symmetric_eigen(&nalgebra::Matrix3::from_fn(|r, c| rows[r][c]));
/// l.as_mut_slice().sort_by(f64::total_cmp);
/// assert!(l[0] > 0.0);
/// let expected = robot.spatial_inertias()[1].inertia.eigenvalues();
/// assert!((0..3).all(|k| (l[k] - expected[k]).abs() < 1e-12 * expected[2]));
/// ```
pub fn symmetric_eigen<const D: usize>(a: &SMatrix<f64, D, D>) -> (SVector<f64, D>, SMatrix<f64, D, D>) {
    let mut a = (a + a.transpose()) * 0.5;
    let mut v = SMatrix::<f64, D, D>::identity();
    let total = a.norm_squared();
    for _sweep in 0..MAX_SWEEPS {
        let off: f64 = (0..D).flat_map(|p| (p + 1..D).map(move |q| (p, q))).map(|(p, q)| a[(p, q)] * a[(p, q)]).sum();
        if off <= 1e-36 * total || off == 0.0 {
            break;
        }
        for p in 0..D {
            for q in p + 1..D {
                let apq = a[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                // τ = (a_qq − a_pp) / (2 a_pq), t = tan θ the smaller root of t² + 2τt − 1 = 0
                let tau = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = if tau.abs() > 1e150 {
                    0.5 / tau
                } else {
                    let sign = if tau >= 0.0 { 1.0 } else { -1.0 };
                    sign / (tau.abs() + (1.0 + tau * tau).sqrt())
                };
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = t * c;
                // A ← Jᵀ A J, V ← V J with J the rotation by θ in the (p, q) plane
                for k in 0..D {
                    let (akp, akq) = (a[(k, p)], a[(k, q)]);
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..D {
                    let (apk, aqk) = (a[(p, k)], a[(q, k)]);
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                for k in 0..D {
                    let (vkp, vkq) = (v[(k, p)], v[(k, q)]);
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
    }
    (a.diagonal(), v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Matrix4, Vector4};
    use rand::{Rng, SeedableRng};

    /// `‖V diag(λ) Vᵀ − A‖_max / ‖A‖_max` and `‖VᵀV − 1‖_max`.
    fn errors<const D: usize>(a: &SMatrix<f64, D, D>, lambda: &SVector<f64, D>, v: &SMatrix<f64, D, D>) -> (f64, f64) {
        let back = v * SMatrix::<f64, D, D>::from_diagonal(lambda) * v.transpose();
        let scale = a.amax().max(f64::MIN_POSITIVE);
        ((back - a).amax() / scale, (v.transpose() * v - SMatrix::<f64, D, D>::identity()).amax())
    }

    /// Seeded symmetric 4x4 matrices of four shapes: dense, nearly diagonal with ±λ, sparse
    /// and scaled by 10⁻⁶…10⁶, and with row scales 1…10³.
    fn matrices(count: usize) -> Vec<Matrix4<f64>> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        (0..count)
            .map(|k| match k % 4 {
                0 => {
                    let x = Matrix4::from_fn(|_, _| rng.gen_range(-1.0..1.0));
                    x + x.transpose()
                }
                1 => {
                    let l = rng.gen_range(0.1..10.0);
                    let mut d = Matrix4::from_diagonal(&Vector4::new(-l, l, rng.gen_range(-1e-15..1e-15), 0.0));
                    for i in 0..4 {
                        for j in 0..i {
                            let e = if rng.gen_bool(0.5) { 0.0 } else { rng.gen_range(-1e-14..1e-14) };
                            d[(i, j)] = e;
                            d[(j, i)] = e;
                        }
                    }
                    d
                }
                2 => {
                    let s = 10f64.powi(rng.gen_range(-6..6));
                    let x = Matrix4::from_fn(|_, _| if rng.gen_bool(0.6) { 0.0 } else { rng.gen_range(-1.0..1.0) * s });
                    x + x.transpose()
                }
                _ => {
                    let scale = Vector4::from_fn(|_, _| 10f64.powi(rng.gen_range(0..4)));
                    let x = Matrix4::from_fn(|_, _| rng.gen_range(-1.0..1.0));
                    let x = x + x.transpose();
                    Matrix4::from_fn(|i, j| x[(i, j)] * scale[i] * scale[j])
                }
            })
            .collect()
    }

    #[test]
    fn jacobi_reproduces_every_seeded_matrix() {
        for a in matrices(20_000) {
            let (lambda, v) = symmetric_eigen(&a);
            let (rec, orth) = errors(&a, &lambda, &v);
            assert!(rec <= 1e-14 && orth <= 1e-14, "{a}: recompose {rec:e}, orthogonality {orth:e}");
        }
        // 3x3, zero and repeated eigenvalues
        let (l, v) = symmetric_eigen(&Matrix3::<f64>::zeros());
        assert_eq!((l, v), (nalgebra::Vector3::zeros(), Matrix3::identity()));
        let a = Matrix4::from_diagonal(&Vector4::new(2.0, 2.0, 2.0, -1.0));
        let (l, _) = symmetric_eigen(&a);
        assert_eq!(l, Vector4::new(2.0, 2.0, 2.0, -1.0));
    }

    #[test]
    fn a_matrix_nalgebra_gets_wrong() {
        // the first ±λ matrix of `matrices` that nalgebra 0.33's symmetric_eigen does not
        // reproduce (the recomposition is off by about half of ‖A‖)
        #[rustfmt::skip]
        let a = Matrix4::from_column_slice(&[
            -9.761773663736173, 8.501465781364696e-15, -7.146984069607059e-15, -2.3491710941826226e-15,
            8.501465781364696e-15, 9.761773663736173, 0.0, -9.59337025306897e-16,
            -7.146984069607059e-15, 0.0, 6.90199259543725e-16, -9.914801964329269e-15,
            -2.3491710941826226e-15, -9.59337025306897e-16, -9.914801964329269e-15, 0.0,
        ]);
        let theirs = a.symmetric_eigen();
        let (rec, _) = errors(&a, &theirs.eigenvalues, &theirs.eigenvectors);
        assert!(rec > 0.1, "nalgebra's symmetric_eigen reproduces this matrix now (error {rec:e}): this module may go");
        let (lambda, v) = symmetric_eigen(&a);
        let (rec, orth) = errors(&a, &lambda, &v);
        assert!(rec <= 1e-15 && orth <= 1e-15);
    }
}

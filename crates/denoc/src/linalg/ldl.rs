//! Square-root-free factorizations of a symmetric positive definite matrix: `A = L D Lᵀ`
//! (L unit lower-triangular, factored from the first row down) and `A = U D Uᵀ` (U unit
//! upper-triangular, from the last row up; Saha 1997 derives it for the GIM). Both are one
//! recursion: the UDUᵀ of A is the LDLᵀ of A with its rows and columns in reverse order.
//!
//! Why not nalgebra's `cholesky`/`udu`: forward dynamics factors the GIM on every call, and a
//! decomposition of a `DMatrix` allocates its result; [`ldl`] works in place on a row-major
//! slice the caller owns.

use crate::{Error, Result};
use nalgebra::{DMatrix, DVector};

/// Pivots of [`ldl`] at or below `PIVOT_RTOL · n · max_k a_kk` count as zero: a few roundings
/// (4 ε per joint) of the largest diagonal entry.
pub const PIVOT_RTOL: f64 = 4.0 * f64::EPSILON;

/// `A = L D Lᵀ` in place, for the symmetric n × n matrix `a` (row-major, only its lower
/// triangle is read):
///
/// ```text
/// d_j = a_jj − Σ_{k<j} l_jk² d_k,   l_ij = (a_ij − Σ_{k<j} l_ik l_jk d_k) / d_j   (i > j)
/// ```
///
/// On return the strict lower triangle holds L and the diagonal holds D; the strict upper
/// triangle is left as it was. `scratch` (at least n entries) holds `l_jk d_k` of the current
/// row. No allocation; cost n³/6 multiply-adds.
///
/// # Errors
/// [`Error::DimensionMismatch`] when `a` is not n × n or `scratch` is shorter than n;
/// [`Error::SingularInertia`] with the first pivot d_j that is not positive (the matrix is not
/// positive definite; the factors are then partial). "Positive" is relative: a pivot at or
/// below [`PIVOT_RTOL`]` · n · max_k a_kk` is rounding noise of a singular matrix (a joint
/// that moves no mass of its own gives exactly such a pivot), and solving with it would
/// return numbers of order 1/ε with no warning.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("puma560").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let mut a = dynamics::gim(&robot, &mut ws, &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]).unwrap().as_slice().to_vec();
/// denoc::linalg::ldl(&mut a, 6, &mut [0.0; 6]).unwrap();
/// assert!((0..6).all(|j| a[j * 6 + j] > 0.0)); // PUMA's GIM is positive definite: D > 0
/// ```
pub fn ldl(a: &mut [f64], n: usize, scratch: &mut [f64]) -> Result<()> {
    check_square(a, n)?;
    if scratch.len() < n {
        return Err(Error::DimensionMismatch { what: "LDLᵀ scratch row".into(), expected: n, found: scratch.len() });
    }
    let scale = (0..n).map(|j| a[j * n + j]).fold(0.0, f64::max);
    let floor = PIVOT_RTOL * n as f64 * scale;
    for j in 0..n {
        // t_k = l_jk d_k;  d_j = a_jj − Σ_k l_jk t_k
        let mut d = a[j * n + j];
        for k in 0..j {
            scratch[k] = a[j * n + k] * a[k * n + k];
            d -= a[j * n + k] * scratch[k];
        }
        if d <= floor || d <= 0.0 || d.is_nan() {
            return Err(Error::SingularInertia { joint: j + 1, pivot: j, value: d });
        }
        a[j * n + j] = d;
        // l_ij = (a_ij − Σ_k l_ik t_k) / d_j
        let d_inv = 1.0 / d;
        for i in j + 1..n {
            let row = &a[i * n..i * n + j];
            let s: f64 = row.iter().zip(&scratch[..j]).map(|(l, t)| l * t).sum();
            a[i * n + j] = (a[i * n + j] - s) * d_inv;
        }
    }
    Ok(())
}

/// Solve `L D Lᵀ x = b` in place (`x` holds b on entry), with the factors [`ldl`] left in
/// `factors`:
///
/// ```text
/// L y = b,   z = D⁻¹ y,   Lᵀ x = z
/// ```
///
/// No allocation; cost n² multiply-adds.
///
/// # Errors
/// [`Error::DimensionMismatch`] when `factors` is not n × n for n = `x.len()`.
///
/// ```
/// use denoc::{model, dynamics::{self, Workspace}};
/// let robot = model::bundled("ur5").unwrap();
/// let mut ws = Workspace::new(&robot);
/// let gim = dynamics::gim(&robot, &mut ws, &[0.3, -1.0, 1.2, 0.0, 0.5, 0.0]).unwrap().clone();
/// let mut f = gim.as_slice().to_vec();
/// denoc::linalg::ldl(&mut f, 6, &mut [0.0; 6]).unwrap();
/// let mut x = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
/// denoc::linalg::ldl_solve(&f, &mut x).unwrap();
/// // x is the first column of I⁻¹: I x = e₁
/// for i in 0..6 {
///     let ix: f64 = (0..6).map(|j| gim.get(i, j) * x[j]).sum();
///     assert!((ix - if i == 0 { 1.0 } else { 0.0 }).abs() < 1e-12);
/// }
/// ```
pub fn ldl_solve(factors: &[f64], x: &mut [f64]) -> Result<()> {
    let n = x.len();
    check_square(factors, n)?;
    // L y = b
    for i in 0..n {
        let s: f64 = factors[i * n..i * n + i].iter().zip(&x[..i]).map(|(l, y)| l * y).sum();
        x[i] -= s;
    }
    // z = D⁻¹ y;  Lᵀ x = z
    for i in (0..n).rev() {
        let mut s = x[i] / factors[i * n + i];
        for k in i + 1..n {
            s -= factors[k * n + i] * x[k];
        }
        x[i] = s;
    }
    Ok(())
}

fn check_square(a: &[f64], n: usize) -> Result<()> {
    if a.len() == n * n {
        Ok(())
    } else {
        Err(Error::DimensionMismatch { what: "square matrix (entries)".into(), expected: n * n, found: a.len() })
    }
}

/// The unit upper-triangular factorization `M = U D Uᵀ` of a symmetric positive definite
/// matrix (Saha 1997): the decoupling of the GIM behind the recursive forward dynamics.
/// Serialized as `{u: rows, d}`.
#[derive(Clone, Debug, PartialEq)]
pub struct Udu {
    /// Unit upper-triangular U.
    pub u: DMatrix<f64>,
    /// The diagonal of D (all positive).
    pub d: DVector<f64>,
}

impl Udu {
    /// Factor `m` from the last row up:
    ///
    /// ```text
    /// D_j = M_jj − Σ_{k>j} U_jk² D_k,   U_ij = (M_ij − Σ_{k>j} U_ik U_jk D_k) / D_j   (i < j)
    /// ```
    ///
    /// computed as the [`ldl`] of M with rows and columns reversed (`U_ij = L_{n−1−i, n−1−j}`,
    /// `D_j = D'_{n−1−j}`). Allocates the factors.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] for a non-square matrix, [`Error::SingularInertia`] with
    /// the first pivot (from the last row up) that is not positive.
    ///
    /// ```
    /// use denoc::linalg::Udu;
    /// use nalgebra::DMatrix;
    /// let m = DMatrix::from_row_slice(2, 2, &[3.0, 1.0, 1.0, 1.0]);
    /// let f = Udu::factor(&m).unwrap();
    /// assert_eq!(f.u[(0, 1)], 1.0);
    /// assert!((f.d[0] - 2.0).abs() < 1e-15 && f.d[1] == 1.0);
    ///
    /// // Stanford arm's GIM: D_j > 0 for every joint, and U D Uᵀ gives it back
    /// use denoc::{model, dynamics::{self, Workspace}};
    /// let robot = model::bundled("stanford").unwrap();
    /// let mut ws = Workspace::new(&robot);
    /// let gim = dynamics::gim(&robot, &mut ws, &[0.2, -0.4, 0.3, 0.9, 0.1, 0.5]).unwrap();
    /// let m = DMatrix::from_row_slice(6, 6, gim.as_slice());
    /// let f = Udu::factor(&m).unwrap();
    /// assert!(f.d.iter().all(|&d| d > 0.0));
    /// assert!((f.product() - &m).amax() < 1e-12 * m.amax());
    /// ```
    pub fn factor(m: &DMatrix<f64>) -> Result<Udu> {
        let n = m.nrows();
        if m.ncols() != n {
            return Err(Error::DimensionMismatch {
                what: "matrix to factor (square)".into(),
                expected: n,
                found: m.ncols(),
            });
        }
        let r = |i: usize| n - 1 - i;
        let mut a: Vec<f64> = (0..n * n).map(|k| m[(r(k / n), r(k % n))]).collect();
        if let Err(e) = ldl(&mut a, n, &mut vec![0.0; n]) {
            return Err(match e {
                Error::SingularInertia { pivot, value, .. } => {
                    Error::SingularInertia { joint: r(pivot) + 1, pivot: r(pivot), value }
                }
                other => other,
            });
        }
        let u = DMatrix::from_fn(n, n, |i, j| match i.cmp(&j) {
            std::cmp::Ordering::Less => a[r(i) * n + r(j)],
            std::cmp::Ordering::Equal => 1.0,
            std::cmp::Ordering::Greater => 0.0,
        });
        let d = DVector::from_fn(n, |j, _| a[r(j) * n + r(j)]);
        Ok(Udu { u, d })
    }
    /// `U D Uᵀ`.
    ///
    /// ```
    /// use denoc::linalg::Udu;
    /// use nalgebra::DMatrix;
    /// let m = DMatrix::from_row_slice(3, 3, &[4.0, 2.0, 1.0, 2.0, 3.0, 0.5, 1.0, 0.5, 2.0]);
    /// assert!((Udu::factor(&m).unwrap().product() - &m).amax() < 1e-15);
    /// ```
    pub fn product(&self) -> DMatrix<f64> {
        &self.u * DMatrix::from_diagonal(&self.d) * self.u.transpose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Seeded symmetric positive definite matrices `B Bᵀ + n·ε·1`, up to 12 × 12, some nearly
    /// singular.
    fn spd(count: usize) -> Vec<DMatrix<f64>> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        (0..count)
            .map(|_| {
                let n = rng.gen_range(1..13);
                let b = DMatrix::from_fn(n, n, |_, _| rng.gen_range(-1.0..1.0));
                let shift = if rng.gen_bool(0.2) { 1e-9 } else { 0.1 };
                &b * b.transpose() + DMatrix::identity(n, n) * shift
            })
            .collect()
    }

    #[test]
    fn ldl_reproduces_and_solves() {
        for m in spd(300) {
            let n = m.nrows();
            let mut a: Vec<f64> = m.transpose().as_slice().to_vec(); // row-major
            ldl(&mut a, n, &mut vec![0.0; n]).unwrap();
            let l = DMatrix::from_fn(n, n, |i, j| match i.cmp(&j) {
                std::cmp::Ordering::Greater => a[i * n + j],
                std::cmp::Ordering::Equal => 1.0,
                std::cmp::Ordering::Less => 0.0,
            });
            let d = DMatrix::from_fn(n, n, |i, j| if i == j { a[i * n + i] } else { 0.0 });
            assert!((&l * d * l.transpose() - &m).amax() <= 1e-12 * m.amax());
            let b = DVector::from_fn(n, |i, _| (i as f64).sin());
            let mut x = b.as_slice().to_vec();
            ldl_solve(&a, &mut x).unwrap();
            let residual = &m * DVector::from_vec(x) - &b;
            // backward stable: residual ≲ cond-free bound ‖M‖ ‖x‖ ε
            let x_norm = m.clone().cholesky().unwrap().solve(&b).amax();
            assert!(residual.amax() <= 1e-10 * m.amax() * x_norm.max(1.0));
        }
    }

    #[test]
    fn udu_reproduces_and_agrees_with_the_reversed_definition() {
        for m in spd(300) {
            let n = m.nrows();
            let f = Udu::factor(&m).unwrap();
            assert!((f.product() - &m).amax() <= 1e-12 * m.amax());
            assert!((0..n).all(|i| f.u[(i, i)] == 1.0 && (0..i).all(|j| f.u[(i, j)] == 0.0)));
            // the last pivot is the last diagonal entry, untouched
            assert_eq!(f.d[n - 1], m[(n - 1, n - 1)]);
        }
    }

    #[test]
    fn indefinite_and_misshapen_inputs_are_errors() {
        // pivots from the top: 1, then 1 − 4 = −3 at row 1
        let mut a = [1.0, 2.0, 2.0, 1.0];
        assert!(matches!(ldl(&mut a, 2, &mut [0.0; 2]), Err(Error::SingularInertia { pivot: 1, .. })));
        // UDUᵀ from the bottom: 1 at row 2, then 2 − 4 = −2 at row 0 (row 1's pivot is 1)
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.0, 2.0, 0.0, 1.0, 0.0, 2.0, 0.0, 1.0]);
        let e = Udu::factor(&m).unwrap_err();
        assert!(matches!(e, Error::SingularInertia { joint: 1, pivot: 0, value } if value == -2.0), "{e:?}");
        assert!(matches!(ldl(&mut [1.0; 3], 2, &mut [0.0; 2]), Err(Error::DimensionMismatch { found: 3, .. })));
        assert!(matches!(ldl(&mut [1.0; 4], 2, &mut [0.0; 1]), Err(Error::DimensionMismatch { found: 1, .. })));
        assert!(matches!(ldl_solve(&[1.0; 4], &mut [0.0; 3]), Err(Error::DimensionMismatch { .. })));
        assert!(matches!(Udu::factor(&DMatrix::zeros(2, 3)), Err(Error::DimensionMismatch { .. })));
        assert!(ldl(&mut [f64::NAN], 1, &mut [0.0]).is_err());
    }
}

impl serde::Serialize for Udu {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let rows: Vec<Vec<f64>> = self.u.row_iter().map(|r| r.iter().copied().collect()).collect();
        let mut s = serializer.serialize_struct("Udu", 2)?;
        s.serialize_field("u", &rows)?;
        s.serialize_field("d", self.d.as_slice())?;
        s.end()
    }
}

#[cfg(test)]
mod pivot_tests {
    use super::*;

    /// A pivot of rounding size beside the largest diagonal entry is refused; a small but
    /// real one is kept.
    #[test]
    fn a_rounding_level_pivot_is_refused_and_a_small_real_one_kept() {
        for (tiny, singular) in [(1e-17, true), (0.0, true), (-1e-18, true), (1e-12, false)] {
            let mut a = vec![2.0, 0.5, 0.5, 0.125 + tiny];
            let r = ldl(&mut a, 2, &mut [0.0; 2]);
            assert_eq!(matches!(r, Err(Error::SingularInertia { joint: 2, .. })), singular, "{tiny}: {r:?}");
        }
    }

    /// UR5 with its last link a point mass on its own axis: joint 6 moves nothing, and forward
    /// dynamics says so instead of returning accelerations of order 1/ε.
    #[test]
    fn a_point_mass_on_its_own_axis_has_no_forward_dynamics() {
        use crate::dynamics::{self, Workspace};
        let mut spec = crate::model::bundled_spec("ur5").unwrap();
        let last = spec.links.last_mut().unwrap();
        last.inertial.com = crate::spatial::Vec3::zero();
        last.inertial.inertia = crate::spatial::Sym3::zero();
        let arm = crate::Robot::new(spec).unwrap();
        let mut ws = Workspace::new(&arm);
        let q = [0.3, -1.1, 0.8, 0.2, 1.3, -0.4];
        let r = dynamics::forward_dynamics_cholesky(&arm, &mut ws, &q, &[0.0; 6], &[1.0; 6]);
        assert!(matches!(r, Err(Error::SingularInertia { joint: 6, .. })), "{r:?}");
        assert_eq!(dynamics::check_dynamics(&arm).unwrap().len(), 1);
    }
}

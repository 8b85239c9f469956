//! The number type the division-free kernels are generic over.
//!
//! Kinematics, composite inertias, the GIM, gravity and inverse dynamics only add, subtract
//! and multiply, so they run unchanged on `f64` and on the symbolic trig-polynomial type of
//! the analysis module. Anything that divides or compares (forward dynamics, Cholesky,
//! validation) is written for `f64` only. [`Dual`] runs the same kernels in forward-mode
//! automatic differentiation (the derivatives of [`crate::dynamics::inverse_derivatives`]).

mod dual;

pub use dual::Dual;

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A commutative ring with the constants the kernels need.
///
/// `f64` implements it; so does the symbolic polynomial of the analysis module. The trait
/// deliberately has no division, square root or comparison.
///
/// ```
/// use denoc::Scalar;
/// fn square<S: Scalar>(x: S) -> S { x.clone() * x }
/// assert_eq!(square(3.0_f64), 9.0);
/// ```
pub trait Scalar:
    Clone
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
{
    /// The additive identity.
    ///
    /// ```
    /// use denoc::Scalar;
    /// fn sum<S: Scalar>(xs: &[S]) -> S { xs.iter().cloned().fold(S::zero(), |a, b| a + b) }
    /// assert_eq!(sum(&[1.0, 2.5]), 3.5);
    /// assert_eq!(sum::<f64>(&[]), 0.0);
    /// ```
    fn zero() -> Self;
    /// The multiplicative identity.
    ///
    /// ```
    /// use denoc::Scalar;
    /// fn product<S: Scalar>(xs: &[S]) -> S { xs.iter().cloned().fold(S::one(), |a, b| a * b) }
    /// assert_eq!(product(&[2.0, 2.5]), 5.0);
    /// assert_eq!(product::<f64>(&[]), 1.0);
    /// ```
    fn one() -> Self;
    /// The scalar standing for a real constant.
    ///
    /// ```
    /// use denoc::{symbolic::Poly, Scalar};
    /// assert_eq!(f64::from_f64(9.81), 9.81);
    /// // a constant polynomial; a short decimal is held as an exact rational
    /// let g = Poly::from_f64(9.81);
    /// assert!(g.is_constant() && g.is_exact());
    /// assert_eq!(g.eval(&|_| 0.0), 9.81);
    /// ```
    fn from_f64(x: f64) -> Self;
}

impl Scalar for f64 {
    #[inline(always)]
    fn zero() -> Self {
        0.0
    }
    #[inline(always)]
    fn one() -> Self {
        1.0
    }
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        x
    }
}

/// Cosine and sine of an angle, exact at multiples of 90°.
///
/// `f64::sin_cos(PI / 2)` gives a cosine of 6e-17, which would make a GIM element that the
/// mathematics says is zero come out as 1e-17. Angles within 1e-12 rad of a multiple of π/2
/// therefore snap to the exact values 0 and ±1.
///
/// ```
/// let (c, s) = denoc::scalar::exact_cos_sin(std::f64::consts::FRAC_PI_2);
/// assert_eq!((c, s), (0.0, 1.0));
/// ```
pub fn exact_cos_sin(angle: f64) -> (f64, f64) {
    let quarter = angle / std::f64::consts::FRAC_PI_2;
    let k = quarter.round();
    if (angle - k * std::f64::consts::FRAC_PI_2).abs() < 1e-12 {
        match (k as i64).rem_euclid(4) {
            0 => (1.0, 0.0),
            1 => (0.0, 1.0),
            2 => (-1.0, 0.0),
            _ => (0.0, -1.0),
        }
    } else {
        (angle.cos(), angle.sin())
    }
}

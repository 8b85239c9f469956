//! Forward-mode dual numbers with several tangent directions at once.

use super::Scalar;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A dual number x = a + Σ_k b_k ε_k with ε_k ε_l = 0: a value and the derivatives of that
/// value along N directions at once (forward-mode automatic differentiation).
///
/// ```text
/// (a + b·ε) + (c + d·ε) = (a + c) + (b + d)·ε
/// (a + b·ε) · (c + d·ε) = a c + (a d + c b)·ε        (the product rule)
/// ```
///
/// A kernel generic over [`Scalar`] run on `Dual<N>` returns its result together with the
/// directional derivatives of the result along the N seeded directions. Values and tangents
/// are plain arrays: no allocation, and `Dual<N>` is `Copy`. The tangent unit is the unit of
/// the value divided by the unit of the seeded variable.
///
/// ```
/// use denoc::scalar::Dual;
/// // f(x, y) = x² y at (3, 2): value 18, ∂f/∂x = 2xy = 12, ∂f/∂y = x² = 9
/// let x = Dual::<2>::variable(3.0, 0);
/// let y = Dual::<2>::variable(2.0, 1);
/// let f = x * x * y;
/// assert_eq!(f.value(), 18.0);
/// assert_eq!(f.tangent(), &[12.0, 9.0]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value a.
    pub re: f64,
    /// The tangents b_k: the derivatives of the value along the N seeded directions.
    pub eps: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// The dual a + Σ b_k ε_k.
    ///
    /// ```
    /// let d = denoc::scalar::Dual::new(1.5, [1.0, -2.0]);
    /// assert_eq!((d.value(), d.tangent()[1]), (1.5, -2.0));
    /// ```
    #[inline(always)]
    pub const fn new(re: f64, eps: [f64; N]) -> Self {
        Dual { re, eps }
    }
    /// A constant: zero tangent in every direction.
    ///
    /// ```
    /// let c = denoc::scalar::Dual::<3>::constant(9.81);
    /// assert_eq!(c.tangent(), &[0.0; 3]);
    /// ```
    #[inline(always)]
    pub const fn constant(re: f64) -> Self {
        Dual { re, eps: [0.0; N] }
    }
    /// The independent variable of direction `k`: value `re`, tangent e_k (1 in slot `k`).
    ///
    /// # Panics
    /// When `k >= N`.
    ///
    /// ```
    /// let x = denoc::scalar::Dual::<4>::variable(0.5, 2);
    /// assert_eq!(x.tangent(), &[0.0, 0.0, 1.0, 0.0]);
    /// ```
    #[inline]
    pub fn variable(re: f64, k: usize) -> Self {
        let mut eps = [0.0; N];
        eps[k] = 1.0;
        Dual { re, eps }
    }
    /// cos and sin of an angle θ as duals, θ the variable of direction `k` (`None`: a
    /// constant angle): tangents −sin θ and cos θ in slot `k`. The values come from
    /// [`super::exact_cos_sin`] (exact at multiples of 90°).
    ///
    /// # Panics
    /// When `k >= N`.
    ///
    /// ```
    /// let (c, s) = denoc::scalar::Dual::<2>::cos_sin(std::f64::consts::FRAC_PI_2, Some(1));
    /// assert_eq!((c.value(), s.value()), (0.0, 1.0));
    /// assert_eq!((c.tangent(), s.tangent()), (&[0.0, -1.0], &[0.0, 0.0]));
    /// ```
    #[inline]
    pub fn cos_sin(angle: f64, k: Option<usize>) -> (Self, Self) {
        let (c, s) = super::exact_cos_sin(angle);
        let (mut cos, mut sin) = (Self::constant(c), Self::constant(s));
        if let Some(k) = k {
            cos.eps[k] = -s;
            sin.eps[k] = c;
        }
        (cos, sin)
    }
    /// The value a.
    ///
    /// ```
    /// assert_eq!(denoc::scalar::Dual::<1>::constant(2.0).value(), 2.0);
    /// ```
    #[inline(always)]
    pub fn value(&self) -> f64 {
        self.re
    }
    /// The tangents b_1..b_N.
    ///
    /// ```
    /// let x = denoc::scalar::Dual::<2>::variable(2.0, 0);
    /// assert_eq!((x * x).tangent(), &[4.0, 0.0]);
    /// ```
    #[inline(always)]
    pub fn tangent(&self) -> &[f64; N] {
        &self.eps
    }
}

impl<const N: usize> Default for Dual<N> {
    fn default() -> Self {
        Self::constant(0.0)
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, rhs: Self) -> Self {
        self += rhs;
        self
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(mut self, rhs: Self) -> Self {
        self -= rhs;
        self
    }
}

impl<const N: usize> AddAssign for Dual<N> {
    #[inline(always)]
    fn add_assign(&mut self, rhs: Self) {
        self.re += rhs.re;
        for (a, b) in self.eps.iter_mut().zip(rhs.eps) {
            *a += b;
        }
    }
}

impl<const N: usize> SubAssign for Dual<N> {
    #[inline(always)]
    fn sub_assign(&mut self, rhs: Self) {
        self.re -= rhs.re;
        for (a, b) in self.eps.iter_mut().zip(rhs.eps) {
            *a -= b;
        }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, rhs: Self) -> Self {
        let mut eps = [0.0; N];
        for k in 0..N {
            eps[k] = self.re * rhs.eps[k] + rhs.re * self.eps[k];
        }
        Dual { re: self.re * rhs.re, eps }
    }
}

impl<const N: usize> MulAssign for Dual<N> {
    #[inline(always)]
    fn mul_assign(&mut self, rhs: Self) {
        *self = *self * rhs;
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(mut self, rhs: f64) -> Self {
        self.re *= rhs;
        for a in self.eps.iter_mut() {
            *a *= rhs;
        }
        self
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(mut self) -> Self {
        self.re = -self.re;
        for a in self.eps.iter_mut() {
            *a = -*a;
        }
        self
    }
}

impl<const N: usize> From<f64> for Dual<N> {
    fn from(re: f64) -> Self {
        Self::constant(re)
    }
}

/// ```
/// use denoc::{scalar::Dual, Scalar};
/// fn cube<S: Scalar>(x: S) -> S { x.clone() * x.clone() * x }
/// // d(x³)/dx = 3x² = 12 at x = 2
/// assert_eq!(cube(Dual::<1>::variable(2.0, 0)), Dual::new(8.0, [12.0]));
/// assert_eq!(Dual::<1>::one() - Dual::from_f64(0.25), Dual::constant(0.75));
/// assert_eq!(Dual::<1>::zero(), Dual::constant(0.0));
/// ```
impl<const N: usize> Scalar for Dual<N> {
    #[inline(always)]
    fn zero() -> Self {
        Self::constant(0.0)
    }
    #[inline(always)]
    fn one() -> Self {
        Self::constant(1.0)
    }
    #[inline(always)]
    fn from_f64(x: f64) -> Self {
        Self::constant(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_product_rule_in_each_direction() {
        let x = Dual::<3>::variable(1.5, 0);
        let y = Dual::<3>::variable(-2.0, 2);
        let f = (x * y - x) * x + Dual::from_f64(4.0);
        // f = x² y − x² + 4: ∂x = 2xy − 2x, ∂y = x²
        assert_eq!(f.re, 1.5 * 1.5 * -2.0 - 1.5 * 1.5 + 4.0);
        assert_eq!(f.eps, [2.0 * 1.5 * -2.0 - 3.0, 0.0, 2.25]);
        let mut g = f;
        g -= f;
        assert_eq!(g, Dual::zero());
        assert_eq!(-x * 2.0, Dual::new(-3.0, [-2.0, 0.0, 0.0]));
    }

    #[test]
    fn dual_cos_sin_stays_on_the_unit_circle() {
        let (c, s) = Dual::<2>::cos_sin(0.7, Some(0));
        let one = c * c + s * s;
        assert!((one.re - 1.0).abs() < 1e-15 && one.eps.iter().all(|e| e.abs() < 1e-15));
    }
}

//! Exact rationals and the coefficient type of [`super::Poly`].
//!
//! A coefficient is either an exact rational with `i128` numerator and denominator, or an
//! `f64` ("inexact"). Exact arithmetic is checked: when a numerator or denominator would
//! overflow `i128`, the result falls back to `f64` and is inexact from then on. An inexact
//! coefficient "taints" every term it enters: exact ⊕ inexact is inexact.
//!
//! Every inexact coefficient carries, beside its value, a *magnitude*: the sum of the
//! absolute values of everything that was added to form it (products multiply
//! magnitudes). A sum whose value is at most [`INEXACT_RELATIVE_TOLERANCE`] times its
//! magnitude is taken to be zero — the rounding residue of a cancellation such as
//! `r₁₁² + r₁₂² + r₁₃² − 1` for the entries of a rotation matrix given in floating point.

use std::fmt;

/// Relative tolerance of the zero test on inexact coefficients: a sum of inexact terms is
/// zero when `|value| ≤ INEXACT_RELATIVE_TOLERANCE · magnitude`, the magnitude being the
/// sum of the absolute values of its contributions. 1e-12 leaves room for the rounding
/// error of some 10⁴ floating-point operations (unit round-off 1.1e-16).
///
/// The bundled Fig. 3 arm is exact (short decimals, right angles), so its zero tests are
/// exact; the Panda's URDF places joints at ±30° and its hand at −45°, whose cosines are
/// inexact in floating point, so zero tests on its symbolic GIM go through this tolerance:
///
/// ```
/// use denoc::{dynamics::{self, Workspace}, spatial::JointPosition, model, symbolic::{Atom, Poly}, Scalar};
/// let symbolic_gim = |name: &str, dof: usize, i: usize, j: usize| {
///     let robot = model::bundled(name).unwrap().map(|x| Poly::from_f64(*x));
///     let q: Vec<_> = (0..dof)
///         .map(|k| JointPosition::Angle { cos: Poly::atom(Atom::Cos(k)), sin: Poly::atom(Atom::Sin(k)) })
///         .collect();
///     dynamics::gim_from_positions(&robot, &mut Workspace::new(&robot), &q).unwrap().at(i, j).clone()
/// };
/// assert!(symbolic_gim("saha2006-fig3", 3, 2, 2).is_exact());
/// assert!(!symbolic_gim("panda", 7, 6, 6).is_exact());
/// // cos² + sin² − 1 of the Panda's 30° is zero within the tolerance
/// let (c, s) = (Poly::from_f64(30f64.to_radians().cos()), Poly::from_f64(30f64.to_radians().sin()));
/// assert!((&c * &c + &s * &s - Poly::one()).is_zero());
/// ```
pub const INEXACT_RELATIVE_TOLERANCE: f64 = 1e-12;

/// An exact rational number `num / den` in lowest terms, `den > 0`, in `i128`.
///
/// ```
/// use denoc::symbolic::Rational;
/// let r = Rational::new(6, -4).unwrap();
/// assert_eq!((r.num(), r.den()), (-3, 2));
/// assert_eq!(r.to_string(), "-1.5");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den` reduced to lowest terms; `None` when `den` is 0 (or the reduction would
    /// overflow, which only `i128::MIN` can cause).
    ///
    /// ```
    /// assert!(denoc::symbolic::Rational::new(1, 0).is_none());
    /// ```
    pub fn new(num: i128, den: i128) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num.unsigned_abs(), den.unsigned_abs());
        let (mut n, mut d) = (num / g as i128, den / g as i128);
        if d < 0 {
            n = n.checked_neg()?;
            d = d.checked_neg()?;
        }
        Some(Rational { num: n, den: d })
    }
    /// The integer `n`.
    ///
    /// ```
    /// assert_eq!(denoc::symbolic::Rational::integer(7).den(), 1);
    /// ```
    pub const fn integer(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }
    /// Numerator (sign carrier).
    pub fn num(&self) -> i128 {
        self.num
    }
    /// Denominator (positive).
    pub fn den(&self) -> i128 {
        self.den
    }
    /// Whether this is 0.
    pub fn is_zero(&self) -> bool {
        self.num == 0
    }
    /// Nearest `f64` (correctly rounded when numerator and denominator are below 2⁵³).
    ///
    /// ```
    /// assert_eq!(denoc::symbolic::Rational::new(1, 4).unwrap().to_f64(), 0.25);
    /// ```
    pub fn to_f64(&self) -> f64 {
        self.num as f64 / self.den as f64
    }
    /// `self + o`, `None` on `i128` overflow.
    ///
    /// ```
    /// use denoc::symbolic::Rational;
    /// let s = Rational::new(1, 10).unwrap().checked_add(&Rational::new(2, 10).unwrap()).unwrap();
    /// assert_eq!(s, Rational::new(3, 10).unwrap());
    /// ```
    pub fn checked_add(&self, o: &Rational) -> Option<Rational> {
        if self.den == o.den {
            let n = self.num.checked_add(o.num)?;
            if self.den == 1 {
                return Some(Rational { num: n, den: 1 });
            }
            return Rational::new(n, self.den);
        }
        let g = gcd(self.den as u128, o.den as u128) as i128;
        let (da, db) = (self.den / g, o.den / g);
        let n = self.num.checked_mul(db)?.checked_add(o.num.checked_mul(da)?)?;
        // gcd(n, den) divides g·(...) only through g: reduce by gcd(n, g) first.
        let g2 = gcd(n.unsigned_abs(), g as u128) as i128;
        let d = (self.den / g2).checked_mul(db)?;
        Some(Rational { num: n / g2, den: d })
    }
    /// `self · o`, `None` on `i128` overflow.
    ///
    /// ```
    /// use denoc::symbolic::Rational;
    /// let p = Rational::new(2, 3).unwrap().checked_mul(&Rational::new(9, 4).unwrap()).unwrap();
    /// assert_eq!(p, Rational::new(3, 2).unwrap());
    /// ```
    pub fn checked_mul(&self, o: &Rational) -> Option<Rational> {
        if self.den == 1 && o.den == 1 {
            return Some(Rational { num: self.num.checked_mul(o.num)?, den: 1 });
        }
        let g1 = gcd(self.num.unsigned_abs(), o.den as u128) as i128;
        let g2 = gcd(o.num.unsigned_abs(), self.den as u128) as i128;
        let num = (self.num / g1).checked_mul(o.num / g2)?;
        let den = (self.den / g2).checked_mul(o.den / g1)?;
        Some(Rational { num, den })
    }
    /// `−self`, `None` on overflow.
    pub fn checked_neg(&self) -> Option<Rational> {
        Some(Rational { num: self.num.checked_neg()?, den: self.den })
    }
    /// The exact value of a "short decimal" `f64`: one whose shortest round-trip decimal
    /// representation (what `format!("{x:?}")` prints) has at most `max_digits`
    /// significant digits and whose value fits `i128`. `None` otherwise (and for NaN and
    /// infinities).
    ///
    /// ```
    /// use denoc::symbolic::Rational;
    /// assert_eq!(Rational::from_short_decimal(0.4318, 15), Rational::new(4318, 10000));
    /// assert_eq!(Rational::from_short_decimal(1e-3, 15), Rational::new(1, 1000));
    /// assert_eq!(Rational::from_short_decimal(0.1 + 0.2, 15), None); // 0.30000000000000004
    /// ```
    pub fn from_short_decimal(x: f64, max_digits: usize) -> Option<Rational> {
        if !x.is_finite() {
            return None;
        }
        let text = format!("{x:?}");
        let (negative, body) = match text.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, text.as_str()),
        };
        let (mantissa, exp) = match body.split_once(['e', 'E']) {
            Some((m, e)) => (m, e.parse::<i32>().ok()?),
            None => (body, 0),
        };
        let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        let mut digits: String = format!("{int_part}{frac_part}");
        let mut exp10 = exp - frac_part.len() as i32;
        // strip leading zeros (not significant) and trailing zeros (into the exponent)
        let trimmed_front = digits.trim_start_matches('0').len();
        digits = digits[digits.len() - trimmed_front..].to_string();
        while digits.ends_with('0') {
            digits.pop();
            exp10 += 1;
        }
        if digits.is_empty() {
            return Some(Rational::ZERO);
        }
        if digits.len() > max_digits {
            return None;
        }
        let mut num: i128 = digits.parse().ok()?;
        if negative {
            num = -num;
        }
        let pow = 10_i128.checked_pow(exp10.unsigned_abs())?;
        if exp10 >= 0 {
            Some(Rational { num: num.checked_mul(pow)?, den: 1 })
        } else {
            Rational::new(num, pow)
        }
    }
    /// Whether the decimal expansion terminates (denominator of the form 2ᵃ5ᵇ).
    fn is_terminating(&self) -> bool {
        let mut d = self.den;
        while d % 2 == 0 {
            d /= 2;
        }
        while d % 5 == 0 {
            d /= 5;
        }
        d == 1
    }
}

impl fmt::Display for Rational {
    /// Integers as integers, terminating fractions as exact decimals (`0.4318`), others as
    /// `p/q`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            return write!(f, "{}", self.num);
        }
        if !self.is_terminating() {
            return write!(f, "{}/{}", self.num, self.den);
        }
        // num/den = num·k / 10^e with den·k = 10^e, e = max(a, b) for den = 2^a 5^b
        let (mut twos, mut fives, mut d) = (0u32, 0u32, self.den);
        while d % 2 == 0 {
            d /= 2;
            twos += 1;
        }
        while d % 5 == 0 {
            d /= 5;
            fives += 1;
        }
        let e = twos.max(fives);
        let scaled = 10u128.checked_pow(e).and_then(|p| self.num.unsigned_abs().checked_mul(p / self.den as u128));
        let Some(scaled) = scaled else {
            return write!(f, "{}/{}", self.num, self.den);
        };
        let digits = scaled.to_string();
        let e = e as usize;
        let sign = if self.num < 0 { "-" } else { "" };
        if digits.len() > e {
            let (i, frac) = digits.split_at(digits.len() - e);
            write!(f, "{sign}{i}.{frac}")
        } else {
            write!(f, "{sign}0.{}{digits}", "0".repeat(e - digits.len()))
        }
    }
}

/// Greatest common divisor (binary algorithm); `gcd(0, b) = b`, never 0 unless both are.
fn gcd(mut a: u128, mut b: u128) -> u128 {
    if a == 0 {
        return b.max(1);
    }
    if b == 0 {
        return a;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum Repr {
    Exact(Rational),
    Inexact { value: f64, magnitude: f64 },
}

/// The coefficient of one term of a [`super::Poly`]: an exact [`Rational`] or an inexact
/// `f64` (see the module documentation for the taint rule and the zero tolerance).
///
/// ```
/// use denoc::symbolic::Coefficient;
/// let a = Coefficient::from_f64(0.1);
/// assert!(a.is_exact());
/// let b = Coefficient::from_f64(std::f64::consts::PI);
/// assert!(!b.is_exact());
/// assert!(!a.mul(&b).is_exact()); // the inexact factor taints the product
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Coefficient(Repr);

/// Significant decimal digits up to which [`Coefficient::from_f64`] reads an `f64` as the
/// exact decimal it prints as.
pub const SHORT_DECIMAL_DIGITS: usize = 15;

impl Coefficient {
    /// Exact zero.
    pub const ZERO: Coefficient = Coefficient(Repr::Exact(Rational::ZERO));
    /// Exact one.
    pub const ONE: Coefficient = Coefficient(Repr::Exact(Rational::ONE));

    /// An exact coefficient.
    ///
    /// ```
    /// use denoc::symbolic::{Coefficient, Rational};
    /// assert_eq!(Coefficient::exact(Rational::integer(3)).to_f64(), 3.0);
    /// ```
    pub fn exact(r: Rational) -> Coefficient {
        Coefficient(Repr::Exact(r))
    }
    /// An inexact coefficient of value `x` (its magnitude is `|x|`).
    ///
    /// ```
    /// assert!(!denoc::symbolic::Coefficient::inexact(0.5).is_exact());
    /// ```
    pub fn inexact(x: f64) -> Coefficient {
        Coefficient(Repr::Inexact { value: x, magnitude: x.abs() })
    }
    /// `x` as a coefficient: exact when `x` is a short decimal (at most
    /// [`SHORT_DECIMAL_DIGITS`] significant digits in its shortest round-trip form) — so
    /// `0.4318`, `9.81`, `1e-3` are exact, and 0 and ±1 always — inexact otherwise.
    ///
    /// The rule reads digits, not intent: a computed number that happens to print with 15
    /// digits (`0.3_f64.cos()` prints `0.955336489125606`) becomes that exact decimal, and
    /// identities such as `cos² + sin² = 1` then fail by an exact residue of order 1e-16.
    /// Give angles as exact multiples of 90° or keep such numbers inexact
    /// ([`Coefficient::inexact`]) where exact zero tests matter.
    ///
    /// ```
    /// use denoc::symbolic::{Coefficient, Rational};
    /// assert_eq!(Coefficient::from_f64(9.81).rational(), Rational::new(981, 100));
    /// assert_eq!(Coefficient::from_f64(1.0 / 3.0).rational(), None);
    /// ```
    pub fn from_f64(x: f64) -> Coefficient {
        match Rational::from_short_decimal(x, SHORT_DECIMAL_DIGITS) {
            Some(r) => Coefficient(Repr::Exact(r)),
            None => Coefficient::inexact(x),
        }
    }
    /// Whether the coefficient is an exact rational.
    pub fn is_exact(&self) -> bool {
        matches!(self.0, Repr::Exact(_))
    }
    /// The exact value, if exact.
    pub fn rational(&self) -> Option<Rational> {
        match self.0 {
            Repr::Exact(r) => Some(r),
            Repr::Inexact { .. } => None,
        }
    }
    /// The value as `f64`.
    pub fn to_f64(&self) -> f64 {
        match self.0 {
            Repr::Exact(r) => r.to_f64(),
            Repr::Inexact { value, .. } => value,
        }
    }
    /// The magnitude the zero test compares with: `|value|` for an exact coefficient, the
    /// accumulated sum of absolute contributions for an inexact one.
    ///
    /// ```
    /// use denoc::symbolic::Coefficient;
    /// let s = Coefficient::inexact(0.7).add(&Coefficient::inexact(-0.5));
    /// assert!((s.magnitude() - 1.2).abs() < 1e-15);
    /// ```
    pub fn magnitude(&self) -> f64 {
        match self.0 {
            Repr::Exact(r) => r.to_f64().abs(),
            Repr::Inexact { magnitude, .. } => magnitude,
        }
    }
    /// Whether the coefficient is zero: exactly for exact ones; for inexact ones when
    /// `|value| ≤ INEXACT_RELATIVE_TOLERANCE · magnitude`.
    ///
    /// ```
    /// use denoc::symbolic::Coefficient;
    /// let pi = Coefficient::inexact(std::f64::consts::PI);
    /// let d = pi.add(&Coefficient::inexact(-std::f64::consts::PI * (1.0 + 1e-15)));
    /// assert!(d.is_zero());
    /// ```
    pub fn is_zero(&self) -> bool {
        match self.0 {
            Repr::Exact(r) => r.is_zero(),
            Repr::Inexact { value, magnitude } => value == 0.0 || value.abs() <= INEXACT_RELATIVE_TOLERANCE * magnitude,
        }
    }
    /// Whether the coefficient is exactly one.
    pub fn is_one(&self) -> bool {
        matches!(self.0, Repr::Exact(r) if r == Rational::ONE)
    }
    /// Whether the value is negative.
    pub fn is_negative(&self) -> bool {
        self.to_f64() < 0.0
    }
    /// Sum; exact when both are and no overflow occurs.
    ///
    /// ```
    /// use denoc::symbolic::Coefficient;
    /// let s = Coefficient::from_f64(0.1).add(&Coefficient::from_f64(0.2));
    /// assert!(s.is_exact() && s.same_value(&Coefficient::from_f64(0.3)));
    /// ```
    pub fn add(&self, o: &Coefficient) -> Coefficient {
        match (self.0, o.0) {
            (Repr::Exact(a), Repr::Exact(b)) => match a.checked_add(&b) {
                Some(r) => Coefficient(Repr::Exact(r)),
                None => Coefficient(Repr::Inexact {
                    value: a.to_f64() + b.to_f64(),
                    magnitude: a.to_f64().abs() + b.to_f64().abs(),
                }),
            },
            _ => Coefficient(Repr::Inexact {
                value: self.to_f64() + o.to_f64(),
                magnitude: self.magnitude() + o.magnitude(),
            }),
        }
    }
    /// Product; exact when both are and no overflow occurs.
    ///
    /// ```
    /// use denoc::symbolic::Coefficient;
    /// let p = Coefficient::from_f64(0.5).mul(&Coefficient::from_f64(0.4318));
    /// assert_eq!(p.to_string(), "0.2159");
    /// ```
    pub fn mul(&self, o: &Coefficient) -> Coefficient {
        match (self.0, o.0) {
            (Repr::Exact(a), Repr::Exact(b)) => match a.checked_mul(&b) {
                Some(r) => Coefficient(Repr::Exact(r)),
                None => Coefficient::inexact(a.to_f64() * b.to_f64()),
            },
            (Repr::Exact(a), _) | (_, Repr::Exact(a)) if a.is_zero() => Coefficient::ZERO,
            _ => Coefficient(Repr::Inexact {
                value: self.to_f64() * o.to_f64(),
                magnitude: self.magnitude() * o.magnitude(),
            }),
        }
    }
    /// Negation.
    ///
    /// ```
    /// assert_eq!(denoc::symbolic::Coefficient::ONE.neg().to_f64(), -1.0);
    /// ```
    pub fn neg(&self) -> Coefficient {
        match self.0 {
            Repr::Exact(r) => match r.checked_neg() {
                Some(n) => Coefficient(Repr::Exact(n)),
                None => Coefficient::inexact(-r.to_f64()),
            },
            Repr::Inexact { value, magnitude } => Coefficient(Repr::Inexact { value: -value, magnitude }),
        }
    }
    /// Whether two coefficients are the same number: equal rationals, or equal `f64`
    /// values when either is inexact (no tolerance).
    pub fn same_value(&self, o: &Coefficient) -> bool {
        match (self.0, o.0) {
            (Repr::Exact(a), Repr::Exact(b)) => a == b,
            _ => self.to_f64() == o.to_f64(),
        }
    }
}

impl PartialEq for Coefficient {
    /// Structural equality: both exact and equal, or both inexact with equal values.
    fn eq(&self, o: &Coefficient) -> bool {
        match (self.0, o.0) {
            (Repr::Exact(a), Repr::Exact(b)) => a == b,
            (Repr::Inexact { value: a, .. }, Repr::Inexact { value: b, .. }) => a == b,
            _ => false,
        }
    }
}

impl fmt::Display for Coefficient {
    /// Exact: as [`Rational`]; inexact: the shortest round-trip `f64`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Repr::Exact(r) => write!(f, "{r}"),
            Repr::Inexact { value, .. } => write!(f, "{value}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_decimals_are_exact() {
        for (x, n, d) in [(0.4318, 4318, 10000), (9.81, 981, 100), (17.4, 174, 10), (0.5, 1, 2), (-2.0, -2, 1)] {
            assert_eq!(Rational::from_short_decimal(x, 15), Rational::new(n, d), "{x}");
        }
        assert_eq!(Rational::from_short_decimal(1e20, 15), Some(Rational::integer(100_000_000_000_000_000_000)));
        assert_eq!(Rational::from_short_decimal(0.0, 15), Some(Rational::ZERO));
        assert_eq!(Rational::from_short_decimal(-0.0, 15), Some(Rational::ZERO));
        assert_eq!(Rational::from_short_decimal(1e300, 15), None);
        assert_eq!(Rational::from_short_decimal(f64::NAN, 15), None);
        assert_eq!(Rational::from_short_decimal(std::f64::consts::E, 15), None);
    }

    #[test]
    fn display_of_rationals() {
        let show = |n, d| Rational::new(n, d).unwrap().to_string();
        assert_eq!(show(4318, 10000), "0.4318");
        assert_eq!(show(-1, 8), "-0.125");
        assert_eq!(show(1, 3), "1/3");
        assert_eq!(show(-7, 1), "-7");
        assert_eq!(show(3, 1000), "0.003");
    }

    #[test]
    fn overflow_falls_back_to_inexact() {
        let big = Coefficient::exact(Rational::integer(i128::MAX / 2));
        let s = big.add(&big).add(&big);
        assert!(!s.is_exact());
        assert!((s.to_f64() / (1.5 * i128::MAX as f64) - 1.0).abs() < 1e-12);
        let p = big.mul(&big);
        assert!(!p.is_exact());
    }

    #[test]
    fn gcd_cases() {
        assert_eq!(gcd(12, 18), 6);
        assert_eq!(gcd(0, 5), 5);
        assert_eq!(gcd(7, 0), 7);
        assert_eq!(gcd(1 << 100, 1 << 60), 1 << 60);
    }
}

//! The canonical sparse polynomial over atoms and its ring operations.

use super::atom::Atom;
use super::coefficient::{Coefficient, Rational};
use crate::{Error, Result, Scalar};
use std::collections::BTreeSet;
use std::fmt;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use std::sync::Arc;

mod monomial;
mod queries;
pub use monomial::{Monomial, Term};
pub use queries::LinearForm;

/// One factor `atom^exponent`, packed as `code << 32 | exponent` so that sorting packed
/// factors sorts by atom.
type Factor = u64;

#[inline(always)]
fn pack(code: u32, exponent: u32) -> Factor {
    (code as u64) << 32 | exponent as u64
}
#[inline(always)]
fn code_of(f: Factor) -> u32 {
    (f >> 32) as u32
}
#[inline(always)]
fn exponent_of(f: Factor) -> u32 {
    f as u32
}
/// Whether a packed factor is `S_i` (codes of joint atoms are `2³¹ + 4i + kind`, kind 1 = S).
#[inline(always)]
fn is_sin(code: u32) -> bool {
    code >= 1 << 31 && code % 4 == 1
}

#[derive(Clone, Debug)]
struct TermRecord {
    start: usize,
    len: u32,
    coef: Coefficient,
}

/// The terms of a nonzero polynomial: monomials in increasing order, factors of all
/// monomials in one buffer.
#[derive(Debug, Default)]
struct Terms {
    factors: Vec<Factor>,
    terms: Vec<TermRecord>,
}

impl Terms {
    #[inline(always)]
    fn mono(&self, t: &TermRecord) -> &[Factor] {
        &self.factors[t.start..t.start + t.len as usize]
    }
}

/// A polynomial in [`Atom`]s with exact rational (or, when an input was inexact, `f64`)
/// coefficients, kept in canonical form:
///
/// * terms sorted by monomial (atoms in [`Atom`] order inside a monomial), no two terms
///   with the same monomial, no zero coefficient;
/// * `S_i² → 1 − C_i²` applied, so every power of `S_i` is 0 or 1.
///
/// On the joint torus (`C_i² + S_i² = 1`) two polynomials are the same function exactly
/// when their canonical forms are identical, so [`Poly::is_zero`] is an exact zero test
/// (for exact coefficients; inexact ones are zero within [`super::INEXACT_RELATIVE_TOLERANCE`]
/// of their magnitude — see [`Coefficient`]).
///
/// Cloning is cheap (a reference-count increment): the terms are shared, immutable.
///
/// Products panic if an exponent exceeds `u32::MAX` (a power above 4 294 967 295, far
/// beyond any dynamics expression), and atoms if an index exceeds
/// [`super::MAX_ATOM_INDEX`].
///
/// ```
/// use denoc::{symbolic::{Atom, Poly}, Scalar};
/// let (c1, s1) = (Poly::atom(Atom::Cos(0)), Poly::atom(Atom::Sin(0)));
/// // S1² = 1 − C1² is built in
/// assert!((s1.clone() * s1 - (Poly::one() - c1.clone() * c1)).is_zero());
/// // short decimals are exact: 0.1 + 0.2 is 0.3
/// assert_eq!(Poly::from_f64(0.1) + Poly::from_f64(0.2), Poly::from_f64(0.3));
/// ```
#[derive(Clone, Default)]
pub struct Poly {
    data: Option<Arc<Terms>>,
}

fn degree_in(factors: &[Factor], code: u32) -> u32 {
    match factors.binary_search_by_key(&code, |&f| code_of(f)) {
        Ok(i) => exponent_of(factors[i]),
        Err(_) => 0,
    }
}

fn checked_exponent(a: u32, b: u32) -> u32 {
    a.checked_add(b).expect("symbolic exponent overflow (a power above 4294967295)")
}

/// Collects terms in any order, then sorts and combines them into a canonical polynomial.
struct Builder {
    factors: Vec<Factor>,
    terms: Vec<TermRecord>,
}

impl Builder {
    fn with_capacity(terms: usize, factors: usize) -> Builder {
        Builder { factors: Vec::with_capacity(factors), terms: Vec::with_capacity(terms) }
    }
    /// Append a canonical monomial with its coefficient.
    #[inline]
    fn push(&mut self, mono: &[Factor], coef: Coefficient) {
        let start = self.factors.len();
        self.factors.extend_from_slice(mono);
        self.terms.push(TermRecord { start, len: mono.len() as u32, coef });
    }
    /// Append `coef · mono` where `mono` (sorted) may hold `S_i²` factors (a product of two
    /// canonical monomials holds no higher power): each `S_i²` becomes `1 − C_i²`, so
    /// `k` such factors give `2ᵏ` terms.
    fn push_product(&mut self, mono: &[Factor], coef: Coefficient) {
        let squares = mono.iter().filter(|&&f| exponent_of(f) >= 2 && is_sin(code_of(f))).count();
        if squares == 0 {
            self.push(mono, coef);
            return;
        }
        for mask in 0u64..(1u64 << squares) {
            let start = self.factors.len();
            let mut bit = 0;
            let mut negative = false;
            for &f in mono {
                let code = code_of(f);
                if exponent_of(f) >= 2 && is_sin(code) {
                    debug_assert_eq!(exponent_of(f), 2, "canonical inputs hold S_i at most once");
                    let with_c2 = mask >> bit & 1 == 1;
                    bit += 1;
                    if with_c2 {
                        negative = !negative;
                        // C_i's code is S_i's minus one: it can only be the factor just pushed
                        let own = self.factors.len() > start;
                        match self.factors.last_mut() {
                            Some(last) if own && code_of(*last) == code - 1 => {
                                *last = pack(code - 1, checked_exponent(exponent_of(*last), 2));
                            }
                            _ => self.factors.push(pack(code - 1, 2)),
                        }
                    }
                } else {
                    self.factors.push(f);
                }
            }
            let len = (self.factors.len() - start) as u32;
            self.terms.push(TermRecord { start, len, coef: if negative { coef.neg() } else { coef } });
        }
    }
    /// Sort, combine equal monomials, drop zero coefficients.
    fn finish(mut self) -> Poly {
        let factors = &self.factors;
        let mono = |t: &TermRecord| &factors[t.start..t.start + t.len as usize];
        self.terms.sort_unstable_by(|a, b| mono(a).cmp(mono(b)));
        let mut out = Terms { factors: Vec::with_capacity(factors.len()), terms: Vec::with_capacity(self.terms.len()) };
        let mut i = 0;
        while i < self.terms.len() {
            let m = mono(&self.terms[i]);
            let mut coef = self.terms[i].coef;
            let mut j = i + 1;
            while j < self.terms.len() && mono(&self.terms[j]) == m {
                coef = coef.add(&self.terms[j].coef);
                j += 1;
            }
            if !coef.is_zero() {
                let start = out.factors.len();
                out.factors.extend_from_slice(m);
                out.terms.push(TermRecord { start, len: m.len() as u32, coef });
            }
            i = j;
        }
        Poly::from_terms(out)
    }
}

/// Collects `(monomial, coefficient)` terms without a copy of each monomial, then sums them
/// like [`Poly::sum_of_terms`] (same order of the additions, so the same result also for
/// inexact coefficients). The monomials must hold no `S_i²` (the multiple-angle form's
/// parameter monomials hold no `S_i` at all).
#[derive(Default)]
pub(crate) struct TermCollector(Option<Builder>);

impl TermCollector {
    /// Append `coef · mono`.
    pub(crate) fn push(&mut self, mono: &Monomial, coef: Coefficient) {
        debug_assert!(mono.factors.iter().all(|&f| exponent_of(f) < 2 || !is_sin(code_of(f))));
        self.0.get_or_insert_with(|| Builder::with_capacity(0, 0)).push(&mono.factors, coef);
    }
    /// The sum of the terms pushed.
    pub(crate) fn finish(self) -> Poly {
        self.0.map(Builder::finish).unwrap_or_default()
    }
}

impl Poly {
    fn from_terms(t: Terms) -> Poly {
        if t.terms.is_empty() {
            Poly { data: None }
        } else {
            Poly { data: Some(Arc::new(t)) }
        }
    }
    fn records(&self) -> &[TermRecord] {
        match &self.data {
            Some(d) => &d.terms,
            None => &[],
        }
    }

    /// The polynomial made of one atom.
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// assert_eq!(Poly::atom(Atom::Param(0)).atoms().into_iter().collect::<Vec<_>>(), [Atom::Param(0)]);
    /// ```
    pub fn atom(atom: Atom) -> Poly {
        Poly::monomial(&Monomial::new(&[(atom, 1)]), Coefficient::ONE)
    }
    /// The constant `c`.
    ///
    /// ```
    /// use denoc::symbolic::{Coefficient, Poly};
    /// assert!(Poly::from_coefficient(Coefficient::ZERO).is_zero());
    /// ```
    pub fn from_coefficient(c: Coefficient) -> Poly {
        Poly::monomial(&Monomial::one(), c)
    }
    /// The exact constant `num / den` (`None` when `den` is 0).
    ///
    /// ```
    /// use denoc::{symbolic::Poly, Scalar};
    /// assert_eq!(Poly::rational(1, 2).unwrap(), Poly::from_f64(0.5));
    /// ```
    pub fn rational(num: i128, den: i128) -> Option<Poly> {
        Rational::new(num, den).map(|r| Poly::from_coefficient(Coefficient::exact(r)))
    }
    /// `coef · mono`, brought to canonical form (powers of `S_i` above 1 are reduced).
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Coefficient, Monomial, Poly};
    /// let s3 = Poly::monomial(&Monomial::new(&[(Atom::Sin(0), 3)]), Coefficient::ONE);
    /// assert_eq!(s3.degree(Atom::Sin(0)), 1); // S³ = S − S C²
    /// assert_eq!(s3.len(), 2);
    /// ```
    pub fn monomial(mono: &Monomial, coef: Coefficient) -> Poly {
        if coef.is_zero() {
            return Poly::default();
        }
        if mono.factors.iter().all(|&f| exponent_of(f) < 2 || !is_sin(code_of(f))) {
            let mut b = Builder::with_capacity(1, mono.factors.len());
            b.push(&mono.factors, coef);
            return Poly::from_terms(Terms { factors: b.factors, terms: b.terms });
        }
        // reduce S_i^e by repeated canonical multiplication
        let mut p = Poly::from_coefficient(coef);
        for (atom, e) in mono.factors() {
            p *= Poly::atom(atom).pow(e);
        }
        p
    }
    /// `Σ coef · mono` over `terms` (any order, repeats allowed), in canonical form: one
    /// sort for the whole sum rather than one merge per term.
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Coefficient, Monomial, Poly};
    /// let c = Monomial::new(&[(Atom::Cos(0), 1)]);
    /// let p = Poly::sum_of_terms([(c.clone(), Coefficient::ONE), (Monomial::one(), Coefficient::ONE), (c, Coefficient::ONE)]);
    /// assert_eq!(p.to_string(), "1 + 2*C1");
    /// ```
    pub fn sum_of_terms(terms: impl IntoIterator<Item = (Monomial, Coefficient)>) -> Poly {
        let mut b = Builder::with_capacity(0, 0);
        let mut reduced = Poly::default();
        for (mono, coef) in terms {
            if mono.factors.iter().all(|&f| exponent_of(f) < 2 || !is_sin(code_of(f))) {
                b.push(&mono.factors, coef);
            } else {
                reduced += Poly::monomial(&mono, coef);
            }
        }
        b.finish() + reduced
    }
    /// `self^e` by repeated squaring (`self^0 = 1`).
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let x = Poly::atom(Atom::Param(0)) + Poly::one();
    /// assert_eq!(x.pow(3).len(), 4); // P1³ + 3P1² + 3P1 + 1
    /// ```
    pub fn pow(&self, mut e: u32) -> Poly {
        let mut result = Poly::one();
        let mut base = self.clone();
        while e > 0 {
            if e & 1 == 1 {
                result = &result * &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        result
    }
    /// Number of terms.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// assert_eq!((Poly::atom(Atom::Cos(0)) + Poly::one()).len(), 2);
    /// assert_eq!(Poly::zero().len(), 0);
    /// ```
    pub fn len(&self) -> usize {
        self.records().len()
    }
    /// Whether the polynomial is zero (no terms). Exact for exact coefficients.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let c = Poly::atom(Atom::Cos(0));
    /// assert!((&c * &c + Poly::atom(Atom::Sin(0)).pow(2) - Poly::one()).is_zero());
    /// ```
    pub fn is_zero(&self) -> bool {
        self.data.is_none()
    }
    /// Whether there are no terms (the same as [`Poly::is_zero`]).
    pub fn is_empty(&self) -> bool {
        self.is_zero()
    }
    /// The terms in canonical order.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let p = Poly::atom(Atom::Cos(0)) + Poly::from_f64(3.0);
    /// let degrees: Vec<u32> = p.terms().map(|t| t.degree(Atom::Cos(0))).collect();
    /// assert_eq!(degrees, [0, 1]); // the constant sorts first
    /// ```
    pub fn terms(&self) -> impl Iterator<Item = Term<'_>> + '_ {
        self.data.iter().flat_map(|d| d.terms.iter().map(move |t| Term { factors: d.mono(t), coef: &t.coef }))
    }
    fn add_impl(&self, o: &Poly, negate: bool) -> Poly {
        let (Some(a), Some(b)) = (&self.data, &o.data) else {
            return match (&self.data, negate) {
                (Some(_), _) => self.clone(),
                (None, false) => o.clone(),
                (None, true) => -o,
            };
        };
        let mut out = Terms {
            factors: Vec::with_capacity(a.factors.len() + b.factors.len()),
            terms: Vec::with_capacity(a.terms.len() + b.terms.len()),
        };
        let push = |out: &mut Terms, m: &[Factor], coef: Coefficient| {
            let start = out.factors.len();
            out.factors.extend_from_slice(m);
            out.terms.push(TermRecord { start, len: m.len() as u32, coef });
        };
        let sign = |c: &Coefficient| if negate { c.neg() } else { *c };
        let (mut i, mut j) = (0, 0);
        while i < a.terms.len() && j < b.terms.len() {
            let (ta, tb) = (&a.terms[i], &b.terms[j]);
            let (ma, mb) = (a.mono(ta), b.mono(tb));
            match ma.cmp(mb) {
                std::cmp::Ordering::Less => {
                    push(&mut out, ma, ta.coef);
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    push(&mut out, mb, sign(&tb.coef));
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    let c = ta.coef.add(&sign(&tb.coef));
                    if !c.is_zero() {
                        push(&mut out, ma, c);
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        for ta in &a.terms[i..] {
            push(&mut out, a.mono(ta), ta.coef);
        }
        for tb in &b.terms[j..] {
            push(&mut out, b.mono(tb), sign(&tb.coef));
        }
        Poly::from_terms(out)
    }

    fn mul_impl(&self, o: &Poly) -> Poly {
        let (Some(a), Some(b)) = (&self.data, &o.data) else { return Poly::default() };
        if let Some(c) = self.constant() {
            return o.scale(&c);
        }
        if let Some(c) = o.constant() {
            return self.scale(&c);
        }
        let mut builder = Builder::with_capacity(a.terms.len() * b.terms.len(), a.factors.len() * b.terms.len());
        let mut scratch: Vec<Factor> = Vec::with_capacity(16);
        for ta in &a.terms {
            let ma = a.mono(ta);
            for tb in &b.terms {
                merge_monomials(ma, b.mono(tb), &mut scratch);
                builder.push_product(&scratch, ta.coef.mul(&tb.coef));
            }
        }
        builder.finish()
    }
}

/// The product of two sorted monomials into `out` (exponents of shared atoms add).
#[inline]
fn merge_monomials(a: &[Factor], b: &[Factor], out: &mut Vec<Factor>) {
    out.clear();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        let (ca, cb) = (code_of(a[i]), code_of(b[j]));
        if ca < cb {
            out.push(a[i]);
            i += 1;
        } else if cb < ca {
            out.push(b[j]);
            j += 1;
        } else {
            out.push(pack(ca, checked_exponent(exponent_of(a[i]), exponent_of(b[j]))));
            i += 1;
            j += 1;
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
}

impl PartialEq for Poly {
    /// Structural equality of the canonical forms: the same monomials with the same
    /// coefficients (exact ones equal as rationals, inexact ones as `f64`, and an exact
    /// coefficient never equals an inexact one). For a tolerant comparison of inexact
    /// polynomials use `(a - b).is_zero()`.
    fn eq(&self, o: &Poly) -> bool {
        match (&self.data, &o.data) {
            (None, None) => true,
            (Some(a), Some(b)) => {
                a.terms.len() == b.terms.len()
                    && a.terms.iter().zip(&b.terms).all(|(x, y)| x.coef == y.coef && a.mono(x) == b.mono(y))
            }
            _ => false,
        }
    }
}

impl fmt::Debug for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Poly({self})")
    }
}

impl fmt::Display for Poly {
    /// Sum of products with default names (`P1`, `C2`, ...); see [`Poly::to_text`] for named
    /// parameters.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_text(&super::AtomNames::new()))
    }
}

impl Scalar for Poly {
    fn zero() -> Poly {
        Poly::default()
    }
    fn one() -> Poly {
        Poly::from_coefficient(Coefficient::ONE)
    }
    /// Exact when `x` is a short decimal (see [`Coefficient::from_f64`]), inexact otherwise.
    fn from_f64(x: f64) -> Poly {
        Poly::from_coefficient(Coefficient::from_f64(x))
    }
}

macro_rules! binary_ops {
    ($tr:ident, $method:ident, $body:expr) => {
        impl $tr<&Poly> for &Poly {
            type Output = Poly;
            #[inline]
            fn $method(self, o: &Poly) -> Poly {
                $body(self, o)
            }
        }
        impl $tr<Poly> for Poly {
            type Output = Poly;
            #[inline]
            fn $method(self, o: Poly) -> Poly {
                $body(&self, &o)
            }
        }
        impl $tr<&Poly> for Poly {
            type Output = Poly;
            #[inline]
            fn $method(self, o: &Poly) -> Poly {
                $body(&self, o)
            }
        }
        impl $tr<Poly> for &Poly {
            type Output = Poly;
            #[inline]
            fn $method(self, o: Poly) -> Poly {
                $body(self, &o)
            }
        }
    };
}

binary_ops!(Add, add, |a: &Poly, b: &Poly| a.add_impl(b, false));
binary_ops!(Sub, sub, |a: &Poly, b: &Poly| a.add_impl(b, true));
binary_ops!(Mul, mul, |a: &Poly, b: &Poly| a.mul_impl(b));

macro_rules! assign_ops {
    ($tr:ident, $method:ident, $op:tt) => {
        impl $tr<Poly> for Poly {
            #[inline]
            fn $method(&mut self, o: Poly) {
                *self = &*self $op &o;
            }
        }
        impl $tr<&Poly> for Poly {
            #[inline]
            fn $method(&mut self, o: &Poly) {
                *self = &*self $op o;
            }
        }
    };
}

assign_ops!(AddAssign, add_assign, +);
assign_ops!(SubAssign, sub_assign, -);
assign_ops!(MulAssign, mul_assign, *);

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        let Some(d) = &self.data else { return Poly::default() };
        let terms = d.terms.iter().map(|t| TermRecord { start: t.start, len: t.len, coef: t.coef.neg() }).collect();
        Poly::from_terms(Terms { factors: d.factors.clone(), terms })
    }
}

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        -&self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(i: usize) -> Poly {
        Poly::atom(Atom::Cos(i))
    }
    fn s(i: usize) -> Poly {
        Poly::atom(Atom::Sin(i))
    }

    #[test]
    fn sine_squared_rule_keeps_sine_powers_at_most_one() {
        let p = (s(0) * s(1) + c(0)) * (s(0) * s(1) - c(1));
        for t in p.terms() {
            assert!(t.degree(Atom::Sin(0)) <= 1 && t.degree(Atom::Sin(1)) <= 1);
        }
        // (S1 S2)² = (1 − C1²)(1 − C2²)
        let lhs = (s(0) * s(1)).pow(2);
        let one = Poly::one();
        assert_eq!(lhs, (&one - &(c(0) * c(0))) * (&one - &(c(1) * c(1))));
        assert_eq!(lhs.len(), 4);
    }

    #[test]
    fn pythagoras_is_one() {
        let p = c(2) * c(2) + s(2) * s(2);
        assert_eq!(p, Poly::one());
    }

    #[test]
    fn zero_and_constant_fast_paths() {
        let x = c(0) + Poly::from_f64(2.0);
        assert!((x.clone() * Poly::zero()).is_zero());
        assert_eq!(x.clone() * Poly::one(), x);
        assert_eq!(x.clone() + Poly::zero(), x);
        assert_eq!(Poly::zero() - x.clone(), -x.clone());
        assert!((x.clone() - x).is_zero());
    }

    #[test]
    fn monomial_reduces_high_sine_powers() {
        let s5 = Poly::monomial(&Monomial::new(&[(Atom::Sin(0), 5)]), Coefficient::ONE);
        assert_eq!(s5, s(0).pow(5));
        assert!(s5.terms().all(|t| t.degree(Atom::Sin(0)) == 1));
    }

    #[test]
    fn inexact_cancellation_is_zero() {
        let r = [0.36, 0.48, 0.8];
        let rot: Vec<Poly> = r.iter().map(|&x| Poly::from_f64(x * std::f64::consts::SQRT_2)).collect();
        let norm = rot.iter().fold(Poly::zero(), |acc, x| acc + x.clone() * x.clone());
        assert!(!norm.is_exact());
        assert!((norm - Poly::from_f64(2.0)).is_zero());
    }
}

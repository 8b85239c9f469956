//! [`Monomial`] and the borrowed [`Term`] of a [`Poly`].

use super::*;

/// A monomial: a product of atom powers (the empty product is 1).
///
/// ```
/// use denoc::symbolic::{Atom, Monomial};
/// let m = Monomial::new(&[(Atom::Cos(1), 2), (Atom::Param(0), 1), (Atom::Cos(1), 1)]);
/// assert_eq!(m.degree(Atom::Cos(1)), 3);
/// assert_eq!(m.factors().collect::<Vec<_>>(), [(Atom::Param(0), 1), (Atom::Cos(1), 3)]);
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Monomial {
    pub(super) factors: Vec<Factor>,
}

impl Monomial {
    /// The monomial 1.
    ///
    /// ```
    /// assert!(denoc::symbolic::Monomial::one().is_one());
    /// ```
    pub fn one() -> Monomial {
        Monomial::default()
    }
    /// The product of `atom^exponent` over `factors` (any order, repeats multiply, zero
    /// exponents vanish).
    ///
    /// # Panics
    /// When an exponent sum exceeds `u32::MAX`.
    pub fn new(factors: &[(Atom, u32)]) -> Monomial {
        let mut f: Vec<(u32, u32)> = factors.iter().map(|&(a, e)| (a.code(), e)).collect();
        f.sort_unstable();
        let mut out: Vec<Factor> = Vec::with_capacity(f.len());
        for (code, e) in f {
            match out.last_mut() {
                Some(last) if code_of(*last) == code => {
                    *last = pack(code, checked_exponent(exponent_of(*last), e));
                }
                _ => out.push(pack(code, e)),
            }
        }
        out.retain(|&x| exponent_of(x) > 0);
        Monomial { factors: out }
    }
    /// The factors `(atom, exponent)` in atom order.
    pub fn factors(&self) -> impl Iterator<Item = (Atom, u32)> + '_ {
        self.factors.iter().map(|&f| (Atom::from_code(code_of(f)), exponent_of(f)))
    }
    /// The exponent of `atom` (0 when absent).
    pub fn degree(&self, atom: Atom) -> u32 {
        degree_in(&self.factors, atom.code())
    }
    /// Whether this is the monomial 1.
    pub fn is_one(&self) -> bool {
        self.factors.is_empty()
    }
}

/// A term of a polynomial, borrowed: a coefficient times a monomial.
///
/// ```
/// use denoc::{symbolic::{Atom, Poly}, Scalar};
/// let p = Poly::from_f64(2.0) * Poly::atom(Atom::Cos(0));
/// let t = p.terms().next().unwrap();
/// assert_eq!(t.coefficient().to_f64(), 2.0);
/// assert_eq!(t.degree(Atom::Cos(0)), 1);
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Term<'a> {
    pub(super) factors: &'a [Factor],
    pub(super) coef: &'a Coefficient,
}

impl<'a> Term<'a> {
    /// The coefficient.
    pub fn coefficient(&self) -> &'a Coefficient {
        self.coef
    }
    /// The factors `(atom, exponent)` in atom order.
    pub fn factors(&self) -> impl Iterator<Item = (Atom, u32)> + 'a {
        self.factors.iter().map(|&f| (Atom::from_code(code_of(f)), exponent_of(f)))
    }
    /// The exponent of `atom` in this term.
    pub fn degree(&self, atom: Atom) -> u32 {
        degree_in(self.factors, atom.code())
    }
    /// The monomial, owned.
    pub fn monomial(&self) -> Monomial {
        Monomial { factors: self.factors.to_vec() }
    }
    /// Whether the monomial is 1 (a constant term).
    pub fn is_constant(&self) -> bool {
        self.factors.is_empty()
    }
}

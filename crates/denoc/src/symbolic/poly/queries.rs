//! The queries of [`Poly`]: its constant, exactness, coefficients, values, atoms and
//! degrees, and the substitutions and linear decompositions built on them.

use super::*;

impl Poly {
    /// The value when the polynomial is a constant (`Some(0)` for zero), else `None`.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// assert_eq!(Poly::from_f64(2.5).constant().map(|c| c.to_f64()), Some(2.5));
    /// assert!(Poly::atom(Atom::Cos(0)).constant().is_none());
    /// ```
    pub fn constant(&self) -> Option<Coefficient> {
        match self.records() {
            [] => Some(Coefficient::ZERO),
            [t] if t.len == 0 => Some(t.coef),
            _ => None,
        }
    }
    /// Whether the polynomial is a constant (depends on no atom).
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// assert!(Poly::from_f64(3.0).is_constant() && !Poly::atom(Atom::Param(0)).is_constant());
    /// ```
    pub fn is_constant(&self) -> bool {
        self.constant().is_some()
    }
    /// Whether every coefficient is exact.
    ///
    /// ```
    /// use denoc::{symbolic::Poly, Scalar};
    /// assert!(Poly::from_f64(0.25).is_exact());
    /// assert!(!Poly::from_f64(std::f64::consts::PI).is_exact());
    /// ```
    pub fn is_exact(&self) -> bool {
        self.records().iter().all(|t| t.coef.is_exact())
    }
    /// The coefficient of the monomial 1.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let s = Poly::atom(Atom::Sin(0));
    /// assert_eq!((&s * &s).constant_term().to_f64(), 1.0); // S² = 1 − C²
    /// ```
    pub fn constant_term(&self) -> Coefficient {
        self.coefficient_of(&Monomial::one())
    }
    /// The coefficient of one monomial (zero when absent). A monomial holding `S_i²` never
    /// occurs in canonical form.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Monomial, Poly}, Scalar};
    /// let c = Poly::atom(Atom::Cos(1));
    /// let p = Poly::from_f64(3.0) * c.clone() * c;
    /// assert_eq!(p.coefficient_of(&Monomial::new(&[(Atom::Cos(1), 2)])).to_f64(), 3.0);
    /// ```
    pub fn coefficient_of(&self, mono: &Monomial) -> Coefficient {
        let Some(d) = &self.data else { return Coefficient::ZERO };
        match d.terms.binary_search_by(|t| d.mono(t).cmp(&mono.factors)) {
            Ok(i) => d.terms[i].coef,
            Err(_) => Coefficient::ZERO,
        }
    }
    /// The value at the point where each atom has the value `value(atom)`. Meaningful for
    /// the functions on the joint torus when `C_i² + S_i² = 1` at the point.
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let p = Poly::atom(Atom::Cos(0)) * Poly::atom(Atom::Param(0));
    /// let v = p.eval(&|a| match a { Atom::Cos(0) => 0.5, Atom::Param(0) => 4.0, _ => 0.0 });
    /// assert_eq!(v, 2.0);
    /// ```
    pub fn eval(&self, value: &dyn Fn(Atom) -> f64) -> f64 {
        self.terms()
            .map(|t| {
                t.factors.iter().fold(t.coef.to_f64(), |acc, &f| {
                    acc * value(Atom::from_code(code_of(f))).powi(exponent_of(f) as i32)
                })
            })
            .sum()
    }
    /// Every atom that occurs.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let p = Poly::atom(Atom::Sin(2)) * Poly::atom(Atom::Param(4)) + Poly::one();
    /// assert_eq!(p.atoms().into_iter().collect::<Vec<_>>(), [Atom::Param(4), Atom::Sin(2)]);
    /// ```
    pub fn atoms(&self) -> BTreeSet<Atom> {
        let mut codes: BTreeSet<u32> = BTreeSet::new();
        if let Some(d) = &self.data {
            codes.extend(d.factors.iter().map(|&f| code_of(f)));
        }
        codes.into_iter().map(Atom::from_code).collect()
    }
    /// The joints (0-based) whose atoms `C_i`, `S_i` or `q_i` occur.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let p = Poly::atom(Atom::Cos(1)) * Poly::atom(Atom::Displacement(3)) + Poly::atom(Atom::Param(0));
    /// assert_eq!(p.depends_on_joints().into_iter().collect::<Vec<_>>(), [1, 3]);
    /// ```
    pub fn depends_on_joints(&self) -> BTreeSet<usize> {
        self.atoms().iter().filter_map(|a| a.joint()).collect()
    }
    /// The highest power of `atom` in any term.
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let p = Poly::atom(Atom::Cos(0)).pow(3) + Poly::atom(Atom::Sin(0)).pow(3);
    /// assert_eq!((p.degree(Atom::Cos(0)), p.degree(Atom::Sin(0))), (3, 1)); // S³ = S − S C²
    /// ```
    pub fn degree(&self, atom: Atom) -> u32 {
        self.terms().map(|t| t.degree(atom)).max().unwrap_or(0)
    }
    /// The highest total power of the atoms of one joint (`C_i`, `S_i`, `q_i`) in any
    /// term: the trigonometric degree of a revolute joint, the polynomial degree of a
    /// prismatic one.
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let p = Poly::atom(Atom::Cos(0)) * Poly::atom(Atom::Sin(0));
    /// assert_eq!(p.joint_degree(0), 2);
    /// ```
    pub fn joint_degree(&self, joint: usize) -> u32 {
        self.terms()
            .map(|t| t.factors().filter(|(a, _)| a.joint() == Some(joint)).map(|(_, e)| e).sum())
            .max()
            .unwrap_or(0)
    }
    /// Multiply every coefficient by `c`.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Coefficient, Poly}, Scalar};
    /// let p = Poly::atom(Atom::Cos(0)).scale(&Coefficient::from_f64(2.0));
    /// assert_eq!(p, Poly::from_f64(2.0) * Poly::atom(Atom::Cos(0)));
    /// ```
    pub fn scale(&self, c: &Coefficient) -> Poly {
        let Some(d) = &self.data else { return Poly::default() };
        if c.is_one() {
            return self.clone();
        }
        if c.is_zero() {
            return Poly::default();
        }
        let mut b = Builder::with_capacity(d.terms.len(), d.factors.len());
        for t in &d.terms {
            let coef = t.coef.mul(c);
            if !coef.is_zero() {
                b.push(d.mono(t), coef);
            }
        }
        Poly::from_terms(Terms { factors: b.factors, terms: b.terms })
    }
    /// Replace `atom` by `value` everywhere. For joint atoms the result means the function
    /// at that angle only if `C_i` and `S_i` are both replaced by a point of the circle.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let m = Atom::Param(0);
    /// let p = Poly::atom(m) * Poly::atom(Atom::Cos(1)) + Poly::atom(m);
    /// let q = p.substitute(m, &Poly::from_f64(2.0));
    /// assert_eq!(q, Poly::from_f64(2.0) * Poly::atom(Atom::Cos(1)) + Poly::from_f64(2.0));
    /// ```
    pub fn substitute(&self, atom: Atom, value: &Poly) -> Poly {
        let code = atom.code();
        let max = self.degree(atom);
        if max == 0 {
            return self.clone();
        }
        let mut by_power: Vec<Builder> = (0..=max).map(|_| Builder::with_capacity(0, 0)).collect();
        let mut rest: Vec<Factor> = Vec::new();
        for t in self.terms() {
            rest.clear();
            let mut e = 0;
            for &f in t.factors {
                if code_of(f) == code {
                    e = exponent_of(f);
                } else {
                    rest.push(f);
                }
            }
            by_power[e as usize].push(&rest, *t.coef);
        }
        // Horner: (((r_max) v + r_{max−1}) v + ...) + r_0
        let mut result = Poly::default();
        for b in by_power.into_iter().rev() {
            result = &(&result * value) + &b.finish();
        }
        result
    }
    /// [`Poly::substitute`] by a number ([`Scalar::from_f64`]: short decimals stay exact).
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let p = Poly::atom(Atom::Param(0)) * Poly::atom(Atom::Param(0));
    /// assert_eq!(p.substitute_value(Atom::Param(0), 0.5).constant().unwrap().to_f64(), 0.25);
    /// ```
    pub fn substitute_value(&self, atom: Atom, value: f64) -> Poly {
        self.substitute(atom, &Poly::from_f64(value))
    }
    /// Split into `rest + Σ_k P_k · coefficient_k` for the given parameter atoms, where no
    /// `P_k` occurs in `rest` or in any coefficient. A GIM element is linear in the standard
    /// inertial parameters; this returns, per parameter, its coefficient polynomial in the
    /// joint atoms (and any other atom).
    ///
    /// # Errors
    /// [`Error::Degree`] when a term has degree 2 or more in the given atoms.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let (m, c) = (Atom::Param(0), Atom::Cos(1));
    /// let p = Poly::atom(m) * Poly::atom(c) + Poly::from_f64(3.0) * Poly::atom(m) + Poly::one();
    /// let lin = p.linear_in(&[m]).unwrap();
    /// assert_eq!(lin.coefficient(m), Poly::atom(c) + Poly::from_f64(3.0));
    /// assert_eq!(lin.rest, Poly::one());
    /// assert!(matches!((p.clone() * Poly::atom(m)).linear_in(&[m]),
    ///     Err(denoc::Error::Degree { degree: 2, .. })));
    /// ```
    pub fn linear_in(&self, params: &[Atom]) -> Result<LinearForm> {
        let mut codes: Vec<u32> = params.iter().map(|a| a.code()).collect();
        codes.sort_unstable();
        codes.dedup();
        let mut builders: Vec<Builder> = (0..codes.len()).map(|_| Builder::with_capacity(0, 0)).collect();
        let mut rest = Builder::with_capacity(0, 0);
        let mut mono: Vec<Factor> = Vec::new();
        for t in self.terms() {
            mono.clear();
            let mut hit: Option<usize> = None;
            let mut degree = 0;
            for &f in t.factors {
                match codes.binary_search(&code_of(f)) {
                    Ok(k) => {
                        degree += exponent_of(f);
                        hit = Some(k);
                    }
                    Err(_) => mono.push(f),
                }
            }
            match (degree, hit) {
                (0, _) => rest.push(&mono, *t.coef),
                (1, Some(k)) => builders[k].push(&mono, *t.coef),
                _ => {
                    let single = Poly::from_terms(Terms {
                        factors: t.factors.to_vec(),
                        terms: vec![TermRecord { start: 0, len: t.factors.len() as u32, coef: *t.coef }],
                    });
                    return Err(Error::Degree {
                        term: single.to_string(),
                        degree: degree as usize,
                        needed: "a linear decomposition needs degree 0 or 1 in every term".to_string(),
                    });
                }
            }
        }
        let coefficients = codes.iter().zip(builders).map(|(&c, b)| (Atom::from_code(c), b.finish())).collect();
        Ok(LinearForm { coefficients, rest: rest.finish() })
    }
}

/// A polynomial split as `rest + Σ_k P_k · coefficient_k` (see [`Poly::linear_in`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearForm {
    /// Each chosen parameter with its coefficient (zero if it does not occur), in atom order.
    pub coefficients: Vec<(Atom, Poly)>,
    /// The part free of the chosen parameters.
    pub rest: Poly,
}

impl LinearForm {
    /// The coefficient of parameter `p` (zero when `p` was not among the chosen ones).
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let p = Poly::from_f64(2.0) * Poly::atom(Atom::Param(1));
    /// let lin = p.linear_in(&[Atom::Param(0), Atom::Param(1)]).unwrap();
    /// assert_eq!(lin.coefficient(Atom::Param(1)), Poly::from_f64(2.0));
    /// assert!(lin.coefficient(Atom::Param(0)).is_zero());
    /// ```
    pub fn coefficient(&self, p: Atom) -> Poly {
        self.coefficients.iter().find(|(a, _)| *a == p).map(|(_, c)| c.clone()).unwrap_or_default()
    }
    /// `rest + Σ P_k · coefficient_k`, the polynomial the form came from.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let p = Poly::atom(Atom::Param(0)) * Poly::atom(Atom::Sin(0)) + Poly::one();
    /// assert_eq!(p.linear_in(&[Atom::Param(0)]).unwrap().recombine(), p);
    /// ```
    pub fn recombine(&self) -> Poly {
        self.coefficients.iter().fold(self.rest.clone(), |acc, (a, c)| acc + Poly::atom(*a) * c.clone())
    }
}

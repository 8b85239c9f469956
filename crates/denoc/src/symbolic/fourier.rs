//! The multiple-angle (Fourier) form of a trigonometric polynomial.
//!
//! A polynomial in `C_i = cos θ_i`, `S_i = sin θ_i` is a finite Fourier series on the joint
//! torus: `Σ a_k cos(k·θ) + b_k sin(k·θ)` over integer frequency vectors `k`, by the
//! product-to-sum rules (`C2² = (1 + cos 2θ2)/2`). The conversion is exact for exact
//! coefficients. Atoms other than `C_i`, `S_i` (parameters, prismatic `q_i`) stay in the
//! coefficients, which are therefore polynomials.
//!
//! The constant harmonic is the mean of the function over the torus; the other harmonics
//! are its variation: a GIM element is configuration-invariant exactly when its Fourier
//! form has no other harmonic.

use super::atom::{Atom, AtomNames};
use super::coefficient::{Coefficient, Rational};
use super::poly::{Monomial, Poly, TermCollector};
use super::print::{power, sum_of_products, Item, Style};
use crate::Scalar;
use std::collections::{BTreeMap, HashMap};

/// A Fourier series with numeric coefficients.
type Series = Vec<(Harmonic, Coefficient)>;

/// A term's trigonometric part: `(joint, power of C, power of S)` per joint.
type TrigPart = Vec<(usize, u32, u32)>;

/// Cosine or sine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Wave {
    /// cos(k·θ)
    Cos,
    /// sin(k·θ)
    Sin,
}

/// One basis function `cos(k·θ)` or `sin(k·θ)`, `k·θ = Σ k_i θ_i`.
///
/// Canonical: frequencies sorted by joint, none zero, the first one positive
/// (`cos(−x) = cos x`, `sin(−x) = −sin x`); the zero frequency vector only with
/// [`Wave::Cos`] (the constant 1).
///
/// ```
/// use denoc::symbolic::{Harmonic, Wave};
/// let h = Harmonic::constant();
/// assert!(h.is_constant());
/// assert_eq!(h.wave(), Wave::Cos);
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Harmonic {
    frequencies: Vec<(usize, i64)>,
    wave: Wave,
}

impl Harmonic {
    /// The constant function 1.
    pub fn constant() -> Harmonic {
        Harmonic { frequencies: Vec::new(), wave: Wave::Cos }
    }
    /// Cosine or sine.
    pub fn wave(&self) -> Wave {
        self.wave
    }
    /// Nonzero frequencies `(joint, k_joint)` (0-based joints), sorted by joint.
    pub fn frequencies(&self) -> &[(usize, i64)] {
        &self.frequencies
    }
    /// Whether this is the constant 1.
    pub fn is_constant(&self) -> bool {
        self.frequencies.is_empty()
    }
    /// Value at the angles `theta(joint)`.
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let f = (Poly::atom(Atom::Cos(0)) * Poly::atom(Atom::Sin(0))).fourier(); // sin(2θ1)/2
    /// let (h, _) = f.terms().next().unwrap();
    /// assert!((h.eval(&|_| 0.3) - 0.6_f64.sin()).abs() < 1e-15);
    /// assert_eq!(h.frequencies(), &[(0, 2)]);
    /// ```
    pub fn eval(&self, theta: &dyn Fn(usize) -> f64) -> f64 {
        let x: f64 = self.frequencies.iter().map(|&(j, k)| k as f64 * theta(j)).sum();
        match self.wave {
            Wave::Cos => x.cos(),
            Wave::Sin => x.sin(),
        }
    }
    /// Bring `(wave, frequencies)` to canonical form: `None` for sin(0), otherwise the
    /// harmonic and the sign (+1 or −1) it picks up.
    fn canonical(wave: Wave, mut frequencies: Vec<(usize, i64)>) -> Option<(Harmonic, i64)> {
        frequencies.retain(|&(_, k)| k != 0);
        let negative_lead = frequencies.first().is_some_and(|&(_, k)| k < 0);
        if frequencies.is_empty() && wave == Wave::Sin {
            return None;
        }
        let mut sign = 1;
        if negative_lead {
            for f in &mut frequencies {
                f.1 = -f.1;
            }
            if wave == Wave::Sin {
                sign = -1;
            }
        }
        Some((Harmonic { frequencies, wave }, sign))
    }
    /// `self · o` as a sum of harmonics with coefficients ±½ (product-to-sum rules).
    fn product(&self, o: &Harmonic) -> Vec<(Harmonic, Rational)> {
        if self.is_constant() {
            return vec![(o.clone(), Rational::ONE)];
        }
        if o.is_constant() {
            return vec![(self.clone(), Rational::ONE)];
        }
        let combine = |sign: i64| -> Vec<(usize, i64)> {
            let mut out: BTreeMap<usize, i64> = self.frequencies.iter().copied().collect();
            for &(j, k) in &o.frequencies {
                *out.entry(j).or_insert(0) += sign * k;
            }
            out.into_iter().collect()
        };
        let (sum, diff) = (combine(1), combine(-1));
        // (wave of x+y term, its sign), (wave of x−y term, its sign)
        let ((w_sum, s_sum), (w_diff, s_diff)) = match (self.wave, o.wave) {
            (Wave::Cos, Wave::Cos) => ((Wave::Cos, 1), (Wave::Cos, 1)),
            (Wave::Sin, Wave::Sin) => ((Wave::Cos, -1), (Wave::Cos, 1)),
            (Wave::Sin, Wave::Cos) => ((Wave::Sin, 1), (Wave::Sin, 1)),
            (Wave::Cos, Wave::Sin) => ((Wave::Sin, 1), (Wave::Sin, -1)),
        };
        let mut out = Vec::with_capacity(2);
        for (w, s, f) in [(w_sum, s_sum, sum), (w_diff, s_diff, diff)] {
            if let Some((h, sign)) = Harmonic::canonical(w, f) {
                let half = Rational::new((s * sign) as i128, 2).unwrap_or(Rational::ZERO);
                out.push((h, half));
            }
        }
        out
    }
    /// cos/sin of `k·θ` as a polynomial in the `C_i`, `S_i` (multiple-angle formulas).
    fn to_poly(&self) -> Poly {
        let (mut c, mut s) = (Poly::one(), Poly::zero());
        for &(j, k) in &self.frequencies {
            let (ck, sk) = multiple_angle(j, k);
            let next_c = &(&c * &ck) - &(&s * &sk);
            s = &(&s * &ck) + &(&c * &sk);
            c = next_c;
        }
        match self.wave {
            Wave::Cos => c,
            Wave::Sin => s,
        }
    }
}

/// `(cos kθ_j, sin kθ_j)` by `x_{k+1} = 2 C x_k − x_{k−1}` (Chebyshev), `k` of any sign.
fn multiple_angle(j: usize, k: i64) -> (Poly, Poly) {
    let (c1, s1) = (Poly::atom(Atom::Cos(j)), Poly::atom(Atom::Sin(j)));
    let two_c = Poly::from_f64(2.0) * c1.clone();
    let (mut c_prev, mut s_prev) = (Poly::one(), Poly::zero());
    let (mut c, mut s) = (c1, s1);
    for _ in 1..k.unsigned_abs() {
        let c_next = &(&two_c * &c) - &c_prev;
        let s_next = &(&two_c * &s) - &s_prev;
        c_prev = std::mem::replace(&mut c, c_next);
        s_prev = std::mem::replace(&mut s, s_next);
    }
    match k {
        0 => (Poly::one(), Poly::zero()),
        k if k < 0 => (c, -s),
        _ => (c, s),
    }
}

/// A function on the joint torus as `Σ coefficient · harmonic`, coefficients polynomial
/// in the atoms that are not `C_i`, `S_i` (see the module documentation).
///
/// ```
/// use denoc::{symbolic::{Atom, AtomNames, Poly}, Scalar};
/// let c2 = Poly::atom(Atom::Cos(1));
/// let f = (c2.clone() * c2).fourier(); // C2² = 1/2 + cos(2θ2)/2
/// assert_eq!(f.mean(), Poly::from_f64(0.5));
/// assert_eq!(f.to_text(&AtomNames::new()), "0.5 + 0.5*cos(2θ2)");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Fourier {
    terms: BTreeMap<Harmonic, Poly>,
}

impl Poly {
    /// The multiple-angle form (exact for exact coefficients).
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let p = Poly::atom(Atom::Sin(0)) * Poly::atom(Atom::Cos(1));
    /// assert_eq!(p.fourier().to_poly(), p); // the round trip is exact
    /// ```
    pub fn fourier(&self) -> Fourier {
        // expansions of single-joint factors and of whole trigonometric parts, memoized:
        // many terms share their trigonometric part and differ in the parameters
        // expansions of single-joint factors and of whole trigonometric parts memoized (many
        // terms share their trigonometric part and differ in the parameters), the harmonics
        // interned: a part's series refers to them by index
        let mut singles: HashMap<(usize, u32, u32), Series> = HashMap::new();
        let mut harmonics: Vec<Harmonic> = Vec::new();
        let mut index: HashMap<Harmonic, usize> = HashMap::new();
        let mut parts: HashMap<TrigPart, Vec<(usize, Coefficient)>> = HashMap::new();
        let mut acc: Vec<TermCollector> = Vec::new();
        let mut trig: TrigPart = Vec::new();
        let mut rest: Vec<(Atom, u32)> = Vec::new();
        for t in self.terms() {
            rest.clear();
            trig.clear();
            for (a, e) in t.factors() {
                match a {
                    Atom::Cos(j) => trig.push((j, e, 0)),
                    Atom::Sin(j) => match trig.last_mut() {
                        Some(last) if last.0 == j => last.2 = e,
                        _ => trig.push((j, 0, e)),
                    },
                    _ => rest.push((a, e)),
                }
            }
            if !parts.contains_key(&trig) {
                let mut series = vec![(Harmonic::constant(), Coefficient::ONE)];
                for &(j, a, b) in &trig {
                    let single = singles.entry((j, a, b)).or_insert_with(|| single_joint(j, a, b));
                    series = multiply_series(&series, single);
                }
                let indexed = series
                    .into_iter()
                    .map(|(h, r)| {
                        let k = *index.entry(h).or_insert_with_key(|h| {
                            harmonics.push(h.clone());
                            acc.push(TermCollector::default());
                            harmonics.len() - 1
                        });
                        (k, r)
                    })
                    .collect();
                parts.insert(trig.clone(), indexed);
            }
            let rest_mono = Monomial::new(&rest);
            for &(k, ref r) in &parts[&trig] {
                acc[k].push(&rest_mono, t.coefficient().mul(r));
            }
        }
        let terms = harmonics
            .into_iter()
            .zip(acc)
            .map(|(h, collected)| (h, collected.finish()))
            .filter(|(_, p)| !p.is_zero())
            .collect();
        Fourier { terms }
    }
}

/// `C_j^a S_j^b` as a Fourier series (repeated products of cos θ_j and sin θ_j).
fn single_joint(j: usize, a: u32, b: u32) -> Vec<(Harmonic, Coefficient)> {
    let cos = vec![(Harmonic { frequencies: vec![(j, 1)], wave: Wave::Cos }, Coefficient::ONE)];
    let sin = vec![(Harmonic { frequencies: vec![(j, 1)], wave: Wave::Sin }, Coefficient::ONE)];
    let mut series = vec![(Harmonic::constant(), Coefficient::ONE)];
    for _ in 0..a {
        series = multiply_series(&series, &cos);
    }
    for _ in 0..b {
        series = multiply_series(&series, &sin);
    }
    series
}

/// Product of two series, combined and without zero terms. The coefficients are sums of
/// products of binomials and powers of ½: exact unless a degree in the hundreds overflows
/// `i128`, where they become inexact like any overflowing coefficient.
fn multiply_series(a: &[(Harmonic, Coefficient)], b: &[(Harmonic, Coefficient)]) -> Vec<(Harmonic, Coefficient)> {
    let mut out: BTreeMap<Harmonic, Coefficient> = BTreeMap::new();
    for (ha, ra) in a {
        for (hb, rb) in b {
            let rab = ra.mul(rb);
            for (h, half) in ha.product(hb) {
                let c = rab.mul(&Coefficient::exact(half));
                let e = out.entry(h).or_insert(Coefficient::ZERO);
                *e = e.add(&c);
            }
        }
    }
    out.into_iter().filter(|(_, c)| !c.is_zero()).collect()
}

impl Fourier {
    /// The harmonics with their (nonzero) coefficients, in canonical order (the constant
    /// first).
    pub fn terms(&self) -> impl Iterator<Item = (&Harmonic, &Poly)> {
        self.terms.iter()
    }
    /// The constant harmonic's coefficient: the mean over the joint torus.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let s = Poly::atom(Atom::Sin(0));
    /// assert_eq!((&s * &s).fourier().mean(), Poly::from_f64(0.5));
    /// ```
    pub fn mean(&self) -> Poly {
        self.terms.get(&Harmonic::constant()).cloned().unwrap_or_default()
    }
    /// The non-constant harmonics: the part that varies with the joint angles.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let f = (Poly::from_f64(2.0) + Poly::atom(Atom::Sin(2))).fourier();
    /// assert_eq!(f.varying().count(), 1);
    /// ```
    pub fn varying(&self) -> impl Iterator<Item = (&Harmonic, &Poly)> {
        self.terms.iter().filter(|(h, _)| !h.is_constant())
    }
    /// Whether the function is constant on the torus (no non-constant harmonic).
    pub fn is_constant(&self) -> bool {
        self.varying().next().is_none()
    }
    /// Value at angles `theta(joint)` with the other atoms at `value(atom)`.
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let p = Poly::atom(Atom::Cos(0)).pow(3);
    /// let v = p.fourier().eval(&|_| 0.4, &|_| 0.0);
    /// assert!((v - 0.4_f64.cos().powi(3)).abs() < 1e-15);
    /// ```
    pub fn eval(&self, theta: &dyn Fn(usize) -> f64, value: &dyn Fn(Atom) -> f64) -> f64 {
        self.terms.iter().map(|(h, c)| c.eval(value) * h.eval(theta)).sum()
    }
    /// A bound on the variation: `Σ |coefficient|` over the non-constant harmonics, with
    /// the other atoms at `value(atom)`. The function never differs from its mean by more.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, Poly}, Scalar};
    /// let f = (Poly::from_f64(3.0) * Poly::atom(Atom::Cos(1))).fourier();
    /// assert_eq!(f.amplitude_bound(&|_| 0.0), 3.0);
    /// ```
    pub fn amplitude_bound(&self, value: &dyn Fn(Atom) -> f64) -> f64 {
        self.varying().map(|(_, c)| c.eval(value).abs()).sum()
    }
    /// Back to the product form in `C_i`, `S_i` (multiple-angle formulas).
    ///
    /// ```
    /// use denoc::symbolic::{Atom, Poly};
    /// let p = Poly::atom(Atom::Cos(0)).pow(4) * Poly::atom(Atom::Sin(1));
    /// assert_eq!(p.fourier().to_poly(), p);
    /// ```
    pub fn to_poly(&self) -> Poly {
        self.terms.iter().fold(Poly::zero(), |acc, (h, c)| acc + c * &h.to_poly())
    }
    /// Plain text: `0.5*m2 + 0.25*m2*cos(2θ2) - (a + b)*sin(θ2 + θ3)`, joints 1-based.
    pub fn to_text(&self, names: &AtomNames) -> String {
        self.render(names, Style::Text)
    }
    /// LaTeX of [`Fourier::to_text`].
    ///
    /// ```
    /// use denoc::symbolic::{Atom, AtomNames, Poly};
    /// let f = (Poly::atom(Atom::Sin(0)) * Poly::atom(Atom::Cos(1))).fourier();
    /// assert_eq!(f.to_latex(&AtomNames::new()),
    ///     r"0.5 \sin(\theta_{1} - \theta_{2}) + 0.5 \sin(\theta_{1} + \theta_{2})");
    /// ```
    pub fn to_latex(&self, names: &AtomNames) -> String {
        self.render(names, Style::Latex)
    }

    fn render(&self, names: &AtomNames, style: Style) -> String {
        let mut items: Vec<Item> = Vec::new();
        for (h, c) in &self.terms {
            let wave = (!h.is_constant()).then(|| harmonic_text(h, style));
            let single = match c.len() {
                1 => c.terms().next(),
                _ => None,
            };
            match single {
                Some(t) => {
                    let mut factors: Vec<String> = t.factors().map(|(a, e)| power(names, a, e, style)).collect();
                    factors.extend(wave);
                    items.push((*t.coefficient(), factors));
                }
                None => {
                    let inner = match style {
                        Style::Text => format!("({})", c.to_text(names)),
                        Style::Latex => format!(r"\left({}\right)", c.to_latex(names)),
                    };
                    items.push((Coefficient::ONE, std::iter::once(inner).chain(wave).collect()));
                }
            }
        }
        sum_of_products(&items, style)
    }
}

fn harmonic_text(h: &Harmonic, style: Style) -> String {
    let mut arg = String::new();
    for (n, &(j, k)) in h.frequencies.iter().enumerate() {
        match (n, k < 0) {
            (0, _) => {}
            (_, true) => arg.push_str(" - "),
            (_, false) => arg.push_str(" + "),
        }
        let m = k.unsigned_abs();
        if m != 1 {
            arg.push_str(&m.to_string());
        }
        match style {
            Style::Text => arg.push_str(&format!("θ{}", j + 1)),
            Style::Latex => arg.push_str(&format!(r"\theta_{{{}}}", j + 1)),
        }
    }
    let name = match (h.wave, style) {
        (Wave::Cos, Style::Text) => "cos",
        (Wave::Sin, Style::Text) => "sin",
        (Wave::Cos, Style::Latex) => r"\cos",
        (Wave::Sin, Style::Latex) => r"\sin",
    };
    format!("{name}({arg})")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_of_cosine() {
        // C³ = (3 cos θ + cos 3θ)/4
        let f = Poly::atom(Atom::Cos(0)).pow(3).fourier();
        let names = AtomNames::new();
        assert_eq!(f.to_text(&names), "0.75*cos(θ1) + 0.25*cos(3θ1)");
        // C S = sin(2θ)/2
        let g = (Poly::atom(Atom::Cos(0)) * Poly::atom(Atom::Sin(0))).fourier();
        assert_eq!(g.to_text(&names), "0.5*sin(2θ1)");
    }

    #[test]
    fn canonical_sign_of_harmonics() {
        let (h, sign) = Harmonic::canonical(Wave::Sin, vec![(0, -1), (2, 3)]).unwrap();
        assert_eq!((h.frequencies(), sign), (&[(0, 1), (2, -3)][..], -1));
        assert!(Harmonic::canonical(Wave::Sin, vec![(1, 0)]).is_none());
    }

    #[test]
    fn multiple_angle_round_trip() {
        for k in -4..=4 {
            let h = Harmonic::canonical(Wave::Cos, vec![(0, k), (1, 2)]).unwrap().0;
            let p = h.to_poly();
            assert_eq!(p.fourier().terms().map(|(x, _)| x.clone()).collect::<Vec<_>>(), vec![h]);
        }
    }
}

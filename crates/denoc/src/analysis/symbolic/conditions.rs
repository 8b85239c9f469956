//! The conditions solver: a system of polynomial equations `P_k = 0` in the parameters,
//! simplified into a conjunction of clauses as a designer writes them (see the module
//! documentation of [`super`] for the four steps).

use crate::model::SymbolicModel;
use crate::symbolic::{Atom, AtomNames, Coefficient, Monomial, Poly, Rational};
use std::collections::{BTreeMap, BTreeSet};

/// One equation `expr = 0` in the parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Equation {
    /// The left-hand side, normalized (coprime integer coefficients when exact, the first
    /// term positive).
    pub poly: Poly,
    /// Plain text, e.g. `d3x = 0` or `I3xx = I3yy`.
    pub text: String,
    /// LaTeX of the same.
    pub latex: String,
}

/// A disjunction of equations: any one of them suffices.
#[derive(Clone, Debug, PartialEq)]
pub struct Clause {
    /// The alternatives (at least one).
    pub alternatives: Vec<Equation>,
}

impl Clause {
    /// `a = 0 or b = 0`.
    pub fn text(&self) -> String {
        self.alternatives.iter().map(|e| e.text.as_str()).collect::<Vec<_>>().join(" or ")
    }
    /// LaTeX of [`Clause::text`].
    pub fn latex(&self) -> String {
        self.alternatives.iter().map(|e| e.latex.as_str()).collect::<Vec<_>>().join(r" \lor ")
    }
}

/// The conditions on the parameters for a target (an element constant, zero, the whole GIM
/// constant, gravity zero): a conjunction of [`Clause`]s, under stated assumptions.
#[derive(Clone, Debug, PartialEq)]
pub struct Conditions {
    /// Every clause must hold (empty: the target holds already).
    pub clauses: Vec<Clause>,
    /// Parameters taken as non-zero in the simplification (masses, the model's non-zero
    /// kinematic lengths), by name.
    pub assumed_nonzero: Vec<String>,
    /// Why the target cannot be met, when it cannot (an equation with no alternative left,
    /// e.g. a sum of positive terms, or parallel axes).
    pub impossible: Option<String>,
}

impl Conditions {
    /// Whether the target can be met.
    pub fn possible(&self) -> bool {
        self.impossible.is_none()
    }
    /// Whether the target holds for every parameter value.
    pub fn always(&self) -> bool {
        self.possible() && self.clauses.is_empty()
    }
    /// The clauses as text, one per entry.
    pub fn clause_texts(&self) -> Vec<String> {
        self.clauses.iter().map(Clause::text).collect()
    }
}

/// What the simplification may assume of the parameters.
pub(super) struct Assumptions {
    /// Link masses: positive.
    pub(super) masses: BTreeSet<Atom>,
    /// Kinematic lengths with a non-zero default: taken as fixed and non-zero.
    pub(super) lengths: BTreeSet<Atom>,
    /// Masses and diagonal central inertias: non-negative, positive for a physical link.
    positive: BTreeSet<Atom>,
}

impl Assumptions {
    pub(super) fn from_model(model: &SymbolicModel) -> Assumptions {
        let robot = &model.robot;
        let single = |p: &Poly| -> Option<Atom> {
            let mut terms = p.terms();
            let t = terms.next()?;
            if terms.next().is_some() || !t.coefficient().is_one() {
                return None;
            }
            let mut f = t.factors();
            match (f.next(), f.next()) {
                (Some((a, 1)), None) if a.is_param() => Some(a),
                _ => None,
            }
        };
        let masses: BTreeSet<Atom> = robot.links().iter().filter_map(|l| single(&l.inertial.mass)).collect();
        let mut positive = masses.clone();
        for l in robot.links() {
            let i = &l.inertial.inertia;
            positive.extend([&i.xx, &i.yy, &i.zz].into_iter().filter_map(single));
        }
        let mut lengths = BTreeSet::new();
        for j in robot.joints() {
            let t = &j.placement.translation;
            for c in [&t.x, &t.y, &t.z] {
                lengths.extend(c.atoms().into_iter().filter(|a| a.is_param()));
            }
        }
        // a length is assumed non-zero only when the model gives it a non-zero default
        lengths.retain(|a| {
            model.symbols.iter().find(|s| s.atom == *a).is_some_and(|s| s.default.is_some_and(|d| d != 0.0))
        });
        lengths.retain(|a| !masses.contains(a));
        Assumptions { masses, lengths, positive }
    }
    fn droppable(&self, a: Atom) -> bool {
        self.masses.contains(&a) || self.lengths.contains(&a)
    }
}

/// An equation `P = 0` after pulling out and dropping factors.
struct Simplified {
    /// Factors dropped as non-zero.
    dropped: Vec<Atom>,
    /// Alternatives left (normalized polynomials); empty means the equation cannot hold.
    alternatives: Vec<Poly>,
    /// Why it cannot hold, when `alternatives` is empty.
    reason: Option<String>,
}

/// The greatest common monomial of the terms of `p` (parameters only).
fn common_monomial(p: &Poly) -> Vec<(Atom, u32)> {
    let mut terms = p.terms();
    let Some(first) = terms.next() else { return Vec::new() };
    // the factors of a monomial are sorted by atom: intersect the sorted lists in place
    let mut common: Vec<(Atom, u32)> = first.factors().collect();
    for t in terms {
        if common.is_empty() {
            break;
        }
        let mut here = t.factors().peekable();
        common.retain_mut(|(a, e)| {
            while here.next_if(|(b, _)| b < a).is_some() {}
            match here.peek() {
                Some(&(b, f)) if b == *a => {
                    *e = (*e).min(f);
                    true
                }
                _ => false,
            }
        });
    }
    common
}

/// `p / mono` (every term divisible).
fn divide_monomial(p: &Poly, mono: &[(Atom, u32)]) -> Poly {
    if mono.is_empty() {
        return p.clone();
    }
    let divisor: BTreeMap<Atom, u32> = mono.iter().copied().collect();
    Poly::sum_of_terms(p.terms().map(|t| {
        let factors: Vec<(Atom, u32)> =
            t.factors().map(|(a, e)| (a, e - divisor.get(&a).copied().unwrap_or(0))).collect();
        (Monomial::new(&factors), *t.coefficient())
    }))
}

fn gcd(a: u128, b: u128) -> u128 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

/// Largest integer coefficient an equation is printed with; beyond it (decimal inputs give
/// integers like 4661281) the equation is scaled to a unit coefficient of one term instead.
const MAX_INTEGER_COEFFICIENT: f64 = 1e4;

/// `p` scaled to coprime integer coefficients, the first term positive (exact, integers up to
/// [`MAX_INTEGER_COEFFICIENT`]), otherwise to a unit coefficient of a term that leaves finite decimals.
fn normalize(p: &Poly) -> Poly {
    let Some(first) = p.terms().next().map(|t| *t.coefficient()) else { return Poly::default() };
    let rationals: Option<Vec<Rational>> = p.terms().map(|t| t.coefficient().rational()).collect();
    let factor = rationals.and_then(|rs| {
        // content = gcd(numerators) / lcm(denominators)
        let mut num = 0u128;
        let mut den = 1u128;
        for r in &rs {
            num = gcd(num, r.num().unsigned_abs());
            let d = r.den().unsigned_abs();
            den = den.checked_mul(d / gcd(den, d))?;
        }
        let sign: i128 = if first.is_negative() { -1 } else { 1 };
        let (den, num) = (i128::try_from(den).ok()?, i128::try_from(num).ok()?);
        Rational::new(sign.checked_mul(den)?, num).map(Coefficient::exact)
    });
    let integers = factor.map(|f| p.scale(&f));
    let small = |q: &Poly| q.terms().all(|t| t.coefficient().magnitude() <= MAX_INTEGER_COEFFICIENT);
    if let Some(q) = integers.as_ref().filter(|q| small(q)) {
        return q.clone();
    }
    // large integers (decimal inputs): a term gets coefficient 1 such that every other one is a
    // finite decimal, the last such term in canonical order (the highest parameters)
    let decimal = |c: &Coefficient| {
        c.rational().is_some_and(|r| {
            let mut d = r.den();
            while d % 2 == 0 {
                d /= 2;
            }
            while d % 5 == 0 {
                d /= 5;
            }
            d == 1
        })
    };
    let inverse = |c: &Coefficient| match c.rational().and_then(|r| Rational::new(r.den(), r.num())) {
        Some(r) => Coefficient::exact(r),
        None => Coefficient::inexact(1.0 / c.to_f64()),
    };
    let coefficients: Vec<Coefficient> = p.terms().map(|t| *t.coefficient()).collect();
    for c in coefficients.iter().rev() {
        let inv = inverse(c);
        if coefficients.iter().all(|x| decimal(&x.mul(&inv))) {
            return p.scale(&inv);
        }
    }
    match integers {
        Some(q) => q,
        None => p.scale(&inverse(&coefficients[coefficients.len() - 1])),
    }
}

/// A sum of positive terms with a term made of positive atoms alone cannot vanish.
fn surely_positive(p: &Poly, positive: &BTreeSet<Atom>) -> bool {
    let mut anchored = false;
    for t in p.terms() {
        if t.coefficient().is_negative() {
            return false;
        }
        let mut all_positive = true;
        for (a, e) in t.factors() {
            if !positive.contains(&a) {
                all_positive = false;
                if e % 2 == 1 {
                    return false;
                }
            }
        }
        anchored |= all_positive;
    }
    anchored
}

fn simplify(p: &Poly, assume: &Assumptions, names: &AtomNames) -> Option<Simplified> {
    if p.is_zero() {
        return None;
    }
    let mono = common_monomial(p);
    let rest = normalize(&divide_monomial(p, &mono));
    let mut dropped = Vec::new();
    let mut alternatives = Vec::new();
    for &(a, _) in &mono {
        if assume.droppable(a) {
            dropped.push(a);
        } else {
            alternatives.push(Poly::atom(a));
        }
    }
    let mut reason = None;
    if rest.is_constant() {
        // a non-zero number: no alternative from it
    } else if surely_positive(&rest, &assume.positive) {
        reason = Some(format!("{} > 0 for links with positive masses and central inertias", rest.to_text(names)));
    } else {
        alternatives.push(rest);
    }
    if alternatives.is_empty() && reason.is_none() {
        let d: Vec<String> = dropped.iter().map(|&a| names.text(a)).collect();
        reason = Some(if d.is_empty() {
            format!("a coefficient equal to {} cannot vanish", p.to_text(names))
        } else {
            format!("{} = 0 would need {} = 0", p.to_text(names), d.join(" or "))
        });
    }
    Some(Simplified { dropped, alternatives, reason })
}

/// `expr = 0` printed with positive terms left, negative ones right.
fn equation(p: &Poly, names: &AtomNames) -> Equation {
    let mut left = Vec::new();
    let mut right = Vec::new();
    for t in p.terms() {
        let c = *t.coefficient();
        let mono = t.monomial();
        if c.is_negative() {
            right.push((mono, c.neg()));
        } else {
            left.push((mono, c));
        }
    }
    let (l, r) = (Poly::sum_of_terms(left), Poly::sum_of_terms(right));
    Equation {
        poly: p.clone(),
        text: format!("{} = {}", l.to_text(names), r.to_text(names)),
        latex: format!("{} = {}", l.to_latex(names), r.to_latex(names)),
    }
}

/// The variable a one-alternative equation eliminates and its value, if any: `p = 0` for a
/// lone atom, the solution of a linear equation with a constant coefficient otherwise.
fn elimination(p: &Poly, assume: &Assumptions) -> Option<(Atom, Poly)> {
    let atoms: Vec<Atom> = p.atoms().into_iter().collect();
    if p.len() == 1 && atoms.len() == 1 && p.degree(atoms[0]) == 1 {
        return Some((atoms[0], Poly::default()));
    }
    for &a in atoms.iter().rev() {
        if assume.droppable(a) || p.degree(a) != 1 {
            continue;
        }
        let Ok(lin) = p.linear_in(&[a]) else { continue };
        let Some(c) = lin.coefficient(a).constant() else { continue };
        if c.is_zero() {
            continue;
        }
        let inv = match c.rational().and_then(|r| Rational::new(r.den(), r.num())) {
            Some(r) => Coefficient::exact(r),
            None => Coefficient::inexact(1.0 / c.to_f64()),
        };
        return Some((a, (-lin.rest).scale(&inv)));
    }
    None
}

/// One pending equation with its simplification and, for a one-alternative equation, the
/// elimination it allows: computed once, recomputed only when a substitution changes it.
struct Pending {
    poly: Poly,
    simplified: Option<Simplified>,
    elimination: Option<(Atom, Poly)>,
}

impl Pending {
    fn new(poly: Poly, assume: &Assumptions, names: &AtomNames) -> Pending {
        let simplified = simplify(&poly, assume, names);
        let elimination = simplified
            .as_ref()
            .filter(|s| s.alternatives.len() == 1)
            .and_then(|s| elimination(&s.alternatives[0], assume));
        Pending { poly, simplified, elimination }
    }
}

/// Solve the system `P_k = 0` into simplified conditions (see the module documentation).
///
/// Each equation is simplified once and again only when an elimination substitutes into
/// it (the simplification is a function of the polynomial alone).
pub(super) fn solve(equations: Vec<Poly>, assume: &Assumptions, names: &AtomNames) -> Conditions {
    let mut pending: Vec<Pending> =
        equations.into_iter().filter(|p| !p.is_zero()).map(|p| Pending::new(p, assume, names)).collect();
    let mut assumed: BTreeSet<Atom> = BTreeSet::new();
    let mut final_polys: Vec<Vec<Poly>> = Vec::new();
    let mut impossible = None;
    let mut zero_atoms: Vec<Atom> = Vec::new();
    loop {
        if let Some(s) = pending.iter().filter_map(|e| e.simplified.as_ref()).find(|s| s.alternatives.is_empty()) {
            impossible = s.reason.clone();
            assumed.extend(s.dropped.iter().copied());
            break;
        }
        // a lone-atom unit first, then a linear unit
        let units = || pending.iter().enumerate().filter_map(|(k, e)| e.elimination.as_ref().map(|(a, v)| (k, *a, v)));
        let pick = units().find(|(_, _, v)| v.is_zero()).or_else(|| units().next()).map(|(k, a, v)| (k, a, v.clone()));
        let Some((k, atom, value)) = pick else {
            for s in pending.into_iter().filter_map(|e| e.simplified) {
                assumed.extend(s.dropped);
                final_polys.push(s.alternatives);
            }
            break;
        };
        let unit = pending.remove(k);
        if let Some(s) = unit.simplified {
            assumed.extend(s.dropped);
            final_polys.push(s.alternatives);
        }
        if value.is_zero() {
            zero_atoms.push(atom);
        }
        pending = pending
            .into_iter()
            .filter_map(|e| {
                if e.poly.degree(atom) == 0 {
                    return Some(e);
                }
                let p = e.poly.substitute(atom, &value);
                (!p.is_zero()).then(|| Pending::new(p, assume, names))
            })
            .collect();
    }
    // later lone-atom eliminations also simplify earlier clauses
    let mut clauses: Vec<Vec<Poly>> = Vec::new();
    for alts in final_polys {
        let mut out: Vec<Poly> = Vec::new();
        let mut satisfied = false;
        for a in alts {
            let is_lone = a.len() == 1 && a.atoms().len() == 1;
            let reduced = if is_lone {
                a.clone()
            } else {
                zero_atoms.iter().fold(a.clone(), |p, &z| p.substitute(z, &Poly::default()))
            };
            if reduced.is_zero() {
                satisfied = true;
                break;
            }
            match simplify(&reduced, assume, names) {
                Some(s) if !s.alternatives.is_empty() && s.dropped.iter().all(|d| assumed.contains(d)) => {
                    out.extend(s.alternatives)
                }
                _ => out.push(normalize(&a)),
            }
        }
        if !satisfied && !out.is_empty() {
            clauses.push(out);
        }
    }
    // dedupe alternatives and clauses; drop clauses implied by smaller ones
    let key = |p: &Poly| p.to_text(names);
    let mut keyed: Vec<(BTreeSet<String>, Vec<Poly>)> = Vec::new();
    for alts in clauses {
        let mut seen = BTreeSet::new();
        let alts: Vec<Poly> = alts.into_iter().filter(|p| seen.insert(key(p))).collect();
        if !keyed.iter().any(|(k, _)| k == &seen) {
            keyed.push((seen, alts));
        }
    }
    let keys: Vec<BTreeSet<String>> = keyed.iter().map(|(k, _)| k.clone()).collect();
    keyed.retain(|(k, _)| !keys.iter().any(|other| other != k && other.is_subset(k)));
    // lone atoms first (in parameter order), then the other clauses as found
    keyed.sort_by_key(|(_, alts)| {
        let lone = alts.len() == 1 && alts[0].len() == 1;
        (!lone, if lone { alts[0].atoms().into_iter().next() } else { None })
    });
    let clauses = keyed
        .into_iter()
        .map(|(_, alts)| Clause { alternatives: alts.iter().map(|p| equation(p, names)).collect() })
        .collect();
    let mut assumed: Vec<Atom> = assumed.into_iter().collect();
    assumed.sort_by_key(|a| names.text(*a));
    Conditions { clauses, assumed_nonzero: assumed.iter().map(|&a| names.text(a)).collect(), impossible }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scalar;

    #[test]
    fn normalize_gives_coprime_integers() {
        let mut names = AtomNames::new();
        let (a, b) = (Poly::atom(names.param("a")), Poly::atom(names.param("b")));
        let p = Poly::from_f64(-0.5) * a + Poly::from_f64(0.25) * b;
        assert_eq!(normalize(&p).to_text(&names), "2*a - b");
        assert_eq!(equation(&normalize(&p), &names).text, "2*a = b");
    }

    #[test]
    fn common_monomial_is_pulled_out() {
        let mut names = AtomNames::new();
        let (m, a, d) = (names.param("m"), names.param("a"), names.param("d"));
        let p = Poly::atom(m) * Poly::atom(a) * Poly::atom(d) * Poly::from_f64(3.0);
        let assume = Assumptions { masses: [m].into(), lengths: [a].into(), positive: [m].into() };
        let s = simplify(&p, &assume, &names).unwrap();
        assert_eq!(s.dropped, [m, a]);
        assert_eq!(s.alternatives, [Poly::atom(d)]);
        // m (d² + 1) = 0 cannot hold: m > 0 and d² + 1 > 0
        let q = Poly::atom(m) * (Poly::atom(d).pow(2) + Poly::one());
        let s = simplify(&q, &assume, &names).unwrap();
        assert!(s.alternatives.is_empty() && s.reason.is_some());
    }
}

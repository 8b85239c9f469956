//! Symbolic analysis of the GIM and the gravity vector in a model's named parameters: per
//! element the exact expression, its multiple-angle form, its exact class and joints, and
//! the conditions on the parameters that make it constant (or zero), simplified as a
//! designer writes them (`i32: constant ⇔ d3x = 0 and d3y = 0 (a2, m3 ≠ 0)`).
//!
//! # Method
//! The generic kernels run on the model's `Robot<Poly>` ([`crate::dynamics::gim_at`],
//! [`crate::dynamics::gravity_at`]); every element is an exact canonical polynomial in the
//! joint atoms and the parameters. Its basis functions are the harmonics of its
//! [`crate::symbolic::Fourier`] form times the powers of prismatic displacements; their
//! coefficients are polynomials in the parameters. An element is **constant ⇔ every
//! non-constant coefficient vanishes**; an off-diagonal element is **zero ⇔ in addition its
//! mean vanishes**. Each coefficient equation `P = 0` is simplified:
//!
//! 1. common monomial factors are pulled out: `m3*a2*d3x = 0` reads `m3 = 0 or a2 = 0 or d3x = 0`;
//! 2. factors that cannot vanish are dropped and stated: link masses (taken positive; the
//!    model's link masses are the symbols standing alone as a link's mass), and kinematic
//!    lengths (symbols of the joint placements) whose default value is not zero — the
//!    designer changes the mass distribution, not the geometry; a length without a default
//!    or with default 0 stays an alternative;
//! 3. what is left is an equation `expr = 0` with coprime integer coefficients (exact
//!    inputs), printed as `positive terms = negated negative terms`; one that is a sum of
//!    positive terms (masses, diagonal central inertias, even powers) with a term of masses
//!    and inertias alone cannot vanish: the target is impossible;
//! 4. an equation left with one alternative is used to eliminate: `d3x = 0` substitutes 0
//!    for d3x in the other equations, a linear one with a constant coefficient
//!    (`I3xx - I3yy = 0`) substitutes its solution; the result is an equivalent triangular
//!    system, deduplicated, with clauses implied by others removed.
//!
//! The conditions are exact: with exact coefficients (short decimals, multiples of 90°) the
//! equations are those of the model, not a numerical fit. Joints are 0-based in code and
//! 1-based in every printed or serialized field.

use super::ElementClass;
use crate::dynamics::{self, Workspace};
use crate::model::SymbolicModel;
use crate::spatial::JointKind;
use crate::symbolic::{Atom, AtomNames, Coefficient, Fourier, Harmonic, Monomial, Poly, Rational};
use crate::{Error, Result};
use serde_json::{json, Value};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// Options of [`analyze_symbolic`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SymbolicOptions {
    /// Values substituted for some symbols before the analysis (`--set a1=0`): the
    /// expressions and conditions are then in the remaining symbols.
    pub set: Vec<(String, f64)>,
}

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
    /// `d3x = 0 and d3y = 0 (a2, m3 ≠ 0)`; `always`; `never: <reason>`.
    pub fn text(&self) -> String {
        if let Some(r) = &self.impossible {
            return format!("never: {r}");
        }
        if self.clauses.is_empty() {
            return "always".to_string();
        }
        let parts: Vec<String> =
            self.clauses
                .iter()
                .map(|c| {
                    if c.alternatives.len() > 1 && self.clauses.len() > 1 {
                        format!("({})", c.text())
                    } else {
                        c.text()
                    }
                })
                .collect();
        let mut out = parts.join(" and ");
        if !self.assumed_nonzero.is_empty() {
            out.push_str(&format!(" ({} ≠ 0)", self.assumed_nonzero.join(", ")));
        }
        out
    }
    /// LaTeX of [`Conditions::text`].
    pub fn latex(&self) -> String {
        if let Some(r) = &self.impossible {
            return format!(r"\text{{never: {}}}", latex_text(r));
        }
        if self.clauses.is_empty() {
            return r"\text{always}".to_string();
        }
        let parts: Vec<String> = self
            .clauses
            .iter()
            .map(|c| if c.alternatives.len() > 1 { format!(r"\left({}\right)", c.latex()) } else { c.latex() })
            .collect();
        let mut out = parts.join(r" \land ");
        if !self.assumed_nonzero.is_empty() {
            out.push_str(&format!(r" \quad ({} \neq 0)", latex_text(&self.assumed_nonzero.join(", "))));
        }
        out
    }
    fn to_json(&self) -> Value {
        json!({
            "clauses": self.clause_texts(),
            "text": self.text(),
            "assumed_nonzero": self.assumed_nonzero,
            "possible": self.possible(),
            "reason": self.impossible,
        })
    }
}

/// Escape a plain string for `\text{...}`.
fn latex_text(s: &str) -> String {
    s.replace('\\', r"\textbackslash ").replace('_', r"\_").replace('≠', r"$\neq$")
}

/// One lower-triangular GIM element, analysed exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct SymbolicElement {
    /// 1-based row (≥ `col`).
    pub row: usize,
    /// 1-based column.
    pub col: usize,
    /// Zero, constant or varying, exactly.
    pub class: ElementClass,
    /// Joints (1-based) the element depends on.
    pub depends_on: Vec<usize>,
    /// The element as a polynomial (product form).
    pub poly: Poly,
    /// Its multiple-angle form.
    pub fourier: Fourier,
    /// The product form as text, grouped by the inertial parameters.
    pub expression: String,
    /// The product form in LaTeX, grouped the same way.
    pub latex: String,
    /// The multiple-angle form as text.
    pub fourier_text: String,
    /// The mean over the joint torus (at zero prismatic displacements) as a polynomial in
    /// the parameters.
    pub mean: Poly,
    /// Conditions that make the element constant.
    pub constant: Conditions,
    /// Off the diagonal: conditions that make it identically zero (all of them, including
    /// those of `constant`); `None` on the diagonal.
    pub zero: Option<Conditions>,
    /// Structural facts (parallel axes, no constant term for any parameters).
    pub notes: Vec<String>,
}

/// One component of the gravity vector, analysed exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct SymbolicGravity {
    /// 1-based joint.
    pub joint: usize,
    /// Zero, constant or varying.
    pub class: ElementClass,
    /// Joints (1-based) it depends on.
    pub depends_on: Vec<usize>,
    /// The component as a polynomial.
    pub poly: Poly,
    /// As text, grouped by the inertial parameters.
    pub expression: String,
    /// LaTeX of the same.
    pub latex: String,
}

/// The symbolic analysis of a model ([`analyze_symbolic`]).
#[derive(Clone, Debug)]
pub struct SymbolicAnalysis {
    /// Model name.
    pub model: String,
    /// Number of joints.
    pub dof: usize,
    /// Joint names, base to tip.
    pub joints: Vec<String>,
    /// Names of the parameters left symbolic (after `set`).
    pub parameters: Vec<String>,
    /// The name table of the polynomials.
    pub names: AtomNames,
    /// Every lower-triangular element, row by row (`(1,1), (2,1), (2,2), (3,1), ...`).
    pub elements: Vec<SymbolicElement>,
    /// Every element constant for all parameter values: then the Coriolis and centrifugal
    /// terms vanish identically.
    pub coriolis_vanishes: bool,
    /// The gravity vector is identically zero.
    pub gravity_vanishes: bool,
    /// The gravity vector, one entry per joint.
    pub gravity: Vec<SymbolicGravity>,
    /// Conditions for a gravity vector that vanishes (static balance).
    pub gravity_conditions: Conditions,
    /// Conditions for a constant GIM (every element).
    pub gim_constant: Conditions,
    /// Conditions for a constant and diagonal GIM.
    pub gim_constant_diagonal: Conditions,
    /// Pairs of revolute joints (1-based, ascending) whose axes stay parallel or anti-parallel.
    pub parallel_axes: Vec<[usize; 2]>,
    /// Statements about the result a reader should know.
    pub notes: Vec<String>,
}

impl SymbolicAnalysis {
    /// The element at 0-based (i, j), either order.
    pub fn element(&self, i: usize, j: usize) -> Option<&SymbolicElement> {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        if r >= self.dof {
            return None;
        }
        self.elements.get(r * (r + 1) / 2 + c)
    }

    /// The JSON object of `denoc analyze --symbolic --json`: `dof`,
    /// `elements` (row, col, class, depends_on, amplitude = null, expression, conditions,
    /// zero_conditions, and latex, fourier, mean, constant/zero condition objects, notes),
    /// `coriolis_vanishes`, `gravity_vanishes`, and `model`, `route`, `joints`,
    /// `parameters`, `gravity`, `gravity_conditions`, `gim_constant`,
    /// `gim_constant_diagonal`, `parallel_axes`, `notes`.
    pub fn to_json(&self) -> Value {
        let elements: Vec<Value> = self
            .elements
            .iter()
            .map(|e| {
                let zero_extra: Vec<String> = match &e.zero {
                    Some(z) => {
                        let have = e.constant.clause_texts();
                        z.clause_texts().into_iter().filter(|t| !have.contains(t)).collect()
                    }
                    None => Vec::new(),
                };
                json!({
                    "row": e.row,
                    "col": e.col,
                    "class": e.class.as_str(),
                    "depends_on": e.depends_on,
                    "amplitude": Value::Null,
                    "expression": e.expression,
                    "latex": e.latex,
                    "fourier": e.fourier_text,
                    "mean": e.mean.to_text(&self.names),
                    "conditions": e.constant.clause_texts(),
                    "zero_conditions": zero_extra,
                    "constant": e.constant.to_json(),
                    "zero": e.zero.as_ref().map(Conditions::to_json),
                    "notes": e.notes,
                })
            })
            .collect();
        let gravity: Vec<Value> = self
            .gravity
            .iter()
            .map(|g| {
                json!({
                    "joint": g.joint,
                    "class": g.class.as_str(),
                    "depends_on": g.depends_on,
                    "expression": g.expression,
                    "latex": g.latex,
                })
            })
            .collect();
        json!({
            "model": self.model,
            "route": "symbolic",
            "dof": self.dof,
            "joints": self.joints,
            "parameters": self.parameters,
            "elements": elements,
            "coriolis_vanishes": self.coriolis_vanishes,
            "gravity_vanishes": self.gravity_vanishes,
            "gravity": gravity,
            "gravity_conditions": self.gravity_conditions.to_json(),
            "gim_constant": self.gim_constant.to_json(),
            "gim_constant_diagonal": self.gim_constant_diagonal.to_json(),
            "parallel_axes": self.parallel_axes,
            "notes": self.notes,
        })
    }

    /// The expressions and conditions as one LaTeX `align*` block.
    pub fn to_latex(&self) -> String {
        let mut lines = Vec::new();
        for e in &self.elements {
            lines.push(format!(r"i_{{{}{}}} &= {}", e.row, e.col, e.latex));
            if e.class == ElementClass::Varying {
                lines.push(format!(r"&\text{{constant}} \iff {}", e.constant.latex()));
            }
            if let Some(z) = e.zero.as_ref().filter(|_| e.class != ElementClass::Zero) {
                lines.push(format!(r"&\text{{zero}} \iff {}", z.latex()));
            }
        }
        for g in &self.gravity {
            lines.push(format!(r"g_{{{}}} &= {}", g.joint, g.latex));
        }
        lines.push(format!(r"&\text{{constant GIM}} \iff {}", self.gim_constant.latex()));
        lines.push(format!(r"&\text{{constant diagonal GIM}} \iff {}", self.gim_constant_diagonal.latex()));
        lines.push(format!(r"&\text{{zero gravity}} \iff {}", self.gravity_conditions.latex()));
        format!("\\begin{{align*}}\n{}\n\\end{{align*}}\n", lines.join(" \\\\\n"))
    }
}

impl fmt::Display for SymbolicAnalysis {
    /// Every element (class, joints, expression, multiple-angle form, conditions), the
    /// gravity vector and the whole-GIM verdicts.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} ({} joints), symbolic analysis of the GIM in {} parameter{}",
            self.model,
            self.dof,
            self.parameters.len(),
            if self.parameters.len() == 1 { "" } else { "s" }
        )?;
        let joints = |d: &[usize]| d.iter().map(|j| format!("q{j}")).collect::<Vec<_>>().join(", ");
        for e in &self.elements {
            let name = format!("i{}{}", e.row, e.col);
            write!(f, "{name}: {}", e.class)?;
            if !e.depends_on.is_empty() {
                write!(f, " in {}", joints(&e.depends_on))?;
            }
            writeln!(f, "\n    = {}", e.expression)?;
            if e.class == ElementClass::Varying {
                writeln!(f, "    = {}   (multiple-angle form)", e.fourier_text)?;
                writeln!(f, "{name}: constant ⇔ {}", e.constant.text())?;
            }
            if let Some(z) = e.zero.as_ref().filter(|_| e.class != ElementClass::Zero) {
                writeln!(f, "{name}: zero ⇔ {}", z.text())?;
            }
            for n in &e.notes {
                writeln!(f, "    note: {n}")?;
            }
        }
        for g in &self.gravity {
            write!(f, "g{}: {}", g.joint, g.class)?;
            if !g.depends_on.is_empty() {
                write!(f, " in {}", joints(&g.depends_on))?;
            }
            writeln!(f, " = {}", g.expression)?;
        }
        writeln!(f, "constant GIM ⇔ {}", self.gim_constant.text())?;
        writeln!(f, "constant diagonal GIM ⇔ {}", self.gim_constant_diagonal.text())?;
        writeln!(f, "gravity zero (static balance) ⇔ {}", self.gravity_conditions.text())?;
        let yes = |b: bool| if b { "yes" } else { "no" };
        writeln!(f, "Coriolis/centrifugal terms vanish identically: {}", yes(self.coriolis_vanishes))?;
        writeln!(f, "gravity vanishes identically: {}", yes(self.gravity_vanishes))?;
        for n in &self.notes {
            writeln!(f, "note: {n}")?;
        }
        Ok(())
    }
}

/// What the simplification may assume of the parameters.
struct Assumptions {
    /// Link masses: positive.
    masses: BTreeSet<Atom>,
    /// Kinematic lengths with a non-zero default: taken as fixed and non-zero.
    lengths: BTreeSet<Atom>,
    /// Masses and diagonal central inertias: non-negative, positive for a physical link.
    positive: BTreeSet<Atom>,
}

impl Assumptions {
    fn from_model(model: &SymbolicModel) -> Assumptions {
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
    let mut common: Option<BTreeMap<Atom, u32>> = None;
    for t in p.terms() {
        let here: BTreeMap<Atom, u32> = t.factors().collect();
        common = Some(match common {
            None => here,
            Some(c) => c.into_iter().filter_map(|(a, e)| here.get(&a).map(|&f| (a, e.min(f)))).collect(),
        });
    }
    common.unwrap_or_default().into_iter().collect()
}

/// `p / mono` (every term divisible).
fn divide_monomial(p: &Poly, mono: &[(Atom, u32)]) -> Poly {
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

/// Solve the system `P_k = 0` into simplified conditions (see the module documentation).
fn solve(equations: Vec<Poly>, assume: &Assumptions, names: &AtomNames) -> Conditions {
    let mut pending: Vec<Poly> = equations.into_iter().filter(|p| !p.is_zero()).collect();
    let mut assumed: BTreeSet<Atom> = BTreeSet::new();
    let mut final_polys: Vec<Vec<Poly>> = Vec::new();
    let mut impossible = None;
    let mut zero_atoms: Vec<Atom> = Vec::new();
    loop {
        let simplified: Vec<Option<Simplified>> = pending.iter().map(|p| simplify(p, assume, names)).collect();
        if let Some(s) = simplified.iter().flatten().find(|s| s.alternatives.is_empty()) {
            impossible = s.reason.clone();
            assumed.extend(s.dropped.iter().copied());
            break;
        }
        // a lone-atom unit first, then a linear unit
        let units: Vec<(usize, Atom, Poly)> = simplified
            .iter()
            .enumerate()
            .filter_map(|(k, s)| s.as_ref().map(|s| (k, s)))
            .filter(|(_, s)| s.alternatives.len() == 1)
            .filter_map(|(k, s)| elimination(&s.alternatives[0], assume).map(|(a, v)| (k, a, v)))
            .collect();
        let pick = units.iter().find(|(_, _, v)| v.is_zero()).or_else(|| units.first()).cloned();
        let Some((k, atom, value)) = pick else {
            for s in simplified.into_iter().flatten() {
                assumed.extend(s.dropped);
                final_polys.push(s.alternatives);
            }
            break;
        };
        let s = simplified[k].as_ref().map(|s| (s.dropped.clone(), s.alternatives.clone()));
        if let Some((dropped, alternatives)) = s {
            assumed.extend(dropped);
            final_polys.push(alternatives);
        }
        if value.is_zero() {
            zero_atoms.push(atom);
        }
        pending = pending
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != k)
            .map(|(_, p)| p.substitute(atom, &value))
            .filter(|p| !p.is_zero())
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

/// The coefficients of the basis functions (harmonic × power of prismatic displacements) of
/// `p`: the mean first (zero if absent), then the varying ones.
fn basis_coefficients(fourier: &Fourier) -> (Poly, Vec<Poly>) {
    let mut by_basis: BTreeMap<(Harmonic, Monomial), Vec<(Monomial, Coefficient)>> = BTreeMap::new();
    for (h, coef) in fourier.terms() {
        for t in coef.terms() {
            let (q, rest): (Vec<_>, Vec<_>) = t.factors().partition(|(a, _)| matches!(a, Atom::Displacement(_)));
            by_basis.entry((h.clone(), Monomial::new(&q))).or_default().push((Monomial::new(&rest), *t.coefficient()));
        }
    }
    let mut mean = Poly::default();
    let mut varying = Vec::new();
    for ((h, q), terms) in by_basis {
        let c = Poly::sum_of_terms(terms);
        if h.is_constant() && q.is_one() {
            mean = c;
        } else if !c.is_zero() {
            varying.push(c);
        }
    }
    (mean, varying)
}

fn classify(p: &Poly) -> (ElementClass, Vec<usize>) {
    let depends_on: Vec<usize> = p.depends_on_joints().into_iter().map(|j| j + 1).collect();
    let class = if p.is_zero() {
        ElementClass::Zero
    } else if depends_on.is_empty() {
        ElementClass::Constant
    } else {
        ElementClass::Varying
    };
    (class, depends_on)
}

/// Analyse the GIM and the gravity vector of a symbolic model exactly, in its named
/// parameters (see the module documentation).
///
/// # Errors
/// [`Error::Parse`] (file `--set`) when a name in `options.set` is not a symbol of the
/// model; errors of the kernels (none for a valid model).
///
/// ```
/// use denoc::analysis::{symbolic::{analyze_symbolic, SymbolicOptions}, ElementClass};
/// use denoc::model::SymbolicModel;
/// let model = SymbolicModel::load("saha2006-fig3-symbolic", &Default::default()).unwrap();
/// let a = analyze_symbolic(&model, &SymbolicOptions::default()).unwrap();
/// let i32 = a.element(2, 1).unwrap();
/// assert_eq!(i32.class, ElementClass::Varying);
/// assert_eq!(i32.depends_on, [3]);
/// assert_eq!(i32.constant.text(), "d3x = 0 and d3y = 0 (a2, m3 ≠ 0)");
/// ```
pub fn analyze_symbolic(model: &SymbolicModel, options: &SymbolicOptions) -> Result<SymbolicAnalysis> {
    let robot = &model.robot;
    let n = robot.dof();
    let mut set: Vec<(Atom, f64)> = Vec::new();
    for (name, value) in &options.set {
        let Some(atom) = model.atom(name) else {
            let known: Vec<&str> = model.symbols.iter().map(|s| s.name.as_str()).collect();
            return Err(Error::Parse {
                file: "--set".to_string(),
                line: None,
                message: format!(
                    "'{name}' is not a symbol of {} ({})",
                    robot.name(),
                    if known.is_empty() {
                        "it has none".to_string()
                    } else {
                        format!("its symbols: {}", known.join(", "))
                    }
                ),
            });
        };
        if !value.is_finite() {
            return Err(Error::NonFinite { what: format!("--set {name}"), index: 0, value: *value });
        }
        set.push((atom, *value));
    }
    let fix = |p: &Poly| set.iter().fold(p.clone(), |acc, &(a, v)| acc.substitute_value(a, v));
    let assume = Assumptions::from_model(model);
    let names = &model.names;
    let inertial: Vec<Atom> = {
        let mut s: BTreeSet<Atom> = assume.masses.clone();
        for l in robot.links() {
            let i = &l.inertial.inertia;
            for c in [&i.xx, &i.yy, &i.zz, &i.xy, &i.xz, &i.yz] {
                s.extend(c.atoms().into_iter().filter(|a| a.is_param()));
            }
        }
        s.into_iter().collect()
    };

    let atoms = model.joint_atoms();
    let mut ws = Workspace::new(robot);
    let gim = dynamics::gim_at(robot, &mut ws, &atoms)?;
    let polys: Vec<Vec<Poly>> = (0..n).map(|r| (0..=r).map(|c| fix(gim.at(r, c))).collect()).collect();
    let gravity_polys: Vec<Poly> = dynamics::gravity_at(robot, &mut ws, &atoms)?.iter().map(fix).collect();
    let parallel = parallel_axes(model, &mut ws)?;

    let mut elements = Vec::with_capacity(n * (n + 1) / 2);
    let mut all_varying = Vec::new();
    let mut all_means = Vec::new();
    for (r, row) in polys.iter().enumerate() {
        for (c, p) in row.iter().enumerate() {
            let (class, depends_on) = classify(p);
            let fourier = p.fourier();
            let (mean, varying) = basis_coefficients(&fourier);
            all_varying.extend(varying.iter().cloned());
            let constant = solve(varying.clone(), &assume, names);
            let mut notes = Vec::new();
            let is_parallel = parallel.iter().find(|(pair, _)| *pair == [c + 1, r + 1]);
            let zero = (r != c).then(|| {
                all_means.push(mean.clone());
                let mut z = solve(varying.iter().cloned().chain([mean.clone()]).collect(), &assume, names);
                if let Some((_, sign)) = is_parallel {
                    let why = format!(
                        "joints {} and {} have {} axes: the mean of i{}{} is {}the composite inertia of {} about axis {}",
                        c + 1,
                        r + 1,
                        if *sign > 0.0 { "parallel" } else { "anti-parallel" },
                        r + 1,
                        c + 1,
                        if *sign > 0.0 { "" } else { "minus " },
                        if r + 1 == n { format!("link {n}") } else { format!("links {}..{n}", r + 1) },
                        r + 1
                    );
                    notes.push(format!("{why}, so it can be made constant but never zero"));
                    z.impossible.get_or_insert(why);
                }
                z
            });
            if r != c && mean.is_zero() && class != ElementClass::Zero {
                notes.push(
                    "no constant term for any parameters: its mean over the joint angles is identically 0, so it is zero as soon as it is constant"
                        .to_string(),
                );
            }
            elements.push(SymbolicElement {
                row: r + 1,
                col: c + 1,
                class,
                depends_on,
                expression: p.to_grouped_text(names, &inertial),
                latex: p.to_grouped_latex(names, &inertial),
                fourier_text: fourier.to_text(names),
                poly: p.clone(),
                fourier,
                mean,
                constant,
                zero,
                notes,
            });
        }
    }
    let gim_constant = solve(all_varying.clone(), &assume, names);
    let mut gim_constant_diagonal = solve(all_varying.into_iter().chain(all_means).collect(), &assume, names);
    if let Some(([c, r], _)) = parallel.first() {
        gim_constant_diagonal.impossible.get_or_insert(format!(
            "joints {c} and {r} have parallel axes: i{r}{c} has the composite inertia about axis {r} as its mean"
        ));
    }

    let mut gravity = Vec::with_capacity(n);
    let mut gravity_equations = Vec::new();
    for (k, p) in gravity_polys.iter().enumerate() {
        let (class, depends_on) = classify(p);
        let (mean, varying) = basis_coefficients(&p.fourier());
        gravity_equations.push(mean);
        gravity_equations.extend(varying);
        gravity.push(SymbolicGravity {
            joint: k + 1,
            class,
            depends_on,
            poly: p.clone(),
            expression: p.to_grouped_text(names, &inertial),
            latex: p.to_grouped_latex(names, &inertial),
        });
    }
    let gravity_conditions = solve(gravity_equations, &assume, names);

    let coriolis_vanishes = elements.iter().all(|e| e.class != ElementClass::Varying);
    let gravity_vanishes = gravity.iter().all(|g| g.class == ElementClass::Zero);
    let fixed: BTreeSet<Atom> = set.iter().map(|&(a, _)| a).collect();
    let parameters: Vec<String> =
        model.symbols.iter().filter(|s| !fixed.contains(&s.atom)).map(|s| s.name.clone()).collect();
    let mut notes = vec![format!(
        "symbolic route: exact canonical polynomials; conditions take link masses positive{}",
        if assume.lengths.is_empty() {
            String::new()
        } else {
            let mut l: Vec<String> = assume.lengths.iter().map(|&a| names.text(a)).collect();
            l.sort();
            format!(" and the non-zero kinematic lengths of the model ({}) as fixed", l.join(", "))
        }
    )];
    if n > 0 {
        notes.push("no element depends on joint 1".to_string());
    }
    if !polys.iter().flatten().all(Poly::is_exact) {
        notes.push(format!(
            "some coefficients are inexact (an input was not a short decimal): their zero tests use the relative tolerance {:e}",
            crate::symbolic::INEXACT_RELATIVE_TOLERANCE
        ));
    }
    Ok(SymbolicAnalysis {
        model: robot.name().to_string(),
        dof: n,
        joints: robot.joint_names(),
        parameters,
        names: names.clone(),
        elements,
        coriolis_vanishes,
        gravity_vanishes,
        gravity,
        gravity_conditions,
        gim_constant,
        gim_constant_diagonal,
        parallel_axes: parallel.iter().map(|(p, _)| *p).collect(),
        notes,
    })
}

/// Revolute pairs (1-based, ascending) whose axes stay parallel (+1) or anti-parallel (−1):
/// the cosine between the axes, a polynomial in the joints between them, is the constant ±1.
fn parallel_axes(model: &SymbolicModel, ws: &mut Workspace<Poly>) -> Result<Vec<([usize; 2], f64)>> {
    let robot = &model.robot;
    ws.set_positions(robot, &model.joint_atoms())?;
    let frames = dynamics::forward_kinematics_at_positions(robot, ws);
    let axes: Vec<_> = frames.iter().map(|f| f.rotation.col(2)).collect();
    let mut out = Vec::new();
    for r in 0..robot.dof() {
        for c in 0..r {
            let revolute = |k: usize| robot.joints()[k].kind == JointKind::Revolute;
            if !(revolute(r) && revolute(c)) {
                continue;
            }
            if let Some(cos) = axes[r].dot(&axes[c]).constant() {
                let x = cos.to_f64();
                if (x.abs() - 1.0).abs() < 1e-12 {
                    out.push(([c + 1, r + 1], x.signum()));
                }
            }
        }
    }
    Ok(out)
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

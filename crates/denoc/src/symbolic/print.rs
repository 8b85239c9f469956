//! Text and LaTeX forms of polynomials: the plain sum of products and the form grouped by
//! parameters (the paper's `m3*(0.09 + 0.12*C3)`).

use super::atom::{Atom, AtomNames};
use super::coefficient::Coefficient;
use super::poly::Poly;
use std::collections::BTreeMap;

/// One term to print: coefficient and rendered factors.
pub(super) type Item = (Coefficient, Vec<String>);

/// Output notation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Style {
    Text,
    Latex,
}

impl Style {
    fn product_separator(self) -> &'static str {
        match self {
            Style::Text => "*",
            Style::Latex => " ",
        }
    }
}

/// `atom^e` in the style.
pub(super) fn power(names: &AtomNames, atom: Atom, e: u32, style: Style) -> String {
    match (style, e) {
        (Style::Text, 1) => names.text(atom),
        (Style::Text, _) => format!("{}^{e}", names.text(atom)),
        (Style::Latex, 1) => names.latex(atom),
        (Style::Latex, _) => format!("{}^{{{e}}}", names.latex(atom)),
    }
}

/// A nonnegative coefficient in the style.
fn number(c: &Coefficient, style: Style) -> String {
    match (style, c.rational()) {
        (Style::Latex, Some(r)) if r.den() != 1 && r.to_string().contains('/') => {
            format!(r"\frac{{{}}}{{{}}}", r.num(), r.den())
        }
        _ => c.to_string(),
    }
}

/// Write `Σ coefficient · Π factors`, signs folded into the joins (`a - 2*b`), unit
/// coefficients left out; `0` for no items.
pub(super) fn sum_of_products(items: &[Item], style: Style) -> String {
    if items.is_empty() {
        return "0".to_string();
    }
    let mut out = String::new();
    for (k, (coef, factors)) in items.iter().enumerate() {
        let negative = coef.is_negative();
        let magnitude = if negative { coef.neg() } else { *coef };
        match (k, negative) {
            (0, true) => out.push('-'),
            (0, false) => {}
            (_, true) => out.push_str(" - "),
            (_, false) => out.push_str(" + "),
        }
        let mut parts: Vec<String> = Vec::with_capacity(factors.len() + 1);
        if !magnitude.is_one() || factors.is_empty() {
            parts.push(number(&magnitude, style));
        }
        parts.extend(factors.iter().cloned());
        out.push_str(&parts.join(style.product_separator()));
    }
    out
}

fn items(p: &Poly, names: &AtomNames, style: Style) -> Vec<Item> {
    p.terms().map(|t| (*t.coefficient(), t.factors().map(|(a, e)| power(names, a, e, style)).collect())).collect()
}

fn grouped(p: &Poly, names: &AtomNames, outer: &[Atom], style: Style) -> String {
    // outer monomial → inner terms
    let mut groups: BTreeMap<Vec<(Atom, u32)>, Vec<Item>> = BTreeMap::new();
    let mut sorted = outer.to_vec();
    sorted.sort_unstable();
    let is_outer = |a: &Atom| sorted.binary_search(a).is_ok();
    for t in p.terms() {
        let (out_f, in_f): (Vec<_>, Vec<_>) = t.factors().partition(|(a, _)| is_outer(a));
        let inner = in_f.iter().map(|&(a, e)| power(names, a, e, style)).collect();
        groups.entry(out_f).or_default().push((*t.coefficient(), inner));
    }
    let mut top: Vec<Item> = Vec::new();
    for (out_f, inner) in groups {
        let head: Vec<String> = out_f.iter().map(|&(a, e)| power(names, a, e, style)).collect();
        if head.is_empty() || inner.len() == 1 {
            for (c, mut f) in inner {
                let mut factors = head.clone();
                factors.append(&mut f);
                top.push((c, factors));
            }
        } else {
            let mut factors = head;
            let (open, close) = match style {
                Style::Text => ("(", ")"),
                Style::Latex => (r"\left(", r"\right)"),
            };
            factors.push(format!("{open}{}{close}", sum_of_products(&inner, style)));
            top.push((Coefficient::ONE, factors));
        }
    }
    sum_of_products(&top, style)
}

impl Poly {
    /// Plain text as a sum of products in canonical order: `2*m3*C2^2 - 0.5*S3 + 1`-style,
    /// parameters by their names in `names`, joint atoms as `C1`, `S1`, `q1` (1-based).
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, AtomNames, Poly}, Scalar};
    /// let mut names = AtomNames::new();
    /// let m3 = Poly::atom(names.param("m3"));
    /// let c3 = Poly::atom(Atom::Cos(2));
    /// let p = m3.clone() * Poly::from_f64(0.12) * c3.clone() * c3 - m3 + Poly::from_f64(0.5);
    /// assert_eq!(p.to_text(&names), "0.5 - m3 + 0.12*m3*C3^2");
    /// ```
    pub fn to_text(&self, names: &AtomNames) -> String {
        sum_of_products(&items(self, names, Style::Text), Style::Text)
    }
    /// LaTeX of [`Poly::to_text`] (math mode content, no `$`).
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, AtomNames, Poly}, Scalar};
    /// let names = AtomNames::new();
    /// let p = Poly::rational(1, 3).unwrap() * Poly::atom(Atom::Cos(1)).pow(2) - Poly::atom(Atom::Sin(0));
    /// assert_eq!(p.to_latex(&names), r"-S_{1} + \frac{1}{3} C_{2}^{2}");
    /// ```
    pub fn to_latex(&self, names: &AtomNames) -> String {
        sum_of_products(&items(self, names, Style::Latex), Style::Latex)
    }
    /// Text grouped by the `outer` atoms (typically the inertial parameters): terms with the
    /// same product of outer atoms are collected in parentheses, the paper's product form.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, AtomNames, Poly}, Scalar};
    /// let mut names = AtomNames::new();
    /// let (m3, izz) = (names.param("m3"), names.param("I3zz"));
    /// let c3 = Poly::atom(Atom::Cos(2));
    /// let p = Poly::atom(izz) + Poly::atom(m3) * (Poly::from_f64(0.09) + Poly::from_f64(0.12) * c3);
    /// assert_eq!(p.to_grouped_text(&names, &[m3, izz]), "m3*(0.09 + 0.12*C3) + I3zz");
    /// ```
    pub fn to_grouped_text(&self, names: &AtomNames, outer: &[Atom]) -> String {
        grouped(self, names, outer, Style::Text)
    }
    /// LaTeX of [`Poly::to_grouped_text`].
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, AtomNames, Poly}, Scalar};
    /// let mut names = AtomNames::new();
    /// let m2 = names.param("m2");
    /// let p = Poly::atom(m2) * (Poly::one() + Poly::atom(Atom::Cos(1)));
    /// assert_eq!(p.to_grouped_latex(&names, &[m2]), r"m_{2} \left(1 + C_{2}\right)");
    /// ```
    pub fn to_grouped_latex(&self, names: &AtomNames, outer: &[Atom]) -> String {
        grouped(self, names, outer, Style::Latex)
    }
    /// A JSON form for tools: every term with its coefficient (exact ones as the text
    /// of [`super::Rational`]: `"0.4318"`, `"1/3"`), whether it is
    /// exact, its `f64` value, and its factors as `[name, exponent]` pairs.
    ///
    /// ```
    /// use denoc::{symbolic::{Atom, AtomNames, Poly}, Scalar};
    /// let mut names = AtomNames::new();
    /// let p = Poly::from_f64(0.4318) * Poly::atom(names.param("m2")) * Poly::atom(Atom::Cos(1));
    /// let json = p.to_json(&names);
    /// assert_eq!(json["terms"][0]["coefficient"], "0.4318");
    /// assert_eq!(json["terms"][0]["exact"], true);
    /// assert_eq!(json["terms"][0]["factors"][1][0], "C2");
    /// assert_eq!(json["text"], "0.4318*m2*C2");
    /// ```
    pub fn to_json(&self, names: &AtomNames) -> serde_json::Value {
        let terms: Vec<serde_json::Value> = self
            .terms()
            .map(|t| {
                let c = t.coefficient();
                let factors: Vec<serde_json::Value> =
                    t.factors().map(|(a, e)| serde_json::json!([names.text(a), e])).collect();
                serde_json::json!({
                    "coefficient": c.to_string(),
                    "exact": c.is_exact(),
                    "value": c.to_f64(),
                    "factors": factors,
                })
            })
            .collect();
        serde_json::json!({ "text": self.to_text(names), "terms": terms })
    }
}

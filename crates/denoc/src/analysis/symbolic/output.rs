//! The output formats of the symbolic analysis: text ([`std::fmt::Display`]), LaTeX and JSON.

use super::{Conditions, SymbolicAnalysis};
use crate::analysis::ElementClass;
use serde_json::{json, Value};
use std::fmt;

impl SymbolicAnalysis {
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

impl Conditions {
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

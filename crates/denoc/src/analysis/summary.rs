//! The result types of the numeric analysis, their summaries and their text form.

use super::columns::Starts;
use super::fourier::{self, TrigPoly};
use super::{extrema, EXPRESSION_DIGITS};
use crate::spatial::JointKind;
use crate::Result;
use serde::Serialize;
use std::fmt;

/// Class of a GIM element or gravity component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ElementClass {
    /// Identically zero.
    Zero,
    /// Constant and non-zero.
    Constant,
    /// Depends on the configuration.
    Varying,
}

impl ElementClass {
    /// `"zero"`, `"constant"` or `"varying"`.
    pub fn as_str(self) -> &'static str {
        match self {
            ElementClass::Zero => "zero",
            ElementClass::Constant => "constant",
            ElementClass::Varying => "varying",
        }
    }
}

impl fmt::Display for ElementClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What is known of one scalar function of the configuration (a GIM element or a gravity
/// component): its Fourier form and what follows from it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FunctionAnalysis {
    /// Zero, constant or varying.
    pub class: ElementClass,
    /// Joints (1-based) some term depends on.
    pub depends_on: Vec<usize>,
    /// The constant term: the mean over every revolute angle (at zero prismatic displacement).
    pub mean: f64,
    /// Largest minus smallest value over the joint space (revolute joints over the full
    /// circle, prismatic joints between their limits); `None` when unbounded (a prismatic
    /// joint without limits). Exact when [`FunctionAnalysis::amplitude_exact`], otherwise
    /// found by coordinate ascent from the best grid samples: a lower bound of the true
    /// amplitude, reached when the search finds the global extrema.
    pub amplitude: Option<f64>,
    /// True when `amplitude` is exact (the function depends on at most one joint).
    pub amplitude_exact: bool,
    /// A guaranteed upper bound of the amplitude: `2 Σ |c_t| sup |basis_t|` over the
    /// non-constant terms.
    pub amplitude_bound: Option<f64>,
    /// Smallest value found (with `amplitude`).
    pub min: Option<f64>,
    /// Largest value found (with `amplitude`).
    pub max: Option<f64>,
    /// The scale the zero tolerance is relative to.
    pub scale: f64,
    /// The multiple-angle Fourier form as text, `EXPRESSION_DIGITS` significant digits.
    pub expression: String,
    /// The exact (to rounding) Fourier form; serialized as `terms`.
    #[serde(flatten)]
    pub fourier: TrigPoly,
}

/// One lower-triangular GIM element.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ElementAnalysis {
    /// 1-based row (≥ `col`).
    pub row: usize,
    /// 1-based column.
    pub col: usize,
    /// Class, dependence, amplitude and Fourier form.
    #[serde(flatten)]
    pub value: FunctionAnalysis,
    /// Linear equations in the standard inertial parameters (see [`super::StandardParameter`]) that
    /// make the element constant, one independent equation per line; empty when the element
    /// is already constant or when [`super::AnalyzeOptions::conditions`] is off. For the numeric
    /// route these are in the compiled link frames; the symbolic route states them in the
    /// model's named parameters.
    pub conditions: Vec<String>,
    /// Off the diagonal: the further equation that makes the constant term vanish (the
    /// element then is zero); empty on the diagonal or when the mean is zero already.
    pub zero_conditions: Vec<String>,
}

/// One component of the gravity vector g(q).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GravityAnalysis {
    /// 1-based joint.
    pub joint: usize,
    /// Class, dependence, amplitude and Fourier form.
    #[serde(flatten)]
    pub value: FunctionAnalysis,
}

/// A pair of joints and how their GIM element behaves.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Coupling {
    /// The two joints, 1-based, ascending.
    pub joints: [usize; 2],
    /// Class of their off-diagonal element: zero = decoupled.
    pub class: ElementClass,
}

/// Two revolute joints whose axes stay parallel (or anti-parallel) in every configuration.
///
/// Their element `i_rc` can be made constant but never zero: its mean equals `sign` times the
/// mean of the later joint's diagonal element, the composite inertia of the links beyond it
/// about its axis (> 0 for a physical arm). (Average `i_rc = Σ_{k≥r} e_rᵀ I_k e_c + m_k (e_r ×
/// ρ_rk)·(e_c × ρ_ck)` over θ_r: the part linear in the off-axis mass-centre offsets averages
/// out, what is left is `±i_rr`.)
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ParallelAxes {
    /// The two joints, 1-based, ascending.
    pub joints: [usize; 2],
    /// +1 for parallel, −1 for anti-parallel axes.
    pub sign: f64,
    /// Mean of their element.
    pub element_mean: f64,
    /// Mean of the later joint's diagonal element.
    pub diagonal_mean: f64,
}

/// The numeric analysis of an arm's GIM and gravity vector ([`super::analyze`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analysis {
    /// Model name.
    pub model: String,
    /// Number of joints.
    pub dof: usize,
    /// Joint names, base to tip.
    pub joints: Vec<String>,
    /// `"numeric"`.
    pub route: &'static str,
    /// The relative zero tolerance used.
    pub tolerance: f64,
    /// Every lower-triangular element, row by row (`(1,1), (2,1), (2,2), (3,1), ...`).
    pub elements: Vec<ElementAnalysis>,
    /// True when every element is constant: then, and only then, the Coriolis and
    /// centrifugal terms vanish for all velocities (Christoffel identity
    /// `Γ_ijk + Γ_jik = ∂_k M_ij`, docs/theory.md).
    pub coriolis_vanishes: bool,
    /// True when the gravity vector is identically zero (the arm is statically balanced).
    pub gravity_vanishes: bool,
    /// The gravity vector, one entry per joint.
    pub gravity: Vec<GravityAnalysis>,
    /// Joints (1-based) some gravity component depends on.
    pub gravity_depends_on: Vec<usize>,
    /// Every pair of joints with the class of their element.
    pub coupling: Vec<Coupling>,
    /// Pairs of revolute joints with parallel axes in every configuration.
    pub parallel_axes: Vec<ParallelAxes>,
    /// Largest coefficient set to zero, relative to its element's scale.
    pub max_dropped: f64,
    /// Largest coefficient outside the structural degree bounds (degree ≤ 1 in the joints
    /// between the element's two joints), relative to its element's scale.
    pub structure_residual: f64,
    /// Number of kernel evaluations (GIM and gravity) made.
    pub evaluations: usize,
    /// Statements about the result a reader should know.
    pub notes: Vec<String>,
}

impl Analysis {
    /// The element at 0-based (i, j), either order.
    pub fn element(&self, i: usize, j: usize) -> Option<&ElementAnalysis> {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        if r >= self.dof {
            return None;
        }
        self.elements.get(r * (r + 1) / 2 + c)
    }

    /// Serialize as the JSON object of `denoc analyze --json`.
    ///
    /// # Errors
    /// Never in practice (serde_json failing on a plain struct); reported as
    /// [`crate::Error::Output`].
    pub fn to_json(&self) -> Result<String> {
        crate::json::to_string_pretty(self)
    }
}

/// Notes for the reader of an analysis.
pub(super) fn notes(a: &Analysis) -> Vec<String> {
    let mut notes = vec![format!(
        "numeric route: Fourier coefficients from exact grid sampling of the DeNOC GIM; coefficients below {:e} of an element's scale count as zero (largest dropped: {:.1e}); exact classes and conditions in named parameters come from the symbolic route",
        a.tolerance, a.max_dropped
    )];
    if a.dof > 0 {
        notes.push("no element depends on joint 1 (rotating or sliding the whole arm about/along axis 1 leaves its inertia about that axis unchanged)".to_string());
    }
    for p in &a.parallel_axes {
        let (r, c) = (p.joints[1], p.joints[0]);
        notes.push(format!(
            "joints {c} and {r} have {} axes: the mean of element ({r}, {c}) is {}the mean of i{r}{r}, the composite inertia about axis {r} ({}), so it can be made constant but never zero",
            if p.sign > 0.0 { "parallel" } else { "anti-parallel" },
            if p.sign > 0.0 { "" } else { "minus " },
            fourier::format_significant(p.element_mean, EXPRESSION_DIGITS),
        ));
    }
    if a.coriolis_vanishes {
        notes.push(
            "every element is constant: the Coriolis and centrifugal terms vanish for all velocities".to_string(),
        );
    }
    if a.elements.iter().any(|e| !e.conditions.is_empty() || !e.zero_conditions.is_empty()) {
        notes.push(STANDARD_PARAMETER_NOTE.to_string());
    }
    notes
}

/// What the names in the numeric conditions mean (one meaning per name across denoc:
/// `crate::model::parameters`).
pub const STANDARD_PARAMETER_NOTE: &str = "conditions are in the standard parameters of each compiled link frame k (origin on joint axis k, z along it): m_k mass, h_kx..h_kz = m_k c_k first moment, IO_kxx..IO_kyz inertia about the frame origin O_k (not the central inertia I_kxx of a model file)";

/// Class, dependence, mean and amplitude of a Fourier form.
pub(super) fn summarize(
    poly: TrigPoly,
    scale: f64,
    limits: &[Option<(f64, f64)>],
    starts: &Starts,
) -> FunctionAnalysis {
    let class = if poly.is_zero() {
        ElementClass::Zero
    } else if poly.is_constant() {
        ElementClass::Constant
    } else {
        ElementClass::Varying
    };
    let depends_on: Vec<usize> = poly.depends_on().iter().map(|k| k + 1).collect();
    let mean = poly.constant();
    let (amplitude, amplitude_exact, min, max, amplitude_bound) = if class == ElementClass::Varying {
        let bound = amplitude_bound(&poly, limits);
        match extrema::range(&poly, limits, &starts.max, &starts.min, scale) {
            Some(r) => (Some(r.max - r.min), r.exact, Some(r.min), Some(r.max), bound),
            None => (None, false, None, None, None),
        }
    } else {
        (Some(0.0), true, Some(mean), Some(mean), Some(0.0))
    };
    FunctionAnalysis {
        class,
        depends_on,
        mean,
        amplitude,
        amplitude_exact,
        amplitude_bound,
        min,
        max,
        scale,
        expression: poly.to_text(EXPRESSION_DIGITS),
        fourier: poly,
    }
}

/// `2 Σ |c_t| Π_prismatic R_k^{d_k}` over the non-constant terms, R_k = max(|lower|, |upper|);
/// `None` when a prismatic joint with a non-zero power has no limits.
fn amplitude_bound(poly: &TrigPoly, limits: &[Option<(f64, f64)>]) -> Option<f64> {
    let mut sum = 0.0;
    for t in poly.terms.iter().filter(|t| !t.is_constant()) {
        let mut sup = 1.0;
        for (k, &h) in t.index.iter().enumerate() {
            if poly.kinds[k] == JointKind::Prismatic && h != 0 {
                let (lo, hi) = limits[k]?;
                sup *= lo.abs().max(hi.abs()).powi(h);
            }
        }
        sum += t.coefficient.abs() * sup;
    }
    Some(2.0 * sum)
}

impl fmt::Display for Analysis {
    /// A human-readable report: one line per element, then gravity and the verdicts.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{} ({} joints), numeric analysis of the GIM", self.model, self.dof)?;
        for e in &self.elements {
            let v = &e.value;
            write!(f, "i{}{}: {}", e.row, e.col, v.class)?;
            if !v.depends_on.is_empty() {
                let joints: Vec<String> = v.depends_on.iter().map(|j| format!("q{j}")).collect();
                write!(f, " in {}", joints.join(", "))?;
                if let Some(a) = v.amplitude {
                    write!(f, ", amplitude {}", fourier::format_significant(a, EXPRESSION_DIGITS))?;
                }
            }
            writeln!(f, "\n    = {}", v.expression)?;
            for c in &e.conditions {
                writeln!(f, "    constant if {c}")?;
            }
            for c in &e.zero_conditions {
                writeln!(f, "    zero if also {c}")?;
            }
        }
        for g in &self.gravity {
            let joints: Vec<String> = g.value.depends_on.iter().map(|j| format!("q{j}")).collect();
            let within = if joints.is_empty() { String::new() } else { format!(" in {}", joints.join(", ")) };
            writeln!(f, "g{}: {}{within} = {}", g.joint, g.value.class, g.value.expression)?;
        }
        writeln!(
            f,
            "Coriolis/centrifugal terms vanish identically: {}",
            if self.coriolis_vanishes { "yes" } else { "no" }
        )?;
        writeln!(f, "gravity vanishes identically: {}", if self.gravity_vanishes { "yes" } else { "no" })?;
        for n in &self.notes {
            writeln!(f, "note: {n}")?;
        }
        Ok(())
    }
}

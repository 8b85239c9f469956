//! Symbolic analysis of the GIM and the gravity vector in a model's named parameters: per
//! element the exact expression, its multiple-angle form, its exact class and joints, and
//! the conditions on the parameters that make it constant (or zero), simplified as a
//! designer writes them (`i32: constant ⇔ d3x = 0 and d3y = 0 (a2, m3 ≠ 0)`).
//!
//! # Method
//! The generic kernels run on the model's `Robot<Poly>` ([`crate::dynamics::gim_from_positions`],
//! [`crate::dynamics::gravity_from_positions`]); every element is an exact canonical polynomial in the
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
//!
//! # Size
//! The number of terms grows like 5^(n−1) with the number of joints n; before the kernels
//! run, [`estimate_size`] bounds the memory the analysis needs and [`analyze_symbolic`]
//! refuses past [`SymbolicOptions::max_memory_bytes`].
//!
//! # Files
//! `element.rs` runs the kernels and analyses each element, `conditions.rs` is the
//! conditions solver, `output.rs` the text, LaTeX and JSON forms, `size.rs` the bound.

mod conditions;
mod element;
mod output;
mod size;

pub use conditions::{Clause, Conditions, Equation};
pub use element::analyze_symbolic;
pub use size::{
    estimate_size, SizeEstimate, BASE_BYTES, BYTES_GROWTH_PER_JOINT, BYTES_PER_TERM_AT_7_JOINTS,
    DEFAULT_MAX_MEMORY_BYTES,
};

use super::ElementClass;
use crate::symbolic::{AtomNames, Fourier, Poly};

/// Options of [`analyze_symbolic`].
#[derive(Clone, Debug, PartialEq)]
pub struct SymbolicOptions {
    /// Values substituted for some symbols before the analysis (e.g. `("a1", 0.0)`): the
    /// expressions and conditions are then in the remaining symbols.
    pub set: Vec<(String, f64)>,
    /// Largest memory the analysis may need by [`estimate_size`]; a larger problem gives
    /// [`crate::Error::TooLarge`] (unit `"bytes"`) before anything is computed. Default
    /// [`DEFAULT_MAX_MEMORY_BYTES`].
    pub max_memory_bytes: u64,
}

impl Default for SymbolicOptions {
    fn default() -> Self {
        SymbolicOptions { set: Vec::new(), max_memory_bytes: DEFAULT_MAX_MEMORY_BYTES }
    }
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
    /// Wall time of each phase of the analysis (the kernels, the multiple-angle forms, the
    /// conditions, the printed forms), in the order first met: a profile, not part of the
    /// result (not serialized).
    pub timings: Vec<(&'static str, std::time::Duration)>,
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
}

//! Numeric analysis of the generalized inertia matrix: the exact Fourier form of every
//! element, its class (zero / constant / varying), the joints it depends on, the size of its
//! variation, the coupling map, the Coriolis and gravity verdicts, and the linear system
//! `A π = 0` over the standard inertial parameters whose solutions make chosen elements
//! configuration-invariant ([`invariance_system`]).
//!
//! # Why a grid gives exact coefficients
//! Element (r, c), r ≥ c (0-based), of the GIM is `i_rc = p_rᵀ M̃_r A_rc p_c` (eq. 7). In the
//! frame of link r, `p_r` is constant, the composite inertia `M̃_r` depends only on the joints
//! after r (each through one congruence `Xᵀ M X`, so with degree ≤ 2) and the transported rate
//! `A_rc p_c` only on joints c+1..=r (each through one factor, degree ≤ 1). So (`docs/theory.md#degree-bounds`):
//!
//! * `i_rc` does not depend on joints 0..=c — the GIM never depends on the first joint;
//! * it has degree ≤ 1 in joints c+1..=r and degree ≤ 2 in joints r+1..n−1 — trigonometric
//!   degree for revolute joints, polynomial degree in the displacement for prismatic ones.
//!
//! Column c of the GIM is therefore sampled by [`crate::dynamics::gim_at`] on the product grid
//! of 5 equally spaced angles per revolute joint and the displacements {−1, 0, 1} m per
//! prismatic joint among joints c+1..n−1, and a separable DFT / inverse-Vandermonde transform
//! gives its coefficients exactly up to rounding (5 samples resolve harmonics −2..=2, 3 points a
//! quadratic). The between-joint bound (degree ≤ 1) is not assumed: the transform measures
//! the coefficients outside it, and [`Analysis::structure_residual`] reports the largest (it is
//! rounding noise). The gravity vector has degree ≤ 1 in every joint (it involves one rotation
//! per joint and the composite first moments), and is sampled on 3 angles per revolute joint
//! and {−1, 1} m per prismatic joint, over all joints.
//!
//! Cost: one GIM evaluation per point of column 0's grid — 5^(n−1) for n revolute joints,
//! 15 625 for a 7-joint arm — serves every column (column c's grid is a block of it), plus
//! 3^n gravity evaluations. Arms whose grid exceeds [`AnalyzeOptions::max_grid_points`] are
//! refused (use the symbolic route or analyse a sub-chain). Measured times:
//! `docs/benchmarks.md`, "Analysis".
//!
//! # Amplitudes
//! `max − min` over the joint space (see [`FunctionAnalysis::amplitude`]): exact for a function
//! of one joint (the critical points of a degree-2 trigonometric polynomial are the roots of a
//! quartic); otherwise a damped Newton ascent from the best discrete local extrema of the grid
//! samples, whose result is the value at a point actually reached — a lower bound of the true
//! amplitude — reported with the guaranteed upper bound `2 Σ |c|`.
//!
//! # Tolerance
//! The coefficients are floating-point numbers: a coefficient is set to zero when its
//! magnitude is at most [`AnalyzeOptions::tolerance`] (default [`DEFAULT_TOLERANCE`] = 1e-12)
//! times the element's scale `sqrt(s_r s_c)`, where `s_k` is the largest value of the diagonal
//! element `i_kk` on its grid (`|i_rc| ≤ sqrt(i_rr i_cc)` for a positive-definite matrix). The
//! largest coefficient so dropped is reported ([`Analysis::max_dropped`]) to show the margin.
//! Classes are thus decided numerically; **exact classification is the job of the symbolic
//! route** (crate::symbolic), which works with exact rational coefficients.
//!
//! Joints are 0-based in code; every serialized or printed field (`row`, `col`,
//! `depends_on`, `q1..qn` in expressions) is 1-based, as in the paper.

mod balance;
mod extrema;
mod fourier;
mod invariance;
pub mod symbolic;

pub use balance::{balance_system, exact_bounds, BalanceSystem, ExactBounds};
pub use fourier::{Term, TrigPoly, Wave};
pub use invariance::{
    invariance_system, invariance_system_with, standard_parameters, InvarianceSystem, ParamLabel, RowLabel,
    StandardParameter, Target, RANK_TOLERANCE,
};
pub use symbolic::{analyze_symbolic, SymbolicAnalysis, SymbolicElement, SymbolicOptions};

use crate::dynamics::{self, JointPosition, Workspace};
use crate::spatial::JointKind;
use crate::{Error, Result, Robot};
use fourier::{Axis, Grid};
use serde::Serialize;
use std::fmt;

/// Default relative tolerance below which a Fourier coefficient counts as zero.
pub const DEFAULT_TOLERANCE: f64 = 1e-12;

/// Default largest number of grid points of one sampling grid (5^8 = 390 625 fits: a
/// 9-joint revolute arm).
pub const DEFAULT_MAX_GRID_POINTS: usize = 400_000;

/// Number of significant digits of the coefficients in [`FunctionAnalysis::expression`].
pub const EXPRESSION_DIGITS: usize = 6;

/// Options of [`analyze`].
#[derive(Clone, Debug, PartialEq)]
pub struct AnalyzeOptions {
    /// Relative tolerance for zero coefficients (see the module documentation).
    pub tolerance: f64,
    /// Largest sampling grid accepted; a larger arm gives [`Error::Unsupported`].
    pub max_grid_points: usize,
    /// Also state, per element, the linear conditions on the standard inertial parameters
    /// that make it constant (and zero, off the diagonal). Costs one [`invariance_system`]
    /// (10 unit-parameter analyses per link).
    pub conditions: bool,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        AnalyzeOptions { tolerance: DEFAULT_TOLERANCE, max_grid_points: DEFAULT_MAX_GRID_POINTS, conditions: false }
    }
}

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
    /// Linear equations in the standard inertial parameters (see [`StandardParameter`]) that
    /// make the element constant, one independent equation per line; empty when the element
    /// is already constant or when [`AnalyzeOptions::conditions`] is off. For the numeric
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

/// The numeric analysis of an arm's GIM and gravity vector ([`analyze`]).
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
    /// `Γ_ijk + Γ_jik = ∂_k M_ij`, `docs/theory.md#constant-gim-and-coriolis`).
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

    /// Serialize as the JSON object of `denoc analyze --json` (the fields of this struct; `row`, `col`
    /// and `depends_on` 1-based).
    ///
    /// # Errors
    /// Never in practice (serde_json failing on a plain struct); reported as
    /// [`Error::Unsupported`].
    pub fn to_json(&self) -> Result<String> {
        crate::json::to_string_pretty(self)
    }
}

/// Analyse the GIM and the gravity vector of `robot` numerically.
///
/// # Errors
/// [`Error::Unsupported`] when a sampling grid exceeds [`AnalyzeOptions::max_grid_points`]
/// or the tolerance is not a positive finite number.
///
/// ```
/// use denoc::analysis::{analyze, AnalyzeOptions, ElementClass};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let a = analyze(&robot, &AnalyzeOptions::default()).unwrap();
/// let m22 = a.element(1, 1).unwrap();
/// assert_eq!(m22.value.class, ElementClass::Constant);
/// let m11 = a.element(0, 0).unwrap();
/// assert_eq!(m11.value.depends_on, vec![2]);
/// // M11 = const + 2 m2 a1 l2 cos q2 with m2 = 1.5 kg, a1 = 1 m, l2 = 0.4 m
/// assert!((m11.value.amplitude.unwrap() - 4.0 * 1.5 * 1.0 * 0.4).abs() < 1e-12);
/// assert!(!a.coriolis_vanishes);
/// ```
pub fn analyze(robot: &Robot, options: &AnalyzeOptions) -> Result<Analysis> {
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(Error::Unsupported(format!(
            "analysis tolerance must be a positive number, not {}",
            options.tolerance
        )));
    }
    let n = robot.dof();
    let kinds: Vec<JointKind> = robot.joints().iter().map(|j| j.kind).collect();
    let limits: Vec<Option<(f64, f64)>> = robot
        .joints()
        .iter()
        .map(|j| j.limits.filter(|l| l.lower.is_finite() && l.upper.is_finite()).map(|l| (l.lower, l.upper)))
        .collect();
    let mut evaluations = 0;
    let columns = gim_columns(robot, options.max_grid_points, true)?;
    evaluations += columns.first().map_or(0, |c| c.grid.points);

    // element scales sqrt(s_r s_c), s_k = max |i_kk| on its grid
    let diag_scale: Vec<f64> = (0..n).map(|k| columns[k].max_abs(0)).collect();
    let mut elements = Vec::with_capacity(n * (n + 1) / 2);
    let (mut max_dropped, mut structure_residual) = (0.0_f64, 0.0_f64);
    for r in 0..n {
        for c in 0..=r {
            let column = &columns[c];
            let o = r - c;
            let scale = (diag_scale[r] * diag_scale[c]).sqrt();
            let (poly, dropped) =
                column.grid.terms(o, &kinds, options.tolerance * scale, |index| gim_bounds_hold(index, r, c));
            if scale > 0.0 {
                max_dropped = max_dropped.max(dropped.below_tolerance / scale);
                structure_residual = structure_residual.max(dropped.outside_bounds / scale);
            }
            let starts = column.starts.get(o).cloned().unwrap_or_default();
            let value = summarize(poly, scale, &limits, &starts);
            elements.push(ElementAnalysis {
                row: r + 1,
                col: c + 1,
                value,
                conditions: Vec::new(),
                zero_conditions: Vec::new(),
            });
        }
    }

    let (gravity, gravity_evaluations) = gravity_analysis(robot, &kinds, &limits, options)?;
    evaluations += gravity_evaluations;
    let gravity_vanishes = gravity.iter().all(|g| g.value.class == ElementClass::Zero);
    let mut gravity_depends_on: Vec<usize> = gravity.iter().flat_map(|g| g.value.depends_on.clone()).collect();
    gravity_depends_on.sort_unstable();
    gravity_depends_on.dedup();

    let coriolis_vanishes = elements.iter().all(|e| e.value.class != ElementClass::Varying);
    let coupling = elements
        .iter()
        .filter(|e| e.row != e.col)
        .map(|e| Coupling { joints: [e.col, e.row], class: e.value.class })
        .collect();
    let parallel_axes = parallel_axes(robot, &elements)?;

    let mut analysis = Analysis {
        model: robot.name().to_string(),
        dof: n,
        joints: robot.joint_names(),
        route: "numeric",
        tolerance: options.tolerance,
        elements,
        coriolis_vanishes,
        gravity_vanishes,
        gravity,
        gravity_depends_on,
        coupling,
        parallel_axes,
        max_dropped,
        structure_residual,
        evaluations,
        notes: Vec::new(),
    };
    let structural =
        if options.conditions { invariance::fill_conditions(robot, &mut analysis, options)? } else { Vec::new() };
    analysis.notes = notes(&analysis);
    analysis.notes.extend(structural);
    Ok(analysis)
}

/// True when term `index` of element (r, c) respects degree ≤ 1 in joints c+1..=r and does
/// not involve joints 0..=c.
fn gim_bounds_hold(index: &[i32], r: usize, c: usize) -> bool {
    index.iter().enumerate().all(|(k, &h)| {
        if k <= c {
            h == 0
        } else if k <= r {
            h.abs() <= 1
        } else {
            true
        }
    })
}

/// Notes for the reader of an analysis.
fn notes(a: &Analysis) -> Vec<String> {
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
    notes
}

/// Class, dependence, mean and amplitude of a Fourier form.
fn summarize(poly: TrigPoly, scale: f64, limits: &[Option<(f64, f64)>], starts: &Starts) -> FunctionAnalysis {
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

/// Starting points for the extremum search: the best grid samples.
#[derive(Clone, Debug, Default)]
pub(crate) struct Starts {
    max: Vec<Vec<f64>>,
    min: Vec<Vec<f64>>,
}

/// How many grid samples start the search for a maximum (and as many for a minimum).
const STARTS: usize = 4;

/// Column c of the GIM on its grid (joints c+1..n−1), transformed to coefficients.
pub(crate) struct Column {
    /// Outputs `o = r − c` for rows r = c..n−1.
    pub grid: Grid,
    /// Largest |sample| of each output, before the transform.
    pub max_abs: Vec<f64>,
    /// Starting points of each output's extremum search (empty unless asked).
    pub starts: Vec<Starts>,
}

impl Column {
    fn max_abs(&self, o: usize) -> f64 {
        self.max_abs.get(o).copied().unwrap_or(0.0)
    }
}

/// The zero position of every joint.
pub(crate) fn rest_positions(robot: &Robot) -> Vec<JointPosition<f64>> {
    robot
        .joints()
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => JointPosition::Angle { cos: 1.0, sin: 0.0 },
            JointKind::Prismatic => JointPosition::Displacement(0.0),
        })
        .collect()
}

/// Every column of the GIM sampled and transformed (see the module documentation).
///
/// One pass over the grid of column 0 (joints 1..n−1) serves every column: the grid of
/// column c (joints c+1..n−1) is its leading block, the points whose coordinates in joints
/// 1..=c are at their first sample — values on which column c does not depend.
pub(crate) fn gim_columns(robot: &Robot, max_grid_points: usize, with_starts: bool) -> Result<Vec<Column>> {
    let n = robot.dof();
    if n == 0 {
        return Ok(Vec::new());
    }
    let rest = rest_positions(robot);
    let axes_from =
        |c: usize| -> Vec<Axis> { (c + 1..n).map(|k| Axis::for_joint(k, robot.joints()[k].kind, 2)).collect() };
    let full = axes_from(0);
    check_grid_size(robot, &full, max_grid_points, "GIM")?;
    let mut grids: Vec<Grid> = (0..n).map(|c| Grid::zeros(axes_from(c), n - c)).collect();
    let mut ws = Workspace::new(robot);
    let mut failure = None;
    fourier::for_each_point(&full, &rest, |p, positions| match dynamics::gim_at(robot, &mut ws, positions) {
        Ok(gim) => {
            for (c, grid) in grids.iter_mut().enumerate().take_while(|(_, g)| p < g.points) {
                for o in 0..n - c {
                    grid.set(o, p, gim.get(c + o, c));
                }
            }
        }
        Err(e) => failure = Some(e),
    });
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(grids
        .into_iter()
        .map(|mut grid| {
            let max_abs = (0..grid.outputs).map(|o| grid.max_abs_sample(o)).collect();
            let starts =
                if with_starts { (0..grid.outputs).map(|o| grid_starts(&grid, o, n)).collect() } else { Vec::new() };
            grid.transform();
            Column { grid, max_abs, starts }
        })
        .collect())
}

/// Starting points for the maximum (and minimum) of output `o`: the `STARTS` largest
/// (smallest) discrete local maxima (minima) of the samples over the grid's neighbours —
/// periodic along revolute axes — so that different basins are tried.
fn grid_starts(grid: &Grid, o: usize, n: usize) -> Starts {
    let values: Vec<f64> = (0..grid.points).map(|p| grid.sample_value(o, p)).collect();
    let eps = 1e-12 * values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // stride of each axis (last fastest)
    let mut strides = vec![1usize; grid.axes.len()];
    for a in (0..grid.axes.len().saturating_sub(1)).rev() {
        strides[a] = strides[a + 1] * grid.axes[a + 1].len();
    }
    let pick = |sign: f64| -> Vec<Vec<f64>> {
        let v = |p: usize| sign * values[p];
        // q beats p when clearly larger, or equal within eps and earlier (one winner per plateau)
        let beats = |q: usize, p: usize| v(q) > v(p) + eps || ((v(q) - v(p)).abs() <= eps && q < p);
        let mut peaks: Vec<(f64, usize)> = (0..grid.points)
            .filter(|&p| {
                grid.axes.iter().zip(&strides).all(|(axis, &stride)| {
                    let len = axis.len();
                    let i = (p / stride) % len;
                    let periodic = axis.kind == JointKind::Revolute && len > 1;
                    let up = if i + 1 < len { Some(p + stride) } else { periodic.then(|| p - i * stride) };
                    let down = if i > 0 { Some(p - stride) } else { periodic.then(|| p + (len - 1) * stride) };
                    [up, down].iter().flatten().all(|&q| !beats(q, p))
                })
            })
            .map(|p| (v(p), p))
            .collect();
        peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
        peaks.iter().take(STARTS).map(|&(_, p)| grid.point_values(p, n)).collect()
    };
    Starts { max: pick(1.0), min: pick(-1.0) }
}

/// Refuse grids larger than the limit, with a message that says what to do.
pub(crate) fn check_grid_size(robot: &Robot, axes: &[Axis], max_grid_points: usize, what: &str) -> Result<()> {
    let points = Grid::size(axes);
    if points > max_grid_points {
        return Err(Error::Unsupported(format!(
            "{}: the numeric {what} analysis of this {}-joint arm needs {points} samples on one grid (limit {max_grid_points}); analyse a sub-chain, raise the limit, or use the symbolic route",
            robot.source(),
            robot.dof()
        )));
    }
    Ok(())
}

/// The gravity vector on the grid of 3 angles per revolute joint and {−1, 1} m per prismatic
/// joint, with per-component scales `|g| m̃_i L` (revolute) and `|g| m̃_i` (prismatic).
fn gravity_analysis(
    robot: &Robot,
    kinds: &[JointKind],
    limits: &[Option<(f64, f64)>],
    options: &AnalyzeOptions,
) -> Result<(Vec<GravityAnalysis>, usize)> {
    let n = robot.dof();
    let mut grid = balance::gravity_samples(robot, options)?;
    let starts: Vec<Starts> = (0..n).map(|o| grid_starts(&grid, o, n)).collect();
    grid.transform();
    // reach L: sum of joint offsets, the largest mass-centre offset, 1 m per prismatic joint
    let reach = robot.joints().iter().map(|j| j.placement.translation.norm()).sum::<f64>()
        + robot.links().iter().map(|l| l.inertial.com.norm()).fold(0.0, f64::max)
        + kinds.iter().filter(|&&k| k == JointKind::Prismatic).count() as f64;
    let g = robot.gravity().norm();
    let mut composite_mass = 0.0;
    let mut out = Vec::with_capacity(n);
    for i in (0..n).rev() {
        composite_mass += robot.links()[i].inertial.mass;
        let scale = g * composite_mass * if kinds[i] == JointKind::Revolute { reach } else { 1.0 };
        let (poly, _) = grid.terms(i, kinds, options.tolerance * scale, |_| true);
        let poly = if scale > 0.0 { poly } else { TrigPoly { kinds: kinds.to_vec(), terms: Vec::new() } };
        out.push(GravityAnalysis { joint: i + 1, value: summarize(poly, scale, limits, &starts[i]) });
    }
    out.reverse();
    Ok((out, grid.points))
}

/// Revolute pairs whose axes stay parallel: checked at q = 0 and at four seeded random
/// configurations (the cosine between the axes is a trigonometric polynomial of the joints
/// in between; if it is ±1 at random points it is ±1 everywhere, with probability one).
fn parallel_axes(robot: &Robot, elements: &[ElementAnalysis]) -> Result<Vec<ParallelAxes>> {
    use rand::{Rng, SeedableRng};
    let n = robot.dof();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut configs = vec![vec![0.0; n]];
    for _ in 0..4 {
        configs.push((0..n).map(|_| rng.gen_range(-3.0..3.0)).collect());
    }
    let mut ws = Workspace::new(robot);
    let mut axes = Vec::with_capacity(configs.len());
    for q in &configs {
        let frames = dynamics::forward_kinematics(robot, &mut ws, q)?;
        axes.push(frames.iter().map(|f| f.rotation.col(2)).collect::<Vec<_>>());
    }
    let element = |r: usize, c: usize| &elements[r * (r + 1) / 2 + c];
    let mut out = Vec::new();
    for r in 0..n {
        for c in 0..r {
            let revolute = |k: usize| robot.joints()[k].kind == JointKind::Revolute;
            if !(revolute(r) && revolute(c)) {
                continue;
            }
            let cosines: Vec<f64> = axes.iter().map(|a| a[r].dot(&a[c]) / (a[r].norm() * a[c].norm())).collect();
            let sign = cosines[0].signum();
            if cosines.iter().all(|&x| (x - sign).abs() < 1e-9) {
                out.push(ParallelAxes {
                    joints: [c + 1, r + 1],
                    sign,
                    element_mean: element(r, c).value.mean,
                    diagonal_mean: element(r, r).value.mean,
                });
            }
        }
    }
    Ok(out)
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

//! Nearest realizable parameters satisfying linear targets: Dykstra's alternating projections.
//!
//! # Problem
//!
//! Given the stacked standard parameters π₀ ∈ R¹⁰ⁿ of n links (see [`super::LinkParameters`]),
//! linear targets `A π = b` and per-link [`LinkOptions`], find
//!
//! ```text
//! π* = argmin Σₖ ‖Xₖ(π) − Xₖ(π₀)‖²_F   subject to   A π = b,   πₖ ∈ Kₖ for every link k
//! ```
//!
//! where Kₖ is the link's convex set: realizable with a margin (`Jₖ − Eₖ ⪰ 0`, [`Margin`]),
//! optionally only gaining material (`Jₖ − J₀ₖ ⪰ 0`), mass-centre box, mass-centre ellipsoid
//! (as an inscribed polytope, conservative by the factor [`ComEllipsoid::INSCRIBED_RADIUS`]),
//! maximum added mass and reach of the added material (half-spaces), and chosen parameters held
//! fixed (extra rows of the affine set).
//!
//! # Metric
//!
//! The map π ↦ J is linear and invertible, so the problem can be posed on pseudo-inertias.
//! Each link is scaled by a congruence, `Xₖ = (wₖ / mₖ) Sₖ Jₖ Sₖ` with
//! `Sₖ = diag(1/ℓₖ, 1/ℓₖ, 1/ℓₖ, 1)` ([`LinkScale`] mₖ, ℓₖ and [`LinkOptions::weight`] wₖ):
//! every entry of Xₖ is then dimensionless and O(1) for a link of mass mₖ and size ℓₖ, and a
//! congruence maps the PSD cone onto itself, so `Jₖ − Eₖ ⪰ 0 ⇔ Xₖ − Eₖˣ ⪰ 0` with the scaled
//! floor `Eₖˣ = (wₖ/mₖ) Sₖ Eₖ Sₖ`. The cost is the Frobenius distance of the Xₖ; in the
//! parameters it is the quadratic form `(π − π₀)ᵀ QᵀQ (π − π₀)` with Q the (block-diagonal)
//! linear map π ↦ x, where x stacks the upper triangle of each Xₖ with off-diagonals times √2
//! (so that `‖x‖₂ = ‖X‖_F`). In these coordinates
//!
//! * the projection onto a PSD set is exact and cheap: eigenvalue clipping of a 4x4
//!   symmetric matrix ([`super::project_psd`]; exact because the Frobenius norm is
//!   unitarily invariant);
//! * the projection onto the affine set is exact: `x ↦ x − V Vᵀ (x − x_p)` with V an
//!   orthonormal basis of the row space of the scaled, row-normalized constraint matrix and
//!   x_p its minimum-norm solution, both from one SVD ([`crate::linalg::svd`], pure Rust) done up front;
//! * half-space projections are closed-form.
//!
//! Arbitrary per-parameter weights (a diagonal metric on π) would make eigenvalue clipping no
//! longer the projection; the per-link congruence scaling is the freedom that keeps every
//! projection exact.
//!
//! # Method
//!
//! Dykstra's cyclic projection algorithm (Boyle & Dykstra 1986; Bauschke & Borwein 1994) for
//! the projection of x₀ onto the intersection of the affine set and every per-link set. One
//! cycle projects onto each per-link set in turn (each with its Dykstra increment, the
//! running normal-cone vector), then onto the affine set (no increment needed: the increment
//! of an affine set lies in its normal space and is annihilated by the projection). When the
//! intersection is non-empty the iterates converge to the projection x*, the nearest point.
//!
//! Stopping: after a cycle, the *gap* (how far the affine projection moved the point, i.e.
//! the distance from the per-link side to the affine set) and the movement of the per-link
//! projections are both below `tolerance · max(‖x₀‖, 1)`: converged. Also converged, checked
//! every `stall_window` cycles: the gap and every link's constraint violation are within the
//! tolerance and the distance from x₀ exceeds the weak-duality lower bound √(2D) (below) by
//! at most the tolerance — a certificate that the point is feasible and nearest, which ends
//! runs whose per-link projections keep trading rounding-level steps (a limit cycle between
//! one link's sets). The run is declared infeasible-looking when
//!
//! * over `stall_window` cycles the gap, above the tolerance, shrinks by less than the factor
//!   `stall_ratio` while Dykstra's dual objective (which it ascends monotonically; bounded by the optimum when the
//!   sets meet) keeps growing by about gap² per cycle: the two sides have stopped approaching
//!   (a positive distance between the sets) — unless some set's Dykstra increment shrinks at
//!   a rate that spends it within the cycle cap: a constraint active early in the run is then
//!   being unwound, which holds the iterate still with a constant gap until the increment is
//!   spent (plateaus of hundreds of cycles are common among the many faces of a
//!   [`ComEllipsoid`] polytope); or
//! * the gap decays sublinearly — its decay rate per cycle, measured over doubling segments
//!   of cycles, falls by more than 1.5x from one segment to the next — and at the current rate
//!   the tolerance would not be reached within the cycle cap. Dykstra converges linearly when
//!   the sets meet in a strictly feasible point; a power-law gap is the signature of sets that
//!   meet only where some link is degenerate (as the PUMA 560 wrist for a constant GIM), which
//!   with a positive margin means they do not meet.
//!
//! Both are evidence, not proof (a feasible problem with a long slow transient would look the
//! same); the per-link report makes the situation visible. Otherwise the cycle cap ends the
//! run.
//!
//! Polish and report: the final point is projected onto the affine set once more and
//! reported as `pi` with its residual ‖Aπ − b‖ and every link's margin eigenvalue; the
//! per-link side is projected exactly onto each Kₖ and reported as `pi_realizable` (every
//! link realizable, targets possibly violated) with its residual. To make the polished point
//! satisfy the margin and bounds exactly despite the final affine step, the solver works
//! with a guard band: floors raised by `4 · tolerance · max(‖x₀‖, 1)` (scaled units) and
//! half-spaces tightened by as much. The gain-only cone has no guard (that would add a tiny
//! full-rank body to every link), so its margin can be −tolerance-sized.
//!
//! Certificates and evidence: the dual objective D gives `distance_lower_bound` = √(2D), a
//! weak-duality bound no feasible design can beat (equal to the distance found, to the
//! tolerance, when converged). Per link ([`LinkReport`]): the margin eigenvalue and the
//! largest violation of its constraints where the targets are met (`pi`), the distance to
//! the realizable point, the constraints active there, and `forced_degenerate` — the run
//! failed, and meeting the targets leaves the link short of its margin floor by more than
//! half the margin while it sits on that floor at the realizable point.
//!
//! Cost per cycle: one 4x4 symmetric eigensolve (or a Cholesky test, when the point is
//! inside) per per-link set and two products with the N × rank basis V; the default cap of
//! 100 000 cycles bounds a run that neither converges nor stalls. Measured cycle counts and
//! times: `docs/benchmarks.md`, "Timings quoted in the source".

use super::pseudo_inertia::{project_psd, sorted_eigenvalues, LinkParameters, PseudoInertia, PARAMETER_NAMES};
use crate::{Error, Result};
use nalgebra::{DMatrix, DVector, Matrix4, SMatrix, SVector};
use std::fmt;

type V10 = SVector<f64, 10>;
type M10 = SMatrix<f64, 10, 10>;

/// Default relative margin ε of [`Margin::Relative`]: every eigenvalue of the scaled
/// pseudo-inertia at least 10⁻⁶ (a condition number up to ~10⁶ is still "not degenerate").
pub const DEFAULT_MARGIN: f64 = 1e-6;

/// Mass and length scales of one link: they make the metric and the margin dimensionless.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkScale {
    /// Mass scale m_s (kg), positive.
    pub mass: f64,
    /// Length scale ℓ (m), positive.
    pub length: f64,
}

impl LinkScale {
    /// The natural scales of a link: its mass and the RMS distance of its mass from the link
    /// origin, `ℓ = √(tr Σ / m)`; `None` when the link has no positive mass or extent.
    ///
    /// ```
    /// use denoc::design::{parameters_of, LinkScale};
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let s = LinkScale::natural(&parameters_of(&robot.spatial_inertias()[0])).unwrap();
    /// // a uniform 1 m rod with one end at the origin: ℓ² = 1/3
    /// assert!((s.length * s.length - 1.0 / 3.0).abs() < 1e-4);
    /// ```
    pub fn natural(p: &LinkParameters) -> Option<LinkScale> {
        let m = p[0];
        let trace_sigma = 0.5 * (p[4] + p[5] + p[6]);
        let length = (trace_sigma / m).sqrt();
        (m > 0.0 && m.is_finite() && length > 0.0 && length.is_finite()).then_some(LinkScale { mass: m, length })
    }
}

/// How far inside the realizability cone a link must stay.
#[derive(Clone, Debug, PartialEq)]
pub enum Margin {
    /// `J ⪰ ε m_s diag(ℓ², ℓ², ℓ², 1)` with the link's [`LinkScale`] (ε ≥ 0): every
    /// eigenvalue of the scaled pseudo-inertia is at least ε (for weight 1). Meaning: the
    /// link minus a small isotropic body of mass ε m_s at its frame origin, with second
    /// moment ε m_s ℓ²·1, is still physical, so its mass is at least ε m_s and it is not flat
    /// in any direction to within that amount. ε = 0: plain realizability.
    Relative(f64),
    /// `J ⪰ E` for a given symmetric positive semidefinite E (kg·m², kg·m, kg).
    Matrix(Matrix4<f64>),
}

/// What may change in one link, and how changes are weighed.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkOptions {
    /// Name for reports and messages.
    pub name: String,
    /// Mass and length scales of the metric and the relative margin.
    pub scale: LinkScale,
    /// Cost weight wₖ (> 0) of this link's changes: larger keeps it closer to the original.
    pub weight: f64,
    /// Realizability margin.
    pub margin: Margin,
    /// Parameters held at their original value, in [`LinkParameters`] order.
    pub fixed: [bool; 10],
    /// Only add material: `J − J₀ ⪰ 0`, the change is itself a body (buildable as
    /// counter-masses, [`super::realize`]). Combine with [`LinkOptions::added_reach`]: without
    /// it the nearest change may add inertia but no mass (cheapest in the metric), which no
    /// counter-mass can build.
    pub gain_only: bool,
    /// Box `[[x_lo, x_hi], [y_lo, y_hi], [z_lo, z_hi]]` (m, link frame) for the link's mass
    /// centre: `lo·m ≤ h ≤ hi·m` per axis (exact since the margin keeps m > 0).
    pub com_box: Option<[[f64; 2]; 3]>,
    /// Ellipsoid (link frame) for the link's mass centre, kept by an inscribed polytope of
    /// half-spaces (linear in m and h, exact since the margin keeps m > 0): conservative by the
    /// factor [`ComEllipsoid::INSCRIBED_RADIUS`].
    pub com_ellipsoid: Option<ComEllipsoid>,
    /// Largest mass increase (kg): `m − m₀ ≤ Δ`.
    pub max_added_mass: Option<f64>,
    /// Largest RMS distance R (m) of the added material from the link origin:
    /// `tr(Σ − Σ₀) ≤ R² (m − m₀)`. With `gain_only` it bounds where counter-masses may go
    /// and excludes "inertia without mass", which cannot be built.
    pub added_reach: Option<f64>,
}

impl LinkOptions {
    /// Defaults for a link: the given scale, weight 1, margin [`DEFAULT_MARGIN`], everything
    /// free, no bounds.
    pub fn new(name: impl Into<String>, scale: LinkScale) -> Self {
        LinkOptions {
            name: name.into(),
            scale,
            weight: 1.0,
            margin: Margin::Relative(DEFAULT_MARGIN),
            fixed: [false; 10],
            gain_only: false,
            com_box: None,
            com_ellipsoid: None,
            max_added_mass: None,
            added_reach: None,
        }
    }
    /// Hold the mass fixed.
    pub fn fix_mass(mut self) -> Self {
        self.fixed[0] = true;
        self
    }
    /// Hold the first moment h (hence, with the mass, the mass centre) fixed.
    pub fn fix_first_moment(mut self) -> Self {
        self.fixed[1..4].iter_mut().for_each(|f| *f = true);
        self
    }
    /// Hold the inertia about the link origin fixed.
    pub fn fix_inertia(mut self) -> Self {
        self.fixed[4..10].iter_mut().for_each(|f| *f = true);
        self
    }
}

/// Axis-aligned ellipsoid (link frame) the mass centre must stay in:
/// `{c : ‖diag(1/a)(c − c₀)‖ ≤ 1}` with centre c₀ and semi-axes a.
///
/// In the parameters (m, h = m c) the exact set `‖diag(1/a)(h − m c₀)‖ ≤ m` is a second-order
/// cone, whose projection in the solver's metric needs a root search rather than a closed
/// form. The solver keeps every projection exact and cheap (the reason Dykstra stays simple)
/// by replacing the ellipsoid with an inscribed polytope: with `c = c₀ + diag(a) u`, the 42
/// half-spaces `nᵢ·u ≤ ρ` for the unit normals nᵢ of a frequency-2 geodesic sphere (the
/// icosahedron's 12 vertices and 30 edge midpoints), i.e.
///
/// ```text
/// (diag(1/a) nᵢ)·(h − m c₀) ≤ ρ m        (linear in m and h; exact given m > 0)
/// ```
///
/// with ρ = [`ComEllipsoid::INSCRIBED_RADIUS`] (≈ 0.934), to 10⁻¹⁰ the largest value that
/// keeps every vertex of the polytope inside the unit ball (a unit test enumerates them).
/// The allowed set lies between the ellipsoid scaled by ρ about c₀ and the ellipsoid itself:
/// the bound is conservative by the factor ρ. A design never puts the mass centre outside the
/// ellipsoid, but may be refused a mass centre inside it; the loss is largest along the nᵢ,
/// where the polytope's faces sit at ρ, and nil at its vertices, which touch the ellipsoid.
/// Six of the edge midpoints lie on the link-frame axes, so along ±x, ±y, ±z the mass centre
/// may go exactly to `c₀ ± ρ a`.
///
/// ```
/// use denoc::design::solver::ComEllipsoid;
/// use denoc::design::{robot_parameters, solve, DesignProblem, SolverOptions, Status};
/// use nalgebra::{DMatrix, DVector};
/// // Planar 2R: link 2's mass centre on its joint axis, and within 0.3 m of it.
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let mut a = DMatrix::zeros(2, 20);
/// a[(0, 11)] = 1.0; // link 2, h_x
/// a[(1, 12)] = 1.0; // link 2, h_y
/// let mut problem = DesignProblem::new(a, DVector::zeros(2), robot_parameters(&robot)).unwrap();
/// problem.links[1].com_ellipsoid = Some(ComEllipsoid { centre: [0.0; 3], semi_axes: [0.3; 3] });
/// let sol = solve(&problem, &SolverOptions::default()).unwrap();
/// assert_eq!(sol.status, Status::Converged);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComEllipsoid {
    /// Centre c₀ (m, link frame).
    pub centre: [f64; 3],
    /// Semi-axes (a_x, a_y, a_z) along the link-frame axes (m), positive.
    pub semi_axes: [f64; 3],
}

impl ComEllipsoid {
    /// ρ: the inscribed polytope `{u : nᵢ·u ≤ ρ}` contains the ball of radius ρ and lies in
    /// the unit ball, its farthest vertices at norm 1 (to 10⁻⁹). 1/ρ is the largest vertex
    /// norm of `{u : nᵢ·u ≤ 1}` (1.070 466 269 319 27), rounded down at the tenth digit.
    ///
    /// ```
    /// use denoc::design::solver::ComEllipsoid;
    /// assert!(ComEllipsoid::INSCRIBED_RADIUS > 0.93 && ComEllipsoid::INSCRIBED_RADIUS < 1.0);
    /// ```
    pub const INSCRIBED_RADIUS: f64 = 0.934_172_358_9;
}

/// The unit normals nᵢ of the polytope inscribed in a [`ComEllipsoid`] (unit-ball coordinates
/// u): the 12 vertices of the icosahedron (0, ±1, ±φ) (cyclic) and the 30 midpoints of its
/// edges (neighbouring vertices, those with a positive dot product), normalized.
fn ellipsoid_normals() -> Vec<[f64; 3]> {
    let phi = 0.5 * (1.0 + 5f64.sqrt());
    let mut vertices = Vec::with_capacity(12);
    for s1 in [1.0, -1.0] {
        for s2 in [1.0, -1.0] {
            let p = [0.0, s1, s2 * phi];
            for r in 0..3 {
                vertices.push([p[r], p[(r + 1) % 3], p[(r + 2) % 3]]);
            }
        }
    }
    let unit = |v: [f64; 3]| {
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / n, v[1] / n, v[2] / n]
    };
    let mut normals: Vec<[f64; 3]> = vertices.iter().map(|&v| unit(v)).collect();
    for (i, p) in vertices.iter().enumerate() {
        for q in &vertices[i + 1..] {
            if p[0] * q[0] + p[1] * q[1] + p[2] * q[2] > 0.0 {
                normals.push(unit([p[0] + q[0], p[1] + q[1], p[2] + q[2]]));
            }
        }
    }
    normals
}

/// A design problem: targets `A π = b` on the stacked parameters, the original π₀ and what
/// may change per link.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignProblem {
    /// Constraint matrix, one column per parameter (10 per link, [`LinkParameters`] order).
    pub a: DMatrix<f64>,
    /// Right-hand side, one per row of `a`.
    pub b: DVector<f64>,
    /// Original parameters π₀ (10 per link).
    pub pi0: DVector<f64>,
    /// Per-link options (one per link).
    pub links: Vec<LinkOptions>,
}

impl DesignProblem {
    /// A problem with default [`LinkOptions`] per link, named `link 1`, `link 2`, ...: each
    /// link's natural [`LinkScale`] (links without one get the geometric mean of the others'
    /// scales, or 1 kg and 1 m).
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] when π₀ is not 10 per link or `a`, `b` do not fit it.
    ///
    /// ```
    /// use denoc::design::{robot_parameters, DesignProblem};
    /// use nalgebra::{DMatrix, DVector};
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let pi0 = robot_parameters(&robot);
    /// let p = DesignProblem::new(DMatrix::zeros(0, 20), DVector::zeros(0), pi0).unwrap();
    /// assert_eq!(p.links.len(), 2);
    /// ```
    pub fn new(a: DMatrix<f64>, b: DVector<f64>, pi0: DVector<f64>) -> Result<Self> {
        if pi0.len() % 10 != 0 || pi0.is_empty() {
            return Err(Error::DimensionMismatch {
                what: "original parameters π₀ (10 per link)".into(),
                expected: 10 * pi0.len().div_ceil(10).max(1),
                found: pi0.len(),
            });
        }
        check_dims(&a, &b, pi0.len())?;
        let n = pi0.len() / 10;
        let natural: Vec<Option<LinkScale>> = (0..n).map(|k| LinkScale::natural(&block(&pi0, k))).collect();
        let known: Vec<LinkScale> = natural.iter().flatten().copied().collect();
        let fallback = if known.is_empty() {
            LinkScale { mass: 1.0, length: 1.0 }
        } else {
            let mean_ln =
                |f: fn(&LinkScale) -> f64| (known.iter().map(|s| f(s).ln()).sum::<f64>() / known.len() as f64).exp();
            LinkScale { mass: mean_ln(|s| s.mass), length: mean_ln(|s| s.length) }
        };
        let links = natural
            .iter()
            .enumerate()
            .map(|(k, s)| LinkOptions::new(format!("link {}", k + 1), s.unwrap_or(fallback)))
            .collect();
        Ok(DesignProblem { a, b, pi0, links })
    }
    /// Number of links.
    pub fn n_links(&self) -> usize {
        self.links.len()
    }
    /// The original parameters of link k.
    pub fn original(&self, k: usize) -> LinkParameters {
        block(&self.pi0, k)
    }
}

/// Iteration controls of [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOptions {
    /// Cycle cap.
    pub max_cycles: usize,
    /// Relative tolerance (of `max(‖x₀‖, 1)` in scaled units) on the gap and the movement.
    pub tolerance: f64,
    /// Cycles between two stall checks.
    pub stall_window: usize,
    /// A gap that does not shrink below this factor over a window means "stalled".
    pub stall_ratio: f64,
    /// Singular values below this fraction of the largest count as zero (rank of A).
    pub rank_rtol: f64,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions { max_cycles: 100_000, tolerance: 1e-12, stall_window: 500, stall_ratio: 0.999, rank_rtol: 1e-10 }
    }
}

/// How the run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Targets met to rounding and every link realizable with its margin and bounds.
    Converged,
    /// The linear targets (with the fixed parameters) have no solution at all; `pi` is the
    /// least-squares compromise nearest the original.
    InconsistentConstraints,
    /// The distance between the target set and the realizable set stopped shrinking above the
    /// tolerance, or shrinks only sublinearly and would not reach it within the cycle cap: no
    /// realizable design (with the margins) meets the targets — evidence, see the per-link
    /// reports.
    Infeasible,
    /// The cycle cap was reached before convergence or a stall was seen.
    IterationLimit,
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Status::Converged => "converged",
            Status::InconsistentConstraints => "inconsistent linear constraints",
            Status::Infeasible => "infeasible (the target and realizable sets do not meet)",
            Status::IterationLimit => "iteration limit reached",
        })
    }
}

/// Size of `A π − b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual {
    /// ‖A π − b‖₂.
    pub absolute: f64,
    /// ‖A π − b‖₂ / (‖A‖_F ‖π‖₂ + ‖b‖₂): relative to the size of the problem (0 when that
    /// is zero).
    pub relative: f64,
}

/// A per-link constraint of the solver, as named in reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Constraint {
    /// `J − E ⪰ 0`.
    Margin,
    /// `J − J₀ ⪰ 0`.
    GainOnly,
    /// Mass centre on a face of its box: axis (0 = x), upper face or not.
    ComBox {
        /// 0, 1, 2 for x, y, z.
        axis: usize,
        /// True for the upper bound.
        upper: bool,
    },
    /// Mass centre on the boundary of the polytope inscribed in its [`ComEllipsoid`] (listed
    /// once however many of the polytope's faces hold it).
    ComEllipsoid,
    /// `m − m₀ ≤ Δ`.
    MaxAddedMass,
    /// `tr(Σ − Σ₀) ≤ R² (m − m₀)`.
    AddedReach,
}

impl fmt::Display for Constraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Constraint::Margin => f.write_str("realizability margin"),
            Constraint::GainOnly => f.write_str("only-add-material"),
            Constraint::ComBox { axis, upper } => {
                write!(f, "mass-centre box ({} {})", ["x", "y", "z"][*axis], if *upper { "upper" } else { "lower" })
            }
            Constraint::ComEllipsoid => f.write_str("mass-centre ellipsoid"),
            Constraint::MaxAddedMass => f.write_str("maximum added mass"),
            Constraint::AddedReach => f.write_str("reach of the added material"),
        }
    }
}

/// The state of one link at the end of a solve (scaled units: X = (w/m_s) S J S).
#[derive(Clone, Debug, PartialEq)]
pub struct LinkReport {
    /// Link name.
    pub name: String,
    /// Smallest eigenvalue of `X − Eˣ` at `pi` (≥ 0: realizable with its margin).
    pub margin: f64,
    /// The same at `pi_realizable`.
    pub realizable_margin: f64,
    /// Smallest eigenvalue of `X − X₀` at `pi` (gain-only links).
    pub gain_margin: Option<f64>,
    /// Largest violation of a half-space bound at `pi` (0 when all hold).
    pub bound_violation: f64,
    /// Largest violation of any of the link's constraints at `pi` (0 when all hold).
    pub violation: f64,
    /// Distance between the link's blocks of `pi` and `pi_realizable`.
    pub gap: f64,
    /// Constraints holding with equality (within the tolerance) at `pi_realizable`.
    pub active: Vec<Constraint>,
    /// The run did not converge, the target-meeting point `pi` leaves this link short of its
    /// margin floor by more than half the margin (or the tolerance when the margin is 0), and
    /// at the realizable point it sits on the margin: meeting the targets would make the link
    /// degenerate (or unphysical).
    pub forced_degenerate: bool,
}

/// The outcome of [`solve`]: the best point found, its quality and the infeasibility evidence.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// How the run ended.
    pub status: Status,
    /// The design: on the target set (to rounding), realizable when `status` is `Converged`.
    pub pi: DVector<f64>,
    /// The nearest point with every link in its set (realizable, within its bounds); equals
    /// `pi` to the tolerance when converged, otherwise the best realizable compromise.
    pub pi_realizable: DVector<f64>,
    /// Residual of `pi`.
    pub residual: Residual,
    /// Residual of `pi_realizable`.
    pub realizable_residual: Residual,
    /// Per-link state.
    pub links: Vec<LinkReport>,
    /// Dykstra cycles run.
    pub cycles: usize,
    /// Final gap between the per-link side and the target set (scaled units).
    pub gap: f64,
    /// The tolerance used, in scaled units (`tolerance · max(‖x₀‖, 1)`).
    pub tolerance: f64,
    /// Rank of the constraint rows (targets plus fixed parameters).
    pub rank: usize,
    /// Weighted distance from π₀ (the cost, scaled units).
    pub distance: f64,
    /// Weak-duality lower bound √(2D) from Dykstra's dual objective D: every design meeting
    /// the targets with every link in its (guard-banded) set is at least this far from π₀.
    /// Close to `distance` when converged (a certificate of optimality); growing without
    /// bound with the cycles when the sets do not meet.
    pub distance_lower_bound: f64,
}

impl Solution {
    /// Parameters of link k in `pi`.
    pub fn link(&self, k: usize) -> LinkParameters {
        block(&self.pi, k)
    }
    /// 0-based indices of the links reported as forced degenerate.
    pub fn forced_degenerate(&self) -> Vec<usize> {
        (0..self.links.len()).filter(|&k| self.links[k].forced_degenerate).collect()
    }
    /// 0-based indices of the links that block an unfinished design, whatever constraint
    /// blocks them: their `violation` at `pi` exceeds both the tolerance and 10⁻³ of the
    /// largest link's (a ranking that ignores the noise of an unfinished run). Empty when
    /// converged.
    pub fn blocking(&self) -> Vec<usize> {
        if self.status == Status::Converged {
            return vec![];
        }
        let worst = self.links.iter().map(|l| l.violation).fold(0.0, f64::max);
        let threshold = (PIN_FACTOR * self.tolerance).max(1e-3 * worst);
        (0..self.links.len()).filter(|&k| self.links[k].violation > threshold).collect()
    }
    /// A few lines for people: the status, the residuals and, when the design failed, which
    /// links block it and by which constraints.
    pub fn explain(&self) -> String {
        let mut s = format!(
            "{} after {} cycles: residual {:.2e} (relative {:.2e}), gap {:.2e}",
            self.status, self.cycles, self.residual.absolute, self.residual.relative, self.gap
        );
        if self.status != Status::Converged {
            for k in self.blocking() {
                let l = &self.links[k];
                let active: Vec<String> = l.active.iter().map(|c| c.to_string()).collect();
                s += &format!(
                    "\n  link {} ('{}'){}: violated by {:.2e} (scaled) where the targets are met, held by: {}",
                    k + 1,
                    l.name,
                    if l.forced_degenerate { " is forced degenerate" } else { " blocks the targets" },
                    l.violation,
                    if active.is_empty() { "-".into() } else { active.join(", ") }
                );
            }
        }
        s
    }
}

/// A constraint counts as active (and a gap as real) above this many tolerances.
const PIN_FACTOR: f64 = 100.0;

/// Find the nearest realizable parameters meeting the targets (see the module documentation
/// for the method, metric and stopping rules).
///
/// # Errors
/// [`Error::DimensionMismatch`] when `a`, `b`, `pi0` and `links` do not fit together,
/// [`Error::NonFinite`] for NaN or infinite data, [`Error::Unsupported`] for meaningless
/// options (non-positive scales or weights, a negative margin, an empty box, ...), naming
/// the link and the field.
///
/// ```
/// use denoc::design::{robot_parameters, solve, DesignProblem, SolverOptions, Status};
/// use nalgebra::{DMatrix, DVector};
/// // Planar 2R: put link 2's mass centre on its joint axis (h_x = h_y = 0), nothing else.
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let pi0 = robot_parameters(&robot);
/// let mut a = DMatrix::zeros(2, 20);
/// a[(0, 11)] = 1.0; // link 2, h_x
/// a[(1, 12)] = 1.0; // link 2, h_y
/// let problem = DesignProblem::new(a, DVector::zeros(2), pi0).unwrap();
/// let sol = solve(&problem, &SolverOptions::default()).unwrap();
/// assert_eq!(sol.status, Status::Converged);
/// assert!(sol.link(1)[1].abs() < 1e-12 && sol.links[1].margin >= 0.0);
/// ```
pub fn solve(problem: &DesignProblem, options: &SolverOptions) -> Result<Solution> {
    let setup = Setup::new(problem, options)?;
    Ok(setup.run(problem, options))
}

// ---------------------------------------------------------------------------------------
// Scaled coordinates

/// The congruence of one link: `X = factor · S J S`, `S = diag(1/ℓ, 1/ℓ, 1/ℓ, 1)`.
#[derive(Clone, Copy, Debug)]
struct Congruence {
    factor: f64,
    inv_length: f64,
}

impl Congruence {
    fn new(o: &LinkOptions) -> Self {
        Congruence { factor: o.weight / o.scale.mass, inv_length: 1.0 / o.scale.length }
    }
    fn s(&self) -> Matrix4<f64> {
        let l = self.inv_length;
        Matrix4::from_diagonal(&nalgebra::Vector4::new(l, l, l, 1.0))
    }
    fn scale(&self, j: &Matrix4<f64>) -> Matrix4<f64> {
        let s = self.s();
        s * j * s * self.factor
    }
    fn unscale(&self, x: &Matrix4<f64>) -> Matrix4<f64> {
        let l = 1.0 / self.inv_length;
        let s_inv = Matrix4::from_diagonal(&nalgebra::Vector4::new(l, l, l, 1.0));
        s_inv * x * s_inv / self.factor
    }
    fn x_of(&self, p: &LinkParameters) -> V10 {
        vec_of(&self.scale(PseudoInertia::from_parameters(p).matrix()))
    }
    fn pi_of(&self, x: &V10) -> LinkParameters {
        PseudoInertia::from_matrix(&self.unscale(&mat_of(x))).parameters()
    }
    /// Q (π → x) and Q⁻¹ as 10x10 matrices, column by column.
    fn matrices(&self) -> (M10, M10) {
        let mut q = M10::zeros();
        let mut q_inv = M10::zeros();
        for i in 0..10 {
            let mut e = [0.0; 10];
            e[i] = 1.0;
            q.set_column(i, &self.x_of(&e));
            q_inv.set_column(i, &V10::from(self.pi_of(&V10::from(e))));
        }
        (q, q_inv)
    }
}

const SQRT2: f64 = std::f64::consts::SQRT_2;
/// Upper-triangle positions in x order after the diagonal.
const OFF_DIAGONAL: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 2), (0, 3), (1, 3), (2, 3)];

/// x = (X₁₁, X₂₂, X₃₃, X₄₄, √2 X₁₂, √2 X₁₃, √2 X₂₃, √2 X₁₄, √2 X₂₄, √2 X₃₄): ‖x‖₂ = ‖X‖_F.
fn vec_of(x: &Matrix4<f64>) -> V10 {
    let mut v = V10::zeros();
    for i in 0..4 {
        v[i] = x[(i, i)];
    }
    for (k, &(i, j)) in OFF_DIAGONAL.iter().enumerate() {
        v[4 + k] = SQRT2 * 0.5 * (x[(i, j)] + x[(j, i)]);
    }
    v
}

fn mat_of(v: &V10) -> Matrix4<f64> {
    let mut x = Matrix4::zeros();
    for i in 0..4 {
        x[(i, i)] = v[i];
    }
    for (k, &(i, j)) in OFF_DIAGONAL.iter().enumerate() {
        x[(i, j)] = v[4 + k] / SQRT2;
        x[(j, i)] = x[(i, j)];
    }
    x
}

fn block(v: &DVector<f64>, k: usize) -> LinkParameters {
    let mut p = [0.0; 10];
    p.copy_from_slice(&v.as_slice()[10 * k..10 * k + 10]);
    p
}

// ---------------------------------------------------------------------------------------
// Per-link convex sets

#[derive(Clone, Debug)]
enum SetKind {
    /// `{x : mat(x) − floor ⪰ 0}`.
    Cone { floor: Matrix4<f64> },
    /// `{x : gᵀx ≤ beta}` with ‖g‖ = 1.
    HalfSpace { g: V10, beta: f64 },
}

#[derive(Clone, Debug)]
struct LinkSet {
    link: usize,
    kind: SetKind,
}

impl LinkSet {
    fn project(&self, z: &V10) -> V10 {
        match &self.kind {
            SetKind::Cone { floor } => {
                let m = mat_of(z);
                let p = project_psd(&m, floor);
                if p == m {
                    *z
                } else {
                    vec_of(&p)
                }
            }
            SetKind::HalfSpace { g, beta } => {
                let excess = g.dot(z) - beta;
                if excess > 0.0 {
                    z - g * excess
                } else {
                    *z
                }
            }
        }
    }
}

/// Exact projection onto the intersection of one link's sets: the set itself when there is
/// one, otherwise an inner Dykstra run on the 10 numbers.
fn project_link(sets: &[&LinkSet], x: &V10, tol: f64) -> V10 {
    match sets {
        [] => *x,
        [one] => one.project(x),
        _ => {
            let mut incr = vec![V10::zeros(); sets.len()];
            let mut y = *x;
            for _ in 0..100_000 {
                let mut moved = 0.0;
                for (j, s) in sets.iter().enumerate() {
                    let z = y + incr[j];
                    let p = s.project(&z);
                    incr[j] = z - p;
                    moved += (p - y).norm_squared();
                    y = p;
                }
                if moved.sqrt() <= tol {
                    break;
                }
            }
            y
        }
    }
}

// ---------------------------------------------------------------------------------------
// Set-up and the Dykstra loop

struct Setup {
    q_inv: Vec<M10>,
    x0: DVector<f64>,
    /// Orthonormal basis of the scaled constraints' row space (N × rank).
    v: DMatrix<f64>,
    /// Minimum-norm (least-squares) solution of the scaled constraints.
    x_p: DVector<f64>,
    consistent: bool,
    /// Guarded sets (what the iteration uses).
    sets: Vec<LinkSet>,
    /// Unguarded margin floors and gain floors, scaled.
    floors: Vec<Matrix4<f64>>,
    gain_floors: Vec<Option<Matrix4<f64>>>,
    /// Unguarded half-spaces per link, scaled.
    half_spaces: Vec<Vec<(Constraint, V10, f64)>>,
    tol: f64,
}

fn check_dims(a: &DMatrix<f64>, b: &DVector<f64>, n_params: usize) -> Result<()> {
    if a.ncols() != n_params {
        return Err(Error::DimensionMismatch {
            what: "constraint matrix A columns (10 per link)".into(),
            expected: n_params,
            found: a.ncols(),
        });
    }
    if b.len() != a.nrows() {
        return Err(Error::DimensionMismatch {
            what: "right-hand side b (one per row of A)".into(),
            expected: a.nrows(),
            found: b.len(),
        });
    }
    Ok(())
}

fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(Error::NonFinite { what: what.into(), index, value: values[index] }),
        None => Ok(()),
    }
}

fn check_link(k: usize, o: &LinkOptions) -> Result<()> {
    let bad = |field: &str, why: String| {
        Err(Error::Unsupported(format!("design options of link {} ('{}'), field {field}: {why}", k + 1, o.name)))
    };
    let positive = |x: f64| x > 0.0 && x.is_finite();
    if !positive(o.scale.mass) || !positive(o.scale.length) {
        return bad(
            "scale",
            format!("mass {} kg and length {} m must be positive and finite", o.scale.mass, o.scale.length),
        );
    }
    if !positive(o.weight) {
        return bad("weight", format!("{} must be positive and finite", o.weight));
    }
    match &o.margin {
        Margin::Relative(eps) if !(*eps >= 0.0 && eps.is_finite()) => {
            return bad("margin", format!("relative margin {eps} must be zero or positive and finite"));
        }
        Margin::Matrix(e) => {
            if e.iter().any(|x| !x.is_finite()) || (e - e.transpose()).norm() > 1e-12 * e.norm() {
                return bad("margin", "the margin matrix must be finite and symmetric".into());
            }
            if sorted_eigenvalues(e)[0] < -1e-12 * e.norm() {
                return bad("margin", "the margin matrix must be positive semidefinite (a body)".into());
            }
        }
        Margin::Relative(_) => {}
    }
    if let Some(b) = &o.com_box {
        for (axis, [lo, hi]) in b.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return bad(
                    "com_box",
                    format!("{} bounds [{lo}, {hi}] must be finite with lower ≤ upper", ["x", "y", "z"][axis]),
                );
            }
        }
    }
    if let Some(e) = &o.com_ellipsoid {
        if e.centre.iter().any(|x| !x.is_finite()) {
            return bad("com_ellipsoid", format!("centre {:?} m must be finite", e.centre));
        }
        if !e.semi_axes.iter().all(|&a| positive(a)) {
            return bad("com_ellipsoid", format!("semi-axes {:?} m must be positive and finite", e.semi_axes));
        }
    }
    if let Some(dm) = o.max_added_mass {
        if !(dm >= 0.0 && dm.is_finite()) {
            return bad("max_added_mass", format!("{dm} kg must be zero or positive and finite"));
        }
    }
    if let Some(r) = o.added_reach {
        if !positive(r) {
            return bad("added_reach", format!("{r} m must be positive and finite"));
        }
    }
    Ok(())
}

/// Half-spaces of a link in π coordinates: `aᵀπ ≤ β`.
fn half_spaces_in_pi(o: &LinkOptions, p0: &LinkParameters) -> Vec<(Constraint, LinkParameters, f64)> {
    let mut out = Vec::new();
    if let Some(b) = &o.com_box {
        for (axis, [lo, hi]) in b.iter().enumerate() {
            // lo·m − h ≤ 0 and h − hi·m ≤ 0
            let mut a = [0.0; 10];
            a[0] = *lo;
            a[1 + axis] = -1.0;
            out.push((Constraint::ComBox { axis, upper: false }, a, 0.0));
            let mut a = [0.0; 10];
            a[0] = -*hi;
            a[1 + axis] = 1.0;
            out.push((Constraint::ComBox { axis, upper: true }, a, 0.0));
        }
    }
    if let Some(e) = &o.com_ellipsoid {
        // c = c₀ + diag(a) u, nᵢ·u ≤ ρ:  (diag(1/a) nᵢ)·h − (ρ + (diag(1/a) nᵢ)·c₀) m ≤ 0
        for n in ellipsoid_normals() {
            let g = [n[0] / e.semi_axes[0], n[1] / e.semi_axes[1], n[2] / e.semi_axes[2]];
            let mut a = [0.0; 10];
            a[0] = -(ComEllipsoid::INSCRIBED_RADIUS + g[0] * e.centre[0] + g[1] * e.centre[1] + g[2] * e.centre[2]);
            a[1..4].copy_from_slice(&g);
            out.push((Constraint::ComEllipsoid, a, 0.0));
        }
    }
    if let Some(dm) = o.max_added_mass {
        let mut a = [0.0; 10];
        a[0] = 1.0;
        out.push((Constraint::MaxAddedMass, a, p0[0] + dm));
    }
    if let Some(r) = o.added_reach {
        // tr Σ = ½ tr I:  ½ tr(I − I₀) − R²(m − m₀) ≤ 0
        let r2 = r * r;
        let a = [-r2, 0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 0.0, 0.0, 0.0];
        out.push((Constraint::AddedReach, a, 0.5 * (p0[4] + p0[5] + p0[6]) - r2 * p0[0]));
    }
    out
}

impl Setup {
    fn new(problem: &DesignProblem, options: &SolverOptions) -> Result<Setup> {
        let n = problem.links.len();
        let n_params = 10 * n;
        if problem.pi0.len() != n_params {
            return Err(Error::DimensionMismatch {
                what: "original parameters π₀ (10 per link option)".into(),
                expected: n_params,
                found: problem.pi0.len(),
            });
        }
        check_dims(&problem.a, &problem.b, n_params)?;
        check_finite("original parameters π₀", problem.pi0.as_slice())?;
        check_finite("constraint matrix A (column-major)", problem.a.as_slice())?;
        check_finite("right-hand side b", problem.b.as_slice())?;
        for (k, o) in problem.links.iter().enumerate() {
            check_link(k, o)?;
        }
        if !(options.tolerance > 0.0 && options.rank_rtol > 0.0 && options.stall_window > 0) {
            return Err(Error::Unsupported(
                "solver options: tolerance, rank_rtol and stall_window must be positive".into(),
            ));
        }

        let maps: Vec<Congruence> = problem.links.iter().map(Congruence::new).collect();
        let (q, q_inv): (Vec<M10>, Vec<M10>) = maps.iter().map(Congruence::matrices).unzip();
        let mut x0 = DVector::zeros(n_params);
        for k in 0..n {
            x0.fixed_rows_mut::<10>(10 * k).copy_from(&(q[k] * V10::from(problem.original(k))));
        }
        let tol = options.tolerance * x0.norm().max(1.0);
        let guard = 4.0 * tol;

        // Constraint rows in x coordinates: Ã = A · diag(Q⁻¹), then the fixed parameters.
        let n_fixed: usize = problem.links.iter().map(|o| o.fixed.iter().filter(|&&f| f).count()).sum();
        let mut rows = DMatrix::zeros(problem.a.nrows() + n_fixed, n_params);
        let mut rhs = DVector::zeros(problem.a.nrows() + n_fixed);
        for k in 0..n {
            let cols = problem.a.columns(10 * k, 10) * q_inv[k];
            rows.view_mut((0, 10 * k), (problem.a.nrows(), 10)).copy_from(&cols);
        }
        rhs.rows_mut(0, problem.b.len()).copy_from(&problem.b);
        let mut r = problem.a.nrows();
        for (k, o) in problem.links.iter().enumerate() {
            for i in (0..10).filter(|&i| o.fixed[i]) {
                rows.view_mut((r, 10 * k), (1, 10)).copy_from(&q_inv[k].row(i));
                rhs[r] = problem.pi0[10 * k + i];
                r += 1;
            }
        }
        // Row normalization (scale-free rank decision); zero rows only matter if b ≠ 0.
        for i in 0..rows.nrows() {
            let norm = rows.row(i).norm();
            if norm > 0.0 {
                rows.row_mut(i).unscale_mut(norm);
                rhs[i] /= norm;
            }
        }
        let (v, x_p, consistent) = affine_basis(&rows, &rhs, options.rank_rtol);

        // Per-link sets, scaled; the iteration uses guarded copies.
        let mut sets = Vec::new();
        let mut floors = Vec::with_capacity(n);
        let mut gain_floors = Vec::with_capacity(n);
        let mut half_spaces = Vec::with_capacity(n);
        for (k, o) in problem.links.iter().enumerate() {
            let p0 = problem.original(k);
            let e = match &o.margin {
                Margin::Relative(eps) => PseudoInertia::margin_matrix(*eps, o.scale.mass, o.scale.length),
                Margin::Matrix(m) => (m + m.transpose()) * 0.5,
            };
            let floor = maps[k].scale(&e);
            let guarded = floor + Matrix4::identity() * guard;
            let x0_k = mat_of(&maps[k].x_of(&p0));
            let gain = o.gain_only.then_some(x0_k);
            if let Some(g) = gain {
                sets.push(LinkSet { link: k, kind: SetKind::Cone { floor: g } });
            }
            // With gain-only and an original already inside the guarded margin, the margin
            // holds automatically (J ⪰ J₀ ⪰ E): skip its set.
            let implied = gain.is_some() && (x0_k - guarded).cholesky().is_some();
            if !implied {
                sets.push(LinkSet { link: k, kind: SetKind::Cone { floor: guarded } });
            }
            let mut hs = Vec::new();
            for (what, a, beta) in half_spaces_in_pi(o, &p0) {
                // aᵀπ = aᵀQ⁻¹x: g = Q⁻ᵀa, normalized.
                let g = q_inv[k].transpose() * V10::from(a);
                let norm = g.norm();
                if norm == 0.0 {
                    continue;
                }
                let (g, beta) = (g / norm, beta / norm);
                sets.push(LinkSet { link: k, kind: SetKind::HalfSpace { g, beta: beta - guard } });
                hs.push((what, g, beta));
            }
            floors.push(floor);
            gain_floors.push(gain);
            half_spaces.push(hs);
        }
        Ok(Setup { q_inv, x0, v, x_p, consistent, sets, floors, gain_floors, half_spaces, tol })
    }

    fn affine_project(&self, y: &mut DVector<f64>, d: &mut DVector<f64>, t: &mut DVector<f64>) {
        if self.v.ncols() == 0 {
            return;
        }
        // y ← y − V Vᵀ (y − x_p)
        d.copy_from(y);
        *d -= &self.x_p;
        t.gemv_tr(1.0, &self.v, d, 0.0);
        y.gemv(-1.0, &self.v, t, 1.0);
    }

    fn run(&self, problem: &DesignProblem, options: &SolverOptions) -> Solution {
        let n_params = self.x0.len();
        let mut y = self.x0.clone();
        let mut incr = vec![V10::zeros(); self.sets.len()];
        let mut y_links = DVector::zeros(n_params);
        let mut d = DVector::zeros(n_params);
        let mut t = DVector::zeros(self.v.ncols());
        let mut status = Status::IterationLimit;
        let mut gap = f64::INFINITY;
        let mut gap_at_check = f64::INFINITY;
        let mut dual_at_check = 0.0;
        let mut incr_at_check = vec![0.0; self.sets.len()];
        // Gap at cycles W·2^i, to tell linear from sublinear convergence.
        let mut checkpoints: Vec<(usize, f64)> = Vec::new();
        let mut next_checkpoint = options.stall_window;
        let mut cycles = 0;
        while cycles < options.max_cycles {
            cycles += 1;
            // Per-link sets, each with its Dykstra increment.
            let mut moved = 0.0;
            for (j, set) in self.sets.iter().enumerate() {
                let r = 10 * set.link;
                let y_k: V10 = y.fixed_rows::<10>(r).into_owned();
                let z = y_k + incr[j];
                let p = set.project(&z);
                incr[j] = z - p;
                moved += (p - y_k).norm_squared();
                y.fixed_rows_mut::<10>(r).copy_from(&p);
            }
            y_links.copy_from(&y);
            // Affine set (no increment needed).
            self.affine_project(&mut y, &mut d, &mut t);
            gap = t.norm(); // ‖V t‖ = ‖t‖: V is orthonormal
            if gap <= self.tol && moved.sqrt() <= self.tol {
                status = Status::Converged;
                break;
            }
            if cycles % options.stall_window == 0 {
                // Stalled: the gap did not shrink over the window, and the dual objective grew
                // at the rate of sets that stay apart (each cycle adds about gap² to it; a
                // feasible problem cannot keep that up, its dual being bounded by the optimum).
                // Not while some set's increment shrinks fast enough to reach zero within the
                // cycle cap: the iterate is then unwinding a constraint active earlier (it
                // stands still, the gap constant, until the increment is spent, then moves on).
                let dual = self.dual_value(&y, &incr);
                // Certified: the sets meet at y (gap and every link's violation within the
                // tolerance) and y is as near x₀ as weak duality allows, to the tolerance —
                // converged even if the per-link projections still trade rounding-level steps
                // (a limit cycle of one link's sets, seen on the SCARA's gain-only problem)
                if gap <= self.tol {
                    let worst = (0..problem.n_links()).map(|k| self.violation(k, &y)).fold(0.0, f64::max);
                    let lower_bound = (2.0 * dual.max(0.0)).sqrt();
                    if worst <= self.tol && (&y - &self.x0).norm() - lower_bound <= self.tol {
                        status = Status::Converged;
                        break;
                    }
                }
                let dual_growth = dual - dual_at_check;
                let remaining = options.max_cycles.saturating_sub(cycles) as f64;
                let unwinding = incr.iter().zip(&incr_at_check).any(|(p, &before)| {
                    let (now, window) = (p.norm(), options.stall_window as f64);
                    now < before - self.tol && now * window / (before - now) <= remaining
                });
                // (sets at a gap below the tolerance meet: the iterate is moving along their
                // intersection towards the nearest point, however little the gap shrinks)
                if cycles >= 2 * options.stall_window
                    && gap > self.tol
                    && gap > options.stall_ratio * gap_at_check
                    && dual_growth >= 0.25 * options.stall_window as f64 * gap * gap
                    && !unwinding
                {
                    status = Status::Infeasible;
                    break;
                }
                gap_at_check = gap;
                dual_at_check = dual;
                incr_at_check.iter_mut().zip(&incr).for_each(|(before, p)| *before = p.norm());
            }
            if cycles == next_checkpoint {
                checkpoints.push((cycles, gap));
                next_checkpoint *= 2;
                if sublinear(&checkpoints, self.tol, options.max_cycles) {
                    status = Status::Infeasible;
                    break;
                }
            }
        }
        if !self.consistent {
            status = Status::InconsistentConstraints;
        }
        // Polish: project onto the affine set once more (from the affine point: idempotent up
        // to rounding), and project the per-link side exactly onto each link's set.
        self.affine_project(&mut y, &mut d, &mut t);
        let mut y_real = y_links.clone();
        for k in 0..problem.n_links() {
            let sets: Vec<&LinkSet> = self.sets.iter().filter(|s| s.link == k).collect();
            let p = project_link(&sets, &y_links.fixed_rows::<10>(10 * k).into_owned(), self.tol * 1e-2);
            y_real.fixed_rows_mut::<10>(10 * k).copy_from(&p);
        }
        if status == Status::Converged {
            // A converged run that still violates a link set beyond the tolerance is not done.
            let worst = (0..problem.n_links()).map(|k| self.violation(k, &y)).fold(0.0, f64::max);
            if worst > PIN_FACTOR * self.tol {
                status = Status::IterationLimit;
            }
        }
        let dual = self.dual_value(&y, &incr);
        let pi = self.to_pi(&y);
        let pi_realizable = self.to_pi(&y_real);
        let links =
            (0..problem.n_links()).map(|k| self.report(problem, k, &y, &y_real, status != Status::Converged)).collect();
        Solution {
            status,
            residual: residual(&problem.a, &problem.b, &pi),
            realizable_residual: residual(&problem.a, &problem.b, &pi_realizable),
            distance: (&y - &self.x0).norm(),
            distance_lower_bound: (2.0 * dual.max(0.0)).sqrt(),
            pi,
            pi_realizable,
            links,
            cycles,
            gap,
            tolerance: self.tol,
            rank: self.v.ncols(),
        }
    }

    /// Dykstra's dual objective (it is exact block-coordinate ascent on it, so this never
    /// decreases): with s = x₀ − y = Σ increments (the affine one implicit),
    /// `D = ½‖x₀‖² − ½‖y‖² − Σⱼ σⱼ(pⱼ)` where σⱼ is the support function of set j at its
    /// increment (`⟨p, floor⟩` for a cone, `β⟨p, g⟩` for a half-space, `⟨p_A, x_p⟩` for the
    /// affine set). Weak duality: every point of the (guarded) intersection is at least
    /// √(2D) from x₀.
    fn dual_value(&self, y: &DVector<f64>, incr: &[V10]) -> f64 {
        let mut p_affine = &self.x0 - y;
        let mut support = 0.0;
        for (set, p) in self.sets.iter().zip(incr) {
            let r = 10 * set.link;
            let mut block = p_affine.fixed_rows_mut::<10>(r);
            block -= p;
            support += match &set.kind {
                SetKind::Cone { floor } => p.dot(&vec_of(floor)),
                SetKind::HalfSpace { g, beta } => beta * p.dot(g),
            };
        }
        support += p_affine.dot(&self.x_p);
        0.5 * self.x0.norm_squared() - 0.5 * y.norm_squared() - support
    }

    fn to_pi(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut pi = DVector::zeros(x.len());
        for k in 0..self.q_inv.len() {
            let p = self.q_inv[k] * x.fixed_rows::<10>(10 * k);
            pi.fixed_rows_mut::<10>(10 * k).copy_from(&p);
        }
        pi
    }

    fn block_x(x: &DVector<f64>, k: usize) -> V10 {
        x.fixed_rows::<10>(10 * k).into_owned()
    }

    /// Largest violation of link k's (unguarded) constraints at x.
    fn violation(&self, k: usize, x: &DVector<f64>) -> f64 {
        let xk = Self::block_x(x, k);
        let m = mat_of(&xk);
        let mut worst = (-sorted_eigenvalues(&(m - self.floors[k]))[0]).max(0.0);
        if let Some(g) = &self.gain_floors[k] {
            worst = worst.max(-sorted_eigenvalues(&(m - g))[0]);
        }
        for (_, g, beta) in &self.half_spaces[k] {
            worst = worst.max(g.dot(&xk) - beta);
        }
        worst
    }

    fn report(
        &self,
        problem: &DesignProblem,
        k: usize,
        y: &DVector<f64>,
        y_real: &DVector<f64>,
        failed: bool,
    ) -> LinkReport {
        let (xk, rk) = (Self::block_x(y, k), Self::block_x(y_real, k));
        let (mx, mr) = (mat_of(&xk), mat_of(&rk));
        let margin = sorted_eigenvalues(&(mx - self.floors[k]))[0];
        let realizable_margin = sorted_eigenvalues(&(mr - self.floors[k]))[0];
        let gain_margin = self.gain_floors[k].map(|g| sorted_eigenvalues(&(mx - g))[0]);
        let bound_violation = self.half_spaces[k].iter().map(|(_, g, beta)| g.dot(&xk) - beta).fold(0.0, f64::max);
        let pin = PIN_FACTOR * self.tol;
        let mut active = Vec::new();
        if realizable_margin <= pin {
            active.push(Constraint::Margin);
        }
        if let Some(g) = &self.gain_floors[k] {
            if sorted_eigenvalues(&(mr - g))[0] <= pin {
                active.push(Constraint::GainOnly);
            }
        }
        for (what, g, beta) in &self.half_spaces[k] {
            if g.dot(&rk) >= beta - pin && !active.contains(what) {
                active.push(*what);
            }
        }
        let gap = (xk - rk).norm();
        let violation = (-margin).max(-gain_margin.unwrap_or(0.0)).max(bound_violation).max(0.0);
        // Short of the margin floor by more than half the margin itself: degenerate to within
        // half the margin (a threshold above the noise of an unfinished run).
        let half_margin = 0.5 * sorted_eigenvalues(&self.floors[k])[0];
        let forced_degenerate = failed && margin < -half_margin.max(pin) && active.contains(&Constraint::Margin);
        LinkReport {
            name: problem.links[k].name.clone(),
            margin,
            realizable_margin,
            gain_margin,
            bound_violation,
            violation,
            gap,
            forced_degenerate,
            active,
        }
    }
}

/// The sublinear-convergence signature: over the last two doubling segments of cycles the
/// gap's decay rate (ln of the gap ratio per cycle) fell by more than 1.5x, and at the
/// current rate the tolerance would not be reached within the cycle cap. A gap shrinking like
/// a power of the cycle count (rate ∝ 1/cycles) is what Dykstra shows when the target set
/// meets the realizable set only at degenerate links (no strictly feasible point), which
/// with a positive margin means it does not meet it at all.
fn sublinear(checkpoints: &[(usize, f64)], tol: f64, max_cycles: usize) -> bool {
    let [.., (k0, g0), (k1, g1), (k2, g2)] = checkpoints else {
        return false;
    };
    if *g2 <= tol || *g0 <= 0.0 || *g1 <= 0.0 {
        return false;
    }
    let rate_before = (g0 / g1).ln() / (k1 - k0) as f64;
    let rate_now = (g1 / g2).ln() / (k2 - k1) as f64;
    let remaining = max_cycles.saturating_sub(*k2) as f64;
    rate_now < rate_before / 1.5 && (rate_now <= 0.0 || (g2 / tol).ln() / rate_now > remaining)
}

/// Orthonormal row-space basis V, minimum-norm least-squares solution x_p of `rows x = rhs`,
/// and whether the system is consistent, from one SVD.
fn affine_basis(rows: &DMatrix<f64>, rhs: &DVector<f64>, rank_rtol: f64) -> (DMatrix<f64>, DVector<f64>, bool) {
    let n = rows.ncols();
    if rows.nrows() == 0 {
        return (DMatrix::zeros(n, 0), DVector::zeros(n), true);
    }
    // crate::linalg, not nalgebra's svd, which fails on some sparse inputs (see there)
    let svd = crate::linalg::svd(rows);
    let (u, v_t) = (&svd.u, &svd.v_t);
    let sigma_max = svd.singular_values.first().copied().unwrap_or(0.0);
    let kept: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| sigma_max > 0.0 && svd.singular_values[i] > rank_rtol * sigma_max)
        .collect();
    let mut v = DMatrix::zeros(n, kept.len());
    let mut x_p = DVector::zeros(n);
    for (c, &i) in kept.iter().enumerate() {
        let vi = v_t.row(i).transpose();
        x_p += &vi * (u.column(i).dot(rhs) / svd.singular_values[i]);
        v.set_column(c, &vi);
    }
    let consistent = residual(rows, rhs, &x_p).relative <= 1e-9;
    (v, x_p, consistent)
}

/// ‖A π − b‖ and its size relative to the problem, `‖A‖_F ‖π‖ + ‖b‖`.
pub(crate) fn residual(a: &DMatrix<f64>, b: &DVector<f64>, pi: &DVector<f64>) -> Residual {
    if a.nrows() == 0 {
        return Residual { absolute: 0.0, relative: 0.0 };
    }
    let absolute = (a * pi - b).norm();
    let scale = a.norm() * pi.norm() + b.norm();
    Residual { absolute, relative: if scale > 0.0 { absolute / scale } else { 0.0 } }
}

/// The name of parameter i of link k, for messages (`link 2 h_x`).
pub fn parameter_label(index: usize) -> String {
    format!("link {} {}", index / 10 + 1, PARAMETER_NAMES[index % 10])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vec_mat_round_trip_and_norm() {
        let x = Matrix4::new(1.0, 2.0, 3.0, 4.0, 2.0, 5.0, 6.0, 7.0, 3.0, 6.0, 8.0, 9.0, 4.0, 7.0, 9.0, 10.0);
        let v = vec_of(&x);
        assert!((mat_of(&v) - x).norm() <= 1e-15 * x.norm());
        assert!((v.norm() - x.norm()).abs() < 1e-13);
    }

    fn dot3(a: &[f64; 3], b: &[f64; 3]) -> f64 {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }

    #[test]
    fn ellipsoid_normals_are_42_distinct_unit_vectors() {
        let normals = ellipsoid_normals();
        assert_eq!(normals.len(), 42);
        for (i, n) in normals.iter().enumerate() {
            assert!((dot3(n, n) - 1.0).abs() < 1e-15);
            for m in &normals[i + 1..] {
                assert!(dot3(n, m) < 1.0 - 1e-3, "repeated normal {n:?}");
            }
        }
    }

    #[test]
    fn ellipsoid_normals_include_the_axes() {
        let normals = ellipsoid_normals();
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                let mut e = [0.0; 3];
                e[axis] = sign;
                assert!(normals.iter().any(|n| dot3(n, &e) > 1.0 - 1e-15), "{e:?} missing");
            }
        }
    }

    /// Every vertex of `{u : nᵢ·u ≤ ρ}` (a point where three independent planes meet and no
    /// plane is violated) lies in the unit ball, and the farthest is on its surface: ρ is
    /// safe and not needlessly small.
    #[test]
    fn inscribed_polytope_vertices_lie_in_the_unit_ball() {
        let rho = ComEllipsoid::INSCRIBED_RADIUS;
        let normals = ellipsoid_normals();
        let mut farthest: f64 = 0.0;
        let mut n_vertices = 0;
        for i in 0..normals.len() {
            for j in i + 1..normals.len() {
                for k in j + 1..normals.len() {
                    let rows = [normals[i], normals[j], normals[k]];
                    let n = nalgebra::Matrix3::from_fn(|r, c| rows[r][c]);
                    if n.determinant().abs() < 1e-9 {
                        continue;
                    }
                    let Some(u) = n.lu().solve(&nalgebra::Vector3::repeat(rho)) else { continue };
                    let u = [u[0], u[1], u[2]];
                    if normals.iter().all(|m| dot3(m, &u) <= rho + 1e-12) {
                        n_vertices += 1;
                        farthest = farthest.max(dot3(&u, &u).sqrt());
                    }
                }
            }
        }
        assert!(n_vertices > 0);
        assert!(farthest <= 1.0 + 1e-12, "a vertex at norm {farthest} lies outside the ellipsoid");
        assert!(farthest >= 1.0 - 1e-9, "ρ needlessly small: the farthest vertex is at {farthest}");
    }

    /// In (m, h), with m ≠ 1 and an off-centre ellipsoid: mass centres on the ρ-scaled
    /// ellipsoid satisfy every half-space, those just outside the ellipsoid violate one.
    #[test]
    fn ellipsoid_half_spaces_bracket_the_ellipsoid() {
        let e = ComEllipsoid { centre: [0.3, -0.2, 0.1], semi_axes: [0.5, 0.2, 0.05] };
        let mut o = LinkOptions::new("l", LinkScale { mass: 1.0, length: 1.0 });
        o.com_ellipsoid = Some(e);
        let hs = half_spaces_in_pi(&o, &[0.0; 10]);
        assert_eq!(hs.len(), 42);
        assert!(hs.iter().all(|(what, _, beta)| *what == Constraint::ComEllipsoid && *beta == 0.0));
        let m = 2.7;
        let value = |a: &LinkParameters, c: [f64; 3]| a[0] * m + (1..4).map(|j| a[j] * m * c[j - 1]).sum::<f64>();
        let rho = ComEllipsoid::INSCRIBED_RADIUS;
        // Directions spread over the sphere (a Fibonacci lattice).
        for i in 0..200 {
            let z = 1.0 - (2 * i + 1) as f64 / 200.0;
            let t = i as f64 * std::f64::consts::PI * (3.0 - 5f64.sqrt());
            let v = [(1.0 - z * z).sqrt() * t.cos(), (1.0 - z * z).sqrt() * t.sin(), z];
            let at = |s: f64| [0, 1, 2].map(|j| e.centre[j] + e.semi_axes[j] * s * v[j]);
            let inner = at(rho * (1.0 - 1e-12));
            assert!(hs.iter().all(|(_, a, _)| value(a, inner) <= 0.0), "ρ-ellipsoid point {inner:?} cut off");
            let outer = at(1.0 + 1e-9);
            assert!(hs.iter().any(|(_, a, _)| value(a, outer) > 0.0), "point {outer:?} outside the ellipsoid kept");
        }
    }

    #[test]
    fn bad_ellipsoid_is_refused_naming_link_and_field() {
        let mut o = LinkOptions::new("forearm", LinkScale { mass: 1.0, length: 1.0 });
        for e in [
            ComEllipsoid { centre: [0.0; 3], semi_axes: [0.1, 0.0, 0.1] },
            ComEllipsoid { centre: [0.0; 3], semi_axes: [0.1, -0.1, 0.1] },
            ComEllipsoid { centre: [0.0; 3], semi_axes: [0.1, f64::INFINITY, 0.1] },
            ComEllipsoid { centre: [0.0, f64::NAN, 0.0], semi_axes: [0.1; 3] },
        ] {
            o.com_ellipsoid = Some(e);
            let Err(Error::Unsupported(msg)) = check_link(2, &o) else { panic!("{e:?} accepted") };
            assert!(msg.contains("link 3 ('forearm')") && msg.contains("com_ellipsoid"), "{msg}");
        }
        o.com_ellipsoid = Some(ComEllipsoid { centre: [1.0, -2.0, 0.0], semi_axes: [0.1; 3] });
        assert!(check_link(2, &o).is_ok());
    }

    #[test]
    fn congruence_matrices_are_inverse() {
        let o = LinkOptions::new("l", LinkScale { mass: 2.5, length: 0.3 });
        let (q, q_inv) = Congruence::new(&o).matrices();
        assert!((q * q_inv - M10::identity()).norm() < 1e-13);
    }
}

//! The design problem and the per-link options of the solver, with their checks.

use super::super::envelope::Ellipsoid;
use super::super::pseudo_inertia::{sorted_eigenvalues, PseudoInertia};
use super::{block, Constraint, LinkParameters, DEFAULT_MARGIN};
use crate::{Error, Result};
use nalgebra::{DMatrix, DVector, Matrix4};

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
    /// use denoc::{design::LinkScale, model::standard_parameters_of};
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let s = LinkScale::natural(&standard_parameters_of(&robot.spatial_inertias()[0])).unwrap();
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

/// Smallest cost weight of a link. Weights are relative: beyond 1e±6 they only make the
/// metric ill-conditioned (a weight of 1e249 kept the solver busy for 10 s on the planar 2R
/// arm, found by `fuzz/`).
pub const MIN_WEIGHT: f64 = 1e-6;
/// Largest cost weight of a link (see [`MIN_WEIGHT`]).
pub const MAX_WEIGHT: f64 = 1e6;

/// What may change in one link, and how changes are weighed.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkOptions {
    /// Name for reports and messages.
    pub name: String,
    /// Mass and length scales of the metric and the relative margin.
    pub scale: LinkScale,
    /// Cost weight wₖ of this link's changes, within [[`MIN_WEIGHT`], [`MAX_WEIGHT`]]: larger
    /// keeps it closer to the original.
    pub weight: f64,
    /// Realizability margin.
    pub margin: Margin,
    /// Parameters held at their original value, in [`LinkParameters`] order.
    pub fixed: [bool; 10],
    /// Only add material: `J − J₀ ⪰ 0`, the change is itself a body (buildable as
    /// parts, [`crate::design::parts`]). Combine with [`LinkOptions::envelope`]: without it
    /// the nearest change may add inertia but no mass (cheapest in the metric), which nothing
    /// can build.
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
    /// The region (link frame) that must hold the added material: `tr((J − J₀) Q_E) ≥ 0`
    /// ([`crate::design::envelope`]; exact for the added body of a gain-only link, J − J₀ ⪰ 0).
    /// It bounds where material may go and excludes "inertia without mass".
    pub envelope: Option<Ellipsoid>,
    /// Smallest central second moment of the added body in every direction (kg·m²), for a
    /// gain-only link: `J − J₀ ⪰ diag(f, f, f, 0)`, so that solid parts can build it
    /// ([`crate::design::spread_floor`]). 0 by default.
    pub added_spread: f64,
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
            envelope: None,
            added_spread: 0.0,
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
    /// Inequalities `aᵀπ ≤ β` across links (a: 10 per link), e.g. bounds on Fourier
    /// coefficients of a near-constant target. None by default.
    pub inequalities: Vec<(DVector<f64>, f64)>,
    /// A linear cost `cᵀπ` (10 per link) traded against the distance: the solver then
    /// minimizes `½‖x − x₀‖² + λ (Q⁻ᵀc)ᵀ x` in its scaled coordinates, i.e. it projects the
    /// anchor `x₀ − λ Q⁻ᵀc` instead of x₀, with λ such that the anchor moves by
    /// [`COST_PULL`]` · max(‖x₀‖, 1)` (only the direction of c matters). `None` (the default):
    /// the nearest design.
    pub cost: Option<DVector<f64>>,
}

/// How far a [`DesignProblem::cost`] moves the solver's anchor, relative to `max(‖x₀‖, 1)`:
/// far enough that the cost decides between designs at about the same distance, near enough
/// that the projection stays well conditioned.
pub const COST_PULL: f64 = 4.0;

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
        Ok(DesignProblem { a, b, pi0, links, inequalities: Vec::new(), cost: None })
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

/// Iteration controls of [`super::solve`].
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

pub(super) fn check_dims(a: &DMatrix<f64>, b: &DVector<f64>, n_params: usize) -> Result<()> {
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

pub(super) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(Error::NonFinite { what: what.into(), index, value: values[index] }),
        None => Ok(()),
    }
}

pub(super) fn check_link(k: usize, o: &LinkOptions) -> Result<()> {
    let bad = |field: &str, value: String, reason: &str| {
        Err(Error::InvalidOption {
            what: format!("design options of link {} ('{}'), field {field}", k + 1, o.name),
            value,
            reason: reason.into(),
        })
    };
    let positive = |x: f64| x > 0.0 && x.is_finite();
    if !positive(o.scale.mass) || !positive(o.scale.length) {
        return bad(
            "scale",
            format!("mass {} kg, length {} m", o.scale.mass, o.scale.length),
            "both must be positive and finite",
        );
    }
    if !(positive(o.weight) && (MIN_WEIGHT..=MAX_WEIGHT).contains(&o.weight)) {
        let reason = format!("must be within [{MIN_WEIGHT:e}, {MAX_WEIGHT:e}] (a relative cost weight)");
        return bad("weight", o.weight.to_string(), &reason);
    }
    match &o.margin {
        Margin::Relative(eps) if !(*eps >= 0.0 && eps.is_finite()) => {
            return bad("margin", eps.to_string(), "a relative margin must be zero or positive and finite");
        }
        Margin::Matrix(e) => {
            if e.iter().any(|x| !x.is_finite()) || (e - e.transpose()).norm() > 1e-12 * e.norm() {
                return bad("margin", format!("{e:?}"), "the margin matrix must be finite and symmetric");
            }
            if sorted_eigenvalues(e)[0] < -1e-12 * e.norm() {
                return bad("margin", format!("{e:?}"), "the margin matrix must be positive semidefinite (a body)");
            }
        }
        Margin::Relative(_) => {}
    }
    if let Some(b) = &o.com_box {
        for (axis, [lo, hi]) in b.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return bad(
                    "com_box",
                    format!("{} bounds [{lo}, {hi}] m", ["x", "y", "z"][axis]),
                    "the bounds must be finite with lower ≤ upper",
                );
            }
        }
    }
    if let Some(e) = &o.com_ellipsoid {
        if e.centre.iter().any(|x| !x.is_finite()) {
            return bad("com_ellipsoid", format!("centre {:?} m", e.centre), "the centre must be finite");
        }
        if !e.semi_axes.iter().all(|&a| positive(a)) {
            return bad(
                "com_ellipsoid",
                format!("semi-axes {:?} m", e.semi_axes),
                "the semi-axes must be positive and finite",
            );
        }
    }
    if let Some(dm) = o.max_added_mass {
        if !(dm >= 0.0 && dm.is_finite()) {
            return bad("max_added_mass", format!("{dm} kg"), "must be zero or positive and finite");
        }
    }
    if let Some(e) = &o.envelope {
        if !e.centre.is_finite() || !e.semi_axes.iter().all(|&a| positive(a)) || e.axes.iter().any(|x| !x.is_finite()) {
            return bad(
                "envelope",
                format!("centre {:?} m, semi-axes {:?} m", e.centre.to_array(), e.semi_axes),
                "the centre must be finite and the semi-axes positive and finite",
            );
        }
    }
    if !(o.added_spread >= 0.0 && o.added_spread.is_finite()) {
        return bad("added_spread", format!("{} kg·m²", o.added_spread), "must be zero or positive and finite");
    }
    Ok(())
}

/// Half-spaces of a link in π coordinates: `aᵀπ ≤ β`.
pub(super) fn half_spaces_in_pi(o: &LinkOptions, p0: &LinkParameters) -> Vec<(Constraint, LinkParameters, f64)> {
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
    if let Some(e) = &o.envelope {
        // tr((J − J₀) Q) ≥ 0:  −tr(J(π) Q) ≤ −tr(J₀ Q), J linear in π
        let q = e.q_matrix();
        let value = |p: &LinkParameters| (PseudoInertia::from_parameters(p).matrix() * q).trace();
        let mut a = [0.0; 10];
        for (i, ai) in a.iter_mut().enumerate() {
            let mut unit = [0.0; 10];
            unit[i] = 1.0;
            *ai = -value(&unit);
        }
        out.push((Constraint::Envelope, a, -value(p0)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
            let Err(Error::InvalidOption { what, .. }) = check_link(2, &o) else { panic!("{e:?} accepted") };
            assert_eq!(what, "design options of link 3 ('forearm'), field com_ellipsoid");
        }
        o.com_ellipsoid = Some(ComEllipsoid { centre: [1.0, -2.0, 0.0], semi_axes: [0.1; 3] });
        assert!(check_link(2, &o).is_ok());
    }
}

//! Added material realized as concrete counter-masses: point masses and thin bars.
//!
//! A design that only adds material changes a link's pseudo-inertia by `ΔJ ⪰ 0`: the
//! added material is itself a body, with mass `m = ΔJ₄₄`, mass centre `c = h/m` and central
//! second moment `Σ_C = Σ − m c cᵀ ⪰ 0` (see [`super::pseudo_inertia`]). It is built as
//! follows (all exact, so the point masses reproduce ΔJ to rounding):
//!
//! 1. Eigen-decompose `Σ_C = Σᵢ σᵢ uᵢ uᵢᵀ` and keep the s ≤ 3 directions with `σᵢ > 0`
//!    (directions and a negative part below [`REALIZE_RTOL`]·‖ΔJ‖ count as rounding and
//!    are dropped; the result is exact up to what is dropped).
//! 2. s = 0: one point mass m at c.
//! 3. s ≥ 1: for each kept direction a *pair of equal masses* `m/(2s)` at `c ± dᵢ uᵢ`, with
//!    `dᵢ = √(s σᵢ / m)`. The pairs share the mass centre c, so together they carry mass m and
//!    first moment m c; pair i adds `(m/s) dᵢ² uᵢuᵢᵀ = σᵢ uᵢuᵢᵀ` to the central second moment.
//!    Each pair can equally be built as a uniform thin bar of mass m/s through c along uᵢ, of
//!    length `dᵢ √12` (same mass, centre and second moment).
//!
//! Why pairs about the mass centre rather than one point mass per eigenvector of ΔJ (`λ v vᵀ`
//! is a point mass `λ v₄²` at `v₁:₃ / v₄`): eigenvectors with a small fourth component give
//! tiny masses very far away, and those with `v₄ = 0` (pure inertia) give none at all. The
//! pairs stay within `√3` radii of gyration of the added body's mass centre.
//!
//! Added inertia without added mass (`m = 0`, `Σ ≠ 0`) is the limit of ever lighter masses
//! ever farther apart and cannot be built; [`realize`] refuses it with an explanation. Bound
//! the added material's envelope ([`super::LinkOptions::envelope`]) in the solver to exclude it.

use super::pseudo_inertia::symmetric_eigen;
use super::pseudo_inertia::PseudoInertia;
use crate::spatial::Vec3;
use crate::{Error, Result};
use serde::Serialize;

/// Relative size (of ‖ΔJ‖_F) below which a part of ΔJ counts as rounding: a negative
/// eigenvalue that small is accepted (a solver's output meets `ΔJ ⪰ 0` only to its
/// tolerance), a direction of the central second moment that small gets no pair of masses,
/// and a mass that small counts as none. Dropped parts are the only departure from exactness.
pub const REALIZE_RTOL: f64 = 1e-9;

/// A point mass in the link frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointMass {
    /// Mass (kg), positive.
    pub mass: f64,
    /// Position in the link frame (m).
    #[serde(serialize_with = "super::serialize::vec3")]
    pub position: Vec3,
}

/// A uniform thin bar in the link frame (negligible cross-section).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ThinBar {
    /// Mass (kg), positive.
    pub mass: f64,
    /// Centre of the bar, link frame (m).
    #[serde(serialize_with = "super::serialize::vec3")]
    pub centre: Vec3,
    /// Unit direction of the bar, link frame.
    #[serde(serialize_with = "super::serialize::vec3")]
    pub direction: Vec3,
    /// Length (m).
    pub length: f64,
}

/// The added material of one link as buildable counter-masses.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CounterMasses {
    /// Total added mass (kg).
    pub mass: f64,
    /// Mass centre of the added material, link frame (m).
    #[serde(serialize_with = "super::serialize::vec3")]
    pub centre: Vec3,
    /// The point masses (1, 2, 4 or 6 of them; none when nothing is added).
    pub points: Vec<PointMass>,
    /// The same material as thin bars through `centre`, one per pair of `points` (none when
    /// a single point mass suffices).
    pub bars: Vec<ThinBar>,
}

impl CounterMasses {
    /// The pseudo-inertia of the point masses, `Σ mₖ [pₖ; 1][pₖ; 1]ᵀ`.
    pub fn pseudo_inertia(&self) -> PseudoInertia {
        self.points.iter().fold(PseudoInertia::from_matrix(&nalgebra::Matrix4::zeros()), |acc, p| {
            acc + PseudoInertia::point_mass(p.mass, &p.position)
        })
    }
}

/// Realize an added body `ΔJ ⪰ 0` as point masses (and equivalent thin bars); see the
/// module documentation for the construction.
///
/// # Errors
/// [`Error::NonFinite`] for NaN or infinite entries; [`Error::NotPhysical`] when ΔJ is not
/// positive semidefinite (beyond [`REALIZE_RTOL`]: material would have to be removed) or has
/// inertia but no mass.
///
/// ```
/// use denoc::design::{realize, PseudoInertia};
/// use denoc::spatial::{Sym3, Vec3};
/// let added = PseudoInertia::from_mass_com(0.5, &Vec3::new(-0.1, 0.0, 0.0), &Sym3::new(1e-4, 2e-4, 2e-4, 0.0, 0.0, 0.0));
/// let cm = realize(&added).unwrap();
/// assert_eq!(cm.points.len(), 6);
/// assert!((cm.pseudo_inertia().matrix() - added.matrix()).norm() < 1e-12 * added.matrix().norm());
/// ```
pub fn realize(delta: &PseudoInertia) -> Result<CounterMasses> {
    let j = delta.matrix();
    if let Some((index, &value)) = j.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        return Err(Error::NonFinite { what: "added pseudo-inertia (column-major 4x4)".into(), index, value });
    }
    let size = j.norm();
    let nothing = CounterMasses { mass: 0.0, centre: Vec3::zero(), points: vec![], bars: vec![] };
    if size == 0.0 {
        return Ok(nothing);
    }
    let lambda_min = delta.min_eigenvalue();
    if lambda_min < -REALIZE_RTOL * size {
        return Err(Error::NotPhysical {
            what: "the added material".into(),
            reason: format!(
                "its pseudo-inertia has eigenvalue {lambda_min:.3e} (relative {:.3e}); only a positive \
                 semidefinite change (material added, none removed) can be built as counter-masses",
                lambda_min / size
            ),
        });
    }
    let m = delta.mass();
    if m <= REALIZE_RTOL * size {
        return Err(Error::NotPhysical {
            what: "the added material".into(),
            reason: format!(
                "it has inertia (second moment {:.3e} kg·m²) but no mass ({m:.3e} kg): it is the limit of ever \
                 lighter masses ever farther apart and cannot be built; bound the counter-masses' reach in the \
                 design",
                delta.second_moment().trace()
            ),
        });
    }
    let h = delta.first_moment();
    let centre = h.scale(&(1.0 / m));
    let sigma_c = delta.central_second_moment().unwrap_or_else(nalgebra::Matrix3::zeros);
    let (sigma, u) = symmetric_eigen(&sigma_c);
    let kept: Vec<usize> = (0..3).filter(|&i| sigma[i] > REALIZE_RTOL * size).collect();
    if kept.is_empty() {
        return Ok(CounterMasses {
            mass: m,
            centre: centre.clone(),
            points: vec![PointMass { mass: m, position: centre }],
            bars: vec![],
        });
    }
    let s = kept.len() as f64;
    let mut points = Vec::with_capacity(2 * kept.len());
    let mut bars = Vec::with_capacity(kept.len());
    for &i in &kept {
        let u = Vec3::new(u[(0, i)], u[(1, i)], u[(2, i)]);
        let d = (s * sigma[i] / m).sqrt();
        let offset = u.scale(&d);
        points.push(PointMass { mass: m / (2.0 * s), position: &centre + &offset });
        points.push(PointMass { mass: m / (2.0 * s), position: &centre - &offset });
        bars.push(ThinBar { mass: m / s, centre: centre.clone(), direction: u, length: d * 12f64.sqrt() });
    }
    Ok(CounterMasses { mass: m, centre, points, bars })
}

//! Added material built as real parts: a pair of solid blocks (or cylinders) of a named
//! material per link, with their own inertia, that reproduce the added body exactly.
//!
//! # The construction
//!
//! A gain-only design adds to link k a body `ΔJ ⪰ 0` ([`super::PseudoInertia`]): mass m,
//! mass centre c, central second moment `Σ_C = m C`, `C = Σᵢ λᵢ uᵢuᵢᵀ` (λ₁ ≥ λ₂ ≥ λ₃). It is
//! built as two solid parts of density ρ on the line `c + t u_p` through c along one
//! principal direction u_p (tried in the order of decreasing λ), with masses `α = r m` and
//! `β = (1 − r) m` at `t_α = (1 − r) D` and `t_β = −r D` (so their mass centre is c):
//!
//! * **blocks** with edges along `(u_p, u_j, u_k)`: the transverse edges, equal for both,
//!   carry the transverse moments alone, `e_j = √(12 λ_j)`, `e_k = √(12 λ_k)` (a block's
//!   second moment along an edge of length e is `m e²/12`); the axial edges follow from the
//!   volumes, `a = V/(e_j e_k)` with `V = α/ρ` or `β/ρ`;
//! * the axial moment fixes the distance:
//!   `m λ_p = α a_α²/12 + β a_β²/12 + m r (1 − r) D²`.
//!
//! The pair reproduces m, c and `Σ_C` exactly (to rounding), and with them ΔJ. It exists when
//! D² ≥ 0 and the parts do not overlap, `D ≥ (a_α + a_β)/2`; the split r is searched from
//! ½ (a symmetric pair) outwards until both parts also lie inside the link's envelope
//! ([`super::Envelope`]; a block is inside when its 8 corners are, the distance to a convex
//! set being convex). **Cylinders** (`--shape cylinder`) are used when the two transverse
//! moments are equal (to 1e-9), with their axis along u_p and radius `2√λ_j` (a solid
//! cylinder's transverse second moment is `m a²/4`); otherwise blocks, and the part says so.
//!
//! For symmetric blocks the pair exists whenever every λ is at least
//! `f/m = (V_pair/(12√3))^{2/3}`, V_pair = m/(2ρ) (then `λ_p ≥ a²/3`, which is `D ≥ a`): the
//! floor [`spread_floor`] that the design solver imposes on the added body
//! ([`super::LinkOptions::added_spread`]) so that real parts can build it.

use super::envelope::{orthonormal_complement, Envelope};
use super::pseudo_inertia::{symmetric_eigen, PseudoInertia};
use super::serialize::{one_based, vec3};
use crate::spatial::{Mat3, Sym3, Vec3};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;
use std::fmt;

/// A counterweight material.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Material {
    /// Carbon steel, 7850 kg/m³ (the default).
    Steel,
    /// Tungsten heavy alloy (90 % W), 17 000 kg/m³.
    Tungsten,
    /// Brass, 8500 kg/m³.
    Brass,
    /// Aluminium alloy, 2700 kg/m³.
    Aluminium,
    /// Lead, 11 340 kg/m³.
    Lead,
}

impl Material {
    /// Every material, in the order of the table.
    pub const ALL: [Material; 5] =
        [Material::Steel, Material::Tungsten, Material::Brass, Material::Aluminium, Material::Lead];
    /// Density (kg/m³).
    ///
    /// ```
    /// assert_eq!(denoc::design::Material::Steel.density(), 7850.0);
    /// ```
    pub fn density(self) -> f64 {
        match self {
            Material::Steel => 7850.0,
            Material::Tungsten => 17_000.0,
            Material::Brass => 8500.0,
            Material::Aluminium => 2700.0,
            Material::Lead => 11_340.0,
        }
    }
    /// The name used by options and output: `steel`, `tungsten`, `brass`, `aluminium`, `lead`.
    pub fn name(self) -> &'static str {
        match self {
            Material::Steel => "steel",
            Material::Tungsten => "tungsten",
            Material::Brass => "brass",
            Material::Aluminium => "aluminium",
            Material::Lead => "lead",
        }
    }
    /// The material of a name (case-insensitive; `aluminum` too).
    ///
    /// ```
    /// use denoc::design::Material;
    /// assert_eq!(Material::parse("Tungsten"), Some(Material::Tungsten));
    /// assert_eq!(Material::parse("wood"), None);
    /// ```
    pub fn parse(name: &str) -> Option<Material> {
        let lower = name.trim().to_ascii_lowercase();
        if lower == "aluminum" {
            return Some(Material::Aluminium);
        }
        Material::ALL.into_iter().find(|m| m.name() == lower)
    }
}

impl fmt::Display for Material {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The shape asked for the parts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PartShape {
    /// Rectangular blocks (the default: they build any added body).
    #[default]
    Block,
    /// Solid cylinders where the added body allows them (equal transverse moments), else blocks.
    Cylinder,
}

/// The geometry of one part.
#[derive(Clone, Debug, PartialEq)]
pub enum Solid {
    /// A block of edges `size` along `(axis, second, axis × second)`.
    Block {
        /// Edge lengths (m).
        size: [f64; 3],
        /// The direction of the second edge (unit, link frame).
        second: Vec3,
    },
    /// A solid cylinder along `axis`.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
}

/// One counterweight: a solid part fixed to a link.
/// Serialized as `{link (1-based), material, shape: "block"|"cylinder", mass, position, axis,
/// size: [x, y, z], second_axis}` for blocks and `{…, radius, length}` for cylinders (m, kg,
/// compiled link frame; `position` is the part's centre).
#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    /// 0-based link index.
    pub link: usize,
    /// Material.
    pub material: Material,
    /// Mass (kg).
    pub mass: f64,
    /// Centre of the part (m, compiled link frame).
    pub position: Vec3,
    /// The part's axis (unit): the cylinder's axis, the block's first edge; it points along
    /// the line of the pair.
    pub axis: Vec3,
    /// Shape and dimensions.
    pub solid: Solid,
}

impl Part {
    /// The rotation whose columns are the part's axes (axis, second, third).
    pub fn rotation(&self) -> Mat3 {
        let u = Vector3::new(self.axis.x, self.axis.y, self.axis.z);
        let v = match &self.solid {
            Solid::Block { second, .. } => Vector3::new(second.x, second.y, second.z),
            Solid::Cylinder { .. } => orthonormal_complement(&u).0,
        };
        let w = u.cross(&v);
        Mat3::from_cols(Vec3::new(u.x, u.y, u.z), Vec3::new(v.x, v.y, v.z), Vec3::new(w.x, w.y, w.z))
    }
    /// The part's principal moments about its centre along (axis, second, third) (kg·m²).
    fn principal_inertia(&self) -> [f64; 3] {
        let m = self.mass;
        match &self.solid {
            Solid::Block { size: [a, b, c], .. } => {
                [m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0]
            }
            Solid::Cylinder { radius, length } => {
                let t = m * (3.0 * radius * radius + length * length) / 12.0;
                [m * radius * radius / 2.0, t, t]
            }
        }
    }
    /// The part's inertia about its own centre (kg·m², link frame).
    pub fn inertia(&self) -> Sym3 {
        let r = to_na(&self.rotation());
        let i = r * Matrix3::from_diagonal(&Vector3::from(self.principal_inertia())) * r.transpose();
        Sym3::new(i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)])
    }
    /// The part as a body: its pseudo-inertia in the link frame.
    pub fn pseudo_inertia(&self) -> PseudoInertia {
        PseudoInertia::from_mass_com(self.mass, &self.position, &self.inertia())
    }
    /// Points whose convex hull holds the part: a block's 8 corners; for a cylinder the
    /// corners of the 16-sided prism circumscribing it.
    pub fn hull(&self) -> Vec<Vec3> {
        let r = to_na(&self.rotation());
        let c = Vector3::new(self.position.x, self.position.y, self.position.z);
        let local: Vec<Vector3<f64>> = match &self.solid {
            Solid::Block { size: [a, b, e], .. } => (0..8)
                .map(|i| {
                    let s = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
                    Vector3::new(s(1) * a, s(2) * b, s(4) * e)
                })
                .collect(),
            Solid::Cylinder { radius, length } => {
                let n = 16;
                let rc = radius / (std::f64::consts::PI / n as f64).cos();
                (0..2 * n)
                    .map(|i| {
                        let phi = (i % n) as f64 * 2.0 * std::f64::consts::PI / n as f64;
                        let x = if i < n { -0.5 * length } else { 0.5 * length };
                        Vector3::new(x, rc * phi.cos(), rc * phi.sin())
                    })
                    .collect()
            }
        };
        local.into_iter().map(|p| r * p + c).map(|p| Vec3::new(p.x, p.y, p.z)).collect()
    }
    /// How far the part reaches outside `envelope` (m; ≤ 0 when inside).
    pub fn excess(&self, envelope: &Envelope) -> f64 {
        self.hull().iter().map(|p| envelope.excess(p)).fold(f64::NEG_INFINITY, f64::max)
    }
    /// The dimensions in millimetres as a designer reads them: `40.0 x 25.1 x 25.1` for a
    /// block (axial edge first), `d 30.2 x 41.0` (diameter × length) for a cylinder.
    pub fn dimensions_mm(&self) -> String {
        match &self.solid {
            Solid::Block { size: [a, b, c], .. } => format!("{:.1} x {:.1} x {:.1}", a * 1e3, b * 1e3, c * 1e3),
            Solid::Cylinder { radius, length } => format!("d {:.1} x {:.1}", 2e3 * radius, length * 1e3),
        }
    }
    /// The part as a URDF attachment named `name` ([`crate::model::urdf::Attachment`]): a
    /// block's frame along its edges, a cylinder's with z along its axis.
    pub fn attachment(&self, name: String) -> crate::model::urdf::Attachment {
        use crate::model::{urdf::Attachment, Shape};
        let (r, [axial, second, third]) = (self.rotation(), self.principal_inertia());
        let (rotation, inertia, geometry) = match &self.solid {
            Solid::Block { size, .. } => (r, [axial, second, third], Shape::Box(*size)),
            // columns (second, third, axis): z along the axis, still a rotation
            Solid::Cylinder { radius, length } => (
                Mat3::from_cols(r.col(1), r.col(2), r.col(0)),
                [second, third, axial],
                Shape::Cylinder { radius: *radius, length: *length },
            ),
        };
        Attachment {
            link: self.link,
            name,
            mass: self.mass,
            position: self.position.clone(),
            rotation,
            inertia,
            geometry,
        }
    }
    /// The shape's name: `block` or `cylinder`.
    pub fn shape(&self) -> &'static str {
        match self.solid {
            Solid::Block { .. } => "block",
            Solid::Cylinder { .. } => "cylinder",
        }
    }
}

fn to_na(m: &Mat3) -> Matrix3<f64> {
    let (a, b, c) = (m.col(0), m.col(1), m.col(2));
    Matrix3::new(a.x, b.x, c.x, a.y, b.y, c.y, a.z, b.z, c.z)
}

impl Serialize for Part {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Shown<'a> {
            #[serde(serialize_with = "one_based")]
            link: usize,
            material: Material,
            shape: &'static str,
            mass: f64,
            #[serde(serialize_with = "vec3")]
            position: &'a Vec3,
            #[serde(serialize_with = "vec3")]
            axis: &'a Vec3,
            #[serde(skip_serializing_if = "Option::is_none")]
            size: Option<[f64; 3]>,
            #[serde(skip_serializing_if = "Option::is_none")]
            second_axis: Option<[f64; 3]>,
            #[serde(skip_serializing_if = "Option::is_none")]
            radius: Option<f64>,
            #[serde(skip_serializing_if = "Option::is_none")]
            length: Option<f64>,
        }
        let (size, second_axis, radius, length) = match &self.solid {
            Solid::Block { size, second } => (Some(*size), Some(second.to_array()), None, None),
            Solid::Cylinder { radius, length } => (None, None, Some(*radius), Some(*length)),
        };
        Shown {
            link: self.link,
            material: self.material,
            shape: self.shape(),
            mass: self.mass,
            position: &self.position,
            axis: &self.axis,
            size,
            second_axis,
            radius,
            length,
        }
        .serialize(s)
    }
}

/// The smallest central second moment f (kg·m², in every direction) of an added body of
/// mass `mass` for which a symmetric pair of blocks of `material` builds it (module
/// documentation): `f = m (m/(2ρ·12√3))^{2/3}`.
///
/// ```
/// use denoc::design::{spread_floor, Material};
/// // 1 kg of steel: two 0.5 kg blocks of 64 cm³ each
/// let f = spread_floor(1.0, Material::Steel);
/// assert!(f > 2.0e-4 && f < 2.2e-4);
/// assert!(spread_floor(1.0, Material::Tungsten) < f);
/// ```
pub fn spread_floor(mass: f64, material: Material) -> f64 {
    let v_pair = mass / (2.0 * material.density());
    mass * (v_pair / (12.0 * 3f64.sqrt())).powf(2.0 / 3.0)
}

/// Why an added body could not be built as parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Unbuildable {
    /// The added body is too concentrated for solid parts of the material (its central
    /// second moment is below [`spread_floor`] in some direction).
    TooConcentrated,
    /// The parts exist but do not fit in the envelope: the largest excess over the splits
    /// tried (m).
    OutsideEnvelope(f64),
}

/// Relative size (of ‖ΔJ‖) below which an added body counts as none.
pub const NOTHING_ADDED: f64 = 1e-7;

/// Build the added body `delta` of link `link` as a pair of parts of `material` inside
/// `envelope` (module documentation). Nothing added (‖ΔJ‖ ≤ [`NOTHING_ADDED`] of `scale`,
/// the link's own ‖J‖): no parts.
///
/// # Errors
/// [`Unbuildable`] when no pair exists or none fits.
///
/// ```
/// use denoc::design::{build_parts, Envelope, Material, PartShape, PseudoInertia};
/// use denoc::spatial::{Sym3, Vec3};
/// let added = PseudoInertia::from_mass_com(0.4, &Vec3::new(-0.05, 0.0, 0.0), &Sym3::new(2e-4, 6e-4, 6e-4, 0.0, 0.0, 0.0));
/// let capsule = Envelope::Capsule { from: Vec3::new(-0.2, 0.0, 0.0), to: Vec3::new(0.2, 0.0, 0.0), radius: 0.05 };
/// let parts = build_parts(0, &added, Material::Steel, PartShape::Block, &capsule, 1.0).unwrap();
/// assert_eq!(parts.len(), 2);
/// let built = parts.iter().fold(PseudoInertia::from_matrix(&nalgebra::Matrix4::zeros()), |a, p| a + p.pseudo_inertia());
/// assert!((built.matrix() - added.matrix()).norm() < 1e-12 * added.matrix().norm());
/// assert!(parts.iter().all(|p| p.excess(&capsule) <= 0.0));
/// ```
pub fn build_parts(
    link: usize,
    delta: &PseudoInertia,
    material: Material,
    shape: PartShape,
    envelope: &Envelope,
    scale: f64,
) -> Result<Vec<Part>, Unbuildable> {
    let size = delta.matrix().norm();
    if size <= NOTHING_ADDED * scale {
        return Ok(vec![]);
    }
    let m = delta.mass();
    let Some(sigma_c) = delta.central_second_moment() else {
        return Err(Unbuildable::TooConcentrated);
    };
    if m <= 0.0 {
        return Err(Unbuildable::TooConcentrated);
    }
    let c = delta.first_moment().scale(&(1.0 / m));
    let (sigma, u) = symmetric_eigen(&sigma_c);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| sigma[b].total_cmp(&sigma[a]));
    let lambda: Vec<f64> = (0..3).map(|i| sigma[i].max(0.0) / m).collect();
    let rho = material.density();
    let mut best_excess = f64::INFINITY;
    let mut any = false;
    for &p in &order {
        let (j, k) = match p {
            0 => (1, 2),
            1 => (2, 0),
            _ => (0, 1),
        };
        let dir = |i: usize| Vector3::new(u[(0, i)], u[(1, i)], u[(2, i)]);
        let (up, uj) = (dir(p), dir(j));
        let (ej, ek) = ((12.0 * lambda[j]).sqrt(), (12.0 * lambda[k]).sqrt());
        let cylinder = shape == PartShape::Cylinder && (lambda[j] - lambda[k]).abs() <= 1e-9 * lambda[j].max(lambda[k]);
        // cross-section area of the parts: e_j e_k, or π a² with a = 2√λ
        let area = if cylinder { std::f64::consts::PI * 4.0 * lambda[j] } else { ej * ek };
        if area <= 0.0 {
            continue;
        }
        for r in splits() {
            let (alpha, beta) = (r * m, (1.0 - r) * m);
            let (a_alpha, a_beta) = (alpha / rho / area, beta / rho / area);
            let own = (alpha * a_alpha * a_alpha + beta * a_beta * a_beta) / 12.0;
            let d2 = (m * lambda[p] - own) / (m * r * (1.0 - r));
            if d2 < 0.0 || d2.sqrt() < 0.5 * (a_alpha + a_beta) {
                continue;
            }
            any = true;
            let d = d2.sqrt();
            let part = |mass: f64, t: f64, axial: f64| {
                let pos = Vector3::new(c.x, c.y, c.z) + up * t;
                Part {
                    link,
                    material,
                    mass,
                    position: Vec3::new(pos.x, pos.y, pos.z),
                    axis: Vec3::new(up.x, up.y, up.z),
                    solid: if cylinder {
                        Solid::Cylinder { radius: 2.0 * lambda[j].sqrt(), length: axial }
                    } else {
                        Solid::Block { size: [axial, ej, ek], second: Vec3::new(uj.x, uj.y, uj.z) }
                    },
                }
            };
            let parts = vec![part(alpha, (1.0 - r) * d, a_alpha), part(beta, -r * d, a_beta)];
            let excess = parts.iter().map(|q| q.excess(envelope)).fold(f64::NEG_INFINITY, f64::max);
            if excess <= 0.0 {
                return Ok(parts);
            }
            best_excess = best_excess.min(excess);
        }
    }
    Err(if any { Unbuildable::OutsideEnvelope(best_excess) } else { Unbuildable::TooConcentrated })
}

/// The mass splits r tried: ½ first, then outwards to 0.05 and 0.95.
fn splits() -> impl Iterator<Item = f64> {
    std::iter::once(0.5).chain((1..=9).flat_map(|i| {
        let d = 0.05 * i as f64;
        [0.5 - d, 0.5 + d]
    }))
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (p, a) = (&self.position, &self.axis);
        write!(
            f,
            "{} {} {} mm, {:.4} kg at ({:.4}, {:.4}, {:.4}) m, axis ({:.3}, {:.3}, {:.3})",
            self.material,
            self.shape(),
            self.dimensions_mm(),
            self.mass,
            p.x,
            p.y,
            p.z,
            a.x,
            a.y,
            a.z
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix4;

    fn sum(parts: &[Part]) -> Matrix4<f64> {
        parts.iter().map(|p| *p.pseudo_inertia().matrix()).sum()
    }

    #[test]
    fn an_anisotropic_body_is_rebuilt_exactly_by_a_pair_of_blocks() {
        let inertia = Sym3::new(3e-3, 1e-3, 2.5e-3, 2e-4, -1e-4, 3e-4);
        let added = PseudoInertia::from_mass_com(0.8, &Vec3::new(0.1, -0.05, 0.02), &inertia);
        let big = Envelope::Capsule { from: Vec3::zero(), to: Vec3::new(0.3, 0.0, 0.0), radius: 0.3 };
        let parts = build_parts(2, &added, Material::Brass, PartShape::Block, &big, 1.0).unwrap();
        assert_eq!(parts.len(), 2);
        assert!((sum(&parts) - added.matrix()).norm() < 1e-13 * added.matrix().norm());
        assert!(parts.iter().all(|p| p.link == 2 && p.material == Material::Brass));
    }

    #[test]
    fn a_point_like_body_is_too_concentrated() {
        let added = PseudoInertia::from_mass_com(1.0, &Vec3::zero(), &Sym3::new(1e-9, 1e-9, 1e-9, 0.0, 0.0, 0.0));
        let big = Envelope::Capsule { from: Vec3::zero(), to: Vec3::zero(), radius: 1.0 };
        assert_eq!(
            build_parts(0, &added, Material::Steel, PartShape::Block, &big, 1.0),
            Err(Unbuildable::TooConcentrated)
        );
    }

    #[test]
    fn a_body_at_the_spread_floor_is_buildable() {
        let m = 0.3;
        let f = spread_floor(m, Material::Steel) * 1.0001;
        let added =
            PseudoInertia::from_mass_com(m, &Vec3::zero(), &Sym3::new(2.0 * f, 2.0 * f, 2.0 * f, 0.0, 0.0, 0.0));
        // inertia 2f about each axis = second moment f in each direction
        let big = Envelope::Capsule { from: Vec3::zero(), to: Vec3::zero(), radius: 1.0 };
        let parts = build_parts(0, &added, Material::Steel, PartShape::Block, &big, 1.0).unwrap();
        assert!((sum(&parts) - added.matrix()).norm() < 1e-12 * added.matrix().norm());
    }

    #[test]
    fn an_axisymmetric_body_gets_cylinders() {
        let added = PseudoInertia::from_mass_com(0.5, &Vec3::zero(), &Sym3::new(4e-4, 4e-3, 4e-3, 0.0, 0.0, 0.0));
        let big = Envelope::Capsule { from: Vec3::zero(), to: Vec3::zero(), radius: 1.0 };
        let parts = build_parts(0, &added, Material::Steel, PartShape::Cylinder, &big, 1.0).unwrap();
        assert!(parts.iter().all(|p| p.shape() == "cylinder"));
        assert!((sum(&parts) - added.matrix()).norm() < 1e-12 * added.matrix().norm());
    }

    #[test]
    fn parts_that_do_not_fit_say_by_how_much() {
        let added = PseudoInertia::from_mass_com(0.5, &Vec3::zero(), &Sym3::new(0.02, 0.2, 0.2, 0.0, 0.0, 0.0));
        let small = Envelope::Capsule { from: Vec3::zero(), to: Vec3::zero(), radius: 0.1 };
        match build_parts(0, &added, Material::Steel, PartShape::Block, &small, 1.0) {
            Err(Unbuildable::OutsideEnvelope(x)) => assert!(x > 0.0),
            other => panic!("{other:?}"),
        }
    }
}

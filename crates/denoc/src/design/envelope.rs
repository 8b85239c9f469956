//! Where material may be added to a link: its envelope, and the convex condition that keeps
//! added material inside it.
//!
//! # The envelope
//!
//! Each link's [`Envelope`] is one convex region of its compiled link frame (origin on the
//! joint axis, z along it): by default a **capsule** around the link's kinematic segment —
//! from its joint origin to the next joint's origin (the last link: to its mass centre) — of
//! radius `r = DEFAULT_ENVELOPE_RADIUS · L`, L the arm's length scale (the sum of the
//! distances between consecutive joint origins plus twice the last link's mass-centre
//! distance), or a capsule, a **box** (axis-aligned or turned) or a **cylinder** given per
//! link or made from the link's geometry ([`super::geometry_envelopes`]).
//!
//! # Added material inside an ellipsoid
//!
//! For an ellipsoid `E = {x : (x − c)ᵀ S (x − c) ≤ 1}` (S ≻ 0), a body's pseudo-inertia
//! `J = ∫ [x; 1][x; 1]ᵀ dm` ([`super::PseudoInertia`]) has
//!
//! ```text
//! tr(J Q_E) = ∫ (1 − (x − c)ᵀ S (x − c)) dm,    Q_E = [[−S, S c], [cᵀS, 1 − cᵀ S c]],
//! ```
//!
//! which is ≥ 0 for every body inside E; conversely every `ΔJ ⪰ 0` with `tr(ΔJ Q_E) ≥ 0`
//! comes from some mass distribution inside E (Wensing, Kim & Slotine, RA-L 2017: the
//! condition is exact for ellipsoids). It is one half-space in the ten parameters of the
//! added body, so it keeps the design problem convex ([`super::LinkOptions::envelope`]).
//! A capsule of half-length h and radius r holds the ellipsoid with semi-axes
//! `(h + r, r, r)` along its segment (its cross-section radius `r √(1 − t²/(h+r)²)` stays
//! within the capsule's at every distance t from the centre); a box holds the ellipsoid
//! with semi-axes its half-sides along its edges; a cylinder of half-length h the ellipsoid
//! `(h, r, r)` along its axis (|t| ≤ h and a cross-section radius at most r). The solver uses that inscribed ellipsoid, shrunk when the
//! solid parts that build the added body need room ([`super::parts`]); the parts are then
//! checked against the envelope itself ([`Envelope::excess`]).

use super::serialize::{optional_mat3, vec3};
use crate::spatial::{Mat3, Vec3};
use crate::Robot;
use nalgebra::{Matrix3, Matrix4, Vector3};
use serde::Serialize;

/// Default radius of a link's capsule, relative to the arm's length scale.
pub const DEFAULT_ENVELOPE_RADIUS: f64 = 0.1;

/// A convex region of a link's compiled frame where material may be added.
/// Serialized as `{kind: "capsule", from, to, radius}`, `{kind: "box", min, max}` (and
/// `rotation`, its rows, for a turned box) or `{kind: "cylinder", from, to, radius}` (m).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Envelope {
    /// The points within `radius` of the segment from `from` to `to`.
    Capsule {
        /// One end of the segment (m).
        #[serde(serialize_with = "vec3")]
        from: Vec3,
        /// The other end (m).
        #[serde(serialize_with = "vec3")]
        to: Vec3,
        /// Radius (m), positive.
        radius: f64,
    },
    /// The box `min ≤ Rᵀx ≤ max` (m): axis-aligned when `rotation` is `None`, else with its
    /// edges along the columns of R = `rotation`, `min` and `max` being coordinates along
    /// those edges ([`Envelope::oriented_box`]).
    Box {
        /// Lower corner, in the box's axes (m).
        #[serde(serialize_with = "vec3")]
        min: Vec3,
        /// Upper corner, in the box's axes (m).
        #[serde(serialize_with = "vec3")]
        max: Vec3,
        /// R: the box's edge directions as columns, in the link frame; `None` for the link
        /// frame's axes (serialized only when present, as its rows).
        #[serde(skip_serializing_if = "Option::is_none", serialize_with = "optional_mat3")]
        rotation: Option<Mat3>,
    },
    /// The solid cylinder of `radius` around the segment from `from` to `to` (flat ends).
    Cylinder {
        /// Centre of one end face (m).
        #[serde(serialize_with = "vec3")]
        from: Vec3,
        /// Centre of the other (m), not `from`.
        #[serde(serialize_with = "vec3")]
        to: Vec3,
        /// Radius (m), positive.
        radius: f64,
    },
}

/// An ellipsoid `{x : (x − c)ᵀ S (x − c) ≤ 1}`, `S = R diag(1/aᵢ²) Rᵀ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Ellipsoid {
    /// Centre c (m).
    pub centre: Vec3,
    /// The principal axes, the columns of the rotation R (orthonormal).
    pub axes: Matrix3<f64>,
    /// The semi-axes aᵢ (m), positive.
    pub semi_axes: [f64; 3],
}

fn na(v: &Vec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

impl Ellipsoid {
    /// The shape matrix S.
    pub fn shape(&self) -> Matrix3<f64> {
        let d = Matrix3::from_diagonal(&Vector3::from_iterator(self.semi_axes.iter().map(|a| 1.0 / (a * a))));
        self.axes * d * self.axes.transpose()
    }
    /// The 4x4 matrix `Q_E` of the module documentation: `tr(J Q_E) ≥ 0` for a body J inside.
    ///
    /// ```
    /// use denoc::design::{Ellipsoid, PseudoInertia};
    /// use denoc::spatial::Vec3;
    /// // the unit sphere: a point mass at radius 0.5 is inside, one at radius 2 is not
    /// let e = Ellipsoid { centre: Vec3::zero(), axes: nalgebra::Matrix3::identity(), semi_axes: [1.0; 3] };
    /// let inside = PseudoInertia::point_mass(1.0, &Vec3::new(0.5, 0.0, 0.0));
    /// let outside = PseudoInertia::point_mass(1.0, &Vec3::new(0.0, 2.0, 0.0));
    /// assert!((inside.matrix() * e.q_matrix()).trace() > 0.0);
    /// assert!((outside.matrix() * e.q_matrix()).trace() < 0.0);
    /// ```
    pub fn q_matrix(&self) -> Matrix4<f64> {
        let s = self.shape();
        let c = na(&self.centre);
        let sc = s * c;
        let mut q = Matrix4::zeros();
        q.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-s));
        q.fixed_view_mut::<3, 1>(0, 3).copy_from(&sc);
        q.fixed_view_mut::<1, 3>(3, 0).copy_from(&sc.transpose());
        q[(3, 3)] = 1.0 - c.dot(&sc);
        q
    }
    /// The same ellipsoid with its semi-axes multiplied by `factor` about its centre.
    pub fn scaled(&self, factor: f64) -> Ellipsoid {
        Ellipsoid { semi_axes: self.semi_axes.map(|a| a * factor), ..self.clone() }
    }
}

impl Envelope {
    /// The default capsule of link `k` (0-based) of `robot`, of radius `radius` (m): around
    /// the segment from the link's joint origin to the next joint's origin, or to the mass
    /// centre for the last link. Its radius is what the module documentation says only when
    /// the caller passes `DEFAULT_ENVELOPE_RADIUS · L` ([`arm_length_scale`]).
    ///
    /// ```
    /// use denoc::design::Envelope;
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let Envelope::Capsule { to, .. } = Envelope::capsule(&robot, 0, 0.1) else { panic!() };
    /// assert_eq!(to.x, 1.0); // joint 2 sits 1 m along x of link 1
    /// ```
    pub fn capsule(robot: &Robot, k: usize, radius: f64) -> Envelope {
        let to = match robot.joints().get(k + 1) {
            Some(next) => next.placement.translation.clone(),
            None => robot.links()[k].inertial.com.clone(),
        };
        Envelope::Capsule { from: Vec3::zero(), to, radius }
    }
    /// The default envelopes of every link of `robot` for the relative radius `relative`
    /// (radius `relative · L`, [`arm_length_scale`]).
    ///
    /// ```
    /// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
    /// let envelopes = denoc::design::Envelope::defaults(&robot, denoc::design::DEFAULT_ENVELOPE_RADIUS);
    /// assert_eq!(envelopes.len(), 3);
    /// ```
    pub fn defaults(robot: &Robot, relative: f64) -> Vec<Envelope> {
        let radius = relative * arm_length_scale(robot);
        (0..robot.dof()).map(|k| Envelope::capsule(robot, k, radius)).collect()
    }
    /// The largest ellipsoid of the module documentation inside the envelope.
    ///
    /// ```
    /// use denoc::design::Envelope;
    /// use denoc::spatial::Vec3;
    /// let capsule = Envelope::Capsule { from: Vec3::zero(), to: Vec3::new(0.4, 0.0, 0.0), radius: 0.05 };
    /// let e = capsule.inscribed_ellipsoid();
    /// assert_eq!(e.centre.x, 0.2);
    /// assert!((e.semi_axes[0] - 0.25).abs() < 1e-15 && e.semi_axes[1] == 0.05);
    /// ```
    pub fn inscribed_ellipsoid(&self) -> Ellipsoid {
        match self {
            Envelope::Capsule { from, to, radius } => {
                let (centre, half, axes) = segment(from, to);
                Ellipsoid { centre, axes, semi_axes: [half + radius, *radius, *radius] }
            }
            Envelope::Cylinder { from, to, radius } => {
                let (centre, half, axes) = segment(from, to);
                Ellipsoid { centre, axes, semi_axes: [half, *radius, *radius] }
            }
            Envelope::Box { min, max, rotation } => {
                let centre = (min + max).scale(&0.5);
                let semi_axes = [0.5 * (max.x - min.x), 0.5 * (max.y - min.y), 0.5 * (max.z - min.z)];
                match rotation {
                    None => Ellipsoid { centre, axes: Matrix3::identity(), semi_axes },
                    Some(r) => Ellipsoid { centre: r.mul_vec(&centre), axes: to_na(r), semi_axes },
                }
            }
        }
    }
    /// How far the point `p` lies outside the envelope (m; ≤ 0 inside).
    ///
    /// ```
    /// use denoc::design::Envelope;
    /// use denoc::spatial::Vec3;
    /// let capsule = Envelope::Capsule { from: Vec3::zero(), to: Vec3::new(1.0, 0.0, 0.0), radius: 0.1 };
    /// assert!((capsule.excess(&Vec3::new(0.5, 0.3, 0.0)) - 0.2).abs() < 1e-15);
    /// assert!(capsule.excess(&Vec3::new(1.05, 0.0, 0.0)) < 0.0);
    /// ```
    pub fn excess(&self, p: &Vec3) -> f64 {
        match self {
            Envelope::Capsule { from, to, radius } => {
                let (a, d, x) = (na(from), na(to) - na(from), na(p));
                let len2 = d.norm_squared();
                let t = if len2 > 0.0 { ((x - a).dot(&d) / len2).clamp(0.0, 1.0) } else { 0.0 };
                (x - a - d * t).norm() - radius
            }
            Envelope::Cylinder { from, to, radius } => {
                let (a, d, x) = (na(from), na(to) - na(from), na(p));
                let len = d.norm();
                if len == 0.0 {
                    return (x - a).norm(); // degenerate: only its centre is inside
                }
                let u = d / len;
                let t = (x - a).dot(&u);
                let axial = (-t).max(t - len);
                axial.max((x - a - u * t).norm() - radius)
            }
            Envelope::Box { min, max, rotation } => {
                let x = match rotation {
                    None => na(p),
                    Some(r) => na(&r.tr_mul_vec(p)),
                };
                let (lo, hi) = (na(min), na(max));
                (0..3).map(|i| (lo[i] - x[i]).max(x[i] - hi[i])).fold(f64::NEG_INFINITY, f64::max)
            }
        }
    }
    /// The envelope with its cross-section grown by `factor` (the capsule's radius; the box,
    /// and the cylinder's radius and length, about their centres).
    pub fn grown(&self, factor: f64) -> Envelope {
        match self {
            Envelope::Capsule { from, to, radius } => {
                Envelope::Capsule { from: from.clone(), to: to.clone(), radius: radius * factor }
            }
            Envelope::Cylinder { from, to, radius } => {
                let c = (from + to).scale(&0.5);
                let out = |p: &Vec3| &c + &(p - &c).scale(&factor);
                Envelope::Cylinder { from: out(from), to: out(to), radius: radius * factor }
            }
            Envelope::Box { min, max, rotation } => {
                let c = (min + max).scale(&0.5);
                Envelope::Box {
                    min: &c + &(min - &c).scale(&factor),
                    max: &c + &(max - &c).scale(&factor),
                    rotation: rotation.clone(),
                }
            }
        }
    }
    /// The envelope's size across (m): the capsule's radius, the box's smallest half-side,
    /// the cylinder's radius or half-length, the smaller.
    pub fn cross_section(&self) -> f64 {
        match self {
            Envelope::Capsule { radius, .. } => *radius,
            Envelope::Box { .. } | Envelope::Cylinder { .. } => {
                self.inscribed_ellipsoid().semi_axes.iter().cloned().fold(f64::INFINITY, f64::min)
            }
        }
    }
    /// The volume (m³).
    ///
    /// ```
    /// use denoc::design::Envelope;
    /// use denoc::spatial::Vec3;
    /// let unit = Envelope::Box { min: Vec3::zero(), max: Vec3::new(1.0, 2.0, 3.0), rotation: None };
    /// assert_eq!(unit.volume(), 6.0);
    /// let ball = Envelope::Capsule { from: Vec3::zero(), to: Vec3::zero(), radius: 1.0 };
    /// assert!((ball.volume() - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-15);
    /// ```
    pub fn volume(&self) -> f64 {
        let pi = std::f64::consts::PI;
        match self {
            Envelope::Capsule { from, to, radius } => {
                pi * radius * radius * (to - from).norm() + 4.0 / 3.0 * pi * radius.powi(3)
            }
            Envelope::Cylinder { from, to, radius } => pi * radius * radius * (to - from).norm(),
            Envelope::Box { min, max, .. } => (max.x - min.x) * (max.y - min.y) * (max.z - min.z),
        }
    }
    /// The box `{R y : min ≤ y ≤ max}`: with `rotation: None` when R is a signed
    /// permutation (a box turned by multiples of 90°, which is axis-aligned: its corners are
    /// then turned exactly), else with R.
    ///
    /// ```
    /// use denoc::design::Envelope;
    /// use denoc::spatial::{Mat3, Vec3};
    /// let (min, max) = (Vec3::new(0.0, -0.1, -0.2), Vec3::new(0.5, 0.1, 0.2));
    /// // turned 90° about z: the box from (-0.1, 0, -0.2) to (0.1, 0.5, 0.2), axis-aligned
    /// let quarter = Envelope::oriented_box(&Mat3::rot_z(0.0, 1.0), &min, &max);
    /// assert_eq!(quarter, Envelope::Box { min: Vec3::new(-0.1, 0.0, -0.2), max: Vec3::new(0.1, 0.5, 0.2), rotation: None });
    /// let (c, s) = (0.6, 0.8);
    /// let turned = Envelope::oriented_box(&Mat3::rot_z(c, s), &min, &max);
    /// assert!(matches!(turned, Envelope::Box { rotation: Some(_), .. }));
    /// // the far end of the box's long edge, 0.5 m along its first axis (c, s, 0)
    /// assert!(turned.excess(&Vec3::new(0.5 * c, 0.5 * s, 0.0)).abs() < 1e-15);
    /// ```
    pub fn oriented_box(rotation: &Mat3, min: &Vec3, max: &Vec3) -> Envelope {
        let signed_permutation = rotation.m.iter().flatten().all(|&x| x == 0.0 || x.abs() == 1.0);
        if !signed_permutation {
            return Envelope::Box { min: min.clone(), max: max.clone(), rotation: Some(rotation.clone()) };
        }
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for corner in 0..8 {
            let pick = |bit: usize, a: f64, b: f64| if corner & bit == 0 { a } else { b };
            let y = Vec3::new(pick(1, min.x, max.x), pick(2, min.y, max.y), pick(4, min.z, max.z));
            let x = rotation.mul_vec(&y).to_array();
            for i in 0..3 {
                lo[i] = lo[i].min(x[i]);
                hi[i] = hi[i].max(x[i]);
            }
        }
        Envelope::Box { min: Vec3::from_array(lo), max: Vec3::from_array(hi), rotation: None }
    }
}

/// The centre, half-length and axes (first along the segment) of the segment from `from`
/// to `to` (identity axes for a point).
fn segment(from: &Vec3, to: &Vec3) -> (Vec3, f64, Matrix3<f64>) {
    let d = na(to) - na(from);
    let half = 0.5 * d.norm();
    let centre = (from + to).scale(&0.5);
    let axes = if half > 0.0 {
        let u = d / (2.0 * half);
        let (v, w) = orthonormal_complement(&u);
        Matrix3::from_columns(&[u, v, w])
    } else {
        Matrix3::identity()
    };
    (centre, half, axes)
}

fn to_na(m: &Mat3) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| m.m[i][j])
}

impl std::fmt::Display for Envelope {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = |v: &Vec3| format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z);
        match self {
            Envelope::Capsule { from, to, radius } => {
                write!(f, "capsule from {} to {} m, radius {radius:.4} m", p(from), p(to))
            }
            Envelope::Box { min, max, rotation: None } => write!(f, "box from {} to {} m", p(min), p(max)),
            Envelope::Box { min, max, rotation: Some(r) } => {
                // no "-0.0000": angles that print as zero are zero
                let [roll, pitch, yaw] = r.to_rpy().map(|a| if a.abs() < 5e-5 { 0.0 } else { a });
                write!(f, "box from {} to {} m along axes at rpy ({roll:.4}, {pitch:.4}, {yaw:.4}) rad", p(min), p(max))
            }
            Envelope::Cylinder { from, to, radius } => {
                write!(f, "cylinder from {} to {} m, radius {radius:.4} m", p(from), p(to))
            }
        }
    }
}

/// Two unit vectors completing `u` (unit) to a right-handed orthonormal basis `(u, v, w)`.
pub(crate) fn orthonormal_complement(u: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let pick = if u.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let v = (pick - u * u.dot(&pick)).normalize();
    (v, u.cross(&v))
}

/// The arm's length scale L (m): the sum of the distances between consecutive joint
/// origins plus twice the last link's mass-centre distance from its joint (1 m for an arm
/// whose joints all coincide with no offset mass).
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// // joint 2 at 1 m; link 2's mass centre 0.4 m from joint 2
/// assert_eq!(denoc::design::arm_length_scale(&robot), 1.8);
/// ```
pub fn arm_length_scale(robot: &Robot) -> f64 {
    let joints: f64 = robot.joints().iter().skip(1).map(|j| j.placement.translation.norm()).sum();
    let tip = robot.links().last().map(|l| 2.0 * l.inertial.com.norm()).unwrap_or(0.0);
    let l = joints + tip;
    if l > 0.0 && l.is_finite() {
        l
    } else {
        1.0
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::design::PseudoInertia;

    #[test]
    fn the_capsule_holds_its_inscribed_ellipsoid() {
        let capsule =
            Envelope::Capsule { from: Vec3::new(0.1, 0.2, -0.1), to: Vec3::new(0.5, -0.1, 0.3), radius: 0.07 };
        let e = capsule.inscribed_ellipsoid();
        // points on the ellipsoid's surface are inside the capsule
        for i in 0..40 {
            for j in 0..20 {
                let (th, ph) = (i as f64 * 0.157, j as f64 * 0.157);
                let local = Vector3::new(
                    e.semi_axes[0] * ph.sin() * th.cos(),
                    e.semi_axes[1] * ph.sin() * th.sin(),
                    e.semi_axes[2] * ph.cos(),
                );
                let x = na(&e.centre) + e.axes * local;
                assert!(capsule.excess(&Vec3::new(x.x, x.y, x.z)) < 1e-12, "{x:?}");
            }
        }
        // and the segment's ends reach its tips: the ellipsoid touches the capsule's caps
        let tip = na(&e.centre) + e.axes.column(0) * e.semi_axes[0];
        assert!(capsule.excess(&Vec3::new(tip.x, tip.y, tip.z)).abs() < 1e-12);
    }

    #[test]
    fn the_half_space_is_the_mass_weighted_ellipsoid_value() {
        let e = Envelope::Box { min: Vec3::new(-0.1, -0.2, 0.0), max: Vec3::new(0.3, 0.2, 0.1), rotation: None }
            .inscribed_ellipsoid();
        let s = e.shape();
        let p = Vec3::new(0.05, 0.1, 0.02);
        let d = na(&p) - na(&e.centre);
        let j = PseudoInertia::point_mass(2.0, &p);
        let expected = 2.0 * (1.0 - d.dot(&(s * d)));
        assert!(((j.matrix() * e.q_matrix()).trace() - expected).abs() < 1e-12);
    }

    /// Points on the surface of an ellipsoid (40 × 20 directions; also used by the geometry tests).
    pub(crate) fn surface(e: &Ellipsoid) -> Vec<Vec3> {
        let mut out = Vec::new();
        for i in 0..40 {
            for j in 0..=20 {
                let (th, ph) = (i as f64 * std::f64::consts::TAU / 40.0, j as f64 * std::f64::consts::PI / 20.0);
                let local = Vector3::new(
                    e.semi_axes[0] * ph.sin() * th.cos(),
                    e.semi_axes[1] * ph.sin() * th.sin(),
                    e.semi_axes[2] * ph.cos(),
                );
                let x = na(&e.centre) + e.axes * local;
                out.push(Vec3::new(x.x, x.y, x.z));
            }
        }
        out
    }

    #[test]
    fn the_cylinder_holds_its_inscribed_ellipsoid_and_its_excess_is_exact() {
        let (from, to) = (Vec3::new(0.1, -0.2, 0.3), Vec3::new(0.5, 0.2, 0.1));
        let cylinder = Envelope::Cylinder { from: from.clone(), to: to.clone(), radius: 0.05 };
        let e = cylinder.inscribed_ellipsoid();
        let half = 0.5 * (&to - &from).norm();
        assert!((e.semi_axes[0] - half).abs() < 1e-15 && e.semi_axes[1] == 0.05 && e.semi_axes[2] == 0.05);
        assert!(surface(&e).iter().all(|x| cylinder.excess(x) < 1e-12));
        // the ends' centres are on it, a point just past an end face or the side is outside,
        // and the rim of an end face (outside the capsule's ellipsoid) is inside
        assert!(cylinder.excess(&from).abs() < 1e-15 && cylinder.excess(&to).abs() < 1e-15);
        let u = (&to - &from).scale(&(0.5 / half));
        let (v, _) = orthonormal_complement(&na(&u));
        let v = Vec3::new(v.x, v.y, v.z);
        assert!((cylinder.excess(&(&to + &u.scale(&0.01))) - 0.01).abs() < 1e-12);
        let mid = (&from + &to).scale(&0.5);
        assert!((cylinder.excess(&(&mid + &v.scale(&0.07))) - 0.02).abs() < 1e-12);
        assert!(cylinder.excess(&(&to + &v.scale(&0.0499))) < 0.0);
        // grown about its centre: length and radius
        let Envelope::Cylinder { from: f2, radius: r2, .. } = cylinder.grown(2.0) else { panic!() };
        assert!((&f2 - &(&mid - &u.scale(&(2.0 * half)))).max_abs() < 1e-15 && r2 == 0.1);
        assert!((cylinder.volume() - std::f64::consts::PI * 0.05 * 0.05 * 2.0 * half).abs() < 1e-15);
    }

    #[test]
    fn a_turned_box_holds_its_ellipsoid_and_knows_its_corners() {
        let r = Mat3::from_rpy(0.3, -0.5, 1.1);
        let (min, max) = (Vec3::new(-0.1, 0.0, -0.05), Vec3::new(0.3, 0.1, 0.05));
        let turned = Envelope::oriented_box(&r, &min, &max);
        assert!(matches!(turned, Envelope::Box { rotation: Some(_), .. }));
        let e = turned.inscribed_ellipsoid();
        assert!(surface(&e).iter().all(|x| turned.excess(x) < 1e-12));
        // every corner R y is on its surface; just outside along an edge is outside
        for corner in 0..8 {
            let pick = |bit: usize, a: f64, b: f64| if corner & bit == 0 { a } else { b };
            let y = Vec3::new(pick(1, min.x, max.x), pick(2, min.y, max.y), pick(4, min.z, max.z));
            assert!(turned.excess(&r.mul_vec(&y)).abs() < 1e-15);
        }
        let beyond = r.mul_vec(&Vec3::new(0.31, 0.05, 0.0));
        assert!((turned.excess(&beyond) - 0.01).abs() < 1e-12);
        // the same box in the link frame's axes would not hold that corner
        let aligned = Envelope::Box { min: min.clone(), max: max.clone(), rotation: None };
        assert!(aligned.excess(&r.mul_vec(&max)) > 0.0);
        // grown about its centre, in its own axes
        let Envelope::Box { min: lo, rotation, .. } = turned.grown(3.0) else { panic!() };
        assert_eq!(rotation, Some(r));
        assert!((&lo - &Vec3::new(-0.5, -0.1, -0.15)).max_abs() < 1e-15);
    }

    #[test]
    fn a_box_serializes_its_rotation_only_when_turned() {
        let aligned = Envelope::Box { min: Vec3::zero(), max: Vec3::new(1.0, 1.0, 1.0), rotation: None };
        let j = serde_json::to_value(&aligned).unwrap();
        assert_eq!(j, serde_json::json!({"kind": "box", "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 1.0]}));
        let turned = Envelope::oriented_box(&Mat3::rot_z(0.6, 0.8), &Vec3::zero(), &Vec3::new(1.0, 1.0, 1.0));
        let j = serde_json::to_value(&turned).unwrap();
        assert_eq!(j["rotation"], serde_json::json!([[0.6, -0.8, 0.0], [0.8, 0.6, 0.0], [0.0, 0.0, 1.0]]));
        assert!(turned.to_string().contains("rpy (0.0000, 0.0000, 0.9273) rad"), "{turned}");
        let c = Envelope::Cylinder { from: Vec3::zero(), to: Vec3::unit_z(), radius: 0.5 };
        assert_eq!(serde_json::to_value(&c).unwrap()["kind"], "cylinder");
    }

    #[test]
    fn a_point_capsule_is_a_sphere() {
        let c = Envelope::Capsule { from: Vec3::zero(), to: Vec3::zero(), radius: 0.2 };
        assert_eq!(c.inscribed_ellipsoid().semi_axes, [0.2; 3]);
        assert!((c.excess(&Vec3::new(0.0, 0.3, 0.0)) - 0.1).abs() < 1e-15);
    }
}

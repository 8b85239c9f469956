//! A link's shape as its model file gives it: the URDF `<collision>` (or `<visual>`)
//! elements of the link, each a [`Shape`] placed in the link frame ([`Geometry`]).
//!
//! * The URDF loader keeps, per URDF link, its collision elements, or its visual ones when it
//!   has none. A link welded to a moving link (fixed joints, side branches locked at q = 0)
//!   brings its elements into that link's frame, as it brings its mass.
//! * [`crate::Robot::new`] turns them into the **compiled** link frame (origin on the joint
//!   axis, z along it) with the mass properties, and [`crate::Robot::lumped`] carries the
//!   elements of the locked links into the payload link's frame.
//! * TOML and DH models have no geometry: every link's list is empty.
//!
//! Nothing of the dynamics depends on it; the design uses it for the envelopes of
//! `denoc simplify --envelope geometry` ([`crate::design::geometry_envelopes`]).

use crate::spatial::{Mat3, TwistPropagation, Vec3};
use std::fmt;

/// A solid in its own frame, centred on the frame's origin (URDF `<geometry>`).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box of these edges along the frame's x, y, z (m).
    Box([f64; 3]),
    /// A cylinder along the frame's z (m).
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A sphere (m).
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A capsule along the frame's z: a cylinder of `length` with hemispherical caps of
    /// `radius` beyond its ends (m; urdf-rs's `<capsule>`).
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part (m).
        length: f64,
    },
    /// A mesh file, its vertices scaled by `scale` along the frame's axes.
    Mesh {
        /// The file as the model writes it: a path relative to the model file's folder, an
        /// absolute path, `file://PATH` or `package://PACKAGE/PATH`
        /// ([`crate::model::mesh::resolve`]).
        filename: String,
        /// Scale factors along x, y, z (1 when not given).
        scale: [f64; 3],
    },
}

impl Shape {
    /// The volume (m³), `None` for a mesh (known only from its file). Not positive for a
    /// degenerate shape (a side or radius 0 or less).
    ///
    /// ```
    /// use denoc::model::Shape;
    /// assert_eq!(Shape::Box([0.1, 0.2, 0.5]).volume(), Some(0.1 * 0.2 * 0.5));
    /// let pi = std::f64::consts::PI;
    /// assert_eq!(Shape::Cylinder { radius: 1.0, length: 2.0 }.volume(), Some(2.0 * pi));
    /// ```
    pub fn volume(&self) -> Option<f64> {
        let pi = std::f64::consts::PI;
        let ball = |r: f64| 4.0 / 3.0 * pi * r.powi(3);
        match *self {
            Shape::Box([x, y, z]) if x > 0.0 && y > 0.0 && z > 0.0 => Some(x * y * z),
            Shape::Box(_) => Some(0.0),
            Shape::Cylinder { radius, length } if radius > 0.0 && length > 0.0 => Some(pi * radius * radius * length),
            Shape::Sphere { radius } if radius > 0.0 => Some(ball(radius)),
            Shape::Capsule { radius, length } if radius > 0.0 && length >= 0.0 => {
                Some(pi * radius * radius * length + ball(radius))
            }
            Shape::Cylinder { .. } | Shape::Sphere { .. } | Shape::Capsule { .. } => Some(0.0),
            Shape::Mesh { .. } => None,
        }
    }
    /// Every number of the shape is finite (a mesh's scale).
    pub fn is_finite(&self) -> bool {
        match self {
            Shape::Box(s) | Shape::Mesh { scale: s, .. } => s.iter().all(|x| x.is_finite()),
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                radius.is_finite() && length.is_finite()
            }
            Shape::Sphere { radius } => radius.is_finite(),
        }
    }
}

impl fmt::Display for Shape {
    /// `box 0.1 x 0.2 x 0.5 m`, `cylinder of radius 0.05 m and length 0.3 m`, `sphere of
    /// radius 0.1 m`, `capsule ...`, `mesh 'meshes/link1.stl'` (the file name cut to 120
    /// characters, control characters shown as `?`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Shape::Box([x, y, z]) => write!(f, "box {x} x {y} x {z} m"),
            Shape::Cylinder { radius, length } => write!(f, "cylinder of radius {radius} m and length {length} m"),
            Shape::Sphere { radius } => write!(f, "sphere of radius {radius} m"),
            Shape::Capsule { radius, length } => write!(f, "capsule of radius {radius} m and length {length} m"),
            Shape::Mesh { filename, .. } => {
                // a name for a terminal: control characters (tab, newline) shown as '?'
                let shown: String = filename.chars().map(|c| if c.is_control() { '?' } else { c }).collect();
                write!(f, "mesh '{}'", crate::text::truncated(&shown, 120))
            }
        }
    }
}

/// The URDF element a [`Geometry`] came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Element {
    /// A `<collision>` element.
    Collision,
    /// A `<visual>` element (the link has no collision element).
    Visual,
}

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Element::Collision => "collision",
            Element::Visual => "visual",
        })
    }
}

/// One collision or visual element of a link: a [`Shape`] placed in the link frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// The solid, in its own frame.
    pub shape: Shape,
    /// Placement of the shape's frame in the link frame (the element's `<origin>`, composed
    /// with the placement of a welded link).
    pub origin: TwistPropagation,
    /// Collision or visual.
    pub element: Element,
    /// The URDF link it belongs to: the model link's own name, or that of a link welded to it.
    pub link: String,
}

impl Geometry {
    /// The same element in a frame in which `placement` places the current link frame.
    ///
    /// ```
    /// use denoc::model::{Element, Geometry, Shape};
    /// use denoc::spatial::{Mat3, TwistPropagation, Vec3};
    /// let ball = Geometry {
    ///     shape: Shape::Sphere { radius: 0.1 },
    ///     origin: TwistPropagation::new(Mat3::identity(), Vec3::new(0.5, 0.0, 0.0)),
    ///     element: Element::Collision,
    ///     link: "tool".into(),
    /// };
    /// // the tool frame sits 1 m along z of its parent, turned 90° about z
    /// let tool = TwistPropagation::new(Mat3::rot_z(0.0, 1.0), Vec3::new(0.0, 0.0, 1.0));
    /// assert_eq!(ball.placed(&tool).origin.translation, Vec3::new(0.0, 0.5, 1.0));
    /// ```
    pub fn placed(&self, placement: &TwistPropagation) -> Geometry {
        Geometry { origin: placement.then(&self.origin), ..self.clone() }
    }
    /// The same element with the link frame's axes turned: `axes` holds the new axes as
    /// columns, in the current frame (the compiled frame of [`crate::Robot::new`]).
    pub(crate) fn in_axes(&self, axes: &Mat3) -> Geometry {
        self.placed(&TwistPropagation::new(axes.transpose(), Vec3::zero()))
    }
    /// Every number is finite and the origin's rotation is a rotation (orthonormal,
    /// determinant +1, to 1e-9).
    pub fn is_valid(&self) -> bool {
        self.shape.is_finite() && self.origin.translation.is_finite() && is_rotation(&self.origin.rotation)
    }
}

/// `r` is a rotation: finite, orthonormal and of determinant +1, to 1e-9.
pub(crate) fn is_rotation(r: &Mat3) -> bool {
    let rtr = r.tr_mul_mat(r);
    let identity: Mat3 = Mat3::identity();
    let orthonormal = (0..3).all(|i| (0..3).all(|j| (rtr.m[i][j] - identity.m[i][j]).abs() < 1e-9));
    let det = r.col(0).dot(&r.col(1).cross(&r.col(2)));
    r.is_finite() && orthonormal && (det - 1.0).abs() < 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turning_the_axes_moves_the_origin_into_the_new_axes() {
        let g = Geometry {
            shape: Shape::Box([0.1, 0.2, 0.3]),
            origin: TwistPropagation::new(Mat3::identity(), Vec3::new(1.0, 2.0, 3.0)),
            element: Element::Visual,
            link: "l".into(),
        };
        // new z along the old x: aligning_z_to(x) has columns (−z, y, x) … in the old frame
        let axes = Mat3::aligning_z_to(&Vec3::new(1.0, 0.0, 0.0));
        let turned = g.in_axes(&axes);
        assert_eq!(turned.origin.translation, axes.tr_mul_vec(&g.origin.translation));
        assert_eq!(turned.origin.translation.z, 1.0);
        assert!(turned.is_valid() && g.is_valid());
        let mut bad = g.clone();
        bad.origin.rotation.m[0][0] = 2.0;
        assert!(!bad.is_valid());
        bad = g;
        bad.shape = Shape::Sphere { radius: f64::NAN };
        assert!(!bad.is_valid());
    }

    #[test]
    fn degenerate_shapes_have_no_volume() {
        assert_eq!(Shape::Box([0.0, 1.0, 1.0]).volume(), Some(0.0));
        assert_eq!(Shape::Sphere { radius: -1.0 }.volume(), Some(0.0));
        assert_eq!(Shape::Capsule { radius: 1.0, length: -1.0 }.volume(), Some(0.0));
        assert!(Shape::Mesh { filename: "a.stl".into(), scale: [1.0; 3] }.volume().is_none());
    }
}

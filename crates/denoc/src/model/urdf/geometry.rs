//! The collision (or visual) elements of a URDF link as [`Geometry`] in the body frame, and
//! the check of their numbers.

use super::origin;
use crate::model::{Element, Geometry, Shape};
use crate::spatial::TwistPropagation;

/// The geometry of URDF link `link`: its `<collision>` elements, or its `<visual>` ones when
/// it has none, placed in the body frame (`link_in_body` places the link there).
pub(super) fn link_geometry(link: &urdf_rs::Link, link_in_body: &TwistPropagation) -> Vec<Geometry> {
    let (element, elements): (Element, Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)>) = if link.collision.is_empty() {
        (Element::Visual, link.visual.iter().map(|v| (&v.origin, &v.geometry)).collect())
    } else {
        (Element::Collision, link.collision.iter().map(|c| (&c.origin, &c.geometry)).collect())
    };
    elements
        .into_iter()
        .map(|(pose, g)| Geometry {
            shape: shape(g),
            origin: link_in_body.then(&origin(pose)),
            element,
            link: link.name.clone(),
        })
        .collect()
}

/// The denoc shape of a URDF `<geometry>` (a mesh without `scale`: 1 along every axis).
fn shape(g: &urdf_rs::Geometry) -> Shape {
    match g {
        urdf_rs::Geometry::Box { size } => Shape::Box(**size),
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder { radius: *radius, length: *length },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule { radius: *radius, length: *length },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            Shape::Mesh { filename: filename.clone(), scale: scale.map_or([1.0; 3], |s| *s) }
        }
    }
}

/// The first field of a collision or visual element of `link` holding a number that is not
/// finite, with its numbers: (`<collision><origin xyz>`, [..]).
pub(super) fn non_finite(link: &urdf_rs::Link) -> Option<(String, Vec<f64>)> {
    let collision = link.collision.iter().map(|c| ("collision", &c.origin, &c.geometry));
    let visual = link.visual.iter().map(|v| ("visual", &v.origin, &v.geometry));
    for (element, pose, g) in collision.chain(visual) {
        let (tag, numbers): (&str, Vec<f64>) = match g {
            urdf_rs::Geometry::Box { size } => ("box size", size.to_vec()),
            urdf_rs::Geometry::Cylinder { radius, length } => ("cylinder", vec![*radius, *length]),
            urdf_rs::Geometry::Capsule { radius, length } => ("capsule", vec![*radius, *length]),
            urdf_rs::Geometry::Sphere { radius } => ("sphere radius", vec![*radius]),
            urdf_rs::Geometry::Mesh { scale, .. } => ("mesh scale", scale.map_or(vec![], |s| s.to_vec())),
        };
        let fields = [
            (format!("<{element}><origin xyz>"), pose.xyz.to_vec()),
            (format!("<{element}><origin rpy>"), pose.rpy.to_vec()),
            (format!("<{element}><geometry><{tag}>"), numbers),
        ];
        if let Some(bad) = fields.into_iter().find(|(_, v)| !v.iter().all(|x| x.is_finite())) {
            return Some(bad);
        }
    }
    None
}

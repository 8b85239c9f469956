//! Containment of parts in envelopes, computed here from the numbers of each (not by
//! `Part::hull` or `Envelope::excess`): the tests' independent check that a design's parts
//! lie inside their links' envelopes.

use denoc::design::{Envelope, Part, Solid};
use denoc::spatial::Vec3;
use nalgebra::{Matrix3, Vector3};

/// Slack of the containment test (m).
pub const INSIDE_TOLERANCE: f64 = 1e-12;

fn na(x: &Vec3) -> Vector3<f64> {
    Vector3::new(x.x, x.y, x.z)
}

/// The corners of a block, or of the 16-gon prism around a cylinder.
pub fn corners(p: &Part) -> Vec<Vector3<f64>> {
    let r = p.rotation();
    let (c, u, v, w) = (na(&p.position), na(&r.col(0)), na(&r.col(1)), na(&r.col(2)));
    let mut out = Vec::new();
    match p.solid {
        Solid::Block { size: [a, b, e], .. } => {
            for i in 0..8 {
                let s = |bit: usize, len: f64| if i & bit == 0 { -0.5 * len } else { 0.5 * len };
                out.push(c + u * s(1, a) + v * s(2, b) + w * s(4, e));
            }
        }
        Solid::Cylinder { radius, length } => {
            let rc = radius / (std::f64::consts::PI / 16.0).cos();
            for i in 0..16 {
                let phi = i as f64 * std::f64::consts::PI / 8.0;
                for end in [-0.5, 0.5] {
                    out.push(c + u * (end * length) + (v * phi.cos() + w * phi.sin()) * rc);
                }
            }
        }
    }
    out
}

/// The point `x` (link frame) lies in the envelope, to [`INSIDE_TOLERANCE`].
pub fn inside(envelope: &Envelope, x: &Vector3<f64>) -> bool {
    let tol = INSIDE_TOLERANCE;
    match envelope {
        Envelope::Capsule { from, to, radius } => {
            let (a, dir) = (na(from), na(to) - na(from));
            let t =
                if dir.norm_squared() > 0.0 { ((x - a).dot(&dir) / dir.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
            (x - a - dir * t).norm() <= radius + tol
        }
        Envelope::Cylinder { from, to, radius } => {
            let (a, dir) = (na(from), na(to) - na(from));
            let t = (x - a).dot(&dir) / dir.norm_squared();
            let radial = (x - a - dir * t).norm();
            (-tol / dir.norm()..=1.0 + tol / dir.norm()).contains(&t) && radial <= radius + tol
        }
        Envelope::Box { min, max, rotation } => {
            // coordinates along the box's edges: Rᵀ x
            let y = match rotation {
                None => *x,
                Some(r) => Matrix3::from_fn(|i, j| r.m[i][j]).transpose() * x,
            };
            let (lo, hi) = (na(min), na(max));
            (0..3).all(|i| y[i] >= lo[i] - tol && y[i] <= hi[i] + tol)
        }
    }
}

/// Every part lies inside the envelope of its link: (part, corner) of the first that does not.
pub fn outside<'p>(
    parts: impl IntoIterator<Item = &'p Part>,
    envelopes: &[Envelope],
) -> Option<(String, Vector3<f64>)> {
    for p in parts {
        for x in corners(p) {
            if !inside(&envelopes[p.link], &x) {
                return Some((format!("{p} in {}", envelopes[p.link]), x));
            }
        }
    }
    None
}

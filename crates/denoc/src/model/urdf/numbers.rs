//! The numbers of a URDF that no model may hold: non-finite values anywhere (mass
//! properties, joints, collision and visual elements), negative masses, negative effort and
//! velocity limits.

use super::prescan::Outline;
use super::quote;
use crate::{Error, Result};

/// Refuse non-finite numbers anywhere in the file and negative masses, naming the link or
/// joint and the field.
pub(super) fn check_numbers(urdf: &urdf_rs::Robot, outline: &Outline, source: &str) -> Result<()> {
    let bad = |tag: &str, name: &str, message: String| Error::Parse {
        file: source.to_string(),
        line: outline.line(tag, name),
        message: format!("{tag} {}: {message}", quote(name)),
    };
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let not_finite =
        |field: &str, v: &[f64]| format!("{field} {v:?} is not finite: every number must be a finite value");
    for l in &urdf.links {
        let i = &l.inertial;
        let t = &i.inertia;
        let checks: [(&str, &[f64]); 4] = [
            ("<inertial><origin xyz>", &i.origin.xyz[..]),
            ("<inertial><origin rpy>", &i.origin.rpy[..]),
            ("<mass value>", &[i.mass.value]),
            ("<inertia>", &[t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz]),
        ];
        for (field, v) in checks {
            if !finite(v) {
                return Err(bad("link", &l.name, not_finite(field, v)));
            }
        }
        if let Some((field, v)) = super::geometry::non_finite(l) {
            return Err(bad("link", &l.name, not_finite(&field, &v)));
        }
        if i.mass.value < 0.0 {
            return Err(bad("link", &l.name, format!("<mass value> {} is negative", i.mass.value)));
        }
    }
    for j in &urdf.joints {
        let l = &j.limit;
        let checks: [(&str, &[f64]); 4] = [
            ("<origin xyz>", &j.origin.xyz[..]),
            ("<origin rpy>", &j.origin.rpy[..]),
            ("<axis xyz>", &j.axis.xyz[..]),
            ("<limit>", &[l.lower, l.upper, l.velocity, l.effort]),
        ];
        for (field, v) in checks {
            if !finite(v) {
                return Err(bad("joint", &j.name, not_finite(field, v)));
            }
        }
        for (field, v) in [("effort", l.effort), ("velocity", l.velocity)] {
            if v < 0.0 {
                return Err(bad(
                    "joint",
                    &j.name,
                    format!("<limit {field}> {v} is negative: a limit of {field} is a magnitude (0 or more)"),
                ));
            }
        }
    }
    Ok(())
}

//! Physical-consistency checks of a model: every problem is listed, not just the first.

use super::RobotSpec;
use crate::spatial::{Mat3, Sym3};
use serde::Serialize;
use std::collections::HashSet;
use std::fmt;

/// Relative tolerance of the positive-semidefinite and triangle-inequality tests, scaled by
/// the largest principal moment of the link.
pub const INERTIA_RTOL: f64 = 1e-9;

/// How bad a problem is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The dynamics are undefined; every command refuses the model.
    Error,
    /// Physically implausible but harmless to the numerics; commands still compute.
    Warning,
}

/// One problem found in a model: where (link or joint, field) and what.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Problem {
    /// Error or warning.
    pub severity: Severity,
    /// `"link"`, `"joint"` or `"model"`.
    pub kind: &'static str,
    /// Name of the link or joint (model name for model-level problems).
    pub name: String,
    /// The field at fault (`mass`, `inertia`, `com`, `axis`, `origin`, ...).
    pub field: String,
    /// What is wrong, for people.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sev = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{sev}: {} '{}', field {}: {}", self.kind, self.name, self.field, self.message)
    }
}

fn problem(severity: Severity, kind: &'static str, name: &str, field: &str, message: String) -> Problem {
    Problem { severity, kind, name: name.to_string(), field: field.to_string(), message }
}

/// Every problem of `spec`.
///
/// ```
/// // reached through `Robot::check` (and `Robot::new`, which refuses any error)
/// let mut spec = denoc::model::bundled_spec("ur5").unwrap();
/// spec.joints[2].name = spec.joints[1].name.clone();
/// spec.joints[4].axis = denoc::spatial::Vec3::zero();
/// let problems = denoc::Robot::check(&spec);
/// assert_eq!(problems.len(), 2); // every problem, not just the first
/// assert!(problems.iter().any(|p| p.field == "name" && p.name == "shoulder_lift_joint"));
/// assert!(problems.iter().any(|p| p.field == "axis" && p.name == "wrist_2_joint"));
/// ```
pub fn check_spec(spec: &RobotSpec) -> Vec<Problem> {
    use Severity::Error as E;
    let mut out = Vec::new();
    if spec.joints.is_empty() {
        out.push(problem(E, "model", &spec.name, "joints", "the chain has no moving joint".into()));
    }
    if spec.joints.len() != spec.links.len() {
        out.push(problem(
            E,
            "model",
            &spec.name,
            "links",
            format!(
                "{} joints but {} links: every joint must move exactly one link",
                spec.joints.len(),
                spec.links.len()
            ),
        ));
    }
    if !spec.gravity.is_finite() {
        out.push(problem(
            E,
            "model",
            &spec.name,
            "gravity",
            format!("gravity {:?} is not finite", spec.gravity.to_array()),
        ));
    }
    let named = spec.joints.iter().map(|j| ("joint", &j.name)).chain(spec.links.iter().map(|l| ("link", &l.name)));
    for (kind, name) in named.chain([("model", &spec.name), ("link", &spec.base)]) {
        if let Some((at, c)) = crate::text::control_character(name) {
            let message = format!(
                "the name holds the control character U+{:04X} at byte {at}: no URDF reader accepts it and a \
                 terminal would act on it",
                c as u32
            );
            out.push(problem(E, kind, &crate::text::terminal_safe(name), "name", message));
        }
    }
    let mut seen = HashSet::new();
    for j in &spec.joints {
        if !seen.insert(&j.name) {
            out.push(problem(E, "joint", &j.name, "name", "joint name used twice".into()));
        }
        let t = &j.placement;
        if !t.rotation.is_finite() || !t.translation.is_finite() {
            out.push(problem(E, "joint", &j.name, "origin", "placement holds NaN or infinity".into()));
        } else if !is_rotation(&t.rotation) {
            out.push(problem(
                E,
                "joint",
                &j.name,
                "origin",
                "placement rotation is not orthonormal with determinant +1".into(),
            ));
        }
        if !j.axis.is_finite() {
            out.push(problem(E, "joint", &j.name, "axis", format!("axis {:?} is not finite", j.axis.to_array())));
        } else if j.axis.norm() < 1e-12 {
            out.push(problem(
                E,
                "joint",
                &j.name,
                "axis",
                "axis has zero length: give a direction such as 0 0 1".into(),
            ));
        }
        if let Some(l) = j.limits {
            if !(l.lower.is_finite() && l.upper.is_finite()) || l.lower.is_nan() || l.upper.is_nan() {
                out.push(problem(E, "joint", &j.name, "limit", "limits are not finite".into()));
            } else if l.lower == l.upper {
                let message = format!(
                    "lower and upper limit are both {}: an empty range (a joint that cannot move is a fixed \
                     joint; give no limits if they are unknown)",
                    l.lower
                );
                out.push(problem(E, "joint", &j.name, "limit", message));
            } else if l.lower > l.upper {
                out.push(problem(
                    E,
                    "joint",
                    &j.name,
                    "limit",
                    format!("lower limit {} is above upper limit {}", l.lower, l.upper),
                ));
            }
            for (field, v) in [("limit.velocity", l.velocity), ("limit.effort", l.effort)] {
                if !(v.is_finite() && v >= 0.0) {
                    let message = format!("{v} must be a finite number not below 0 (0 means unknown)");
                    out.push(problem(E, "joint", &j.name, field, message));
                }
            }
        }
    }
    let mut seen = HashSet::new();
    for l in &spec.links {
        if !seen.insert(&l.name) {
            out.push(problem(E, "link", &l.name, "name", "link name used twice".into()));
        }
        out.extend(check_inertial(&l.name, l.inertial.mass, &l.inertial.com.to_array(), &l.inertial.inertia));
    }
    if out.iter().all(|p| p.severity != E) {
        out.extend(check_scale(spec));
    }
    out
}

/// The largest size of an inertia term (kg·m², or N·m for gravity with |g| in m/s²) that the
/// kernels accept: every GIM entry, gravity torque and joint force is a sum of such terms,
/// and the forward dynamics and the Coriolis matrix multiply two of them, so terms up to
/// 1e100 keep every product far inside f64's range (≈ 1.8e308).
pub const MAX_INERTIA_TERM: f64 = 1e100;

/// Links whose mass properties, at their distance from the base, give inertia terms beyond
/// [`MAX_INERTIA_TERM`]: such an arm computes infinities or NaN, so it is refused up front.
///
/// For link k at most `r_k = Σ_{j≤k} |p_j| + |c_k|` from the base (the placements' lengths
/// and its mass centre; a prismatic joint's travel adds its larger limit), its terms are
/// bounded by `m_k (1 + r_k²)`, `m_k |g| r_k` and `|I_k|`.
fn check_scale(spec: &RobotSpec) -> Vec<Problem> {
    let mut out = Vec::new();
    let g = spec.gravity.norm();
    let mut reach = 0.0;
    for (j, l) in spec.joints.iter().zip(&spec.links) {
        reach += j.placement.translation.norm();
        if j.kind == crate::spatial::JointKind::Prismatic {
            reach += j.limits.map_or(0.0, |l| l.lower.abs().max(l.upper.abs()));
        }
        if reach.is_nan() || reach > MAX_INERTIA_TERM.sqrt() {
            let message = format!(
                "the joint origins reach {reach:e} m from the base, beyond the {:e} m whose squares the dynamics can carry",
                MAX_INERTIA_TERM.sqrt()
            );
            out.push(problem(Severity::Error, "joint", &j.name, "origin", message));
            return out;
        }
        let m = l.inertial.mass;
        let r = reach + l.inertial.com.norm();
        let terms = [
            ("mass", m * (1.0 + r * r), "kg·m²"),
            ("mass", m * g * r, "N·m of gravity torque"),
            ("inertia", l.inertial.inertia.max_abs(), "kg·m²"),
        ];
        if let Some((field, size, unit)) = terms.into_iter().find(|t| t.1.is_nan() || t.1 > MAX_INERTIA_TERM) {
            let message = format!(
                "mass {m:e} kg at up to {r:e} m from the base gives terms of {size:e} {unit}, beyond the \
                 {MAX_INERTIA_TERM:e} that the dynamics can carry in f64 (products of such terms overflow); \
                 check the units"
            );
            out.push(problem(Severity::Error, "link", &l.name, field, message));
        }
    }
    out
}

/// Problems of one link's mass properties (mass, mass centre, inertia about the mass centre).
///
/// ```
/// use denoc::{model::{check_inertial, Severity}, spatial::Sym3};
/// let rod = Sym3::new(0.001, 0.1, 0.1, 0.0, 0.0, 0.0);
/// assert!(check_inertial("rod", 2.0, &[0.0, 0.0, -0.5], &rod).is_empty());
/// // the PUMA's link 3 as published: 0.066 + 0.0125 < 0.086
/// let link3 = Sym3::new(0.066, 0.086, 0.0125, 0.0, 0.0, 0.0);
/// let p = check_inertial("link3", 4.8, &[0.0; 3], &link3);
/// assert_eq!((p.len(), p[0].severity, p[0].field.as_str()), (1, Severity::Warning, "inertia"));
/// assert_eq!(check_inertial("rod", -2.0, &[0.0; 3], &rod)[0].severity, Severity::Error);
/// ```
pub fn check_inertial(link: &str, mass: f64, com: &[f64; 3], inertia: &Sym3) -> Vec<Problem> {
    use Severity::{Error as E, Warning as W};
    let mut out = Vec::new();
    if !mass.is_finite() {
        out.push(problem(E, "link", link, "mass", format!("mass {mass} is not finite")));
    } else if mass == 0.0 {
        out.push(problem(
            E,
            "link",
            link,
            "mass",
            "mass 0 must be positive: a moving link needs mass properties (a URDF link without <inertial> has none)"
                .into(),
        ));
    } else if mass < 0.0 {
        out.push(problem(E, "link", link, "mass", format!("mass {mass} must be positive")));
    }
    if com.iter().any(|x| !x.is_finite()) {
        out.push(problem(E, "link", link, "com", format!("mass centre {com:?} is not finite")));
    }
    if !inertia.is_finite() {
        out.push(problem(E, "link", link, "inertia", "inertia holds NaN or infinity".into()));
        return out;
    }
    let [l1, l2, l3] = inertia.eigenvalues();
    let scale = l3.abs().max(inertia.max_abs()).max(f64::MIN_POSITIVE);
    if l1 < -INERTIA_RTOL * scale {
        out.push(problem(
            E,
            "link",
            link,
            "inertia",
            format!("inertia about the mass centre is not positive semidefinite (principal moments {l1:.6e}, {l2:.6e}, {l3:.6e})"),
        ));
    } else if l1 + l2 < l3 - INERTIA_RTOL * scale {
        out.push(problem(
            W,
            "link",
            link,
            "inertia",
            format!(
                "principal moments {l1:.6e}, {l2:.6e}, {l3:.6e} violate the triangle inequality ({l1:.3e} + {l2:.3e} < {l3:.3e}): no real body has this inertia"
            ),
        ));
    }
    out
}

fn is_rotation(r: &Mat3) -> bool {
    let rtr = r.tr_mul_mat(r);
    let id: Mat3 = Mat3::identity();
    let orth = (0..3).all(|i| (0..3).all(|j| (rtr.m[i][j] - id.m[i][j]).abs() < 1e-9));
    let m = &r.m;
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    orth && (det - 1.0).abs() < 1e-9
}

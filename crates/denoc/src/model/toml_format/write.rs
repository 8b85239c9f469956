//! Writing a robot as denoc TOML ([`to_string`]).

use crate::model::dh::{DhConvention, DhLink, DhTable};
use crate::model::{Inertial, Robot};
use crate::scalar::exact_cos_sin;
use crate::spatial::{JointKind, Mat3, Sym3, Vec3};
use crate::text::round_trip;
use std::fmt::Write as _;

/// Absolute tolerance (m, and rotation entries) for accepting a robot's DH table as the
/// description of its compiled joint placements when writing the DH form back.
const DH_MATCH_TOL: f64 = 1e-12;

/// Write a robot as denoc TOML.
///
/// A robot that came from a DH table (its [`Robot::dh`] table still describes its joint
/// placements) is written in the DH form, with each link's mass properties moved back into
/// DH frame i (for the standard convention `c = Rx(α)ᵀ (c_body − a x̂)`,
/// `I = Rx(α)ᵀ I_body Rx(α)`); any other robot in the frames form, joint axes all z.
/// Angles are written in degrees when every one converts exactly and the degrees are the
/// shorter text (e.g. 90 rather than 1.5707963267948966), otherwise in radians;
/// numbers in their shortest round-trip form, except that a value needing 16 or more digits
/// that lies within 2 ulps (of the largest entry of its vector or tensor) of a decimal of at
/// most 12 digits is written as that decimal (this removes the float noise of frame changes,
/// e.g. `-0.36379999999999996` becomes `-0.3638`).
/// Parsing the text gives the same dynamics.
///
/// ```
/// use denoc::model::{self, toml_format};
/// let robot = model::bundled("puma560").unwrap();
/// let text = toml_format::to_string(&robot);
/// let again = denoc::Robot::new(toml_format::parse_str(&text, "puma.toml").unwrap()).unwrap();
/// assert_eq!(again.dof(), 6);
/// assert!(text.contains("[dh]"));
/// ```
pub fn to_string(robot: &Robot) -> String {
    let dh = robot.dh().filter(|table| dh_matches(robot, table));
    let mut angles = Vec::new();
    match dh {
        Some(table) => {
            for row in &table.rows {
                angles.extend([row.alpha, row.theta]);
            }
        }
        None => {
            for j in robot.joints() {
                angles.extend(j.placement.rotation.to_rpy());
            }
        }
    }
    for j in robot.joints() {
        if let (JointKind::Revolute, Some(l)) = (j.kind, j.limits) {
            angles.extend([l.lower, l.upper, l.velocity]);
        }
    }
    // Degrees when every angle converts exactly and the file gets shorter (90 rather than
    // 1.5707963267948966); radians when the source was in radians (1.7628 rather than 101.0...).
    let degrees = angles.iter().all(|&v| to_degrees_exact(v).is_some())
        && angles.iter().map(|&v| digits(to_degrees_exact(v).unwrap_or(v))).sum::<usize>()
            < angles.iter().map(|&v| digits(v)).sum::<usize>();
    let angle = |v: f64| if degrees { to_degrees_exact(v).unwrap_or(v.to_degrees()) } else { v };

    let mut out = String::new();
    let _ = writeln!(out, "name = {}", quote(robot.name()));
    let _ = writeln!(out, "units = \"SI\"");
    let _ = writeln!(out, "angles = \"{}\"", if degrees { "deg" } else { "rad" });
    let _ = writeln!(out, "gravity = {}", vec(&robot.gravity().to_array()));
    if robot.base() != "base" {
        let _ = writeln!(out, "base = {}", quote(robot.base()));
    }
    let _ = writeln!(out, "\n[source]");
    let _ = writeln!(out, "reference = {}", quote(&format!("written by denoc from {}", robot.source())));
    if let Some(table) = dh {
        let convention = match table.convention {
            DhConvention::Standard => "standard",
            DhConvention::Modified => "modified",
        };
        let _ = writeln!(out, "\n[dh]\nconvention = \"{convention}\"");
    }
    for (i, (joint, link)) in robot.joints().iter().zip(robot.links()).enumerate() {
        let kind = match joint.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(out, "\n[[link]]");
        let _ = writeln!(out, "name = {}", quote(&link.name));
        let _ = writeln!(out, "joint = {}", quote(&joint.name));
        let _ = writeln!(out, "type = \"{kind}\"");
        let mut inertial = link.inertial.clone();
        // size of the numbers a frame change mixed into the mass centre (float noise scale)
        let mut com_scale = inertial.com.max_abs();
        match dh {
            Some(table) => {
                let row = &table.rows[i];
                let _ = writeln!(
                    out,
                    "a = {}\nalpha = {}\nd = {}\ntheta = {}",
                    num(row.a),
                    num(angle(row.alpha)),
                    num(row.d),
                    num(angle(row.theta))
                );
                if table.convention == DhConvention::Standard {
                    // inverse of dh.rs: body frame → DH frame i = body · Tx(a) Rx(α)
                    let (ca, sa) = exact_cos_sin(row.alpha);
                    let r = Mat3::rot_x(ca, sa);
                    inertial.com = r.tr_mul_vec(&(&inertial.com - &Vec3::new(row.a, 0.0, 0.0)));
                    com_scale = com_scale.max(row.a.abs());
                    inertial.inertia = inertial.inertia.rotated_tr(&r);
                }
            }
            None => {
                let p = &joint.placement;
                let rpy = p.rotation.to_rpy().map(angle);
                let _ = writeln!(out, "origin = {{ xyz = {}, rpy = {} }}", vec(&p.translation.to_array()), vec(&rpy));
                let _ = writeln!(out, "axis = [0, 0, 1]");
            }
        }
        let c = &inertial;
        let _ = writeln!(out, "mass = {}", num(c.mass));
        let _ = writeln!(out, "com = {}", vec_in(&c.com.to_array(), com_scale));
        let scale = c.inertia.max_abs();
        let entry = |v: f64| num_in(v, scale);
        let mut inertia =
            format!("xx = {}, yy = {}, zz = {}", entry(c.inertia.xx), entry(c.inertia.yy), entry(c.inertia.zz));
        for (key, v) in [("xy", c.inertia.xy), ("xz", c.inertia.xz), ("yz", c.inertia.yz)] {
            if v != 0.0 {
                let _ = write!(inertia, ", {key} = {}", entry(v));
            }
        }
        let _ = writeln!(out, "inertia = {{ {inertia} }}");
        if let Some(l) = joint.limits {
            let pos = |v: f64| if joint.kind == JointKind::Revolute { angle(v) } else { v };
            let mut s = format!("lower = {}, upper = {}", num(pos(l.lower)), num(pos(l.upper)));
            if l.velocity != 0.0 {
                let _ = write!(s, ", velocity = {}", num(pos(l.velocity)));
            }
            if l.effort != 0.0 {
                let _ = write!(s, ", effort = {}", num(l.effort));
            }
            let _ = writeln!(out, "limits = {{ {s} }}");
        }
    }
    out
}

/// True when the DH table reproduces the robot's compiled joint placements (so writing the
/// DH form loses nothing).
fn dh_matches(robot: &Robot, table: &DhTable) -> bool {
    if table.rows.len() != robot.dof() || table.rows.iter().zip(robot.joints()).any(|(r, j)| r.kind != j.kind) {
        return false;
    }
    let dummy: Vec<DhLink> = robot
        .joints()
        .iter()
        .map(|j| DhLink {
            joint: j.name.clone(),
            link: String::new(),
            inertial: Inertial { mass: 1.0, com: Vec3::zero(), inertia: Sym3::zero() },
            limits: None,
        })
        .collect();
    let spec = table.to_spec("", "", &dummy, Vec3::zero());
    spec.joints.iter().zip(robot.joints()).all(|(s, j)| {
        let (a, b) = (&s.placement, &j.placement);
        let dr = (0..3)
            .flat_map(|r| (0..3).map(move |c| (r, c)))
            .all(|(r, c)| (a.rotation.m[r][c] - b.rotation.m[r][c]).abs() <= DH_MATCH_TOL);
        dr && (&a.translation - &b.translation).max_abs() <= DH_MATCH_TOL
    })
}

/// Degrees of an angle in radians, when converting them back with `to_radians` (as the parser
/// does) gives exactly the same number.
fn to_degrees_exact(rad: f64) -> Option<f64> {
    let deg = tidy(rad.to_degrees(), rad.to_degrees().abs());
    (deg.to_radians() == rad).then_some(deg)
}

/// Significant digits of a number as [`num`] writes it.
fn digits(v: f64) -> usize {
    let shortest = format!("{:e}", tidy(v, v.abs()));
    shortest.split('e').next().unwrap_or("").chars().filter(char::is_ascii_digit).count()
}

/// Most significant digits a value may have to replace float noise (see [`tidy`]).
const TIDY_DIGITS: usize = 12;

/// `v`, or a decimal of at most 12 significant digits within 2 ulps of `scale` (the largest
/// number `v` was computed with: `|v|`, or the largest entry of its vector or tensor) when `v`
/// itself needs 16 or more digits. The noise of a frame change (`(x + a) − a`, a rotated
/// tensor) or of a degree conversion is removed; a value that really has 16 digits is kept.
fn tidy(v: f64, scale: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    let shortest = format!("{v:e}");
    let mantissa = shortest.split('e').next().unwrap_or("");
    if mantissa.chars().filter(char::is_ascii_digit).count() < 16 {
        return v;
    }
    for digits in 1..=TIDY_DIGITS {
        let rounded: f64 = format!("{v:.prec$e}", prec = digits - 1).parse().unwrap_or(v);
        if (rounded - v).abs() <= 2.0 * f64::EPSILON * scale.max(v.abs()) {
            return rounded;
        }
    }
    v
}

/// A TOML number: [`round_trip`] of the tidied value; `nan` and `inf` spelled as TOML does.
fn num(v: f64) -> String {
    num_in(v, v.abs())
}

/// [`num`] for a value computed with numbers up to `scale` (see [`tidy`]).
///
/// The text is [`round_trip`]'s (shortest form, `-0` as `0`); [`tidy`] is a separate step
/// before it, not another formatter: it changes the *value* (drops the float noise of a frame
/// change) where `round_trip` writes any value exactly, so it belongs to this writer, whose
/// inputs come from such frame changes.
fn num_in(v: f64, scale: f64) -> String {
    if v.is_nan() {
        return "nan".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    round_trip(tidy(v, scale))
}

fn vec(v: &[f64; 3]) -> String {
    let scale = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    vec_in(v, scale)
}

fn vec_in(v: &[f64; 3], scale: f64) -> String {
    format!("[{}, {}, {}]", num_in(v[0], scale), num_in(v[1], scale), num_in(v[2], scale))
}

/// A TOML basic string.
fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

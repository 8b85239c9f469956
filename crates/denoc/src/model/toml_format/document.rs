//! The shared form of a model file as read: its numbers still values or symbols. The reader
//! (`read`) builds it; [`Document::to_spec`] gives the numeric spec and
//! [`crate::model::SymbolicModel`] keeps the symbols as polynomial atoms.

use crate::model::dh::{DhConvention, DhLink, DhRow, DhTable};
use crate::model::symbolic_model::{resolve_values, Unresolved};
use crate::model::{Inertial, JointSpec, Limits, LinkSpec, RobotSpec};
use crate::spatial::{JointKind, Mat3, Sym3, TwistPropagation, Vec3};
use crate::Result;

/// A number of a model as read: a value, or the symbol `Document::symbols[k]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Param {
    /// A literal number.
    Value(f64),
    /// Index of a symbol in [`Document::symbols`].
    Symbol(usize),
}

impl Param {
    /// The number, with `values[k]` for symbol k.
    pub(crate) fn value(&self, values: &[f64]) -> f64 {
        match *self {
            Param::Value(v) => v,
            Param::Symbol(k) => values[k],
        }
    }
}

/// A symbol of a model file: its name, default and where it is used.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DocSymbol {
    /// The name as written (`"a2"`).
    pub(crate) name: String,
    /// The `[symbols]` default, if any.
    pub(crate) default: Option<f64>,
    /// Every use, as `link 'link2', field 'a'`.
    pub(crate) uses: Vec<String>,
    /// Line of the first use (none for symbols added after reading).
    pub(crate) line: Option<usize>,
}

/// One DH row as read (angles in radians; lengths may be symbols).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DhParams {
    pub(crate) a: Param,
    pub(crate) alpha: f64,
    pub(crate) d: Param,
    pub(crate) theta: f64,
}

/// One joint frame of the frames form as read (the origin may hold symbols).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FrameParams {
    pub(crate) xyz: [Param; 3],
    /// `Rz(yaw) Ry(pitch) Rx(roll)` of the file's `rpy`.
    pub(crate) rotation: Mat3,
    pub(crate) axis: Vec3,
}

/// The geometry of a model as read: DH rows or joint frames, one per link.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Form {
    /// DH form. `com_from_proximal`: mass centres measured from the proximal joint axis
    /// (`[dh] com_from = "proximal"`) rather than from the origin of DH frame i.
    Dh { convention: DhConvention, com_from_proximal: bool, rows: Vec<DhParams> },
    /// Frames form.
    Frames(Vec<FrameParams>),
}

/// One link as read: names, joint kind, mass properties (numbers or symbols) as written,
/// in the frame the file gives them in, and limits.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DocLink {
    pub(crate) name: String,
    pub(crate) joint: String,
    pub(crate) kind: JointKind,
    pub(crate) mass: Param,
    pub(crate) com: [Param; 3],
    /// xx, yy, zz, xy, xz, yz about the mass centre.
    pub(crate) inertia: [Param; 6],
    pub(crate) limits: Option<Limits>,
}

/// A model file as read, its numbers still values or symbols: every check of the format is
/// done, none of the physics.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Document {
    pub(crate) name: String,
    pub(crate) source: String,
    pub(crate) base: String,
    pub(crate) gravity: Vec3,
    pub(crate) form: Form,
    pub(crate) links: Vec<DocLink>,
    pub(crate) symbols: Vec<DocSymbol>,
    /// Frames form only: a DH table describing the same joints, kept for display (a robot
    /// that came from a DH table and is written as frames); `None` for files.
    pub(crate) frames_dh: Option<DhTable>,
}

impl Document {
    /// The numeric spec with `values[k]` for symbol k (one value per symbol).
    ///
    /// For standard DH with `com_from = "proximal"`, the mass centre in DH frame i is
    /// `c − aᵢ x̂` (the proximal joint axis is at `−aᵢ x̂` in frame i).
    pub(crate) fn to_spec(&self, values: &[f64]) -> RobotSpec {
        let v = |p: &Param| p.value(values);
        let inertial = |l: &DocLink| Inertial {
            mass: v(&l.mass),
            com: Vec3::from_array(l.com.map(|p| v(&p))),
            inertia: {
                let [xx, yy, zz, xy, xz, yz] = l.inertia.map(|p| v(&p));
                Sym3::new(xx, yy, zz, xy, xz, yz)
            },
        };
        match &self.form {
            Form::Dh { convention, com_from_proximal, rows } => {
                let mut dh_rows = Vec::with_capacity(rows.len());
                let mut dh_links = Vec::with_capacity(rows.len());
                for (row, l) in rows.iter().zip(&self.links) {
                    let a = v(&row.a);
                    dh_rows.push(DhRow { a, alpha: row.alpha, d: v(&row.d), theta: row.theta, kind: l.kind });
                    let mut inertial = inertial(l);
                    if *com_from_proximal && *convention == DhConvention::Standard {
                        inertial.com.x -= a;
                    }
                    dh_links.push(DhLink { joint: l.joint.clone(), link: l.name.clone(), inertial, limits: l.limits });
                }
                let table = DhTable { convention: *convention, rows: dh_rows };
                let mut spec = table.to_spec(&self.name, &self.source, &dh_links, self.gravity.clone());
                spec.base = self.base.clone();
                spec
            }
            Form::Frames(frames) => {
                let mut joints = Vec::with_capacity(frames.len());
                let mut links = Vec::with_capacity(frames.len());
                for (f, l) in frames.iter().zip(&self.links) {
                    let xyz = Vec3::from_array(f.xyz.map(|p| v(&p)));
                    joints.push(JointSpec {
                        name: l.joint.clone(),
                        kind: l.kind,
                        placement: TwistPropagation::new(f.rotation.clone(), xyz),
                        axis: f.axis.clone(),
                        limits: l.limits,
                    });
                    links.push(LinkSpec { name: l.name.clone(), inertial: inertial(l), geometry: Vec::new() });
                }
                RobotSpec {
                    name: self.name.clone(),
                    source: self.source.clone(),
                    base: self.base.clone(),
                    gravity: self.gravity.clone(),
                    joints,
                    links,
                    dh: self.frames_dh.clone(),
                }
            }
        }
    }

    /// One value per symbol: its default, or the value in `overrides`.
    ///
    /// # Errors
    /// As [`crate::model::symbolic_model::resolve_values`].
    pub(crate) fn values(&self, overrides: &[(String, f64)]) -> Result<Vec<f64>> {
        let symbols: Vec<Unresolved<'_>> = self
            .symbols
            .iter()
            .map(|s| Unresolved { name: &s.name, default: s.default, used_in: &s.uses, line: s.line })
            .collect();
        resolve_values(&self.source, &symbols, overrides)
    }
}

/// Why `name` cannot name a symbol, if it cannot: it must be an identifier (a letter, then
/// letters, digits or `_`) and not one of the joint atoms `C1`, `S1`, `q1`, ... (`C`, `S` or
/// `q` followed by digits only).
pub(crate) fn name_problem(name: &str) -> Option<String> {
    let mut chars = name.chars();
    let first_is_letter = chars.next().is_some_and(|c| c.is_ascii_alphabetic());
    if !first_is_letter || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Some(format!(
            "\"{name}\" is not a valid symbol name: use letters, digits and '_', starting with a letter (e.g. \"a2\", \"m3\", \"I3xx\")"
        ));
    }
    let (head, digits) = name.split_at(1);
    if matches!(head, "C" | "S" | "q") && digits.chars().all(|c| c.is_ascii_digit()) && !digits.is_empty() {
        return Some(format!(
            "the symbol name \"{name}\" is reserved: C1, S1 and q1 stand for cos θ1, sin θ1 and the displacement of joint 1 (C23 for cos(θ2 + θ3)) in symbolic expressions; choose another name"
        ));
    }
    None
}

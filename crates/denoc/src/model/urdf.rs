//! URDF import and export.
//!
//! # Import ([`parse_str`])
//!
//! A URDF is a tree of links joined by joints; denoc models one serial chain of it, from the
//! root link (the fixed base) to a tip link:
//!
//! * **Root**: the one link that is no joint's child. Several roots, cycles, a link with two
//!   parent joints and joints naming links that do not exist are refused ("broken chain").
//! * **Tip**: without `tip`, the chain follows the moving joints from the root until no
//!   moving joint remains below; if at some link two or more children each lead to a moving
//!   joint, the chain branches and the import fails, listing every tip (a link moved by a
//!   joint with no moving joint below it, [`Error::BranchingTree`]) so that the caller can
//!   choose one ([`crate::model::LoadOptions::tip`]). With `tip`
//!   the chain is the unique path from the root to that link (any link may be named).
//! * **Fixed joints** on the chain are merged: the link after a fixed joint is welded to the
//!   link before it, with exact mass-property transfer (joint origin xyz *and* rpy, the
//!   `<inertial><origin rpy>` that turns the inertia frame, masses added, mass centre moved,
//!   inertia about the new mass centre by the parallel-axis theorem). The placement of the
//!   next moving joint is the composition of the origins in between.
//! * **Branches off the chain** are lumped into the chain link they hang on. Branches of fixed
//!   joints only (tool flanges, sensor frames) are rigid, so this is exact. Branches that
//!   contain moving joints (e.g. gripper fingers when the chain ends at the hand) are **locked
//!   at q = 0** and then lumped the same way: the model is the arm with those joints held at
//!   their zero position (Pinocchio's reduced model with a zero reference configuration).
//! * **Base**: the root link and everything welded to it carry no dynamics; their inertias
//!   are ignored.
//! * **Joints**: `revolute`, `continuous` (a revolute joint with one angle and no limits) and
//!   `prismatic`. `floating`, `planar`, `spherical` and `<mimic>` joints on the chain are
//!   refused with a message saying what to change. The axis is kept as written (default
//!   `1 0 0`); [`Robot::new`] rejects a zero axis and turns every axis into local z.
//! * **Limits**: `<limit lower upper velocity effort>` of revolute and prismatic joints go into
//!   [`Limits`]. A limit whose `lower` and `upper` are both 0 (URDF's defaults, i.e. no
//!   position range given) is read as "no limits".
//! * **Mass**: a link without `<inertial>` has zero mass: fine when it is welded to a real
//!   link; a moving link whose total mass is 0 is reported by [`Robot::new`].
//! * **Geometry**: each URDF link's `<collision>` elements, or its `<visual>` ones when it
//!   has none (box, cylinder, sphere, capsule, mesh file and scale, with their `<origin>`),
//!   are kept in the link's [`LinkSpec::geometry`], a welded or lumped link's in the frame of
//!   the link it joins ([`crate::model::geometry`]). Mesh files are not opened here.
//! * **Gravity**: URDF has none; denoc uses 9.81 m/s² along −z of the root link.
//!
//! * **Limits**: `effort` and `velocity` may be left out (unknown, 0 in [`Limits`]); negative
//!   ones are refused.
//!
//! Rotations come from [`Mat3::from_rpy`], exact within 1e-12 rad of multiples of 90° (see
//! `docs/model-format.md`, "Angles near multiples of 90°"). Numbers that are not finite
//! (`nan`, `inf`, also in collision and visual elements) and negative masses are refused by
//! name; a literal beyond the range of `f64` (`1e400`) is refused as out of range.
//!
//! **Before parsing**, one non-recursive pass bounds the input: at most
//! [`crate::model::MAX_MODEL_BYTES`] bytes, [`MAX_DEPTH`] levels of nesting,
//! [`MAX_ELEMENTS`] elements and [`crate::model::MAX_LINKS`] links and joints (urdf-rs
//! recurses per level and would overflow the stack on deep input). The root element must be
//! `<robot>`; control characters are refused in the text (where XML forbids them, at their
//! line and column) and in every name (C0, DEL and C1, by element and attribute), so a name
//! that no URDF reader accepts or that would drive a terminal never enters a model.
//!
//! # Export ([`to_string`])
//!
//! The compiled robot: its link frames are the joint frames of [`Robot`] (every axis along
//! local z), so the URDF has `axis xyz="0 0 1"` everywhere and each `<inertial>` gives the
//! mass centre with `rpy="0 0 0"` and the inertia about the mass centre in link axes. Numbers
//! are written by [`crate::text::round_trip`], so export then import gives the same numbers to
//! the bit, except joint rotations, which pass through roll-pitch-yaw angles. Of the limits
//! only what is known is written: `lower` and `upper`, and `effort` and `velocity` only when
//! they are not 0 (unknown); a reader that requires them refuses the file rather than taking
//! 0 for a real limit. Names are escaped by [`crate::text::xml_escape`].

use super::samples::STANDARD_GRAVITY;
#[cfg(doc)]
use super::Robot;
use super::{check_inertial, Geometry, Inertial, JointSpec, Limits, LinkSpec, Problem, RobotSpec, Severity};
use crate::model::lines::LineIndex;
use crate::spatial::{JointKind, Mat3, Sym3, TwistPropagation, Vec3};
use crate::text::truncated;
use crate::{Error, Result};
use prescan::{Outline, QUOTE};
use std::collections::{HashMap, VecDeque};
use std::fmt::Write as _;
use urdf_rs::JointType;

mod diagnose;
mod geometry;
mod numbers;
mod prescan;
mod write;

use numbers::check_numbers;
pub use prescan::{MAX_DEPTH, MAX_ELEMENTS};
pub use write::{to_string, to_string_with, Attachment};

/// Longest message text quoted from a reader (characters).
const MESSAGE: usize = 300;
/// Most names listed in one message; the rest are counted ("and N more").
const NAMES: usize = 10;

/// Parse URDF text into the spec of the serial chain from the root link to a tip (see the
/// [module documentation](self) for the rules: tip choice, fixed-joint merging, lumping of
/// side branches, supported joint types).
///
/// `source` names the text in messages (a file path); `tip` chooses the last link of the
/// chain when the tree branches.
///
/// # Errors
/// [`Error::Parse`] naming the file, and where possible the link or joint and its line:
/// malformed XML or numbers, a root element other than `<robot>`, control characters,
/// missing or duplicated links, several roots, cycles, an unknown `tip`, unsupported joint
/// types or `<mimic>` on the chain, non-finite or out-of-range numbers, negative masses and
/// negative effort or velocity limits; [`Error::BranchingTree`] for a branching tree without
/// `tip`; [`Error::TooLarge`] for the size, nesting, element, link and joint bounds.
///
/// ```
/// let urdf = r#"<robot name="pendulum">
///   <link name="base"/>
///   <joint name="hinge" type="continuous">
///     <parent link="base"/> <child link="rod"/> <axis xyz="0 1 0"/>
///   </joint>
///   <link name="rod">
///     <inertial>
///       <origin xyz="0 0 -0.5"/> <mass value="2"/>
///       <inertia ixx="0.1" iyy="0.1" izz="0.001" ixy="0" ixz="0" iyz="0"/>
///     </inertial>
///   </link>
/// </robot>"#;
/// let spec = denoc::model::urdf::parse_str(urdf, "pendulum.urdf", None).unwrap();
/// assert_eq!(spec.joints.len(), 1);
/// assert_eq!(spec.links[0].inertial.mass, 2.0);
/// assert!(spec.joints[0].limits.is_none());
/// ```
pub fn parse_str(text: &str, source: &str, tip: Option<&str>) -> Result<RobotSpec> {
    let err = |line: Option<usize>, message: String| Error::Parse { file: source.to_string(), line, message };
    let lines = LineIndex::new(text);
    let outline = prescan::prescan(text, &lines, source)?;
    let patched = outline.with_default_velocity(text);
    let urdf = urdf_rs::read_from_string(&patched).map_err(|e| match diagnose::diagnose(text, &lines) {
        Some((line, message)) => err(Some(line), truncated(&message, MESSAGE)),
        None => err(None, format!("not a readable URDF: {}", truncated(&e.to_string(), MESSAGE))),
    })?;
    check_numbers(&urdf, &outline, source)?;
    let tree = Tree::new(&urdf, &outline, source)?;
    let path = tree.chain(tip, source)?;
    for &j in &path {
        refuse_unsupported(&urdf.joints[j]).map_err(|m| err(outline.line("joint", &urdf.joints[j].name), m))?;
    }
    let (spec, hidden) = tree.build(&path, source);
    if !hidden.is_empty() {
        return Err(Error::InvalidModel { file: source.to_string(), problems: hidden });
    }
    Ok(spec)
}

/// The link/joint structure of a URDF, checked to be a tree with one root.
struct Tree<'u> {
    urdf: &'u urdf_rs::Robot,
    /// Per link: the joint whose child it is (`None` for the root).
    parent_joint: Vec<Option<usize>>,
    /// Per link: the joints whose parent it is.
    children: Vec<Vec<usize>>,
    /// Per joint: (parent link, child link).
    ends: Vec<(usize, usize)>,
    /// Links in breadth-first order from the root (so parents come first).
    order: Vec<usize>,
    /// Per link: some joint below it (in its subtree) moves.
    moving_below: Vec<bool>,
}

impl<'u> Tree<'u> {
    /// Index the links and joints; refuse duplicates, dangling references, several roots,
    /// links with two parents and cycles.
    fn new(urdf: &'u urdf_rs::Robot, outline: &Outline, source: &str) -> Result<Tree<'u>> {
        let err = |line: Option<usize>, message: String| Error::Parse { file: source.to_string(), line, message };
        if urdf.links.is_empty() {
            return Err(err(None, "the URDF defines no <link>".into()));
        }
        let mut index = HashMap::new();
        for (k, l) in urdf.links.iter().enumerate() {
            if index.insert(l.name.as_str(), k).is_some() {
                let line = outline.lines("link", &l.name).get(1).copied();
                return Err(err(line, format!("link name {} is used twice", quote(&l.name))));
            }
        }
        let mut joint_names = HashMap::new();
        for j in &urdf.joints {
            if joint_names.insert(j.name.as_str(), ()).is_some() {
                let line = outline.lines("joint", &j.name).get(1).copied();
                return Err(err(line, format!("joint name {} is used twice", quote(&j.name))));
            }
        }
        let n = urdf.links.len();
        let mut parent_joint: Vec<Option<usize>> = vec![None; n];
        let mut children = vec![Vec::new(); n];
        let mut ends = Vec::with_capacity(urdf.joints.len());
        for (k, j) in urdf.joints.iter().enumerate() {
            let line = outline.line("joint", &j.name);
            let find = |role: &str, name: &str| {
                index.get(name).copied().ok_or_else(|| {
                    err(
                        line,
                        format!("broken chain: joint '{}' names {role} link '{name}', which no <link> defines", j.name),
                    )
                })
            };
            let parent = find("parent", &j.parent.link)?;
            let child = find("child", &j.child.link)?;
            if let Some(other) = parent_joint[child] {
                return Err(err(
                    line,
                    format!(
                        "link '{}' is the child of two joints ('{}' and '{}'): a URDF must be a tree",
                        j.child.link, urdf.joints[other].name, j.name
                    ),
                ));
            }
            parent_joint[child] = Some(k);
            children[parent].push(k);
            ends.push((parent, child));
        }
        let roots: Vec<usize> = (0..n).filter(|&l| parent_joint[l].is_none()).collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => {
                return Err(err(
                    None,
                    "no root link: every link is the child of some joint, so the joints form a cycle".into(),
                ))
            }
            _ => {
                return Err(err(
                    None,
                    format!(
                        "several root links ({}): every link but the base must be the child of a joint; \
                         connect them with joints or remove the extra ones",
                        names(roots.iter().map(|&l| &urdf.links[l].name))
                    ),
                ))
            }
        };
        let mut order = Vec::with_capacity(n);
        let mut queue = VecDeque::from([root]);
        while let Some(l) = queue.pop_front() {
            order.push(l);
            queue.extend(children[l].iter().map(|&j| ends[j].1));
        }
        if order.len() < n {
            let mut reached = vec![false; n];
            order.iter().for_each(|&l| reached[l] = true);
            return Err(err(
                None,
                format!(
                    "links {} are not connected to the root link '{}': their joints form a cycle",
                    names((0..n).filter(|&l| !reached[l]).map(|l| &urdf.links[l].name)),
                    urdf.links[root].name
                ),
            ));
        }
        let mut moving_below = vec![false; n];
        for &l in order.iter().rev() {
            moving_below[l] = children[l].iter().any(|&j| is_moving(&urdf.joints[j]) || moving_below[ends[j].1]);
        }
        Ok(Tree { urdf, parent_joint, children, ends, order, moving_below })
    }

    /// The root link.
    fn root(&self) -> usize {
        self.order[0]
    }

    /// The joints from the root to the tip, in order: to the named link, or along the moving
    /// joints while the moving chain does not branch.
    ///
    /// # Errors
    /// [`Error::Parse`] for a tip that is no link, [`Error::BranchingTree`] without a tip
    /// where the moving chain branches.
    fn chain(&self, tip: Option<&str>, source: &str) -> Result<Vec<usize>> {
        let links = &self.urdf.links;
        let mut path = Vec::new();
        if let Some(tip) = tip {
            let mut l = links.iter().position(|l| l.name == tip).ok_or_else(|| Error::Parse {
                file: source.to_string(),
                line: None,
                message: format!(
                    "tip link {} does not exist; the links are: {}",
                    quote(tip),
                    names(links.iter().map(|l| &l.name))
                ),
            })?;
            while let Some(j) = self.parent_joint[l] {
                path.push(j);
                l = self.ends[j].0;
            }
            path.reverse();
            return Ok(path);
        }
        let mut l = self.root();
        loop {
            let onward: Vec<usize> = self.children[l]
                .iter()
                .copied()
                .filter(|&j| is_moving(&self.urdf.joints[j]) || self.moving_below[self.ends[j].1])
                .collect();
            match onward.as_slice() {
                [] => return Ok(path),
                [j] => {
                    path.push(*j);
                    l = self.ends[*j].1;
                }
                _ => {
                    let tips = self.order.iter().filter(|&&t| {
                        self.parent_joint[t].is_some_and(|j| is_moving(&self.urdf.joints[j])) && !self.moving_below[t]
                    });
                    return Err(Error::BranchingTree {
                        file: source.to_string(),
                        link: links[l].name.clone(),
                        tips: tips.map(|&t| links[t].name.clone()).collect(),
                    });
                }
            }
        }
    }

    /// The spec of the chain `path` (joint indices from the root): fixed joints merged,
    /// side branches lumped, the base's inertia dropped; with the error-level problems of
    /// the links lumped into another one (their own mass properties, which the lumped body's
    /// check would no longer see: a non-physical link can hide inside a physical sum).
    fn build(&self, path: &[usize], source: &str) -> (RobotSpec, Vec<Problem>) {
        let urdf = self.urdf;
        let mut joints = Vec::new();
        let mut links = Vec::new();
        let mut hidden = Vec::new();
        // Mass properties and geometry of the current body (None: the fixed base) in its
        // frame, and the placement of the current chain link in that frame.
        let mut body: Option<(String, Vec<Piece>, Vec<Geometry>)> = None;
        let mut link_in_body = TwistPropagation::identity();
        let mut link = self.root();
        for step in 0..=path.len() {
            let next = path.get(step).copied();
            let (pieces, geometry) = self.subtree(link, &link_in_body, next);
            if let Some((_, body_pieces, body_geometry)) = body.as_mut() {
                body_pieces.extend(pieces);
                body_geometry.extend(geometry);
            }
            let Some(j) = next else { break };
            let joint = &urdf.joints[j];
            let origin = origin(&joint.origin);
            link = self.ends[j].1;
            let Some(kind) = joint_kind(&joint.joint_type) else {
                // fixed: the next link is welded to this body
                link_in_body = link_in_body.then(&origin);
                continue;
            };
            if let Some((name, pieces, geometry)) = body.take() {
                hidden.extend(self.lumped_problems(&pieces));
                links.push(LinkSpec { name, inertial: lumped(&pieces), geometry });
            }
            joints.push(JointSpec {
                name: joint.name.clone(),
                kind,
                placement: link_in_body.then(&origin),
                axis: Vec3::from_array(*joint.axis.xyz),
                limits: limits(joint),
            });
            body = Some((urdf.links[link].name.clone(), Vec::new(), Vec::new()));
            link_in_body = TwistPropagation::identity();
        }
        if let Some((name, pieces, geometry)) = body {
            hidden.extend(self.lumped_problems(&pieces));
            links.push(LinkSpec { name, inertial: lumped(&pieces), geometry });
        }
        let spec = RobotSpec {
            name: if urdf.name.is_empty() { source.to_string() } else { urdf.name.clone() },
            source: source.to_string(),
            base: urdf.links[self.root()].name.clone(),
            gravity: Vec3::new(0.0, 0.0, -STANDARD_GRAVITY),
            joints,
            links,
            dh: None,
        };
        (spec, hidden)
    }

    /// The error-level problems of each piece of a body made of several links (a body of
    /// one link is checked as a link of the spec).
    fn lumped_problems(&self, pieces: &[Piece]) -> Vec<Problem> {
        if pieces.len() < 2 {
            return Vec::new();
        }
        pieces
            .iter()
            .flat_map(|p| {
                let name = &self.urdf.links[p.link].name;
                check_inertial(name, p.mass, &p.com.to_array(), &p.inertia).into_iter().map(move |mut problem| {
                    problem.message =
                        format!("{} (a link lumped into the chain: {name} is held fixed to it)", problem.message);
                    problem
                })
            })
            .filter(|p| p.severity == Severity::Error)
            .collect()
    }

    /// The mass properties and the geometry of `link` and of every branch below it except
    /// the one through joint `skip` (the chain), in the body frame (`link_in_body` places
    /// `link` there). Joints of the branches are taken at q = 0.
    fn subtree(
        &self,
        link: usize,
        link_in_body: &TwistPropagation,
        skip: Option<usize>,
    ) -> (Vec<Piece>, Vec<Geometry>) {
        let (mut out, mut shapes) = (Vec::new(), Vec::new());
        let mut stack = vec![(link, link_in_body.clone())];
        while let Some((l, placement)) = stack.pop() {
            out.extend(piece(&self.urdf.links[l].inertial, &placement, l));
            shapes.extend(geometry::link_geometry(&self.urdf.links[l], &placement));
            for &j in &self.children[l] {
                if Some(j) != skip {
                    stack.push((self.ends[j].1, placement.then(&origin(&self.urdf.joints[j].origin))));
                }
            }
        }
        (out, shapes)
    }
}

/// A joint that moves (anything but `fixed`).
fn is_moving(joint: &urdf_rs::Joint) -> bool {
    joint.joint_type != JointType::Fixed
}

/// The denoc kind of a one-degree-of-freedom joint; `None` for `fixed` (and for the
/// unsupported kinds, which [`refuse_unsupported`] rejects first on the chain).
fn joint_kind(t: &JointType) -> Option<JointKind> {
    match t {
        JointType::Revolute | JointType::Continuous => Some(JointKind::Revolute),
        JointType::Prismatic => Some(JointKind::Prismatic),
        JointType::Fixed | JointType::Floating | JointType::Planar | JointType::Spherical => None,
    }
}

/// Refuse the joint types a serial chain of one-degree-of-freedom joints cannot hold.
fn refuse_unsupported(joint: &urdf_rs::Joint) -> std::result::Result<(), String> {
    let name = &joint.name;
    let what = match joint.joint_type {
        JointType::Floating => Some("floating (6 degrees of freedom)"),
        JointType::Planar => Some("planar (3 degrees of freedom)"),
        JointType::Spherical => Some("spherical (3 degrees of freedom)"),
        _ => None,
    };
    if let Some(what) = what {
        return Err(format!(
            "joint '{name}' is {what}: denoc models fixed-base arms of one-degree-of-freedom joints; \
             make it type=\"fixed\", or replace it by revolute/prismatic joints"
        ));
    }
    if let Some(m) = &joint.mimic {
        return Err(format!(
            "joint '{name}' mimics joint '{}': its motion is tied to another joint's, which a chain of \
             independent joints cannot express; make it type=\"fixed\" (and drop the <mimic> tag), or \
             drop the <mimic> tag to make it an independent joint",
            m.joint
        ));
    }
    Ok(())
}

/// The placement given by a URDF `<origin xyz rpy>`.
fn origin(pose: &urdf_rs::Pose) -> TwistPropagation {
    let [r, p, y] = *pose.rpy;
    TwistPropagation::new(Mat3::from_rpy(r, p, y), Vec3::from_array(*pose.xyz))
}

/// The limits of a revolute or prismatic joint (`None` for continuous joints and when
/// `lower` and `upper` are both 0, URDF's default, i.e. no range given).
fn limits(joint: &urdf_rs::Joint) -> Option<Limits> {
    let l = &joint.limit;
    match joint.joint_type {
        JointType::Revolute | JointType::Prismatic if !(l.lower == 0.0 && l.upper == 0.0) => {
            Some(Limits { lower: l.lower, upper: l.upper, velocity: l.velocity, effort: l.effort })
        }
        _ => None,
    }
}

/// One rigid contribution to a body: mass, mass centre and inertia about that mass centre,
/// all in the body's frame.
#[derive(Clone, Debug)]
struct Piece {
    /// The URDF link it is the inertial of.
    link: usize,
    mass: f64,
    com: Vec3,
    inertia: Sym3,
}

/// A URDF `<inertial>` of a link placed in the body frame by `link_in_body`; `None` for a
/// link without mass or inertia.
fn piece(inertial: &urdf_rs::Inertial, link_in_body: &TwistPropagation, link: usize) -> Option<Piece> {
    let t = &inertial.inertia;
    let inertia = Sym3::new(t.ixx, t.iyy, t.izz, t.ixy, t.ixz, t.iyz);
    if inertial.mass.value == 0.0 && inertia.max_abs() == 0.0 {
        return None;
    }
    let frame = origin(&inertial.origin);
    // inertia frame axes in the body frame: R_body = R_link · R_rpy
    let rotation = link_in_body.rotation.mul_mat(&frame.rotation);
    let inertia = if rotation == Mat3::identity() { inertia } else { inertia.rotated(&rotation) };
    Some(Piece { link, mass: inertial.mass.value, com: link_in_body.point_to_parent(&frame.translation), inertia })
}

/// The pieces as one body: m = Σ m_k, c = Σ m_k c_k / m,
/// I_C = Σ [I_k + m_k (|d_k|² 1 − d_k d_kᵀ)] with d_k = c_k − c (parallel-axis theorem).
/// A single piece is taken as it is (no rounding); a massless body keeps c = 0.
fn lumped(pieces: &[Piece]) -> Inertial {
    if let [one] = pieces {
        return Inertial { mass: one.mass, com: one.com.clone(), inertia: one.inertia.clone() };
    }
    // fold from +0.0: an empty f64 sum is −0.0, which would print as "mass -0"
    let mass = pieces.iter().fold(0.0, |a, p| a + p.mass);
    let mut first_moment = Vec3::zero();
    for p in pieces {
        first_moment += &p.com.scale(&p.mass);
    }
    let com = if mass > 0.0 { first_moment.scale(&(1.0 / mass)) } else { Vec3::zero() };
    let mut inertia = Sym3::zero();
    for p in pieces {
        inertia += &p.inertia.add_point_mass(&p.mass, &(&p.com - &com));
    }
    Inertial { mass, com, inertia }
}

/// Names quoted and comma separated, for messages: at most [`NAMES`] of them, each cut to
/// [`QUOTE`] characters, the rest counted.
fn names<'a>(mut it: impl Iterator<Item = &'a String>) -> String {
    let mut out = it.by_ref().take(NAMES).map(|n| quote(n)).collect::<Vec<_>>().join(", ");
    let rest = it.count();
    if rest > 0 {
        let _ = write!(out, " and {rest} more");
    }
    out
}

/// `names` quoted and comma separated, at most ten of them, the rest counted ("and N
/// more"): how [`Error::BranchingTree`] lists its tips.
///
/// ```
/// let tips: Vec<String> = (1..=12).map(|k| format!("finger{k}")).collect();
/// let list = denoc::model::urdf::name_list(&tips);
/// assert!(list.starts_with("'finger1', 'finger2'") && list.ends_with("'finger10' and 2 more"));
/// ```
pub fn name_list(names_: &[String]) -> String {
    names(names_.iter())
}

/// A name from the file in quotes, cut to [`QUOTE`] characters.
fn quote(name: &str) -> String {
    format!("'{}'", truncated(name, QUOTE))
}

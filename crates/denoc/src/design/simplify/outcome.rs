//! The result of [`super::simplify`]: a [`SimplifyReport`] whose [`Outcome`] is a verified
//! [`Redesign`] or the [`Reason`]s and [`Alternative`]s of an infeasible target, and its JSON.

use super::alternatives::Alternative;
use super::reasons::{joined, Reason};
use super::request::{Lump, SimplifyTarget};
use super::verify::Verification;
use crate::design::serialize::{one_based, optional_rows, sym3, vec3};
use crate::design::{Envelope, EnvelopeSource, Material, Part, Price};
use crate::model::urdf;
use crate::spatial::{Sym3, Vec3};
use crate::{Error, Result, Robot};
use nalgebra::DMatrix;
use serde::{Serialize, Serializer};
use std::fmt;

/// Which freedoms produced the design.
/// Serialized as `"gain_only"` or `"free"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignMode {
    /// Material only added, as counter-masses within the reach bound.
    GainOnly,
    /// Mass, mass centres and inertias moved within the link rules (nearest realizable change).
    Free,
}

impl fmt::Display for DesignMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DesignMode::GainOnly => "counter-masses only (material added, none removed)",
            DesignMode::Free => "free (mass centres and inertias moved, nearest change)",
        })
    }
}

pub use crate::linalg::Udu;

/// What changed on one link.
/// Serialized as `{link (1-based), name, mass_before, mass_after, com_before, com_after,
/// inertia_before, inertia_after, parts}`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkChange {
    /// 0-based link index.
    pub link: usize,
    /// Link name.
    pub name: String,
    /// Mass before and after (kg).
    pub mass: [f64; 2],
    /// Mass centre before and after (m, compiled link frame: origin on joint axis, z along it).
    pub com: [Vec3; 2],
    /// Inertia about the mass centre before and after (kg·m², compiled link frame).
    pub inertia: [Sym3; 2],
    /// The parts that build the added material (gain-only designs; empty when nothing was
    /// added or material was also moved).
    pub parts: Vec<Part>,
}

impl Serialize for LinkChange {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Shown<'a> {
            #[serde(serialize_with = "one_based")]
            link: usize,
            name: &'a str,
            mass_before: f64,
            mass_after: f64,
            #[serde(serialize_with = "vec3")]
            com_before: &'a Vec3,
            #[serde(serialize_with = "vec3")]
            com_after: &'a Vec3,
            #[serde(serialize_with = "sym3")]
            inertia_before: &'a Sym3,
            #[serde(serialize_with = "sym3")]
            inertia_after: &'a Sym3,
            parts: &'a [Part],
        }
        Shown {
            link: self.link,
            name: &self.name,
            mass_before: self.mass[0],
            mass_after: self.mass[1],
            com_before: &self.com[0],
            com_after: &self.com[1],
            inertia_before: &self.inertia[0],
            inertia_after: &self.inertia[1],
            parts: &self.parts,
        }
        .serialize(s)
    }
}

/// A design that met the target and passed its verification.
#[derive(Clone, Debug)]
pub struct Redesign {
    /// The freedoms that produced it.
    pub mode: DesignMode,
    /// The redesigned arm, every joint, under its own name (`NAME-constant`).
    pub robot: Robot,
    /// The arm the target holds on: the redesigned lumped arm for a lump, else `robot`.
    pub target_robot: Robot,
    /// The GIM of `target_robot`: its constant coefficients (the mean over the joint space).
    pub gim: DMatrix<f64>,
    /// `U D Uᵀ` factors of `gim` (none when it is not positive definite).
    pub factors: Option<Udu>,
    /// The verification it passed.
    pub verification: Verification,
    /// Per-link changes (every link of the full arm, changed or not).
    pub changes: Vec<LinkChange>,
    /// Total added mass (kg; negative if mass was removed in the free mode).
    pub added_mass: f64,
    /// Per joint of the target arm, the inertia its motor sees: the GIM diagonal, before (mean
    /// over the joint space) and after.
    pub motor_inertia: Vec<[f64; 2]>,
    /// Each link's envelope (links of the target arm), compiled link frames.
    pub envelopes: Vec<Envelope>,
    /// The counterweights' material.
    pub material: Material,
    /// What the design costs the motors, against the original arm (full arms; the
    /// verification's samples and seed).
    pub price: Price,
}

impl Redesign {
    /// Every part, link by link (the bill of materials).
    ///
    /// ```
    /// use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let design = simplify(&robot, &SimplifyRequest::new(SimplifyTarget::CONSTANT)).unwrap().design().unwrap().clone();
    /// let mass: f64 = design.parts().map(|p| p.mass).sum();
    /// assert!((mass - design.added_mass).abs() < 1e-9 * design.added_mass);
    /// ```
    pub fn parts(&self) -> impl Iterator<Item = &Part> {
        self.changes.iter().flat_map(|c| c.parts.iter())
    }
    /// The redesigned arm as URDF: the original links with every part fixed to its link as a
    /// child link (`LINK_counterweight_N`, visual and collision geometry, its own inertial),
    /// so that a URDF viewer shows the parts and a reader that lumps fixed links gets the
    /// designed dynamics; without parts (free mode, nothing added), [`urdf::to_string`] of
    /// [`Redesign::robot`]. `original` is the arm given to [`super::simplify`].
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] when `original` is not the arm of the design (another
    /// number of joints).
    ///
    /// ```
    /// use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// use denoc::model::urdf;
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let design = simplify(&robot, &SimplifyRequest::new(SimplifyTarget::CONSTANT)).unwrap().design().unwrap().clone();
    /// let text = design.to_urdf(&robot).unwrap();
    /// assert!(text.contains("link2_counterweight_1") && text.contains("<box size="));
    /// let back = denoc::Robot::new(urdf::parse_str(&text, "planar-2r-constant.urdf", None).unwrap()).unwrap();
    /// let (a, b) = (&back.links()[1].inertial, &design.robot.links()[1].inertial);
    /// assert!((a.mass - b.mass).abs() < 1e-12 * b.mass && (&a.com - &b.com).norm() < 1e-12);
    /// ```
    pub fn to_urdf(&self, original: &Robot) -> Result<String> {
        if original.dof() != self.robot.dof() {
            return Err(Error::DimensionMismatch {
                what: "joints of the original arm of the design".into(),
                expected: self.robot.dof(),
                found: original.dof(),
            });
        }
        if self.mode == DesignMode::Free || self.parts().next().is_none() {
            return Ok(urdf::to_string(&self.robot));
        }
        let mut spec = original.to_spec();
        spec.name = self.robot.name().to_string();
        let base = Robot::new(spec)?;
        let mut attachments = Vec::new();
        for c in &self.changes {
            for (i, p) in c.parts.iter().enumerate() {
                attachments.push(p.attachment(format!("{}_counterweight_{}", c.name, i + 1)));
            }
        }
        Ok(urdf::to_string_with(&base, &attachments))
    }
}

/// Whether the target was met, with what belongs to each case.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// A design meeting the target was found and verified.
    Feasible {
        /// The design.
        design: Box<Redesign>,
    },
    /// No design meeting the target was found.
    Infeasible {
        /// Why, most specific first.
        reasons: Vec<Reason>,
        /// What is achievable instead.
        alternatives: Vec<Alternative>,
        /// Links the solver reports forced degenerate, 0-based (last run that counts).
        forced_degenerate: Vec<usize>,
    },
}

/// The result of [`super::simplify`]: what was asked, what was found out on the way, and
/// the [`Outcome`].
#[derive(Clone, Debug)]
pub struct SimplifyReport {
    /// The name of the arm as given.
    pub model: String,
    /// The target asked.
    pub target: SimplifyTarget,
    /// The targeted joints, 0-based (of the lumped arm for a lump).
    pub joints: Vec<usize>,
    /// The targeted elements (row ≥ column, 0-based) of an element target; empty otherwise.
    pub elements: Vec<(usize, usize)>,
    /// The lump asked, if any.
    pub lump: Option<Lump>,
    /// The GIM variation accepted (relative), `None` for an exactly constant target.
    pub tolerance: Option<f64>,
    /// Pairs (i, j), i < j, 0-based, of targeted revolute joints with parallel axes at every
    /// configuration.
    pub parallel_axes: Vec<(usize, usize)>,
    /// The solver's account of each run, for people.
    pub solver_log: Vec<String>,
    /// Where each link's envelope came from when the request asked for the links' geometry
    /// ([`SimplifyRequest::envelope_geometry`](super::SimplifyRequest::envelope_geometry),
    /// links of the arm the target is posed on, with the warnings of meshes not read);
    /// empty otherwise.
    pub envelope_sources: Vec<EnvelopeSource>,
    /// Feasible (the design) or infeasible (reasons and alternatives).
    pub outcome: Outcome,
}

impl SimplifyReport {
    /// A design meeting the target was found and verified.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// # let robot = denoc::model::bundled("planar-2r").unwrap();
    /// # let run = |t| simplify(&robot, &SimplifyRequest::new(t)).unwrap();
    /// assert!(run(SimplifyTarget::CONSTANT).is_feasible());
    /// assert!(!run(SimplifyTarget::DECOUPLED).is_feasible());
    /// ```
    pub fn is_feasible(&self) -> bool {
        matches!(self.outcome, Outcome::Feasible { .. })
    }
    /// The design, when feasible.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// # let robot = denoc::model::bundled("planar-2r").unwrap();
    /// # let run = |t| simplify(&robot, &SimplifyRequest::new(t)).unwrap();
    /// let design = run(SimplifyTarget::CONSTANT).design().unwrap().clone();
    /// assert!(design.verification.passed && design.added_mass > 0.0);
    /// ```
    pub fn design(&self) -> Option<&Redesign> {
        match &self.outcome {
            Outcome::Feasible { design } => Some(design),
            Outcome::Infeasible { .. } => None,
        }
    }
    /// The redesigned arm (every joint), when feasible.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// # let robot = denoc::model::bundled("planar-2r").unwrap();
    /// # let run = |t| simplify(&robot, &SimplifyRequest::new(t)).unwrap();
    /// assert_eq!(run(SimplifyTarget::CONSTANT).robot().unwrap().name(), "planar-2r-constant");
    /// ```
    pub fn robot(&self) -> Option<&Robot> {
        self.design().map(|d| &d.robot)
    }
    /// Why the target is infeasible (empty when feasible).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// # let robot = denoc::model::bundled("planar-2r").unwrap();
    /// # let run = |t| simplify(&robot, &SimplifyRequest::new(t)).unwrap();
    /// use denoc::design::Reason;
    /// let r = run(SimplifyTarget::DECOUPLED);
    /// assert_eq!(r.reasons()[0], Reason::ParallelAxes { joints: (0, 1), links: (1, 1) });
    /// ```
    pub fn reasons(&self) -> &[Reason] {
        match &self.outcome {
            Outcome::Infeasible { reasons, .. } => reasons,
            Outcome::Feasible { .. } => &[],
        }
    }
    /// The reasons as one text (`; `-separated), when infeasible.
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// # let robot = denoc::model::bundled("planar-2r").unwrap();
    /// # let run = |t| simplify(&robot, &SimplifyRequest::new(t)).unwrap();
    /// let text = run(SimplifyTarget::DECOUPLED).reason().unwrap();
    /// assert!(text.starts_with("joints 1 and 2 have parallel axes"));
    /// assert_eq!(run(SimplifyTarget::CONSTANT).reason(), None);
    /// ```
    pub fn reason(&self) -> Option<String> {
        (!self.is_feasible()).then(|| joined(self.reasons()))
    }
    /// What is achievable instead (empty when feasible).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// # let robot = denoc::model::bundled("planar-2r").unwrap();
    /// # let run = |t| simplify(&robot, &SimplifyRequest::new(t)).unwrap();
    /// let r = run(SimplifyTarget::DECOUPLED);
    /// assert_eq!(r.alternatives()[0].coordinates(), ["φ2 = θ1 + θ2"]);
    /// ```
    pub fn alternatives(&self) -> &[Alternative] {
        match &self.outcome {
            Outcome::Infeasible { alternatives, .. } => alternatives,
            Outcome::Feasible { .. } => &[],
        }
    }
    /// Links forced degenerate, 0-based (empty when feasible).
    /// ```
    /// # use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// # let robot = denoc::model::bundled("planar-2r").unwrap();
    /// # let run = |t| simplify(&robot, &SimplifyRequest::new(t)).unwrap();
    /// // decoupling the planar 2R would leave link 2 without mass
    /// assert_eq!(run(SimplifyTarget::DECOUPLED).forced_degenerate(), [1]);
    /// ```
    pub fn forced_degenerate(&self) -> &[usize] {
        match &self.outcome {
            Outcome::Infeasible { forced_degenerate, .. } => forced_degenerate,
            Outcome::Feasible { .. } => &[],
        }
    }

    /// The JSON object of `denoc simplify --json` (keys in docs/design.md): every key
    /// present in both outcomes, null or empty where the outcome has no such thing; indices
    /// 1-based.
    ///
    /// # Errors
    /// [`Error::Output`] if serialization fails (not expected: every key is a string).
    ///
    /// ```
    /// use denoc::design::{simplify, SimplifyRequest, SimplifyTarget};
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let report = simplify(&robot, &SimplifyRequest::new(SimplifyTarget::DECOUPLED)).unwrap();
    /// let j = report.to_json().unwrap();
    /// assert_eq!(j["feasible"], false);
    /// assert_eq!(j["parallel_axes"], serde_json::json!([[1, 2]]));
    /// assert_eq!(j["alternatives"][0]["coordinates"][0], "φ2 = θ1 + θ2");
    /// assert!(j["tolerance"].is_null()); // exactly constant asked
    /// ```
    pub fn to_json(&self) -> Result<serde_json::Value> {
        serde_json::to_value(self)
            .map_err(|e| Error::Output { what: "the simplify report as JSON".into(), reason: e.to_string() })
    }
}

impl Serialize for SimplifyReport {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct MotorInertia {
            before_mean: f64,
            after: f64,
        }
        #[derive(Serialize)]
        struct ShownEnvelope<'a> {
            #[serde(serialize_with = "one_based")]
            link: usize,
            #[serde(flatten)]
            envelope: &'a Envelope,
        }
        #[derive(Serialize)]
        struct Shown<'a> {
            target: SimplifyTarget,
            feasible: bool,
            reason: Option<String>,
            reasons: &'a [Reason],
            alternatives: &'a [Alternative],
            #[serde(serialize_with = "optional_rows")]
            gim: Option<DMatrix<f64>>,
            max_variation: Option<f64>,
            changes: &'a [LinkChange],
            parts: Vec<&'a Part>,
            envelopes: Vec<ShownEnvelope<'a>>,
            envelope_sources: &'a [EnvelopeSource],
            frame: &'static str,
            material: Option<Material>,
            price: Option<&'a Price>,
            model: &'a str,
            #[serde(serialize_with = "one_based")]
            joints: Vec<usize>,
            #[serde(serialize_with = "one_based")]
            elements: Vec<(usize, usize)>,
            lump: Option<&'a Lump>,
            tolerance: Option<f64>,
            mode: Option<DesignMode>,
            factors: Option<&'a Udu>,
            added_mass: Option<f64>,
            motor_inertia: Vec<MotorInertia>,
            verification: Option<&'a Verification>,
            #[serde(serialize_with = "one_based")]
            parallel_axes: Vec<(usize, usize)>,
            #[serde(serialize_with = "one_based")]
            forced_degenerate: Vec<usize>,
        }
        let d = self.design();
        Shown {
            target: self.target,
            feasible: self.is_feasible(),
            reason: self.reason(),
            reasons: self.reasons(),
            alternatives: self.alternatives(),
            gim: d.map(|d| d.gim.clone()),
            max_variation: d.map(|d| d.verification.max_variation),
            changes: d.map_or(&[], |d| &d.changes),
            parts: d.map_or(vec![], |d| d.parts().collect()),
            envelopes: d.map_or(vec![], |d| {
                d.envelopes.iter().enumerate().map(|(k, e)| ShownEnvelope { link: k, envelope: e }).collect()
            }),
            envelope_sources: &self.envelope_sources,
            frame: "compiled link frames (origin on the joint axis, z along it; denoc info)",
            material: d.map(|d| d.material),
            price: d.map(|d| &d.price),
            model: &self.model,
            joints: self.joints.clone(),
            elements: self.elements.clone(),
            lump: self.lump.as_ref(),
            tolerance: self.tolerance,
            mode: d.map(|d| d.mode),
            factors: d.and_then(|d| d.factors.as_ref()),
            added_mass: d.map(|d| d.added_mass),
            motor_inertia: d
                .map_or(&[][..], |d| &d.motor_inertia)
                .iter()
                .map(|m| MotorInertia { before_mean: m[0], after: m[1] })
                .collect(),
            verification: d.map(|d| &d.verification),
            parallel_axes: self.parallel_axes.clone(),
            forced_degenerate: self.forced_degenerate().to_vec(),
        }
        .serialize(s)
    }
}

/// The redesigned arm under its own name (`NAME-constant`, `NAME-decoupled+balanced`), so
/// reports and files written from it do not pass for the original.
pub(super) fn renamed(robot: Robot, target: SimplifyTarget) -> Result<Robot> {
    let mut spec = robot.to_spec();
    spec.name = format!("{}-{}", spec.name, target.to_string().replace('+', "-"));
    Robot::new(spec)
}

/// The change table; `parts[k]` are link k's parts (links past the list: none).
pub(super) fn link_changes(before: &Robot, after: &Robot, parts: &[Vec<Part>]) -> Vec<LinkChange> {
    (0..before.dof())
        .map(|k| {
            let (b, a) = (&before.links()[k].inertial, &after.links()[k].inertial);
            LinkChange {
                link: k,
                name: before.links()[k].name.clone(),
                mass: [b.mass, a.mass],
                com: [b.com.clone(), a.com.clone()],
                inertia: [b.inertia.clone(), a.inertia.clone()],
                parts: parts.get(k).cloned().unwrap_or_default(),
            }
        })
        .collect()
}

//! Why a target is infeasible (module documentation of [`super`], step 5): the facts, as
//! [`Reason`]s, each with its sentence.

use super::super::Constraint;
use super::request::{GimTarget, SimplifyRequest, SimplifyTarget};
use crate::design::serialize::one_based;
use crate::dynamics::{self, Workspace};
use crate::spatial::JointKind;
use crate::{Result, Robot};

use crate::model::sampling::{ConfigurationSampler, JointSpace};
use serde::Serialize;
use std::fmt;

/// A link named in a reason: 0-based index (serialized 1-based) and name.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct NamedLink {
    /// 0-based link.
    #[serde(serialize_with = "one_based")]
    pub link: usize,
    /// Its name.
    pub name: String,
}

/// One reason why a target could not be met. Indices are 0-based (serialized 1-based, with
/// the variant as `kind`); [`fmt::Display`] gives the sentence, 1-based.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reason {
    /// Revolute joints i < j with parallel axes at every configuration: the element (j, i)
    /// is never identically zero, its mean being the composite inertia of links j..n about
    /// axis j (`decoupled` targets).
    ParallelAxes {
        /// (i, j), i < j.
        #[serde(serialize_with = "one_based")]
        joints: (usize, usize),
        /// The links of that composite inertia, first and last (j, n − 1).
        #[serde(serialize_with = "one_based")]
        links: (usize, usize),
    },
    /// A prismatic joint whose axis is not always perpendicular to gravity carries the weight
    /// of the links beyond it (`balanced` targets).
    UnbalanceablePrismatic {
        /// The joint.
        #[serde(serialize_with = "one_based")]
        joint: usize,
        /// The links it carries, first and last.
        #[serde(serialize_with = "one_based")]
        links: (usize, usize),
    },
    /// Meeting the target would make these links degenerate (mass on a line or a plane, or no
    /// mass).
    ForcedDegenerate {
        /// The target.
        target: SimplifyTarget,
        /// The links.
        links: Vec<NamedLink>,
    },
    /// These links block the target within the allowed changes and bounds.
    Blocked {
        /// The target.
        target: SimplifyTarget,
        /// The links.
        links: Vec<NamedLink>,
    },
    /// No realizable design was found, and no link stands out.
    NotFound {
        /// The target.
        target: SimplifyTarget,
    },
    /// Bounds of the request hold the blocking links.
    HeldByBounds {
        /// The envelopes of the added material hold them.
        envelope: bool,
        /// The largest added mass holds them.
        max_added_mass: bool,
    },
    /// The envelopes are too small: the target needs material outside them, or the parts
    /// that build it stick out.
    EnvelopesTooSmall {
        /// The links whose envelopes hold the design (0-based, named).
        links: Vec<NamedLink>,
        /// The smallest factor on every envelope's cross-section (capsule radius; box and
        /// cylinder about their centres) that makes the target feasible, to 5 %; `None` when
        /// none up to [`super::MAX_ENVELOPE_GROWTH`] does.
        growth: Option<f64>,
    },
    /// The targeted elements that still vary at the nearest realizable design (row ≥ column).
    StillVarying {
        /// The elements, largest variation first.
        #[serde(serialize_with = "one_based")]
        elements: Vec<(usize, usize)>,
    },
}

/// `link 3` or `links 3..6` (1-based, inclusive).
pub(super) fn span(what: &str, first: usize, last: usize) -> String {
    if first == last {
        format!("{what} {first}")
    } else {
        format!("{what}s {first}..{last}")
    }
}

fn names(links: &[NamedLink]) -> String {
    links.iter().map(|l| format!("link {} ('{}')", l.link + 1, l.name)).collect::<Vec<_>>().join(", ")
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Reason::ParallelAxes { joints: (i, j), links: (first, last) } => write!(
                f,
                "joints {} and {} have parallel axes at every configuration, so element ({}, {}) can never be \
                 identically zero: its mean over the configurations is the composite inertia of {} about axis {}, \
                 positive for any non-degenerate arm",
                i + 1,
                j + 1,
                j + 1,
                i + 1,
                span("link", first + 1, last + 1),
                j + 1
            ),
            Reason::UnbalanceablePrismatic { joint, links: (first, last) } => write!(
                f,
                "joint {} is prismatic and its axis is not always perpendicular to gravity: its gravity force is \
                 the weight of {} along the axis, zero only if they are massless",
                joint + 1,
                span("link", first + 1, last + 1)
            ),
            Reason::ForcedDegenerate { target, links } => write!(
                f,
                "a {target} design would force {} to be degenerate (mass on a line or a plane, or no mass)",
                names(links)
            ),
            Reason::Blocked { target, links } => write!(
                f,
                "the {target} target could not be met with {} physically realizable within the allowed changes \
                 and bounds",
                names(links)
            ),
            Reason::NotFound { target } => write!(
                f,
                "no physically realizable mass distribution meeting the {target} target was found within the \
                 allowed changes and bounds"
            ),
            Reason::HeldByBounds { envelope, max_added_mass } => {
                let mut hints = Vec::new();
                if *envelope {
                    hints.push(
                        "the envelopes of the added material hold the blocking links: larger envelopes may do"
                            .to_string(),
                    );
                }
                if *max_added_mass {
                    hints.push("the largest added mass holds the blocking links".to_string());
                }
                f.write_str(&hints.join("; "))
            }
            Reason::EnvelopesTooSmall { links, growth } => {
                write!(f, "the envelopes of {} are too small for the material the target needs", names(links))?;
                match growth {
                    Some(g) => write!(
                        f,
                        "; growing every envelope's cross-section {g:.2}x (--envelope-radius, or --envelope per link) \
                         makes it feasible"
                    ),
                    None => write!(f, "; no growth up to {}x makes it feasible", super::MAX_ENVELOPE_GROWTH),
                }
            }
            Reason::StillVarying { elements } => {
                let list: Vec<String> = elements.iter().map(|(r, c)| format!("i{}{}", r + 1, c + 1)).collect();
                write!(f, "the elements that stay varying at the nearest realizable design: {}", list.join(", "))
            }
        }
    }
}

/// What the solver found in the way: links forced degenerate, links that block the target,
/// and the constraints holding the latter.
pub(super) struct Blocked<'a> {
    pub(super) degenerate: &'a [usize],
    pub(super) blocking: &'a [usize],
    pub(super) holding: &'a [Constraint],
    /// The links whose envelopes hold the gain-only design, and the growth that frees it
    /// (when the envelopes hold it).
    pub(super) envelopes: Option<(Vec<usize>, Option<f64>)>,
}

/// The reasons of an infeasible target, most specific first: parallel axes (decoupled),
/// unbalanceable prismatic joints, links forced degenerate, else the blocking links, else
/// "not found"; then the bounds that hold the blocking links, if any.
pub(super) fn reasons(
    robot: &Robot,
    request: &SimplifyRequest,
    parallel: &[(usize, usize)],
    blocked: &Blocked,
    unbalanceable: &[usize],
) -> Vec<Reason> {
    let target = request.target;
    let last = robot.dof() - 1;
    let named = |ks: &[usize]| -> Vec<NamedLink> {
        ks.iter().map(|&k| NamedLink { link: k, name: robot.links()[k].name.clone() }).collect()
    };
    let mut out = Vec::new();
    if target.gim == GimTarget::Decoupled {
        out.extend(parallel.iter().map(|&(i, j)| Reason::ParallelAxes { joints: (i, j), links: (j, last) }));
    }
    out.extend(unbalanceable.iter().map(|&i| Reason::UnbalanceablePrismatic { joint: i, links: (i, last) }));
    if !blocked.degenerate.is_empty() {
        out.push(Reason::ForcedDegenerate { target, links: named(blocked.degenerate) });
    } else if !blocked.blocking.is_empty() && out.is_empty() {
        out.push(Reason::Blocked { target, links: named(blocked.blocking) });
    }
    if out.is_empty() {
        out.push(Reason::NotFound { target });
    }
    // which bound holds the blocking links, when one of the user's (or the default envelopes) does
    if blocked.degenerate.is_empty() && !blocked.blocking.is_empty() {
        let held = |c: Constraint| blocked.holding.contains(&c);
        let envelope = held(Constraint::Envelope) && blocked.envelopes.is_none();
        let max_added_mass = held(Constraint::MaxAddedMass);
        if envelope || max_added_mass {
            out.push(Reason::HeldByBounds { envelope, max_added_mass });
        }
    }
    if let Some((links, growth)) = &blocked.envelopes {
        out.push(Reason::EnvelopesTooSmall { links: named(links), growth: *growth });
    }
    out
}

/// The reasons as one text, `; `-separated.
pub(super) fn joined(reasons: &[Reason]) -> String {
    reasons.iter().map(Reason::to_string).collect::<Vec<_>>().join("; ")
}

/// Targeted prismatic joints whose axis is not perpendicular to gravity at some sampled
/// configuration: their gravity force is the weight of the links beyond along the axis.
pub(super) fn unbalanceable_prismatic(work: &Robot, joints: &[usize], request: &SimplifyRequest) -> Result<Vec<usize>> {
    if !request.target.balanced {
        return Ok(Vec::new());
    }
    let g = work.gravity().clone();
    let gn = g.norm();
    if gn == 0.0 {
        return Ok(Vec::new());
    }
    let mut sampler = ConfigurationSampler::new(work, JointSpace::FullTurn, request.seed ^ 0x9f15);
    let mut ws = Workspace::new(work);
    let mut out = Vec::new();
    for _ in 0..5 {
        let q = sampler.next().unwrap_or_default();
        let frames = dynamics::forward_kinematics(work, &mut ws, &q)?;
        for &i in joints {
            if work.joints()[i].kind == JointKind::Prismatic
                && frames[i].rotation.col(2).dot(&g).abs() > 1e-9 * gn
                && !out.contains(&i)
            {
                out.push(i);
            }
        }
    }
    out.sort_unstable();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reasons_read_one_based_and_serialize_their_facts() {
        let r = Reason::ParallelAxes { joints: (1, 2), links: (2, 2) };
        assert!(r.to_string().starts_with("joints 2 and 3 have parallel axes"), "{r}");
        assert!(r.to_string().contains("composite inertia of link 3 about axis 3"), "{r}");
        let j = serde_json::to_value(&r).unwrap();
        assert_eq!(j, serde_json::json!({"kind": "parallel_axes", "joints": [2, 3], "links": [3, 3]}));
        let held = Reason::HeldByBounds { envelope: true, max_added_mass: false };
        assert!(held.to_string().contains("envelopes"), "{held}");
        assert!(!held.to_string().contains("--"), "no command-line flag in the library: {held}");
        let varying = Reason::StillVarying { elements: vec![(0, 0), (3, 0)] };
        assert!(varying.to_string().ends_with("design: i11, i41"), "{varying}");
    }
}

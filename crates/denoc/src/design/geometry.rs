//! Envelopes made from the links' own geometry (`denoc simplify --envelope geometry`,
//! [`super::SimplifyRequest::envelope_geometry`]).
//!
//! # The rule
//!
//! Every collision element of a link — or visual element, for a URDF link without collision
//! elements ([`crate::model::geometry`]), in the compiled link frame, with those of the links
//! welded or lumped onto it — gives a candidate region:
//!
//! * a **box** → that box, turned with its `<origin>` (axis-aligned when turned by multiples
//!   of 90°, [`Envelope::oriented_box`]);
//! * a **cylinder** → that cylinder ([`Envelope::Cylinder`]);
//! * a **sphere** → a capsule with equal ends; a **capsule** → that capsule;
//! * a **mesh** → the box of its vertices (scaled, in the mesh frame, turned with the
//!   element's `<origin>`) when its file is found and read ([`crate::model::mesh`]: STL or
//!   OBJ, relative, `file://` and `package://` names); otherwise the link's default capsule
//!   stands for it, with a warning naming the link and the file.
//!
//! The link's envelope is the candidate of **largest volume**: the design keeps a link's
//! added material in *one* convex region (its inscribed ellipsoid is one half-space of the
//! design solver, [`super::envelope`]), so a link made of several solids gets the largest of
//! them, not their union. Elements without volume (a side or radius of 0 or less), with
//! numbers that are not finite or with an origin that is not a rotation are skipped. A link
//! without a usable element gets the **default capsule** around its segment
//! ([`Envelope::defaults`] with the request's `envelope_radius`, or
//! [`super::DEFAULT_ENVELOPE_RADIUS`]), and the report says so ([`EnvelopeSource`]).
//! Envelopes given per link replace the geometry's.
//!
//! A model without any geometry (TOML, DH, or a URDF without collision and visual elements)
//! is refused. Mesh files are read each time the envelopes are formed (at most
//! [`crate::model::mesh::MAX_MESH_BYTES`] each).

use super::serialize::one_based;
use super::{Envelope, DEFAULT_ENVELOPE_RADIUS};
use crate::model::{mesh, Geometry, Shape};
use crate::spatial::{TwistPropagation, Vec3};
use crate::{Error, Result, Robot};
use serde::Serialize;

/// Where one link's envelope came from under `--envelope geometry`.
/// Serialized as `{link (1-based), from, warnings}`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnvelopeSource {
    /// The link, 0-based.
    #[serde(serialize_with = "one_based")]
    pub link: usize,
    /// What the envelope was made from, for people: `the collision box of 'forearm'`, `the
    /// bounding box of the collision mesh 'meshes/l2.stl' of 'l2'`, `the default capsule: the
    /// link has no collision or visual geometry`, ….
    pub from: String,
    /// The link's meshes that could not be read, each with the reason (a warning each).
    pub warnings: Vec<String>,
}

/// Every link's envelope from its geometry, and where each came from.
#[derive(Clone, Debug, PartialEq)]
pub struct GeometryEnvelopes {
    /// One per link, compiled link frames.
    pub envelopes: Vec<Envelope>,
    /// One per link.
    pub sources: Vec<EnvelopeSource>,
}

/// Every link's envelope from its geometry (module documentation); links without usable
/// geometry get the default capsule of radius `relative · L` ([`Envelope::defaults`]).
///
/// # Errors
/// [`Error::InvalidOption`] (`what` = `"envelope source"`) naming the model when no link has
/// any collision or visual geometry.
///
/// ```
/// use denoc::design::{geometry_envelopes, Envelope, DEFAULT_ENVELOPE_RADIUS};
/// let ur5 = denoc::model::bundled("ur5").unwrap();
/// let g = geometry_envelopes(&ur5, DEFAULT_ENVELOPE_RADIUS).unwrap();
/// // the bundled UR5's collision meshes are not shipped: every link falls back to its
/// // default capsule, with a warning naming the mesh
/// assert_eq!(g.envelopes, Envelope::defaults(&ur5, DEFAULT_ENVELOPE_RADIUS));
/// assert!(g.sources[1].warnings[0].contains("upperarm.stl"));
/// // a DH model has no geometry at all
/// let puma = denoc::model::bundled("puma560").unwrap();
/// assert!(geometry_envelopes(&puma, DEFAULT_ENVELOPE_RADIUS).unwrap_err().to_string().contains("no collision or visual geometry"));
/// ```
pub fn geometry_envelopes(robot: &Robot, relative: f64) -> Result<GeometryEnvelopes> {
    if robot.links().iter().all(|l| l.geometry.is_empty()) {
        return Err(Error::InvalidOption {
            what: "envelope source".into(),
            value: "geometry".into(),
            reason: format!(
                "model '{}' ({}) has no collision or visual geometry (TOML and DH models have none): give the \
                 envelopes per link, or leave the default ones",
                crate::text::truncated(robot.name(), 80),
                crate::text::truncated(robot.source(), 200)
            ),
        });
    }
    let defaults = Envelope::defaults(robot, relative);
    let (mut envelopes, mut sources) = (Vec::new(), Vec::new());
    for (k, (link, default)) in robot.links().iter().zip(defaults).enumerate() {
        let (envelope, from, warnings) = link_envelope(&link.geometry, robot.source(), default);
        let name = crate::text::truncated(&link.name, 80);
        let warnings = warnings.into_iter().map(|w| format!("link {} ('{name}'): {w}", k + 1)).collect();
        envelopes.push(envelope);
        sources.push(EnvelopeSource { link: k, from, warnings });
    }
    Ok(GeometryEnvelopes { envelopes, sources })
}

/// The envelopes of [`geometry_envelopes`] for a request that asks for them (`None`
/// otherwise, or for a model without geometry, which [`sources`] refuses first).
pub(super) fn requested(work: &Robot, request: &super::SimplifyRequest) -> Option<Vec<Envelope>> {
    let relative = request.envelope_radius.unwrap_or(DEFAULT_ENVELOPE_RADIUS);
    request.envelope_geometry.then(|| geometry_envelopes(work, relative).ok()).flatten().map(|g| g.envelopes)
}

/// Where each envelope of a request that asks for the geometry comes from (empty when it
/// does not), links with an envelope given marked so.
///
/// # Errors
/// As [`geometry_envelopes`].
pub(super) fn sources(work: &Robot, request: &super::SimplifyRequest) -> Result<Vec<EnvelopeSource>> {
    if !request.envelope_geometry {
        return Ok(Vec::new());
    }
    let relative = request.envelope_radius.unwrap_or(DEFAULT_ENVELOPE_RADIUS);
    let mut sources = geometry_envelopes(work, relative)?.sources;
    for (k, _) in &request.envelopes {
        if let Some(s) = sources.get_mut(*k) {
            s.from = "given for the link (in place of its geometry)".into();
        }
    }
    Ok(sources)
}

/// One link's envelope from its elements: the largest candidate, or `default`; what it was
/// made from; the warnings of meshes not read.
fn link_envelope(geometry: &[Geometry], source: &str, default: Envelope) -> (Envelope, String, Vec<String>) {
    let mut warnings = Vec::new();
    let mut best: Option<(Envelope, String, f64)> = None;
    let mut offer = |e: Envelope, from: String| {
        let v = e.volume();
        if v > 0.0 && v.is_finite() && best.as_ref().is_none_or(|b| v > b.2) {
            best = Some((e, from, v));
        }
    };
    for g in geometry.iter().filter(|g| g.is_valid()) {
        match candidate(g, source) {
            Ok(Some((e, from))) => offer(e, from),
            Ok(None) => {}
            Err(why) => {
                warnings.push(format!("{} {} of '{}' not read ({why}): the default capsule stands for it", g.element, g.shape, g.link));
                let from = format!("the default capsule, for the {} {} of '{}', not read", g.element, g.shape, g.link);
                offer(default.clone(), from);
            }
        }
    }
    match best {
        Some((e, from, _)) => (e, from, warnings),
        None if geometry.is_empty() => (default, "the default capsule: the link has no collision or visual geometry".into(), warnings),
        None => (default, "the default capsule: no element of the link's geometry has a volume".into(), warnings),
    }
}

/// The region of one element (`None` without volume), what it is, or why its mesh was not
/// read.
fn candidate(g: &Geometry, source: &str) -> std::result::Result<Option<(Envelope, String)>, String> {
    let what = format!("the {} {} of '{}'", g.element, kind(&g.shape), g.link);
    let (r, c) = (&g.origin.rotation, &g.origin.translation);
    // a point along the element frame's z
    let along_z = |t: f64| c + &r.col(2).scale(&t);
    let region = match &g.shape {
        _ if g.shape.volume().is_some_and(|v| !(v > 0.0)) => return Ok(None),
        Shape::Box(size) => {
            let half = Vec3::from_array(size.map(|s| 0.5 * s));
            boxed(&g.origin, &half.scale(&-1.0), &half)
        }
        Shape::Cylinder { radius, length } => {
            Envelope::Cylinder { from: along_z(-0.5 * length), to: along_z(0.5 * length), radius: *radius }
        }
        Shape::Sphere { radius } => Envelope::Capsule { from: c.clone(), to: c.clone(), radius: *radius },
        Shape::Capsule { radius, length } => {
            Envelope::Capsule { from: along_z(-0.5 * length), to: along_z(0.5 * length), radius: *radius }
        }
        Shape::Mesh { filename, scale } => {
            let [lo, hi] = mesh::resolve(filename, source).and_then(|p| mesh::read_bounds(&p)).map_err(|e| why(&e))?;
            // scaled along the mesh frame's axes (a negative factor mirrors)
            let scaled = |v: [f64; 3]| -> [f64; 3] { std::array::from_fn(|i| v[i] * scale[i]) };
            let (lo, hi) = (scaled(lo), scaled(hi));
            let min = Vec3::from_array(std::array::from_fn(|i| lo[i].min(hi[i])));
            let max = Vec3::from_array(std::array::from_fn(|i| lo[i].max(hi[i])));
            let region = boxed(&g.origin, &min, &max);
            if !(region.volume() > 0.0 && region.volume().is_finite()) {
                return Ok(None); // a flat mesh
            }
            return Ok(Some((region, format!("the bounding box of {what}"))));
        }
    };
    Ok(Some((region, what)))
}

/// The box `{c + R y : lo ≤ y ≤ hi}` of an element placed at `(R, c)`: in the box axes R,
/// from `Rᵀc + lo` to `Rᵀc + hi`.
fn boxed(origin: &TwistPropagation, lo: &Vec3, hi: &Vec3) -> Envelope {
    let c = origin.rotation.tr_mul_vec(&origin.translation);
    Envelope::oriented_box(&origin.rotation, &(&c + lo), &(&c + hi))
}

/// The shape's word: `box`, `cylinder`, `sphere`, `capsule`, `mesh 'FILE'`.
fn kind(shape: &Shape) -> String {
    match shape {
        Shape::Box(_) => "box".into(),
        Shape::Cylinder { .. } => "cylinder".into(),
        Shape::Sphere { .. } => "sphere".into(),
        Shape::Capsule { .. } => "capsule".into(),
        Shape::Mesh { .. } => shape.to_string(),
    }
}

/// Why a mesh was not read, without repeating its name: an I/O error's own text.
fn why(e: &Error) -> String {
    match e {
        Error::Io { source, .. } => source.to_string(),
        other => other.to_string(),
    }
}

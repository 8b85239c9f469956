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
//! is refused. Mesh files are read each time the envelopes are formed, each distinct file
//! once: at most [`crate::model::mesh::MAX_MESH_BYTES`] each, [`MAX_MESH_FILES`] files and
//! [`MAX_MODEL_MESH_BYTES`] in all (the others count as not read), and at most
//! [`MAX_WARNINGS`] warnings per link (the rest counted).

use super::serialize::one_based;
use super::{Envelope, DEFAULT_ENVELOPE_RADIUS};
use crate::model::{mesh, Geometry, Shape};
use crate::spatial::{TwistPropagation, Vec3};
use crate::{Error, Result, Robot};
use serde::Serialize;
use std::collections::HashMap;

/// Most distinct mesh files looked up for one model's envelopes.
pub const MAX_MESH_FILES: usize = 1000;
/// Most bytes of mesh files read for one model's envelopes: 1 GiB.
pub const MAX_MODEL_MESH_BYTES: u64 = 1 << 30;
/// Most warnings of meshes not read listed per link; the rest are counted.
pub const MAX_WARNINGS: usize = 10;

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
    let mut meshes = Meshes::new(robot.source());
    for (k, (link, default)) in robot.links().iter().zip(defaults).enumerate() {
        let (envelope, from, warnings) = link_envelope(&link.geometry, &mut meshes, default);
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
fn link_envelope(geometry: &[Geometry], meshes: &mut Meshes, default: Envelope) -> (Envelope, String, Vec<String>) {
    let mut warnings = Vec::new();
    let mut best: Option<(Envelope, String, f64)> = None;
    let mut offer = |e: Envelope, from: String| {
        let v = e.volume();
        if v > 0.0 && v.is_finite() && best.as_ref().is_none_or(|b| v > b.2) {
            best = Some((e, from, v));
        }
    };
    let mut unread = 0;
    for g in geometry.iter().filter(|g| g.is_valid()) {
        match candidate(g, meshes) {
            Ok(Some((e, from))) => offer(e, from),
            Ok(None) => {}
            Err(why) => {
                let (element, shape, link) = (g.element, &g.shape, &g.link);
                unread += 1;
                if unread <= MAX_WARNINGS {
                    warnings.push(format!(
                        "{element} {shape} of '{link}' not read: {why}; the default capsule stands for it"
                    ));
                }
                if unread == 1 {
                    offer(
                        default.clone(),
                        format!("the default capsule, for the {element} {shape} of '{link}', not read"),
                    );
                }
            }
        }
    }
    if unread > MAX_WARNINGS {
        warnings.push(format!("and {} more meshes not read", unread - MAX_WARNINGS));
    }
    match best {
        Some((e, from, _)) => (e, from, warnings),
        None if geometry.is_empty() => {
            (default, "the default capsule: the link has no collision or visual geometry".into(), warnings)
        }
        None => (default, "the default capsule: no element of the link's geometry has a volume".into(), warnings),
    }
}

/// The region of one element (`None` without volume), what it is, or why its mesh was not
/// read.
fn candidate(g: &Geometry, meshes: &mut Meshes) -> std::result::Result<Option<(Envelope, String)>, String> {
    let what = format!("the {} {} of '{}'", g.element, kind(&g.shape), g.link);
    let (r, c) = (&g.origin.rotation, &g.origin.translation);
    // a point along the element frame's z
    let along_z = |t: f64| c + &r.col(2).scale(&t);
    let region = match &g.shape {
        // (the numbers are finite: `link_envelope` passes valid elements only)
        _ if g.shape.volume().is_some_and(|v| v <= 0.0) => return Ok(None),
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
            let [lo, hi] = meshes.bounds(filename)?;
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

/// The bounding boxes of a model's mesh files, each distinct file name looked up and read
/// once, within [`MAX_MESH_FILES`] and [`MAX_MODEL_MESH_BYTES`].
struct Meshes<'s> {
    /// The model's source, the folder names are found from.
    source: &'s str,
    /// Each file name looked up: its box, or why not.
    seen: HashMap<String, std::result::Result<[[f64; 3]; 2], String>>,
    /// Bytes that may still be read.
    bytes_left: u64,
}

impl<'s> Meshes<'s> {
    fn new(source: &'s str) -> Self {
        Meshes { source, seen: HashMap::new(), bytes_left: MAX_MODEL_MESH_BYTES }
    }
    /// The box of the mesh file `filename`, or why it is not read.
    fn bounds(&mut self, filename: &str) -> std::result::Result<[[f64; 3]; 2], String> {
        if let Some(known) = self.seen.get(filename) {
            return known.clone();
        }
        if self.seen.len() >= MAX_MESH_FILES {
            return Err(format!("the model names more than {MAX_MESH_FILES} mesh files; the rest are not looked up"));
        }
        let read = self.read(filename);
        self.seen.insert(filename.to_string(), read.clone());
        read
    }
    fn read(&mut self, filename: &str) -> std::result::Result<[[f64; 3]; 2], String> {
        let path = mesh::resolve(filename, self.source).map_err(|e| why(&e))?;
        let size = std::fs::metadata(&path).map_or(0, |m| m.len());
        if size > self.bytes_left {
            let mib = MAX_MODEL_MESH_BYTES >> 20;
            return Err(format!("{}: the model's mesh files would pass {mib} MiB read in all", path.display()));
        }
        self.bytes_left -= size.min(mesh::MAX_MESH_BYTES);
        mesh::read_bounds(&path).map_err(|e| why(&e))
    }
}

/// Why a mesh was not read, without repeating its name: an I/O error's own text.
fn why(e: &Error) -> String {
    match e {
        Error::Io { source, .. } => source.to_string(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::{build_parts, Material, PartShape, PseudoInertia};
    use crate::model::Element;
    use crate::spatial::{Mat3, Sym3};
    use nalgebra::{Matrix3, Vector3};

    fn placed(shape: Shape, rpy: [f64; 3], xyz: [f64; 3]) -> Geometry {
        let origin = TwistPropagation::new(Mat3::from_rpy(rpy[0], rpy[1], rpy[2]), Vec3::from_array(xyz));
        Geometry { shape, origin, element: Element::Collision, link: "l".into() }
    }

    /// `x` (link frame) inside the element's solid, from the shape's own numbers: the point
    /// in the element frame, `y = Rᵀ (x − c)`, against the shape (slack 1e-12 m).
    fn inside_shape(g: &Geometry, x: &Vec3) -> bool {
        let y = g.origin.rotation.tr_mul_vec(&(x - &g.origin.translation));
        let tol = 1e-12;
        let radial = y.x.hypot(y.y);
        match &g.shape {
            Shape::Box(s) => (0..3).all(|i| y.to_array()[i].abs() <= 0.5 * s[i] + tol),
            Shape::Cylinder { radius, length } => y.z.abs() <= 0.5 * length + tol && radial <= radius + tol,
            Shape::Sphere { radius } => y.norm() <= radius + tol,
            Shape::Capsule { radius, length } => {
                let dz = (y.z.abs() - 0.5 * length).max(0.0);
                radial.hypot(dz) <= radius + tol
            }
            Shape::Mesh { .. } => unreachable!("meshes are checked against their box"),
        }
    }

    /// A tungsten body of 20 g at the inscribed ellipsoid's centre, spread as a solid
    /// ellipsoid of half its semi-axes, built as parts of `shape`.
    fn parts_in(e: &Envelope, shape: PartShape) -> Vec<crate::design::Part> {
        let el = e.inscribed_ellipsoid();
        let m = 0.02;
        // second moments m (a/2)²/5 along the axes; inertia tr(Σ) 1 − Σ
        let sigma = el.axes
            * Matrix3::from_diagonal(&Vector3::from(el.semi_axes.map(|a| m * (0.5 * a).powi(2) / 5.0)))
            * el.axes.transpose();
        let i = Matrix3::identity() * sigma.trace() - sigma;
        let inertia = Sym3::new(i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]);
        let added = PseudoInertia::from_mass_com(m, &el.centre, &inertia);
        let parts =
            build_parts(0, &added, Material::Tungsten, shape, e, 1.0).expect("parts in the middle of the envelope");
        assert_eq!(parts.len(), 2);
        parts
    }

    #[test]
    fn each_primitive_becomes_its_own_region() {
        let shapes = [
            (Shape::Box([0.3, 0.1, 0.05]), [0.3, -0.4, 1.2]),
            (Shape::Box([0.3, 0.1, 0.05]), [0.0, std::f64::consts::FRAC_PI_2, 0.0]),
            (Shape::Cylinder { radius: 0.04, length: 0.35 }, [0.2, 0.9, -0.3]),
            (Shape::Sphere { radius: 0.08 }, [0.0, 0.0, 0.0]),
            (Shape::Capsule { radius: 0.03, length: 0.2 }, [-1.0, 0.2, 0.5]),
        ];
        for (shape, rpy) in shapes {
            let g = placed(shape.clone(), rpy, [0.1, -0.05, 0.2]);
            let (e, from) = candidate(&g, &mut Meshes::new("test.urdf")).unwrap().unwrap();
            assert!(from.contains("collision") && from.contains("'l'"), "{from}");
            // the region is the shape: same volume, its inscribed ellipsoid inside the shape
            let v = shape.volume().unwrap();
            assert!((e.volume() - v).abs() < 1e-12 * v, "{shape}: {} against {v}", e.volume());
            for x in crate::design::envelope::tests::surface(&e.inscribed_ellipsoid()) {
                assert!(inside_shape(&g, &x), "{shape}: ellipsoid point {x:?} of {e} outside");
            }
            // and parts built in the envelope lie in the shape
            for part_shape in [PartShape::Block, PartShape::Cylinder] {
                for p in parts_in(&e, part_shape) {
                    assert!(p.hull().iter().all(|x| inside_shape(&g, x)), "{shape}: part {p} outside");
                }
            }
        }
    }

    #[test]
    fn a_quarter_turned_box_is_axis_aligned_and_a_sphere_a_point_capsule() {
        let g = placed(Shape::Box([0.3, 0.1, 0.05]), [0.0, 0.0, std::f64::consts::FRAC_PI_2], [1.0, 0.0, 0.0]);
        let (e, _) = candidate(&g, &mut Meshes::new("t.urdf")).unwrap().unwrap();
        assert_eq!(
            e,
            Envelope::Box { min: Vec3::new(0.95, -0.15, -0.025), max: Vec3::new(1.05, 0.15, 0.025), rotation: None }
        );
        let g = placed(Shape::Sphere { radius: 0.1 }, [0.3, 0.0, 0.0], [0.0, 0.2, 0.0]);
        let (e, _) = candidate(&g, &mut Meshes::new("t.urdf")).unwrap().unwrap();
        assert_eq!(e, Envelope::Capsule { from: Vec3::new(0.0, 0.2, 0.0), to: Vec3::new(0.0, 0.2, 0.0), radius: 0.1 });
    }

    #[test]
    fn the_largest_element_wins_and_unusable_ones_are_skipped() {
        let default = Envelope::Capsule { from: Vec3::zero(), to: Vec3::new(0.5, 0.0, 0.0), radius: 0.01 };
        let small = placed(Shape::Box([0.1, 0.1, 0.1]), [0.0; 3], [0.0; 3]);
        let big = placed(Shape::Sphere { radius: 0.2 }, [0.0; 3], [0.3, 0.0, 0.0]);
        let flat = placed(Shape::Box([1.0, 1.0, 0.0]), [0.0; 3], [0.0; 3]);
        let mut nan = big.clone();
        nan.shape = Shape::Sphere { radius: f64::NAN };
        let (e, from, warnings) =
            link_envelope(&[small.clone(), big, flat.clone(), nan], &mut Meshes::new("t.urdf"), default.clone());
        assert!(matches!(e, Envelope::Capsule { radius: 0.2, .. }) && from.contains("sphere") && warnings.is_empty());
        let (e, from, _) = link_envelope(&[], &mut Meshes::new("t.urdf"), default.clone());
        assert_eq!(e, default);
        assert!(from.contains("no collision or visual geometry"), "{from}");
        let (e, from, _) = link_envelope(&[flat], &mut Meshes::new("t.urdf"), default.clone());
        assert!(e == default && from.contains("no element"), "{from}");
        // a mesh that is not found stands as the default capsule, which a smaller box beats
        let mesh = placed(Shape::Mesh { filename: "missing.stl".into(), scale: [1.0; 3] }, [0.0; 3], [0.0; 3]);
        let (e, from, warnings) =
            link_envelope(&[mesh.clone(), small], &mut Meshes::new("/nowhere/t.urdf"), default.clone());
        assert!(matches!(e, Envelope::Box { .. }) && from.contains("box"), "{from}");
        assert!(
            warnings[0].contains("collision mesh 'missing.stl' of 'l' not read") && warnings[0].contains("looked for")
        );
        let (e, from, _) = link_envelope(&[mesh], &mut Meshes::new("/nowhere/t.urdf"), default.clone());
        assert!(e == default && from.contains("not read"), "{from}");
    }

    #[test]
    fn many_missing_meshes_are_counted_and_bounded() {
        let default = Envelope::Capsule { from: Vec3::zero(), to: Vec3::new(0.5, 0.0, 0.0), radius: 0.01 };
        let mesh =
            |i: usize| placed(Shape::Mesh { filename: format!("m{i}.stl"), scale: [1.0; 3] }, [0.0; 3], [0.0; 3]);
        let many: Vec<Geometry> = (0..MAX_MESH_FILES + 15).map(mesh).collect();
        let mut meshes = Meshes::new("/nowhere/t.urdf");
        let (e, _, warnings) = link_envelope(&many, &mut meshes, default.clone());
        assert_eq!(e, default);
        assert_eq!(warnings.len(), MAX_WARNINGS + 1);
        assert_eq!(warnings[MAX_WARNINGS], format!("and {} more meshes not read", MAX_MESH_FILES + 15 - MAX_WARNINGS));
        // the files past the limit are not looked up
        assert_eq!(meshes.seen.len(), MAX_MESH_FILES);
        assert!(meshes.bounds("another.stl").unwrap_err().contains("more than 1000 mesh files"));
        // a name seen before answers from what was found then, past the limit too
        assert!(meshes.bounds("m3.stl").unwrap_err().contains("looked for"));
    }

    #[test]
    fn a_mesh_gives_its_scaled_bounding_box_in_its_frame() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.obj"), "v -0.1 0 0\nv 0.2 0.05 0.01\nv 0 -0.05 0.03\n").unwrap();
        let source = dir.path().join("arm.urdf");
        let mesh = Shape::Mesh { filename: "m.obj".into(), scale: [2.0, 1.0, -1.0] };
        let g = placed(mesh, [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]);
        let (e, from) = candidate(&g, &mut Meshes::new(source.to_str().unwrap())).unwrap().unwrap();
        assert!(from.starts_with("the bounding box of the collision mesh 'm.obj'"), "{from}");
        let expected =
            Envelope::Box { min: Vec3::new(-0.2, -0.05, 0.97), max: Vec3::new(0.4, 0.05, 1.0), rotation: None };
        let (Envelope::Box { min, max, .. }, Envelope::Box { min: emin, max: emax, .. }) = (&e, &expected) else {
            panic!()
        };
        assert!((min - emin).max_abs() < 1e-15 && (max - emax).max_abs() < 1e-15, "{e}");
        // turned with the element's origin
        let turned = placed(g.shape.clone(), [0.4, 0.1, 0.0], [0.0, 0.0, 1.0]);
        let (e, _) = candidate(&turned, &mut Meshes::new(source.to_str().unwrap())).unwrap().unwrap();
        assert!(matches!(e, Envelope::Box { rotation: Some(_), .. }));
        let corner = turned.origin.point_to_parent(&Vec3::new(0.4, 0.05, -0.03));
        assert!(e.excess(&corner).abs() < 1e-12);
        // a flat mesh has no volume
        std::fs::write(dir.path().join("flat.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        let flat = placed(Shape::Mesh { filename: "flat.obj".into(), scale: [1.0; 3] }, [0.0; 3], [0.0; 3]);
        assert_eq!(candidate(&flat, &mut Meshes::new(source.to_str().unwrap())), Ok(None));
    }
}

//! The options of a simplify request as people write them — the text of `denoc simplify`'s
//! flags and of the Python `denoc.simplify` keyword arguments (`--link 2:mass`, `link="2:mass"`):
//! the parsers of each (plain functions from text, so that `fuzz/` can run them), the
//! [`SimplifyOptions`] that turns them into a [`SimplifyRequest`](super::SimplifyRequest) for one arm (joints and links
//! 1-based here, 0-based from the request on), and [`options_text`], the flags that ask for an
//! alternative.

use super::request::SimplifyTarget;
use crate::design::{Envelope, Material, PartShape};
use crate::spatial::Vec3;

mod build;

pub use build::{options_text, OptionError, SimplifyOptions};

/// A value for one link, 1-based, with the text it came from (for messages).
#[derive(Clone, Debug)]
pub struct PerLink<T> {
    /// The link, 1-based.
    pub link: usize,
    /// The value for it.
    pub value: T,
    /// The text it was read from.
    pub text: String,
}

/// The argument of `--link`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Freedom {
    /// Nothing may change.
    Fixed,
    /// Only added material.
    CounterMasses,
    /// These quantities may change (the others are held).
    Change {
        /// The mass.
        mass: bool,
        /// The mass centre.
        com: bool,
        /// The inertia about the mass centre.
        inertia: bool,
    },
}

/// The argument of `--max-added-mass`: one link (1-based) or every link.
#[derive(Clone, Debug)]
pub struct MaxAddedMass {
    /// The link, 1-based; `None` for every link.
    pub link: Option<usize>,
    /// The bound (kg).
    pub kg: f64,
    /// The text it was read from.
    pub text: String,
}

/// The argument of `--joints`: ascending 1-based ranges, checked against the arm later.
#[derive(Clone, Debug)]
pub struct JointList {
    /// Inclusive 1-based ranges.
    pub ranges: Vec<(usize, usize)>,
    /// The text it was read from.
    pub text: String,
}

/// The argument of `--elements`: 1-based (row, column) pairs, checked against the arm later.
#[derive(Clone, Debug)]
pub struct ElementList {
    /// 1-based (row, column) pairs.
    pub pairs: Vec<(usize, usize)>,
    /// The text it was read from.
    pub text: String,
}

/// `ROW:COL,...` (1-based), e.g. `2:1,3:2`.
pub fn element_list(text: &str) -> Result<ElementList, String> {
    let mut pairs = Vec::new();
    for piece in text.split(',') {
        let Some((r, c)) = piece.split_once(':') else {
            return Err(format!("'{piece}' is not an element: write ROW:COL, e.g. 3:2"));
        };
        pairs.push((number(r, "joint")?, number(c, "joint")?));
    }
    Ok(ElementList { pairs, text: text.to_string() })
}

/// The argument of `--lump`: 1-based `first..=last`, `first >= 2`.
#[derive(Clone, Copy, Debug)]
pub struct LumpRange {
    /// The first locked joint, 1-based.
    pub first: usize,
    /// The last locked joint, 1-based.
    pub last: usize,
}

impl std::fmt::Display for LumpRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.first == self.last {
            write!(f, "{}", self.first)
        } else {
            write!(f, "{}-{}", self.first, self.last)
        }
    }
}

/// The argument of `--lump-at` (a newtype: clap reads `Option<Vec<_>>` as repeated values).
#[derive(Clone, Debug)]
pub struct LumpAt(pub Vec<f64>);

/// The values of the locked joints, comma-separated (rad or m).
pub fn lump_at_arg(text: &str) -> Result<LumpAt, String> {
    crate::text::parse_numbers(text).map(LumpAt)
}

/// A target: `constant`, `decoupled`, `balanced` or a combination ([`SimplifyTarget::parse`]).
pub fn target_arg(text: &str) -> Result<SimplifyTarget, String> {
    SimplifyTarget::parse(text).map_err(|e| e.to_string())
}

/// A joint or link number: 1-based.
pub fn number(piece: &str, what: &str) -> Result<usize, String> {
    let piece = piece.trim();
    match piece.parse::<usize>() {
        Ok(0) => Err(format!("{what} 0 does not exist: {what}s are numbered from 1")),
        Ok(k) => Ok(k),
        Err(_) => Err(format!("'{piece}' is not a {what} number (1 is the first {what})")),
    }
}

/// `a-b` or `a`, 1-based, ascending.
pub fn range(piece: &str, what: &str) -> Result<(usize, usize), String> {
    let piece = piece.trim();
    if piece.is_empty() {
        return Err(format!("an empty item: write {what} numbers such as 1-3 or 1,2,4"));
    }
    let (lo, hi) = match piece.split_once('-') {
        Some((a, b)) => (number(a, what)?, number(b, what)?),
        None => {
            let k = number(piece, what)?;
            (k, k)
        }
    };
    if lo > hi {
        return Err(format!("the range '{piece}' runs backwards: write {hi}-{lo}"));
    }
    Ok((lo, hi))
}

/// Joints as ranges, e.g. `1-3`, `1,2,4` or `2-3,5` (1-based).
pub fn joint_list(text: &str) -> Result<JointList, String> {
    let ranges = text.split(',').map(|p| range(p, "joint")).collect::<Result<Vec<_>, _>>()?;
    Ok(JointList { ranges, text: text.to_string() })
}

/// The locked joints `k-n` or `k` (1-based, k ≥ 2).
pub fn lump_range(text: &str) -> Result<LumpRange, String> {
    let (first, last) = range(text, "joint")?;
    if first < 2 {
        return Err("joint 1 cannot be locked: the target needs at least one free joint, so start the range at 2 \
                    or later (e.g. 4-6 on a 6-joint arm)"
            .to_string());
    }
    Ok(LumpRange { first, last })
}

/// `K:REST` with K a 1-based link number.
pub fn link_and<'t>(text: &'t str, example: &str) -> Result<(usize, &'t str), String> {
    let Some((k, rest)) = text.split_once(':') else {
        return Err(format!("write the link number, a colon and the value, e.g. {example}"));
    };
    Ok((number(k, "link")?, rest))
}

/// Exactly `count` comma-separated finite numbers.
pub fn numbers(text: &str, count: usize, names: &str) -> Result<Vec<f64>, String> {
    let v = crate::text::parse_numbers(text)?;
    if v.len() != count {
        return Err(format!("{} value(s) given, {count} needed: {names}", v.len()));
    }
    Ok(v)
}

/// What may change on a link: `K:fixed`, `K:counter-masses`, `K:any` or `K:` and a comma list
/// of `mass`, `com`, `inertia`.
pub fn link_arg(text: &str) -> Result<PerLink<Freedom>, String> {
    let (link, what) = link_and(text, "2:com,inertia")?;
    let value = match what.trim() {
        "fixed" => Freedom::Fixed,
        "counter-masses" => Freedom::CounterMasses,
        "any" => Freedom::Change { mass: true, com: true, inertia: true },
        list => {
            let (mut mass, mut com, mut inertia) = (false, false, false);
            for word in list.split(',').map(str::trim) {
                match word {
                    "mass" => mass = true,
                    "com" => com = true,
                    "inertia" => inertia = true,
                    other => {
                        return Err(format!(
                            "'{other}' is not something a link can change: write fixed, counter-masses, any, or a \
                             comma list of mass, com, inertia"
                        ))
                    }
                }
            }
            if com && !inertia {
                return Err(format!(
                    "'{what}' moves the mass centre of link {link} but holds its inertia about the mass centre, \
                     which is not a linear condition: add inertia ({link}:{what},inertia) or hold the mass centre"
                ));
            }
            Freedom::Change { mass, com, inertia }
        }
    };
    Ok(PerLink { link, value, text: text.to_string() })
}

/// A mass-centre box `K:XLO,XHI,YLO,YHI,ZLO,ZHI` (m, compiled link frame).
pub fn com_box_arg(text: &str) -> Result<PerLink<[[f64; 2]; 3]>, String> {
    let (link, rest) = link_and(text, "2:-0.1,0.1,-0.05,0.05,0,0.3")?;
    let v = numbers(rest, 6, "XLO,XHI,YLO,YHI,ZLO,ZHI (m)")?;
    let value = [[v[0], v[1]], [v[2], v[3]], [v[4], v[5]]];
    Ok(PerLink { link, value, text: text.to_string() })
}

/// A mass-centre ellipsoid `K:CX,CY,CZ,AX,AY,AZ` (m, compiled link frame).
pub fn com_ellipsoid_arg(text: &str) -> Result<PerLink<[f64; 6]>, String> {
    let (link, rest) = link_and(text, "2:0.1,0,0,0.05,0.05,0.05")?;
    let v = numbers(rest, 6, "CX,CY,CZ,AX,AY,AZ (m)")?;
    Ok(PerLink { link, value: std::array::from_fn(|i| v[i]), text: text.to_string() })
}

/// A link's envelope, `K:capsule,R` (the default capsule of link K with radius R, m),
/// `K:capsule,FX,FY,FZ,TX,TY,TZ,R` (the segment from F to T, radius R),
/// `K:cylinder,FX,FY,FZ,TX,TY,TZ,R` (the solid cylinder around it) or
/// `K:box,XLO,XHI,YLO,YHI,ZLO,ZHI` (m, compiled link frame). A capsule with only a radius is
/// completed by [`SimplifyOptions::request`], which knows the arm.
///
/// ```
/// use denoc::design::simplify::options::{envelope_arg, EnvelopeArg};
/// let e = envelope_arg("2:capsule,0.04").unwrap();
/// assert_eq!((e.link, e.value), (2, EnvelopeArg::Radius(0.04)));
/// assert!(envelope_arg("2:sphere,1").unwrap_err().contains("capsule, cylinder or box"));
/// ```
pub fn envelope_arg(text: &str) -> Result<PerLink<EnvelopeArg>, String> {
    let (link, rest) = link_and(text, "2:capsule,0.05")?;
    let (kind, numbers_text) = rest.split_once(',').unwrap_or((rest, ""));
    let value = match kind.trim() {
        "capsule" => {
            let count = numbers_text.split(',').count();
            if count == 1 {
                EnvelopeArg::Radius(numbers(numbers_text, 1, "R (m)")?[0])
            } else {
                let v = numbers(numbers_text, 7, "FX,FY,FZ,TX,TY,TZ,R (m)")?;
                EnvelopeArg::Given(Envelope::Capsule {
                    from: Vec3::new(v[0], v[1], v[2]),
                    to: Vec3::new(v[3], v[4], v[5]),
                    radius: v[6],
                })
            }
        }
        "cylinder" => {
            let v = numbers(numbers_text, 7, "FX,FY,FZ,TX,TY,TZ,R (m)")?;
            let (from, to) = (Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]));
            EnvelopeArg::Given(Envelope::Cylinder { from, to, radius: v[6] })
        }
        "box" => {
            let v = numbers(numbers_text, 6, "XLO,XHI,YLO,YHI,ZLO,ZHI (m)")?;
            let (min, max) = (Vec3::new(v[0], v[2], v[4]), Vec3::new(v[1], v[3], v[5]));
            EnvelopeArg::Given(Envelope::Box { min, max, rotation: None })
        }
        other => {
            return Err(format!(
                "'{other}': the envelope is a capsule, cylinder or box (e.g. 2:capsule,0.05), or geometry for \
                 every link"
            ))
        }
    };
    Ok(PerLink { link, value, text: text.to_string() })
}

/// The argument of `--envelope` (repeatable): `geometry`, every link's envelope from its
/// collision or visual geometry ([`crate::design::geometry`]), or one link's envelope
/// ([`envelope_arg`]), which wins over the geometry for that link.
#[derive(Clone, Debug)]
pub enum EnvelopeOption {
    /// Every link's envelope from its geometry.
    Geometry,
    /// One link's envelope.
    Link(PerLink<EnvelopeArg>),
}

/// `geometry`, or a link's envelope as [`envelope_arg`] reads it.
///
/// ```
/// use denoc::design::simplify::options::{envelope_option, EnvelopeOption};
/// assert!(matches!(envelope_option(" geometry "), Ok(EnvelopeOption::Geometry)));
/// assert!(matches!(envelope_option("3:box,0,0.1,0,0.1,0,0.1"), Ok(EnvelopeOption::Link(e)) if e.link == 3));
/// assert!(envelope_option("geometri").unwrap_err().contains("geometry"));
/// ```
pub fn envelope_option(text: &str) -> Result<EnvelopeOption, String> {
    if text.trim() == "geometry" {
        return Ok(EnvelopeOption::Geometry);
    }
    if !text.contains(':') {
        return Err(format!(
            "'{}': write geometry (every link's envelope from its collision or visual geometry) or a link's \
             envelope, e.g. 2:capsule,0.05",
            crate::text::truncated(text.trim(), 40)
        ));
    }
    envelope_arg(text).map(EnvelopeOption::Link)
}

/// An envelope option's value: a radius for the link's default capsule, or a whole envelope.
#[derive(Clone, Debug, PartialEq)]
pub enum EnvelopeArg {
    /// The default capsule with this radius (m).
    Radius(f64),
    /// This envelope.
    Given(Envelope),
}

/// A counterweight material by name (`steel`, `tungsten`, `brass`, `aluminium`, `lead`).
///
/// ```
/// assert!(denoc::design::simplify::options::material_arg("copper").unwrap_err().contains("steel"));
/// ```
pub fn material_arg(text: &str) -> Result<Material, String> {
    Material::parse(text).ok_or_else(|| {
        let names: Vec<&str> = Material::ALL.iter().map(|m| m.name()).collect();
        format!("'{}' is not a material: {}", text.trim(), names.join(", "))
    })
}

/// A part shape by name (`block`, `cylinder`).
///
/// ```
/// use denoc::design::PartShape;
/// assert_eq!(denoc::design::simplify::options::shape_arg("cylinder"), Ok(PartShape::Cylinder));
/// ```
pub fn shape_arg(text: &str) -> Result<PartShape, String> {
    match text.trim() {
        "block" => Ok(PartShape::Block),
        "cylinder" => Ok(PartShape::Cylinder),
        other => Err(format!("'{other}' is not a part shape: block, cylinder")),
    }
}

/// A number (its range is the library's to check; the subcommand names the flag in the message).
pub fn number_of(text: &str) -> Result<f64, String> {
    let text = text.trim();
    text.parse::<f64>().map_err(|_| format!("'{text}' is not a number"))
}

/// A largest added mass, `K:KG` for link K or `KG` for every link.
pub fn max_added_mass_arg(text: &str) -> Result<MaxAddedMass, String> {
    let (link, kg) = match text.split_once(':') {
        Some(_) => {
            let (k, rest) = link_and(text, "2:0.5")?;
            (Some(k), rest)
        }
        None => (None, text),
    };
    Ok(MaxAddedMass { link, kg: number_of(kg)?, text: text.to_string() })
}

/// A cost weight `K:W` of link K.
pub fn weight_arg(text: &str) -> Result<PerLink<f64>, String> {
    let (link, w) = link_and(text, "2:10")?;
    Ok(PerLink { link, value: number_of(w)?, text: text.to_string() })
}

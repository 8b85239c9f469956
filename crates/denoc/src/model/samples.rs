//! Bundled arms and seeded random chains.
//!
//! Every bundled model names its source, units and assumptions in
//! `crates/denoc/models/README.md` and in the file itself. Planar arms are built here from
//! their DH tables; the others are model files in `crates/denoc/models/` (denoc TOML or
//! URDF), compiled into the library with `include_str!` (so they ship inside the crate) and
//! parsed on request. A bundled model's [`RobotSpec::source`] is `bundled:NAME`.

use super::dh::{DhConvention, DhLink, DhRow, DhTable};
use super::{toml_format, urdf, Inertial, JointSpec, Limits, LinkSpec, RobotSpec};
use crate::scalar::exact_cos_sin;
use crate::spatial::{JointKind, Mat3, Sym3, TwistPropagation, Vec3};
use crate::Result;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Gravity used by every bundled model: 9.81 m/s² along −z of the base.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// The text of a bundled model file, by format.
enum File {
    /// denoc TOML.
    Toml(&'static str),
    /// URDF (a serial chain from the root to its only tip).
    Urdf(&'static str),
}

/// The model files of `crates/denoc/models/`, compiled in.
const FILES: [(&str, File); 8] = [
    ("saha2006-fig3", File::Toml(include_str!("../../models/saha2006-fig3.toml"))),
    ("saha2006-fig3-symbolic", File::Toml(include_str!("../../models/saha2006-fig3-symbolic.toml"))),
    ("puma560", File::Toml(include_str!("../../models/puma560.toml"))),
    ("stanford", File::Toml(include_str!("../../models/stanford.toml"))),
    ("scara", File::Toml(include_str!("../../models/scara.toml"))),
    ("ur5", File::Urdf(include_str!("../../models/ur5_robot.urdf"))),
    ("panda", File::Urdf(include_str!("../../models/panda_arm.urdf"))),
    ("iiwa", File::Urdf(include_str!("../../models/lbr_iiwa.urdf"))),
];

/// Names of the bundled models.
///
/// ```
/// let names = denoc::model::samples::names();
/// assert!(names.contains(&"puma560") && names.contains(&"saha2006-fig3"));
/// ```
pub fn names() -> &'static [&'static str] {
    &[
        "planar-2r",
        "planar-3r",
        "saha2006-fig3",
        "saha2006-fig3-symbolic",
        "puma560",
        "stanford",
        "scara",
        "ur5",
        "panda",
        "iiwa",
    ]
}

/// The spec of a bundled model, `None` if no model has that name.
///
/// ```
/// let spec = denoc::model::samples::spec("scara").unwrap().unwrap();
/// assert_eq!(spec.source, "bundled:scara");
/// assert!(denoc::model::samples::spec("no-such-arm").is_none());
/// ```
pub fn spec(name: &str) -> Option<Result<RobotSpec>> {
    let in_plane = Vec3::new(0.0, -STANDARD_GRAVITY, 0.0);
    let source = format!("bundled:{name}");
    match name {
        "planar-2r" => Some(Ok(planar(name, &[(1.0, 2.0), (0.8, 1.5)], in_plane))),
        "planar-3r" => Some(Ok(planar(name, &[(1.0, 2.0), (0.8, 1.5), (0.5, 0.7)], in_plane))),
        _ => FILES.iter().find(|(n, _)| *n == name).map(|(_, file)| match file {
            File::Toml(text) => toml_format::parse_str(text, &source),
            File::Urdf(text) => urdf::parse_str(text, &source, None),
        }),
    }
}

/// The text of a bundled model written in denoc TOML (`None` for the URDF and planar
/// models and unknown names); [`super::symbolic_model::SymbolicModel`] reads its symbols.
///
/// ```
/// let text = denoc::model::samples::toml_text("saha2006-fig3-symbolic").unwrap();
/// assert!(text.contains("[symbols]"));
/// assert!(denoc::model::samples::toml_text("ur5").is_none());
/// ```
pub fn toml_text(name: &str) -> Option<&'static str> {
    FILES.iter().find_map(|(n, file)| match file {
        File::Toml(text) if *n == name => Some(*text),
        _ => None,
    })
}

/// The text of a bundled model written in URDF (`None` for the TOML and planar models and
/// unknown names); the loaders read it with a tip link.
///
/// ```
/// let text = denoc::model::samples::urdf_text("ur5").unwrap();
/// assert!(text.contains("<robot"));
/// assert!(denoc::model::samples::urdf_text("puma560").is_none());
/// ```
pub fn urdf_text(name: &str) -> Option<&'static str> {
    FILES.iter().find_map(|(n, file)| match file {
        File::Urdf(text) if *n == name => Some(*text),
        _ => None,
    })
}

/// A planar arm of uniform rods (length a, mass m) moving in the vertical x-y plane of the
/// base: joint axes along base z, gravity along −y. Each rod has its mass centre at its
/// middle and inertia m a²/12 about it (standard DH, mass properties in the distal frame).
fn planar(name: &str, rods: &[(f64, f64)], gravity: Vec3) -> RobotSpec {
    let rows: Vec<DhRow> =
        rods.iter().map(|&(a, _)| DhRow { a, alpha: 0.0, d: 0.0, theta: 0.0, kind: JointKind::Revolute }).collect();
    let links: Vec<DhLink> = rods
        .iter()
        .enumerate()
        .map(|(i, &(a, m))| {
            let iz = m * a * a / 12.0;
            DhLink {
                joint: format!("joint{}", i + 1),
                link: format!("link{}", i + 1),
                inertial: Inertial {
                    mass: m,
                    com: Vec3::new(-a / 2.0, 0.0, 0.0),
                    // a thin rod along x: no moment about its own axis, a tiny one to stay
                    // physical (triangle inequality holds with equality otherwise)
                    inertia: Sym3::new(1e-4 * iz, iz, iz, 0.0, 0.0, 0.0),
                },
                limits: Some(Limits {
                    lower: -std::f64::consts::PI,
                    upper: std::f64::consts::PI,
                    velocity: 0.0,
                    effort: 0.0,
                }),
            }
        })
        .collect();
    let table = DhTable { convention: DhConvention::Standard, rows };
    table.to_spec(name, &format!("bundled:{name}"), &links, gravity)
}

/// A seeded random serial chain of `n` joints: random placements (rotations and offsets up
/// to 0.5 m), random axes, a share `prismatic` (0..1) of prismatic joints, and random
/// physically consistent links (positive principal moments obeying the triangle inequality,
/// randomly rotated, mass 0.5–5 kg). Used by tests and benchmarks.
///
/// ```
/// let spec = denoc::model::samples::random_chain(6, 42, 0.3);
/// let robot = denoc::Robot::new(spec).unwrap();
/// assert_eq!(robot.dof(), 6);
/// ```
pub fn random_chain(n: usize, seed: u64, prismatic: f64) -> RobotSpec {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut joints = Vec::with_capacity(n);
    let mut links = Vec::with_capacity(n);
    for i in 0..n {
        let kind = if rng.gen::<f64>() < prismatic { JointKind::Prismatic } else { JointKind::Revolute };
        let placement = TwistPropagation::new(random_rotation(&mut rng), random_vec(&mut rng, 0.5));
        let axis = random_vec(&mut rng, 1.0);
        let axis = if axis.norm() < 0.1 { Vec3::unit_z() } else { axis };
        joints.push(JointSpec { name: format!("j{}", i + 1), kind, placement, axis, limits: None });
        let mass = rng.gen_range(0.5..5.0);
        // principal moments from a box of random sides: always physical
        let (a, b, c) = (rng.gen_range(0.05..0.6), rng.gen_range(0.05..0.6), rng.gen_range(0.05..0.6));
        let k = mass / 12.0;
        let principal = Sym3::new(k * (b * b + c * c), k * (a * a + c * c), k * (a * a + b * b), 0.0, 0.0, 0.0);
        let inertia = principal.rotated(&random_rotation(&mut rng));
        links.push(LinkSpec {
            name: format!("l{}", i + 1),
            inertial: Inertial { mass, com: random_vec(&mut rng, 0.3), inertia },
            geometry: Vec::new(),
        });
    }
    RobotSpec {
        name: format!("random-{n}-{seed}"),
        source: format!("random_chain({n}, {seed}, {prismatic})"),
        base: "base".into(),
        gravity: Vec3::new(0.0, 0.0, -STANDARD_GRAVITY),
        joints,
        links,
        dh: None,
    }
}

fn random_vec(rng: &mut ChaCha8Rng, scale: f64) -> Vec3 {
    Vec3::new(rng.gen_range(-scale..scale), rng.gen_range(-scale..scale), rng.gen_range(-scale..scale))
}

fn random_rotation(rng: &mut ChaCha8Rng) -> Mat3 {
    let angle = |rng: &mut ChaCha8Rng| exact_cos_sin(rng.gen_range(-3.1..3.1));
    let (c1, s1) = angle(rng);
    let (c2, s2) = angle(rng);
    let (c3, s3) = angle(rng);
    Mat3::rot_z(c1, s1).mul_mat(&Mat3::rot_y(c2, s2)).mul_mat(&Mat3::rot_x(c3, s3))
}

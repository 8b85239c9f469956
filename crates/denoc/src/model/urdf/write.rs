//! Writing a robot as URDF ([`to_string`]; the rules are in the [module documentation](super)).

use crate::model::{Robot, Shape};
use crate::spatial::{JointKind, Mat3, Vec3};
use crate::text::{round_trip, xml_escape};
use std::fmt::Write as _;

/// Write a robot as URDF: a base link, one link per moving link with its `<inertial>`, and
/// one joint per joint (`revolute`, `continuous` when a revolute joint has no limits, or
/// `prismatic`) with its origin, `axis xyz="0 0 1"` and its limits when known.
///
/// ```
/// use denoc::model::{self, urdf};
/// let robot = model::bundled("planar-3r").unwrap();
/// let text = urdf::to_string(&robot);
/// let back = denoc::Robot::new(urdf::parse_str(&text, "planar-3r.urdf", None).unwrap()).unwrap();
/// assert_eq!(back.dof(), 3);
/// assert_eq!(back.links()[2].inertial, robot.links()[2].inertial);
/// ```
pub fn to_string(robot: &Robot) -> String {
    to_string_with(robot, &[])
}

/// A rigid part fixed to a moving link, written as a child link on a `fixed` joint with its
/// inertial, visual and collision elements (a URDF reader lumps it into the link: the
/// dynamics are those of the link with the part).
#[derive(Clone, Debug, PartialEq)]
pub struct Attachment {
    /// The link it is fixed to (0-based).
    pub link: usize,
    /// Its name (unique in the file).
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
    /// Its frame in the link's (compiled) frame: origin at its mass centre.
    pub position: Vec3,
    /// Its frame's orientation in the link's frame.
    pub rotation: Mat3,
    /// Its principal inertia about its mass centre, along its frame's x, y, z (kg·m²).
    pub inertia: [f64; 3],
    /// Its shape (visual and collision geometry), in its frame.
    pub geometry: Shape,
}

/// [`to_string`] with parts fixed to the links ([`Attachment`]), each after its link.
///
/// ```
/// use denoc::model::{urdf::{self, Attachment}, Shape};
/// use denoc::spatial::{Mat3, Vec3};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let block = Attachment {
///     link: 1, name: "weight".into(), mass: 2.0, position: Vec3::new(-0.1, 0.0, 0.0),
///     rotation: Mat3::identity(), inertia: [1e-3, 1e-3, 1e-3], geometry: Shape::Box([0.05, 0.05, 0.1]),
/// };
/// let text = urdf::to_string_with(&robot, &[block]);
/// let back = denoc::Robot::new(urdf::parse_str(&text, "with-part.urdf", None).unwrap()).unwrap();
/// assert_eq!(back.dof(), 2);
/// assert!((back.links()[1].inertial.mass - 3.5).abs() < 1e-12); // 1.5 kg link + 2 kg part
/// ```
pub fn to_string_with(robot: &Robot, attachments: &[Attachment]) -> String {
    let base = if robot.links().iter().any(|l| l.name == robot.base()) {
        format!("{}_fixed", robot.base())
    } else {
        robot.base().to_string()
    };
    let mut out = String::new();
    // `write!` to a String cannot fail.
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(out, "<!-- written by denoc: link frames are the joint frames, every joint axis is z -->");
    let _ = writeln!(out, "<robot name=\"{}\">", xml_escape(robot.name()));
    let _ = writeln!(out, "  <link name=\"{}\"/>", xml_escape(&base));
    let mut parent = base;
    for (joint, link) in robot.joints().iter().zip(robot.links()) {
        let kind = match (joint.kind, joint.limits) {
            (JointKind::Revolute, Some(_)) => "revolute",
            (JointKind::Revolute, None) => "continuous",
            (JointKind::Prismatic, _) => "prismatic",
        };
        let p = &joint.placement;
        let _ = writeln!(out, "  <joint name=\"{}\" type=\"{kind}\">", xml_escape(&joint.name));
        let _ = writeln!(out, "    <parent link=\"{}\"/>", xml_escape(&parent));
        let _ = writeln!(out, "    <child link=\"{}\"/>", xml_escape(&link.name));
        let _ = writeln!(
            out,
            "    <origin xyz=\"{}\" rpy=\"{}\"/>",
            triple(&p.translation.to_array()),
            triple(&p.rotation.to_rpy())
        );
        let _ = writeln!(out, "    <axis xyz=\"0 0 1\"/>");
        if let Some(l) = joint.limits {
            // only what is known: an effort or velocity limit of 0 means "unknown" in
            // `Limits`, and written as 0 a reader would take it for a real limit
            let mut limit = format!("lower=\"{}\" upper=\"{}\"", round_trip(l.lower), round_trip(l.upper));
            for (key, v) in [("effort", l.effort), ("velocity", l.velocity)] {
                if v != 0.0 {
                    let _ = write!(limit, " {key}=\"{}\"", round_trip(v));
                }
            }
            let _ = writeln!(out, "    <limit {limit}/>");
        }
        let _ = writeln!(out, "  </joint>");
        let i = &link.inertial;
        let _ = writeln!(out, "  <link name=\"{}\">", xml_escape(&link.name));
        let _ = writeln!(out, "    <inertial>");
        let _ = writeln!(out, "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>", triple(&i.com.to_array()));
        let _ = writeln!(out, "      <mass value=\"{}\"/>", round_trip(i.mass));
        let t = &i.inertia;
        let [xx, xy, xz, yy, yz, zz] = [t.xx, t.xy, t.xz, t.yy, t.yz, t.zz].map(round_trip);
        let _ = writeln!(
            out,
            "      <inertia ixx=\"{xx}\" ixy=\"{xy}\" ixz=\"{xz}\" iyy=\"{yy}\" iyz=\"{yz}\" izz=\"{zz}\"/>"
        );
        let _ = writeln!(out, "    </inertial>");
        let _ = writeln!(out, "  </link>");
        parent = link.name.clone();
        for a in attachments.iter().filter(|a| robot.links().get(a.link).is_some_and(|l| l.name == link.name)) {
            write_attachment(&mut out, &link.name, a);
        }
    }
    let _ = writeln!(out, "</robot>");
    out
}

/// Three numbers in shortest round-trip form, space separated.
fn triple(v: &[f64; 3]) -> String {
    format!("{} {} {}", round_trip(v[0]), round_trip(v[1]), round_trip(v[2]))
}

fn write_attachment(out: &mut String, parent: &str, a: &Attachment) {
    let name = xml_escape(&a.name);
    let _ = writeln!(out, "  <joint name=\"{name}_mount\" type=\"fixed\">");
    let _ = writeln!(out, "    <parent link=\"{}\"/>", xml_escape(parent));
    let _ = writeln!(out, "    <child link=\"{name}\"/>");
    let rpy = a.rotation.to_rpy();
    let _ = writeln!(out, "    <origin xyz=\"{}\" rpy=\"{}\"/>", triple(&a.position.to_array()), triple(&rpy));
    let _ = writeln!(out, "  </joint>");
    let geometry = match &a.geometry {
        Shape::Box(size) => format!("<box size=\"{}\"/>", triple(size)),
        Shape::Cylinder { radius, length } => {
            format!("<cylinder radius=\"{}\" length=\"{}\"/>", round_trip(*radius), round_trip(*length))
        }
        Shape::Sphere { radius } => format!("<sphere radius=\"{}\"/>", round_trip(*radius)),
        Shape::Capsule { radius, length } => {
            format!("<capsule radius=\"{}\" length=\"{}\"/>", round_trip(*radius), round_trip(*length))
        }
        Shape::Mesh { filename, scale } => {
            format!("<mesh filename=\"{}\" scale=\"{}\"/>", xml_escape(filename), triple(scale))
        }
    };
    let [ixx, iyy, izz] = a.inertia.map(round_trip);
    let _ = writeln!(out, "  <link name=\"{name}\">");
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(out, "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>");
    let _ = writeln!(out, "      <mass value=\"{}\"/>", round_trip(a.mass));
    let _ = writeln!(out, "      <inertia ixx=\"{ixx}\" ixy=\"0\" ixz=\"0\" iyy=\"{iyy}\" iyz=\"0\" izz=\"{izz}\"/>");
    let _ = writeln!(out, "    </inertial>");
    for element in ["visual", "collision"] {
        let _ = writeln!(out, "    <{element}>");
        let _ = writeln!(out, "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>");
        let _ = writeln!(out, "      <geometry>{geometry}</geometry>");
        let _ = writeln!(out, "    </{element}>");
    }
    let _ = writeln!(out, "  </link>");
}

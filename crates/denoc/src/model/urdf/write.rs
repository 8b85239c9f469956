//! Writing a robot as URDF ([`to_string`]; the rules are in the [module documentation](super)).

use crate::model::Robot;
use crate::spatial::JointKind;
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
    }
    let _ = writeln!(out, "</robot>");
    out
}

/// Three numbers in shortest round-trip form, space separated.
fn triple(v: &[f64; 3]) -> String {
    format!("{} {} {}", round_trip(v[0]), round_trip(v[1]), round_trip(v[2]))
}

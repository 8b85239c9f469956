//! `denoc info MODEL`: joints, DH table, mass properties and a consistency summary.

use crate::format::{self, kind, num, problem_line, triple, Align, Table};
use denoc::model::{DhConvention, RobotSpec, Severity};
use denoc::text::terminal_safe;
use denoc::Robot;
use std::fmt::Write;

/// The report printed by `denoc info` for a validated model and the spec it came from (every
/// name from the file escaped: table cells by [`Table`], the rest here).
pub fn report(spec: &RobotSpec, robot: &Robot, frame: Frame) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} ({}): {}, base link '{}', total mass {} kg, gravity {} m/s²",
        terminal_safe(robot.name()),
        terminal_safe(robot.source()),
        format::joints(robot.dof()),
        terminal_safe(robot.base()),
        num(robot.total_mass()),
        triple(spec.gravity.to_array())
    );
    out.push_str("\nJoints (SI units: rad, m, rad/s or m/s, N·m or N; '-' = not given)\n");
    out.push_str(&joints(spec));
    out.push_str("\nJoint placements (frame of the joint in its parent link frame, at q = 0)\n");
    out.push_str(&placements(spec));
    if let Some(dh) = &spec.dh {
        out.push_str(&dh_table(dh));
    }
    let _ = writeln!(
        out,
        "\nLinks (mass kg; mass centre m and inertia kg·m² about the mass centre, in {}; --frame {} for {})",
        frame.describe(spec),
        frame.other().name(),
        frame.other().describe(spec)
    );
    out.push_str(&links(spec, robot, frame));
    out.push_str("\nConsistency (principal moments of inertia about the mass centre, kg·m²)\n");
    out.push_str(&consistency(spec));
    out
}

fn joints(spec: &RobotSpec) -> String {
    let mut t = Table::new(&[
        ("#", Align::Right),
        ("name", Align::Left),
        ("type", Align::Left),
        ("lower", Align::Right),
        ("upper", Align::Right),
        ("velocity", Align::Right),
        ("effort", Align::Right),
    ]);
    let known = |x: f64| if x > 0.0 { num(x) } else { "-".to_string() };
    for (i, j) in spec.joints.iter().enumerate() {
        let (lower, upper, velocity, effort) = match j.limits {
            Some(l) => (num(l.lower), num(l.upper), known(l.velocity), known(l.effort)),
            None => ("-".into(), "-".into(), "-".into(), "-".into()),
        };
        t.row(vec![(i + 1).to_string(), j.name.clone(), kind(j.kind).into(), lower, upper, velocity, effort]);
    }
    t.render()
}

fn placements(spec: &RobotSpec) -> String {
    let mut t = Table::new(&[
        ("#", Align::Right),
        ("joint", Align::Left),
        ("xyz (m)", Align::Left),
        ("rpy (rad)", Align::Left),
        ("axis", Align::Left),
    ]);
    for (i, j) in spec.joints.iter().enumerate() {
        t.row(vec![
            (i + 1).to_string(),
            j.name.clone(),
            triple(j.placement.translation.to_array()),
            triple(j.placement.rotation.to_rpy()),
            triple(j.axis.to_array()),
        ]);
    }
    t.render()
}

fn dh_table(dh: &denoc::model::DhTable) -> String {
    let (name, cols) = match dh.convention {
        DhConvention::Standard => ("standard", ["a_i (m)", "alpha_i (rad)", "d_i (m)", "theta_i (rad)"]),
        DhConvention::Modified => ("modified", ["a_{i-1} (m)", "alpha_{i-1} (rad)", "d_i (m)", "theta_i (rad)"]),
    };
    let mut t = Table::new(&[
        ("i", Align::Right),
        ("type", Align::Left),
        (cols[0], Align::Right),
        (cols[1], Align::Right),
        (cols[2], Align::Right),
        (cols[3], Align::Right),
    ]);
    for (i, r) in dh.rows.iter().enumerate() {
        t.row(vec![(i + 1).to_string(), kind(r.kind).into(), num(r.a), num(r.alpha), num(r.d), num(r.theta)]);
    }
    format!(
        "\nDH table ({name} convention; the joint variable adds to theta (revolute) or d (prismatic))\n{}",
        t.render()
    )
}

/// The frame `info` gives mass properties in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Frame {
    /// The frame the model file writes them in.
    Written,
    /// The compiled frame of the kernels: origin on joint axis i, z along it.
    Joint,
}

impl Frame {
    fn name(self) -> &'static str {
        match self {
            Frame::Written => "written",
            Frame::Joint => "joint",
        }
    }
    fn other(self) -> Frame {
        match self {
            Frame::Written => Frame::Joint,
            Frame::Joint => Frame::Written,
        }
    }
    fn describe(self, spec: &RobotSpec) -> &'static str {
        match (self, spec.dh.as_ref().map(|d| d.convention)) {
            (Frame::Joint, _) => "the joint frame (origin on joint axis i, z along it, as the kernels use)",
            (Frame::Written, Some(DhConvention::Standard)) => {
                "DH frame i as the file writes them (standard DH: at the distal joint)"
            }
            (Frame::Written, Some(DhConvention::Modified)) => {
                "DH frame i as the file writes them (modified DH: on joint axis i)"
            }
            (Frame::Written, None) => "the link frame as the file writes them",
        }
    }
}

fn links(spec: &RobotSpec, robot: &Robot, frame: Frame) -> String {
    let mut t = Table::new(&[
        ("#", Align::Right),
        ("name", Align::Left),
        ("mass", Align::Right),
        ("mass centre", Align::Left),
        ("Ixx", Align::Right),
        ("Iyy", Align::Right),
        ("Izz", Align::Right),
        ("Ixy", Align::Right),
        ("Ixz", Align::Right),
        ("Iyz", Align::Right),
    ]);
    for (i, l) in spec.links.iter().enumerate() {
        let inertial = match (frame, &spec.dh) {
            (Frame::Joint, _) => robot.links()[i].inertial.clone(),
            (Frame::Written, Some(dh)) => dh.inertial_as_written(i, &l.inertial),
            (Frame::Written, None) => l.inertial.clone(),
        };
        let k = &inertial.inertia;
        t.row(vec![
            (i + 1).to_string(),
            l.name.clone(),
            num(inertial.mass),
            triple(inertial.com.to_array()),
            num(k.xx),
            num(k.yy),
            num(k.zz),
            num(k.xy),
            num(k.xz),
            num(k.yz),
        ]);
    }
    t.render()
}

fn consistency(spec: &RobotSpec) -> String {
    let problems = Robot::check(spec);
    let mut t = Table::new(&[
        ("#", Align::Right),
        ("link", Align::Left),
        ("principal moments", Align::Left),
        ("status", Align::Left),
    ]);
    for (i, l) in spec.links.iter().enumerate() {
        let mine: Vec<&str> = problems
            .iter()
            .filter(|p| p.kind == "link" && p.name == l.name)
            .map(|p| match p.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            })
            .collect();
        let status = if mine.is_empty() { "ok".to_string() } else { format!("{} (see below)", mine.join(", ")) };
        t.row(vec![(i + 1).to_string(), l.name.clone(), triple(l.inertial.inertia.eigenvalues()), status]);
    }
    let mut out = t.render();
    if problems.is_empty() {
        out.push_str(
            "  every link: positive mass, finite mass centre, inertia positive semidefinite and obeying the triangle inequality\n",
        );
    }
    for p in &problems {
        let _ = writeln!(out, "  {}", problem_line(&spec.source, p));
    }
    out
}

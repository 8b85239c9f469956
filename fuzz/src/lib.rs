//! Properties shared by the fuzz targets: what a loaded model must satisfy beyond "no panic".
//!
//! A property that fails panics with a message naming it, so libFuzzer records the input as
//! a crash like any other.

use denoc::dynamics::{self, Workspace};
use denoc::model::{toml_format, urdf, Limits, RobotSpec};
use denoc::text::control_character;
use denoc::Robot;

/// Relative (to the largest entry) deviation allowed between the GIMs of a model and of its
/// re-exported and re-loaded copy: the writers keep every number to the bit or to 2 ulps of a
/// short decimal, the angles pass through roll-pitch-yaw.
pub const ROUND_TRIP_RTOL: f64 = 1e-9;

/// Every number of a spec is finite: what the URDF loader and [`Robot::new`] guarantee.
pub fn assert_finite_spec(spec: &RobotSpec) {
    assert_finite_geometry(spec);
    let mut numbers: Vec<f64> = Vec::new();
    for l in &spec.links {
        let i = &l.inertial;
        numbers.extend([i.mass, i.com.x, i.com.y, i.com.z]);
        numbers.extend([i.inertia.xx, i.inertia.yy, i.inertia.zz, i.inertia.xy, i.inertia.xz, i.inertia.yz]);
    }
    assert!(numbers.iter().all(|v| v.is_finite()), "a non-finite mass property: {spec:?}");
    // collision and visual elements: finite, with rotations for origins
    assert!(spec.links.iter().flat_map(|l| &l.geometry).all(|g| g.is_valid()), "invalid link geometry: {spec:?}");
}

/// The geometry of a spec (gravity, joint placements and axes) is finite, and there is one
/// link per joint: what every loader guarantees (the TOML loader leaves the mass properties
/// to [`Robot::new`]).
pub fn assert_finite_geometry(spec: &RobotSpec) {
    let mut numbers: Vec<f64> = vec![spec.gravity.x, spec.gravity.y, spec.gravity.z];
    for j in &spec.joints {
        numbers.extend(j.placement.rotation.m.iter().flatten());
        numbers.extend([j.placement.translation.x, j.placement.translation.y, j.placement.translation.z]);
        numbers.extend([j.axis.x, j.axis.y, j.axis.z]);
    }
    assert!(numbers.iter().all(|v| v.is_finite()), "a loader returned non-finite geometry: {spec:?}");
    assert_eq!(spec.joints.len(), spec.links.len(), "one link per joint");
}

/// `b` has the joints of `a`: names, kinds and limits, and link names.
pub fn assert_same_joints(a: &Robot, b: &Robot, how: &str) {
    assert_same_joints_but(a, b, how, |l| l);
}

/// [`assert_same_joints`] after passing the limits of `a` through `limits`.
fn assert_same_joints_but(a: &Robot, b: &Robot, how: &str, limits: impl Fn(Option<Limits>) -> Option<Limits>) {
    assert_eq!(a.dof(), b.dof(), "{how}: number of joints");
    for (x, y) in a.joints().iter().zip(b.joints()) {
        assert_eq!(x.name, y.name, "{how}: joint name");
        assert_eq!(x.kind, y.kind, "{how}: kind of joint '{}'", x.name);
        assert_eq!(limits(x.limits), y.limits, "{how}: limits of joint '{}'", x.name);
    }
    for (x, y) in a.links().iter().zip(b.links()) {
        assert_eq!(x.name, y.name, "{how}: link name");
    }
}

/// The GIMs of `a` and `b` agree within [`ROUND_TRIP_RTOL`] (relative to their largest
/// entry) at a few configurations, where they are finite.
pub fn assert_same_dynamics(a: &Robot, b: &Robot, how: &str) {
    let n = a.dof();
    let (mut wa, mut wb) = (Workspace::new(a), Workspace::new(b));
    for k in 0..3 {
        let q: Vec<f64> = (0..n).map(|i| if k == 0 { 0.0 } else { 0.37 * k as f64 * (i as f64 + 1.0) }).collect();
        let ma = dynamics::gim(a, &mut wa, &q).expect("a finite q of the right length").to_rows().concat();
        let mb = dynamics::gim(b, &mut wb, &q).expect("a finite q of the right length").to_rows().concat();
        if ma.iter().chain(&mb).any(|v| !v.is_finite()) {
            // an arm whose numbers overflow the GIM (mass 1e308): nothing to compare
            return;
        }
        // The writers tidy numbers relative to the scale they were computed with (a link's
        // largest inertia entry): a link whose entries span more than 1/ε (an inertia of 4e43
        // beside 5e-4, artifacts-found/urdf/inertia-spanning-47-orders.urdf) has its small
        // entries at rounding level already, so they are compared at that level.
        let parameters = a.spatial_inertias().iter().map(|m| m.inertia.max_abs()).fold(0.0_f64, f64::max);
        let scale = ma.iter().fold(0.0_f64, |s, v| s.max(v.abs())).max(parameters * 1e-7);
        let worst = ma.iter().zip(&mb).fold(0.0_f64, |s, (x, y)| s.max((x - y).abs()));
        assert!(
            worst <= ROUND_TRIP_RTOL * scale || worst <= f64::MIN_POSITIVE,
            "{how}: GIM at q = {q:?} differs by {worst:e} (largest entry {scale:e})"
        );
    }
}

/// A valid robot written as URDF and as denoc TOML reads back, valid, with the same joints
/// and dynamics. (A valid robot has no control character in a name: `Robot::new` refuses
/// them since `fuzz/artifacts-found/toml/control-character-in-name.toml`.)
pub fn assert_round_trips(robot: &Robot) {
    assert_finite_spec(&robot.to_spec());
    assert!(!has_control_character(robot), "a valid robot with a control character in a name");
    assert_urdf_round_trip(robot);
    let text = toml_format::to_string(robot);
    let back = toml_format::parse_str(&text, "exported.toml")
        .and_then(Robot::new)
        .unwrap_or_else(|e| panic!("the TOML written for a valid robot does not load: {e}\n{text}"));
    assert_same_joints(robot, &back, "TOML export → import");
    assert_same_dynamics(robot, &back, "TOML export → import");
}

/// A name of the robot, its base, a joint or a link holds a control character.
pub fn has_control_character(robot: &Robot) -> bool {
    let names = [robot.name(), robot.base()].into_iter();
    let names = names.chain(robot.joints().iter().map(|j| j.name.as_str()));
    let mut names = names.chain(robot.links().iter().map(|l| l.name.as_str()));
    names.any(|n| control_character(n).is_some())
}

fn assert_urdf_round_trip(robot: &Robot) {
    let text = urdf::to_string(robot);
    let back = urdf::parse_str(&text, "exported.urdf", None)
        .and_then(Robot::new)
        .unwrap_or_else(|e| panic!("the URDF written for a valid robot does not load: {e}\n{text}"));
    // an empty range (URDF reads 0..0 as "no range") is refused by `Robot::new` since
    // fuzz/artifacts-found/toml/zero-limits-lost-in-urdf.toml, so limits come back as written
    assert_same_joints_but(robot, &back, "URDF export → import", |l: Option<Limits>| l);
    assert_same_dynamics(robot, &back, "URDF export → import");
}

/// An error's message is not empty and (the text `Display` gives) does not panic.
pub fn assert_message(error: &denoc::Error) {
    let message = error.to_string();
    assert!(!message.trim().is_empty(), "an error without a message: {error:?}");
}

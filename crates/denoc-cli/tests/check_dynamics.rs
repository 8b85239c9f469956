//! `denoc check` finds what only the dynamics show (issue 14: a point mass on its own joint
//! axis passed `check`, though its GIM is singular everywhere and forward dynamics undefined).

mod common;

use common::{arg, denoc};

/// A two-link planar arm whose second link is a point mass on its own axis (`com_x` = 0, no
/// inertia) or off it (`com_x` = 0.2).
fn two_link(com_x: f64) -> String {
    format!(
        r#"name = "two-link"

[[link]]
name = "upper"
joint = "shoulder"
type = "revolute"
mass = 1.0
com = [0.25, 0, 0]
inertia = {{ xx = 0.001, yy = 0.02, zz = 0.02 }}

[[link]]
name = "tip"
joint = "elbow"
type = "revolute"
origin = {{ xyz = [0.5, 0, 0] }}
mass = 0.5
com = [{com_x}, 0, 0]
inertia = {{ xx = 0, yy = 0, zz = 0 }}
"#
    )
}

#[test]
fn a_point_mass_on_its_own_axis_is_an_error_naming_the_joint() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, two_link(0.0)).unwrap();
    let run = denoc(["check", arg(&bad)]).expect_code(1);
    assert!(run.stdout.contains("joint 'elbow', field motion"), "{}", run.stdout);
    assert!(run.stdout.contains("singular at every one of the 4 configurations"), "{}", run.stdout);

    // the same arm with the mass off the axis is fine
    let good = dir.path().join("good.toml");
    std::fs::write(&good, two_link(0.2)).unwrap();
    denoc(["check", arg(&good)]).expect_code(0);
}

//! Model validation of inputs that would make the dynamics non-finite or meaningless: each
//! class is refused by `Robot::new` with the link or joint and the field at fault.

use denoc::model::{bundled_spec, Problem, Severity, MAX_INERTIA_TERM};
use denoc::{Error, Robot};

fn errors(spec: denoc::model::RobotSpec) -> Vec<Problem> {
    match Robot::new(spec) {
        Err(Error::InvalidModel { problems, .. }) => {
            problems.into_iter().filter(|p| p.severity == Severity::Error).collect()
        }
        other => panic!("accepted: {:?}", other.map(|r| r.name().to_string())),
    }
}

#[test]
fn a_huge_mass_is_refused_naming_the_link() {
    for mass in [1e308, 1e120] {
        let mut spec = bundled_spec("puma560").unwrap();
        spec.links[3].inertial.mass = mass;
        let name = spec.links[3].name.clone();
        let e = errors(spec);
        assert_eq!(e.len(), 1, "{e:?}");
        assert_eq!((e[0].kind, e[0].name.as_str(), e[0].field.as_str()), ("link", name.as_str(), "mass"));
    }
    // just inside the limit is accepted
    let mut spec = bundled_spec("planar-2r").unwrap();
    spec.links[0].inertial.mass = 1e90;
    assert!(Robot::new(spec).is_ok());
}

#[test]
fn a_huge_inertia_or_origin_is_refused() {
    let mut spec = bundled_spec("ur5").unwrap();
    spec.links[5].inertial.inertia.xx = 1e200;
    spec.links[5].inertial.inertia.yy = 1e200;
    spec.links[5].inertial.inertia.zz = 1e200;
    let e = errors(spec);
    assert!(e.iter().any(|p| p.field == "inertia"), "{e:?}");

    let mut spec = bundled_spec("ur5").unwrap();
    spec.joints[2].placement.translation.x = 1e160;
    let joint = spec.joints[2].name.clone();
    let e = errors(spec);
    assert!(e.iter().any(|p| p.kind == "joint" && p.name == joint && p.field == "origin"), "{e:?}");
}

#[test]
fn negative_velocity_or_effort_limits_are_refused() {
    for (field, set) in [("limit.velocity", 0usize), ("limit.effort", 1)] {
        let mut spec = bundled_spec("ur5").unwrap();
        let l = spec.joints[1].limits.as_mut().expect("ur5 has limits");
        if set == 0 {
            l.velocity = -3.0;
        } else {
            l.effort = -150.0;
        }
        let e = errors(spec);
        assert!(e.iter().any(|p| p.field == field), "{field}: {e:?}");
    }
}

#[test]
fn every_bundled_arm_is_far_inside_the_scale_limit() {
    for &name in denoc::model::samples::names() {
        let robot = denoc::model::bundled(name).unwrap();
        let g = robot.gravity().norm();
        let worst = robot.links().iter().map(|l| l.inertial.mass * (1.0 + g)).fold(0.0, f64::max);
        assert!(worst < 1e-90 * MAX_INERTIA_TERM, "{name}: {worst}");
    }
}

#[test]
fn control_characters_in_names_are_refused_even_in_a_hand_built_spec() {
    for bad in ["link\u{1b}[2J", "a\nerror: forged", "nul\u{0}", "del\u{7f}"] {
        let mut spec = bundled_spec("planar-2r").unwrap();
        spec.links[1].name = bad.to_string();
        let e = errors(spec);
        assert!(
            e.iter().any(|p| p.kind == "link" && p.field == "name" && !p.name.chars().any(char::is_control)),
            "{e:?}"
        );
    }
    let mut spec = bundled_spec("planar-2r").unwrap();
    spec.joints[0].name = "j\u{9b}1".to_string(); // C1 CSI
    assert!(errors(spec).iter().any(|p| p.kind == "joint" && p.field == "name"));
}

//! Facts an independent cross-check against the Robotics Toolbox for Python found about the
//! bundled arms, each pinned by a test (models/README.md states them).

use denoc::dynamics::{self, Workspace};
use denoc::model::{bundled, bundled_spec, Robot};

/// The Stanford arm follows the MATLAB toolbox: a3 = 0 and d6 = 0.263 m (the Python port has
/// a3 = 0.0203 m and d6 = 0).
#[test]
fn stanford_follows_the_matlab_kinematics() {
    let dh = bundled("stanford").unwrap().dh().cloned().expect("stanford is a DH model");
    assert_eq!(dh.rows[2].a, 0.0);
    assert_eq!(dh.rows[5].d, 0.263);
    let others: Vec<f64> = dh.rows.iter().flat_map(|r| [r.a, r.d]).collect();
    assert_eq!(others, [0.0, 0.412, 0.0, 0.154, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.263]);
}

/// PUMA 560: d1 = 0.672 m; the Python toolbox's current 26.45 in = 0.67183 m (and MATLAB's 0)
/// give the same joint torques, since a shift along the vertical axis 1 moves every body
/// along gravity's line.
#[test]
fn puma_d1_changes_no_joint_torque() {
    let puma = bundled("puma560").unwrap();
    assert_eq!(puma.dh().unwrap().rows[0].d, 0.672);
    let (q, qd, qdd) =
        ([0.3, -0.8, 1.1, 0.4, -0.6, 0.9], [0.5, -0.2, 0.3, 0.1, 0.7, -0.4], [1.0, 0.5, -0.3, 0.2, 0.0, 0.8]);
    let tau = |robot: &Robot| {
        let mut ws = Workspace::new(robot);
        dynamics::inverse_dynamics(robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec()
    };
    let reference = tau(&puma);
    for d1 in [26.45 * 0.0254, 0.0] {
        let mut spec = bundled_spec("puma560").unwrap();
        spec.joints[0].placement.translation.z += d1 - 0.672;
        let shifted = Robot::new(spec).unwrap();
        for (a, b) in tau(&shifted).iter().zip(&reference) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "d1 = {d1}: {a} vs {b}");
        }
    }
}

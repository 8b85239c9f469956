//! The comparison of two arms with the same kinematics: what changed per link, and the same
//! move tracked by both under the same independent-joint gains and under computed torque.

use crate::simulate::{
    demo, mean_gim_diagonal, run, Bandwidth, ControllerKind, Outcome, PdGains, Scenario, TrajectoryKind, DEMO_DURATION,
    GAIN_SAMPLES, GAIN_SEED,
};
use crate::{Error, Result, Robot};

/// Relative difference below which a link parameter counts as unchanged.
pub const CHANGE_RTOL: f64 = 1e-9;

/// Refuse a comparison of arms that do not have the same joints (number and kinds).
///
/// # Errors
/// [`Error::Conflict`] naming both models and the first difference.
///
/// ```
/// let fig3 = denoc::model::bundled("saha2006-fig3").unwrap();
/// let puma = denoc::model::bundled("puma560").unwrap();
/// assert!(denoc::report::check_comparable(&fig3, &fig3).is_ok());
/// // 3 joints against 6: refused, naming both arms and their joint counts
/// match denoc::report::check_comparable(&fig3, &puma) {
///     Err(denoc::Error::Conflict { what, .. }) => {
///         assert!(what.contains("saha2006-fig3 (3 joints)") && what.contains("puma560 (6 joints)"), "{what}")
///     }
///     other => panic!("{other:?}"),
/// }
/// ```
pub fn check_comparable(first: &Robot, other: &Robot) -> Result<()> {
    let (a, b) = (first.source(), other.source());
    if first.dof() != other.dof() {
        return Err(Error::Conflict {
            what: format!("{a} ({} joints) and {b} ({} joints)", first.dof(), other.dof()),
            reason: "a comparison needs arms with the same joints".into(),
        });
    }
    for (i, (ja, jb)) in first.joints().iter().zip(other.joints()).enumerate() {
        if ja.kind != jb.kind {
            return Err(Error::Conflict {
                what: format!("{a} and {b}"),
                reason: format!(
                    "joint {} is {:?} in one and {:?} in the other; a comparison needs the same joints",
                    i + 1,
                    ja.kind,
                    jb.kind
                ),
            });
        }
    }
    Ok(())
}

/// One link's mass properties in both arms, in the link's compiled frame (origin on its
/// joint axis, z along it: the frame of [`Robot::links`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LinkChange {
    /// Link (0-based).
    pub link: usize,
    /// Link name in the first arm.
    pub name: String,
    /// Mass (kg): first, other.
    pub mass: [f64; 2],
    /// Mass centre (m): first, other.
    pub com: [[f64; 3]; 2],
    /// Inertia about the mass centre (kg·m²) as xx, yy, zz, xy, xz, yz: first, other.
    pub inertia: [[f64; 6]; 2],
}

impl LinkChange {
    /// Whether anything differs by more than [`CHANGE_RTOL`] relative to the link's scale
    /// (its mass, its largest mass-centre coordinate or inertia entry).
    pub fn changed(&self) -> bool {
        let differs = |a: &[f64], b: &[f64]| {
            let scale = a.iter().chain(b).map(|x| x.abs()).fold(0.0, f64::max);
            a.iter().zip(b).any(|(x, y)| (x - y).abs() > CHANGE_RTOL * scale.max(f64::MIN_POSITIVE))
        };
        differs(&self.mass[..1], &self.mass[1..])
            || differs(&self.com[0], &self.com[1])
            || differs(&self.inertia[0], &self.inertia[1])
    }
}

/// The mass properties of every link of both arms.
///
/// # Errors
/// As [`check_comparable`].
///
/// ```
/// let fig3 = denoc::model::bundled("saha2006-fig3").unwrap();
/// let changes = denoc::report::link_changes(&fig3, &fig3).unwrap();
/// assert_eq!(changes.len(), 3);
/// assert!(changes.iter().all(|c| !c.changed()));
/// ```
pub fn link_changes(first: &Robot, other: &Robot) -> Result<Vec<LinkChange>> {
    check_comparable(first, other)?;
    let props = |robot: &Robot, k: usize| {
        let i = &robot.links()[k].inertial;
        let c = &i.inertia;
        (i.mass, i.com.to_array(), [c.xx, c.yy, c.zz, c.xy, c.xz, c.yz])
    };
    Ok((0..first.dof())
        .map(|k| {
            let (ma, ca, ia) = props(first, k);
            let (mb, cb, ib) = props(other, k);
            LinkChange {
                link: k,
                name: first.links()[k].name.clone(),
                mass: [ma, mb],
                com: [ca, cb],
                inertia: [ia, ib],
            }
        })
        .collect())
}

/// One arm's runs on the shared move.
#[derive(Clone, Debug)]
pub struct ArmRuns {
    /// The arm's name.
    pub name: String,
    /// Under the independent-joint controller with the shared gains.
    pub independent: Outcome,
    /// Under computed torque on its own model.
    pub computed_torque: Outcome,
}

/// Every arm on the first arm's demo move, under one set of independent-joint gains (from the
/// FIRST arm's mean GIM diagonal) and under computed torque.
#[derive(Clone, Debug)]
pub struct TrackingComparison {
    /// The independent-joint controller (PD or PD + gravity).
    pub controller: ControllerKind,
    /// Closed-loop bandwidth the gains were placed at.
    pub bandwidth: Bandwidth,
    /// The inertias the gains come from: the first arm's mean GIM diagonal.
    pub inertia: Vec<f64>,
    /// The shared gains.
    pub gains: PdGains,
    /// One entry per arm, the first arm first.
    pub arms: Vec<ArmRuns>,
}

/// Run every arm on the first arm's demo move (rest to rest, [`DEMO_DURATION`] s, then
/// settling) under `controller` (an independent-joint law: PD or PD + gravity) with the gains
/// of the first arm's mean GIM diagonal for all, and under computed torque.
///
/// # Errors
/// [`Error::InvalidOption`] for no arm, [`Error::Conflict`] for a `controller` that is not an
/// independent-joint law (PD, PID, PD + gravity), or
/// arms that are not comparable; the simulation errors.
///
/// ```
/// use denoc::report::compare_tracking;
/// use denoc::simulate::{Bandwidth, ControllerKind};
/// let fig3 = denoc::model::bundled("saha2006-fig3").unwrap();
/// let c = compare_tracking(&[&fig3], ControllerKind::PdGravity, Bandwidth::default()).unwrap();
/// assert!(c.arms[0].computed_torque.metrics.peak_error.iter().all(|e| *e < 1e-6));
/// assert!(c.arms[0].independent.metrics.peak_error.iter().all(|e| *e > 1e-4));
/// ```
pub fn compare_tracking(
    arms: &[&Robot],
    controller: ControllerKind,
    bandwidth: Bandwidth,
) -> Result<TrackingComparison> {
    let first = *arms.first().ok_or_else(|| Error::InvalidOption {
        what: "arms of a tracking comparison".into(),
        value: "0".into(),
        reason: "at least one arm is needed".into(),
    })?;
    if !controller.is_independent_joint() {
        return Err(Error::Conflict {
            what: format!("the {} controller in a shared-gain comparison", controller.name()),
            reason: "the arms share the gains of an independent-joint law (pd, pid, pd-gravity)".into(),
        });
    }
    for other in &arms[1..] {
        check_comparable(first, other)?;
    }
    let demo = demo(first)?;
    let scenario = |kind| Scenario {
        controller: kind,
        trajectory: TrajectoryKind::Quintic,
        from: Some(demo.start().to_vec()),
        to: Some(demo.goal().to_vec()),
        move_time: DEMO_DURATION,
        bandwidth,
        ..Default::default()
    };
    let mut runs = Vec::with_capacity(arms.len());
    for arm in arms {
        runs.push(ArmRuns {
            name: arm.name().to_string(),
            independent: run(arm, first, &scenario(controller), &mut |_| {})?,
            computed_torque: run(arm, arm, &scenario(ControllerKind::ComputedTorque), &mut |_| {})?,
        });
    }
    let inertia = mean_gim_diagonal(first, GAIN_SAMPLES, GAIN_SEED)?;
    let gains = PdGains::from_inertia(&inertia, bandwidth.omega, bandwidth.zeta)?;
    Ok(TrackingComparison { controller, bandwidth, inertia, gains, arms: runs })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::ReferenceTrajectory;

    #[test]
    fn the_constant_arm_tracks_better_under_the_same_gains() {
        let original = crate::model::bundled("saha2006-fig3").unwrap();
        let constant = crate::report::tests::constant_fig3();
        let c = compare_tracking(&[&original, &constant], ControllerKind::PdGravity, Bandwidth::default()).unwrap();
        let rms = |k: usize| c.arms[k].independent.metrics.rms_error.clone();
        eprintln!("RMS error under PD + g: original {:?}, constant {:?}", rms(0), rms(1));
        // both followed the same move with the same gains
        assert_eq!(c.arms[0].independent.trajectory.q_ref, c.arms[1].independent.trajectory.q_ref);
        assert_eq!(c.arms[1].name, "saha2006-fig3-constant");
        // no coupling in the constant-GIM arm on joint 1 (i21 = i31 = 0, no Coriolis terms)
        assert!(c.arms[1].independent.coupling_share[0] < 1e-9);
        assert!(c.arms[0].independent.coupling_share[0] > 1e-3);
        // computed torque tracks both exactly
        for arm in &c.arms {
            assert!(arm.computed_torque.metrics.peak_error.iter().all(|e| *e < 1e-6), "{}", arm.name);
        }
        assert_eq!(c.gains.kp.len(), 3);
        assert!((c.gains.kp[0] - 100.0 * c.inertia[0]).abs() < 1e-9);
    }

    #[test]
    fn the_move_is_the_first_arms_demo() {
        let original = crate::model::bundled("saha2006-fig3").unwrap();
        let c = compare_tracking(&[&original], ControllerKind::Pd, Bandwidth::default()).unwrap();
        let run = &c.arms[0].independent.trajectory;
        let demo = demo(&original).unwrap();
        assert_eq!(run.q_ref.row(0), demo.start());
        assert_eq!(run.q_ref.last().unwrap(), demo.goal());
        assert!((run.time.last().unwrap() - demo.duration() - crate::simulate::SETTLE_TIME).abs() < 1e-12);
    }

    #[test]
    fn changes_are_found_per_link() {
        let original = crate::model::bundled("saha2006-fig3").unwrap();
        let constant = crate::report::tests::constant_fig3();
        let changed: Vec<bool> = link_changes(&original, &constant).unwrap().iter().map(LinkChange::changed).collect();
        assert_eq!(changed, [false, true, true]);
        let puma = crate::model::bundled("puma560").unwrap();
        let conflict = |r: Result<()>| matches!(r, Err(Error::Conflict { .. }));
        assert!(
            matches!(link_changes(&original, &puma), Err(Error::Conflict { ref what, .. }) if what.contains("3 joints"))
        );
        let scara = crate::model::bundled("scara").unwrap();
        let stanford = crate::model::bundled("stanford").unwrap();
        assert!(conflict(check_comparable(&scara, &crate::model::bundled("planar-3r").unwrap())));
        assert!(conflict(check_comparable(&stanford, &crate::model::bundled("puma560").unwrap()))); // joint 3 kind
        assert!(matches!(
            compare_tracking(&[], ControllerKind::Pd, Bandwidth::default()),
            Err(Error::InvalidOption { .. })
        ));
        for law in [ControllerKind::ComputedTorque, ControllerKind::Free] {
            assert!(matches!(compare_tracking(&[&original], law, Bandwidth::default()), Err(Error::Conflict { .. })));
        }
    }
}

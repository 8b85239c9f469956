//! Every kernel on branched chains (the loaders build serial ones only): a parent array
//! other than `i − 1` must give the same identities as a serial chain, and two chains
//! hanging from the base must give the dynamics of each chain on its own.

use super::*;
use crate::model::samples::random_chain;
use crate::spatial::{JointKind, JointPosition};
use crate::Robot;

const TOL: f64 = 1e-10;

fn tree(parents: Vec<Option<usize>>, seed: u64) -> Robot {
    Robot::new(random_chain(parents.len(), seed, 0.3)).unwrap().with_parents(parents)
}

fn positions(robot: &Robot, q: &[f64]) -> Vec<JointPosition<f64>> {
    robot
        .joints()
        .iter()
        .zip(q)
        .map(|(j, &x)| match j.kind {
            JointKind::Revolute => JointPosition::Angle { cos: x.cos(), sin: x.sin() },
            JointKind::Prismatic => JointPosition::Displacement(x),
        })
        .collect()
}

fn close(a: &[f64], b: &[f64]) -> bool {
    let scale = b.iter().fold(1.0_f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= TOL * scale)
}

fn state(n: usize, k: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let f = |s: f64| (0..n).map(|i| (s * (i + 1 + k) as f64).sin()).collect::<Vec<_>>();
    (f(0.7), f(1.3), f(2.1))
}

#[test]
fn identities_hold_on_branched_chains() {
    // 1 and 5 hang from 0, 2 and 3 from 1 (siblings), 4 from 3
    for (seed, parents) in [
        (5, vec![None, Some(0), Some(1), Some(1), Some(3), Some(0)]),
        (6, vec![None, None, Some(0), Some(1), Some(2), Some(2), Some(4)]),
    ] {
        let robot = tree(parents, seed);
        let n = robot.dof();
        let mut ws = Workspace::new(&robot);
        // dirty every buffer with the serial chain of the same bodies first
        let serial = Robot::new(random_chain(n, seed, 0.3)).unwrap();
        for k in 0..3 {
            let (q, qd, qdd) = state(n, k);
            gim(&serial, &mut ws, &q).unwrap();
            coriolis(&serial, &mut ws, &q, &qd).unwrap();
            gravity(&serial, &mut ws, &q).unwrap();
            inverse_dynamics(&serial, &mut ws, &q, &qd, &qdd).unwrap();

            let m = gim(&robot, &mut ws, &q).unwrap().clone();
            // GIM column j = inverse dynamics without gravity at rest with θ̈ = e_j
            for j in 0..n {
                let e: Vec<f64> = (0..n).map(|i| if i == j { 1.0 } else { 0.0 }).collect();
                let col = inverse_dynamics_from_positions(
                    &robot,
                    &mut ws,
                    &positions(&robot, &q),
                    &vec![0.0; n],
                    &e,
                    Gravity::Omitted,
                )
                .unwrap()
                .to_vec();
                let mine: Vec<f64> = (0..n).map(|i| m.get(i, j)).collect();
                assert!(close(&mine, &col), "seed {seed}: GIM column {j}: {mine:?} vs {col:?}");
            }
            // τ = I θ̈ + C θ̇ + g, and forward(inverse(θ̈)) = θ̈ by both forward routes
            let tau = inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
            let g = gravity(&robot, &mut ws, &q).unwrap().to_vec();
            let c = coriolis(&robot, &mut ws, &q, &qd).unwrap().clone();
            let sum: Vec<f64> = (0..n)
                .map(|i| (0..n).map(|j| m.get(i, j) * qdd[j] + c.get(i, j) * qd[j]).sum::<f64>() + g[i])
                .collect();
            assert!(close(&sum, &tau), "seed {seed}: I θ̈ + C θ̇ + g = τ");
            assert!(close(forward_dynamics(&robot, &mut ws, &q, &qd, &tau).unwrap(), &qdd), "seed {seed}: ABA");
            assert!(
                close(forward_dynamics_cholesky(&robot, &mut ws, &q, &qd, &tau).unwrap(), &qdd),
                "seed {seed}: LDLᵀ"
            );
            assert!(close(
                nonlinear_effects(&robot, &mut ws, &q, &qd).unwrap(),
                &(0..n).map(|i| tau[i] - (0..n).map(|j| m.get(i, j) * qdd[j]).sum::<f64>()).collect::<Vec<_>>()
            ));
        }
    }
}

#[test]
fn two_chains_from_the_base_are_independent() {
    // bodies 0-1-2 and 3-4 both hang from the base
    let robot = tree(vec![None, Some(0), Some(1), None, Some(3)], 9);
    let split = |range: std::ops::Range<usize>| {
        let (joints, links) = (robot.joints()[range.clone()].to_vec(), robot.links()[range].to_vec());
        Robot::from_compiled(
            "part".into(),
            "test".into(),
            "base".into(),
            joints,
            links,
            robot.gravity().clone(),
            None,
            vec![],
        )
    };
    let (first, second) = (split(0..3), split(3..5));
    let (q, qd, qdd) = state(5, 0);
    let mut ws = Workspace::new(&robot);
    let m = gim(&robot, &mut ws, &q).unwrap().clone();
    let tau = inverse_dynamics(&robot, &mut ws, &q, &qd, &qdd).unwrap().to_vec();
    let c = coriolis(&robot, &mut ws, &q, &qd).unwrap().clone();
    for (part, offset) in [(&first, 0), (&second, 3)] {
        let k = part.dof();
        let mut w = Workspace::new(part);
        let r = offset..offset + k;
        let mp = gim(part, &mut w, &q[r.clone()]).unwrap().clone();
        let cp = coriolis(part, &mut w, &q[r.clone()], &qd[r.clone()]).unwrap().clone();
        for i in 0..k {
            for j in 0..k {
                assert!((m.get(offset + i, offset + j) - mp.get(i, j)).abs() <= TOL);
                assert!((c.get(offset + i, offset + j) - cp.get(i, j)).abs() <= TOL);
            }
        }
        let tp = inverse_dynamics(part, &mut w, &q[r.clone()], &qd[r.clone()], &qdd[r.clone()]).unwrap().to_vec();
        assert!(close(&tau[r], &tp));
    }
    // no coupling between the two chains
    assert!((0..3).all(|i| (3..5).all(|j| m.get(i, j) == 0.0 && m.get(j, i) == 0.0 && c.get(i, j) == 0.0)));
}

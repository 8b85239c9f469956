//! How the GIM elements vary over the joint space: sweeps of one joint at a time about a
//! nominal configuration, and the sampled range of every element.
//!
//! Element i_rc (r ≥ c, 0-based) can only depend on joints c+1 … n−1 (the composite-body
//! form, eq. 7: i_rc = p_rᵀ M̃_r A_rc p_c involves no joint up to c), so element (r, c) is
//! swept along each of those joints; the last diagonal element i_{n−1,n−1} depends on none.

use crate::dynamics::{self, Workspace};
use crate::model::sampling::{ConfigurationSampler, JointSpace};
use crate::{Error, Result, Robot};

/// The range a joint is swept or sampled over: its limits, a revolute range clipped to
/// [−π, π]; without limits [−π, π] (revolute) or [0, 0.1] m (prismatic). The same rule as
/// [`crate::simulate::mean_gim_diagonal`].
///
/// ```
/// let robot = denoc::model::bundled("scara").unwrap();
/// let (lo, hi) = denoc::report::joint_range(&robot, 2); // the quill (m)
/// assert!(lo < hi && hi < 1.0);
/// ```
pub fn joint_range(robot: &Robot, joint: usize) -> (f64, f64) {
    robot.joints()[joint].sampling_range()
}

/// `count` configurations drawn uniformly (seeded, reproducible) from the joint ranges of
/// [`joint_range`], shrunk by `margin` (a fraction of each range) at both ends: the first
/// `count` of [`crate::model::sampling::ConfigurationSampler`] over
/// `JointSpace::Limits { margin }`.
///
/// ```
/// let robot = denoc::model::bundled("puma560").unwrap();
/// let qs = denoc::report::sample_configurations(&robot, 10, 0.1, 3);
/// assert_eq!((qs.len(), qs[0].len()), (10, 6));
/// assert_eq!(qs, denoc::report::sample_configurations(&robot, 10, 0.1, 3));
/// ```
pub fn sample_configurations(robot: &Robot, count: usize, margin: f64, seed: u64) -> Vec<Vec<f64>> {
    ConfigurationSampler::new(robot, JointSpace::Limits { margin }, seed).take(count).collect()
}

/// One element along one swept joint.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepLine {
    /// The swept joint (0-based).
    pub joint: usize,
    /// Its positions (rad or m), evenly spaced over [`joint_range`].
    pub positions: Vec<f64>,
    /// The element's value at each position (kg·m², kg·m or kg).
    pub values: Vec<f64>,
}

/// The sweeps of one lower-triangular element i_rc.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementSweep {
    /// Row r (0-based).
    pub row: usize,
    /// Column c ≤ r (0-based).
    pub col: usize,
    /// One line per joint the element may depend on (joints c+1 … n−1).
    pub lines: Vec<SweepLine>,
}

/// Sweep every lower-triangular element that may vary (column c < n−1) along each joint
/// k > c, one joint at a time, the others held at `nominal`; `points` positions per sweep.
///
/// Cost: (n−1)·`points` GIM evaluations (one sweep of joint k serves every element).
///
/// # Errors
/// As [`crate::dynamics::gim`] for a bad `nominal`; [`Error::InvalidOption`] for fewer than
/// 2 points, [`Error::TooLarge`] for more than [`super::MAX_SWEEP_POINTS`].
///
/// ```
/// let robot = denoc::model::bundled("saha2006-fig3").unwrap();
/// let sweeps = denoc::report::sweep_gim(&robot, &[0.0; 3], 41).unwrap();
/// assert_eq!(sweeps.len(), 5); // i11, i21, i22, i31, i32 (i33 depends on no joint)
/// let i32_ = sweeps.iter().find(|s| (s.row, s.col) == (2, 1)).unwrap();
/// let (lo, hi) = i32_.lines[0].values.iter().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
/// assert!(hi - lo > 1e-3); // i32 = I3zz + m3 (d3² + a2 d3 cos θ3) varies with θ3
/// ```
pub fn sweep_gim(robot: &Robot, nominal: &[f64], points: usize) -> Result<Vec<ElementSweep>> {
    let n = robot.dof();
    dynamics::check_vector(robot, "nominal configuration", nominal)?;
    if points < 2 {
        return Err(Error::InvalidOption {
            what: "points per GIM sweep".into(),
            value: points.to_string(),
            reason: "at least 2 are needed".into(),
        });
    }
    if points > super::MAX_SWEEP_POINTS {
        return Err(Error::TooLarge {
            what: "points per GIM sweep".into(),
            size: points as u64,
            limit: super::MAX_SWEEP_POINTS as u64,
            unit: "points",
            hint: None,
        });
    }
    let mut ws = Workspace::new(robot);
    // values[k][p] = GIM (row-major) with joint k at its p-th position
    let mut grids = Vec::with_capacity(n);
    for k in 1..n {
        let (lo, hi) = joint_range(robot, k);
        let positions: Vec<f64> = (0..points).map(|p| lo + (hi - lo) * p as f64 / (points - 1) as f64).collect();
        let mut q = nominal.to_vec();
        let mut gims = Vec::with_capacity(points);
        for &x in &positions {
            q[k] = x;
            gims.push(dynamics::gim(robot, &mut ws, &q)?.as_slice().to_vec());
        }
        grids.push((k, positions, gims));
    }
    let mut sweeps = Vec::new();
    for r in 0..n {
        for c in 0..=r.min(n.saturating_sub(2)) {
            let lines = grids
                .iter()
                .filter(|(k, _, _)| *k > c)
                .map(|(k, positions, gims)| SweepLine {
                    joint: *k,
                    positions: positions.clone(),
                    values: gims.iter().map(|g| g[r * n + c]).collect(),
                })
                .collect();
            sweeps.push(ElementSweep { row: r, col: c, lines });
        }
    }
    Ok(sweeps)
}

/// The sampled range of one element over the joint space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementRange {
    /// Row r (0-based).
    pub row: usize,
    /// Column c ≤ r (0-based).
    pub col: usize,
    /// Smallest value seen.
    pub min: f64,
    /// Largest value seen.
    pub max: f64,
}

impl ElementRange {
    /// max − min: the element's variation (0 for a configuration-invariant element, up to
    /// rounding). Sampled, so a lower bound of the true variation over the joint space.
    pub fn amplitude(&self) -> f64 {
        self.max - self.min
    }
}

/// The range of every lower-triangular element (row-major order: i11, i21, i22, i31, …)
/// over `samples` configurations drawn by [`sample_configurations`] (no margin) with `seed`.
///
/// # Errors
/// [`Error::InvalidOption`] for zero samples, [`Error::TooLarge`] for more than
/// [`crate::model::sampling::MAX_CONFIGURATIONS`].
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let ranges = denoc::report::sampled_ranges(&robot, 500, 1).unwrap();
/// assert!(ranges[0].amplitude() > 0.1);  // i11 has a cos θ2 term
/// assert!(ranges[2].amplitude() < 1e-12); // i22 is constant
/// ```
pub fn sampled_ranges(robot: &Robot, samples: usize, seed: u64) -> Result<Vec<ElementRange>> {
    if samples == 0 {
        return Err(Error::InvalidOption {
            what: "configurations of the GIM ranges".into(),
            value: "0".into(),
            reason: "at least 1 is needed".into(),
        });
    }
    crate::model::sampling::check_count("configurations of the GIM ranges", samples)?;
    let n = robot.dof();
    let mut ranges: Vec<ElementRange> = (0..n)
        .flat_map(|r| (0..=r).map(move |c| ElementRange { row: r, col: c, min: f64::INFINITY, max: f64::NEG_INFINITY }))
        .collect();
    let mut ws = Workspace::new(robot);
    for q in sample_configurations(robot, samples, 0.0, seed) {
        let gim = dynamics::gim(robot, &mut ws, &q)?;
        for e in &mut ranges {
            let v = gim.get(e.row, e.col);
            e.min = e.min.min(v);
            e.max = e.max.max(v);
        }
    }
    Ok(ranges)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand-made constant-GIM Fig. 3 arm of the test data.
    fn constant_fig3() -> Robot {
        crate::report::tests::constant_fig3()
    }

    /// Relative size below which an element's variation is rounding noise.
    const FLAT: f64 = 1e-12;

    #[test]
    fn sweeps_follow_the_structure_and_agree_with_the_kernel() {
        let robot = crate::model::bundled("puma560").unwrap();
        let nominal = [0.1, 0.2, -0.3, 0.4, 0.5, -0.6];
        let sweeps = sweep_gim(&robot, &nominal, 7).unwrap();
        // every element but i66; element (r, c) swept along joints c+1..6
        assert_eq!(sweeps.len(), 21 - 1);
        for s in &sweeps {
            assert_eq!(s.lines.iter().map(|l| l.joint).collect::<Vec<_>>(), (s.col + 1..6).collect::<Vec<_>>());
        }
        // a value checked against the kernel at its configuration
        let s = sweeps.iter().find(|s| (s.row, s.col) == (3, 1)).unwrap();
        let line = &s.lines[2]; // swept joints 2..=5 (0-based): the third is joint 4 (the paper's joint 5)
        assert_eq!(line.joint, 4);
        let mut q = nominal.to_vec();
        q[line.joint] = line.positions[5];
        let mut ws = Workspace::new(&robot);
        let gim = dynamics::gim(&robot, &mut ws, &q).unwrap();
        assert_eq!(line.values[5], gim.get(3, 1));
        assert_eq!(line.positions[0], joint_range(&robot, 4).0);
    }

    #[test]
    fn the_constant_arm_has_flat_sweeps_and_the_original_does_not() {
        let flat = |robot: &Robot| {
            let ranges = sampled_ranges(robot, 300, 5).unwrap();
            let scale = ranges.iter().map(|e| e.max.abs()).fold(0.0, f64::max);
            ranges.iter().all(|e| e.amplitude() <= FLAT * scale)
        };
        assert!(flat(&constant_fig3()));
        assert!(!flat(&crate::model::bundled("saha2006-fig3").unwrap()));
        let sweeps = sweep_gim(&constant_fig3(), &[0.3, -1.0, 2.0], 25).unwrap();
        for line in sweeps.iter().flat_map(|s| &s.lines) {
            let (lo, hi) = line.values.iter().fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
            assert!(hi - lo <= FLAT, "joint {} varies by {}", line.joint + 1, hi - lo);
        }
    }

    #[test]
    fn configurations_stay_inside_the_shrunk_ranges() {
        let robot = crate::model::bundled("panda").unwrap();
        for q in sample_configurations(&robot, 50, 0.2, 9) {
            for (j, x) in q.iter().enumerate() {
                let (lo, hi) = joint_range(&robot, j);
                let m = 0.2 * (hi - lo);
                assert!(*x >= lo + m && *x <= hi - m, "joint {} at {x}", j + 1);
            }
        }
        assert!(sampled_ranges(&robot, 0, 1).is_err());
        assert!(sweep_gim(&robot, &[0.0; 7], 1).is_err());
        assert!(sweep_gim(&robot, &[0.0; 3], 5).is_err());
    }
}

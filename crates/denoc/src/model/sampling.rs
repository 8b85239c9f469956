//! Seeded random joint configurations: the one configuration sampler of the crate.
//!
//! Every joint is drawn uniformly and independently from a range ([`JointSpace`]): within
//! its limits as [`crate::model::Joint::sampling_range`] gives them — a revolute range
//! clipped to [−π, π], without limits [−π, π] for a revolute joint and [0, 0.1] m for a
//! prismatic one — shrunk by a margin, or, for statements over every configuration,
//! revolute joints over the full turn whatever their limits. The generator is ChaCha8
//! seeded with the caller's seed, so a seed gives the same configurations on every machine
//! and in every release; a configuration is drawn joint by joint, base to tip, one uniform
//! number per joint: `q_j = lo_j + (hi_j − lo_j) u`.
//!
//! Counts are bounded: [`configurations`] and [`check_count`] refuse more than
//! [`MAX_CONFIGURATIONS`] with [`Error::TooLarge`].

use crate::{Error, Result, Robot, Scalar};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// Most configurations one request may draw (each costs at least one kernel evaluation; a
/// million of a 7-joint arm hold 56 MB).
pub const MAX_CONFIGURATIONS: usize = 1_000_000;

/// Largest margin, as a fraction of a joint's range at each end (what is left is at least
/// 2 % of the range).
pub const MAX_MARGIN: f64 = 0.49;

/// Where each joint is drawn from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointSpace {
    /// Within [`crate::model::Joint::sampling_range`], shrunk by `margin` (a fraction of
    /// the range, clamped to [0, [`MAX_MARGIN`]]; not a number counts as 0) at both ends.
    Limits {
        /// Fraction of each range left out at each end.
        margin: f64,
    },
    /// Revolute joints over the full turn [−π, π] whatever their limits (the GIM, the
    /// Coriolis terms and the gravity vector are periodic, so properties claimed for every
    /// configuration are checked there); prismatic joints as `Limits { margin: 0.0 }`.
    FullTurn,
}

/// Draws configurations of one arm, one after another ([`Iterator`] of `Vec<f64>`, or
/// [`ConfigurationSampler::fill`] without allocating).
///
/// ```
/// use denoc::model::sampling::{ConfigurationSampler, JointSpace};
/// let puma = denoc::model::bundled("puma560").unwrap();
/// let mut sampler = ConfigurationSampler::new(&puma, JointSpace::Limits { margin: 0.1 }, 7);
/// let q = sampler.next().unwrap();
/// assert_eq!(q.len(), 6);
/// // every joint inside its limits, 10 % of the range away from either end
/// for (j, &x) in puma.joints().iter().zip(&q) {
///     let (lo, hi) = j.sampling_range();
///     assert!(x >= lo + 0.1 * (hi - lo) && x <= hi - 0.1 * (hi - lo));
/// }
/// ```
#[derive(Clone, Debug)]
pub struct ConfigurationSampler {
    ranges: Vec<(f64, f64)>,
    rng: ChaCha8Rng,
}

impl ConfigurationSampler {
    /// A sampler over `space` for `robot`, seeded with `seed`.
    pub fn new<S: Scalar>(robot: &Robot<S>, space: JointSpace, seed: u64) -> ConfigurationSampler {
        let ranges = robot
            .joints()
            .iter()
            .map(|j| match space {
                JointSpace::FullTurn if j.kind == crate::spatial::JointKind::Revolute => (-PI, PI),
                JointSpace::FullTurn => j.sampling_range(),
                JointSpace::Limits { margin } => {
                    let (lo, hi) = j.sampling_range();
                    let m = if margin.is_nan() { 0.0 } else { margin.clamp(0.0, MAX_MARGIN) } * (hi - lo);
                    (lo + m, hi - m)
                }
            })
            .collect();
        ConfigurationSampler { ranges, rng: ChaCha8Rng::seed_from_u64(seed) }
    }

    /// The range `(lo, hi)` of each joint, base to tip.
    ///
    /// ```
    /// use denoc::model::sampling::{ConfigurationSampler, JointSpace};
    /// let scara = denoc::model::bundled("scara").unwrap();
    /// let sampler = ConfigurationSampler::new(&scara, JointSpace::FullTurn, 1);
    /// assert_eq!(sampler.ranges()[0], (-std::f64::consts::PI, std::f64::consts::PI));
    /// assert_eq!(sampler.ranges()[2], scara.joints()[2].sampling_range()); // the quill
    /// ```
    pub fn ranges(&self) -> &[(f64, f64)] {
        &self.ranges
    }

    /// Draw the next configuration into `q` (its first `dof` entries; a shorter `q` takes
    /// the first joints only and the draws of the others are skipped).
    pub fn fill(&mut self, q: &mut [f64]) {
        for (k, &(lo, hi)) in self.ranges.iter().enumerate() {
            let x = lo + (hi - lo) * self.rng.gen::<f64>();
            if let Some(slot) = q.get_mut(k) {
                *slot = x;
            }
        }
    }
}

impl Iterator for ConfigurationSampler {
    type Item = Vec<f64>;

    /// The next configuration (never `None`).
    fn next(&mut self) -> Option<Vec<f64>> {
        let mut q = vec![0.0; self.ranges.len()];
        self.fill(&mut q);
        Some(q)
    }
}

/// Refuse a request for more than [`MAX_CONFIGURATIONS`] configurations; `what` says what
/// they are for (e.g. `"verification samples"`).
///
/// # Errors
/// [`Error::TooLarge`] with unit `"configurations"`.
///
/// ```
/// use denoc::model::sampling::{check_count, MAX_CONFIGURATIONS};
/// assert!(check_count("verification samples", 2000).is_ok());
/// assert!(matches!(check_count("verification samples", MAX_CONFIGURATIONS + 1),
///     Err(denoc::Error::TooLarge { unit: "configurations", .. })));
/// ```
pub fn check_count(what: &str, count: usize) -> Result<()> {
    if count > MAX_CONFIGURATIONS {
        return Err(Error::TooLarge {
            what: what.to_string(),
            size: count as u64,
            limit: MAX_CONFIGURATIONS as u64,
            unit: "configurations",
            hint: None,
        });
    }
    Ok(())
}

/// `count` configurations of `robot` drawn over `space` with `seed` (the first `count`
/// items of [`ConfigurationSampler`]).
///
/// # Errors
/// [`Error::TooLarge`] past [`MAX_CONFIGURATIONS`] (see [`check_count`]).
///
/// ```
/// use denoc::model::sampling::{configurations, JointSpace};
/// let puma = denoc::model::bundled("puma560").unwrap();
/// let qs = configurations(&puma, 100, JointSpace::FullTurn, 3).unwrap();
/// assert_eq!((qs.len(), qs[0].len()), (100, 6));
/// // the same seed gives the same configurations, another seed others
/// assert_eq!(qs, configurations(&puma, 100, JointSpace::FullTurn, 3).unwrap());
/// assert_ne!(qs, configurations(&puma, 100, JointSpace::FullTurn, 4).unwrap());
/// // the full turn: some joint 1 angle beyond ±170° although the PUMA's limit is ±160°
/// assert!(qs.iter().any(|q| q[0].abs() > 170f64.to_radians()));
/// ```
pub fn configurations<S: Scalar>(
    robot: &Robot<S>,
    count: usize,
    space: JointSpace,
    seed: u64,
) -> Result<Vec<Vec<f64>>> {
    check_count("configurations", count)?;
    Ok(ConfigurationSampler::new(robot, space, seed).take(count).collect())
}

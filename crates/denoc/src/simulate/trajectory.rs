//! Reference trajectories: per-joint point-to-point profiles (quintic polynomial, trapezoidal
//! velocity), their multi-joint synchronised form, set-points, and a demo move per bundled arm.
//!
//! A profile runs from t = 0 to its duration T and holds its end point afterwards (and its
//! start point before 0).

use crate::text::round_trip;
use crate::{Error, Result, Robot};
use serde::{Deserialize, Serialize};

/// The reference state at one time: q_ref, q̇_ref, q̈_ref, one entry per joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// Reference positions (rad, m).
    pub q: Vec<f64>,
    /// Reference velocities (rad/s, m/s).
    pub qd: Vec<f64>,
    /// Reference accelerations (rad/s², m/s²).
    pub qdd: Vec<f64>,
}

impl Reference {
    /// A zero reference for `n` joints (the buffer [`ReferenceTrajectory::sample`] fills).
    pub fn zeros(n: usize) -> Self {
        Reference { q: vec![0.0; n], qd: vec![0.0; n], qdd: vec![0.0; n] }
    }
}

/// A joint-space reference q_ref(t) with its first two derivatives.
pub trait ReferenceTrajectory {
    /// Number of joints.
    fn dof(&self) -> usize;
    /// Time (s) after which the reference stands still.
    fn duration(&self) -> f64;
    /// Write q_ref, q̇_ref, q̈_ref at time `t` into `out` (sized [`ReferenceTrajectory::dof`]);
    /// must not allocate.
    fn sample(&self, t: f64, out: &mut Reference);
}

/// Position, velocity and acceleration of one joint's profile at one time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ProfilePoint {
    /// Position (rad, m).
    pub q: f64,
    /// Velocity (rad/s, m/s).
    pub qd: f64,
    /// Acceleration (rad/s², m/s²).
    pub qdd: f64,
}

impl ProfilePoint {
    /// A point at rest at position `q`.
    pub fn at_rest(q: f64) -> Self {
        ProfilePoint { q, qd: 0.0, qdd: 0.0 }
    }
}

fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite { what: what.to_string(), index, value: values[index] }),
    }
}

fn check_duration(duration: f64) -> Result<()> {
    if duration.is_finite() && duration > 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidOption {
            what: "profile duration".into(),
            value: round_trip(duration),
            reason: "must be a positive number of seconds".into(),
        })
    }
}

/// Quintic polynomial profile between two states (position, velocity, acceleration) in time T.
///
/// With s = t/T ∈ [0, 1], Δ = q₁ − q₀ and the end velocities and accelerations scaled to the
/// unit interval (v̄ = vT, ā = aT²):
///
/// ```text
/// q(s) = c₀ + c₁ s + c₂ s² + c₃ s³ + c₄ s⁴ + c₅ s⁵
/// c₀ = q₀,  c₁ = v̄₀,  c₂ = ā₀/2
/// c₃ = 10Δ − 6v̄₀ − 4v̄₁ − (3ā₀ − ā₁)/2
/// c₄ = −15Δ + 8v̄₀ + 7v̄₁ + (3ā₀ − 2ā₁)/2
/// c₅ = 6Δ − 3(v̄₀ + v̄₁) + (ā₁ − ā₀)/2
/// ```
/// the unique quintic meeting the six boundary conditions. At rest at both ends it is
/// q = q₀ + Δ (10s³ − 15s⁴ + 6s⁵), with peak velocity 15Δ/(8T) at s = ½ and peak
/// acceleration 10Δ/(√3 T²) at s = ½ ∓ √3/6.
///
/// ```
/// use denoc::simulate::{ProfilePoint, Quintic};
/// let p = Quintic::rest_to_rest(0.0, 1.0, 2.0).unwrap();
/// assert!((p.sample(1.0).q - 0.5).abs() < 1e-15);
/// assert!((p.sample(1.0).qd - 15.0 / 16.0).abs() < 1e-14);
/// assert_eq!(p.sample(5.0), ProfilePoint::at_rest(1.0));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quintic {
    /// Coefficients c₀ … c₅ in the normalised time s = t/T.
    coefficients: [f64; 6],
    duration: f64,
    end: ProfilePoint,
}

impl Quintic {
    /// The quintic from `start` to `end` in `duration` seconds.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] for a duration that is not positive, [`Error::NonFinite`] for
    /// a non-finite boundary value.
    pub fn new(start: ProfilePoint, end: ProfilePoint, duration: f64) -> Result<Self> {
        check_duration(duration)?;
        check_finite("quintic boundary values", &[start.q, start.qd, start.qdd, end.q, end.qd, end.qdd])?;
        let t = duration;
        let d = end.q - start.q;
        let (v0, v1) = (start.qd * t, end.qd * t);
        let (a0, a1) = (start.qdd * t * t, end.qdd * t * t);
        let coefficients = [
            start.q,
            v0,
            0.5 * a0,
            10.0 * d - 6.0 * v0 - 4.0 * v1 - 0.5 * (3.0 * a0 - a1),
            -15.0 * d + 8.0 * v0 + 7.0 * v1 + 0.5 * (3.0 * a0 - 2.0 * a1),
            6.0 * d - 3.0 * (v0 + v1) + 0.5 * (a1 - a0),
        ];
        Ok(Quintic { coefficients, duration, end })
    }
    /// From `q0` to `q1` in `duration` seconds, at rest at both ends.
    ///
    /// # Errors
    /// As [`Quintic::new`].
    pub fn rest_to_rest(q0: f64, q1: f64, duration: f64) -> Result<Self> {
        Quintic::new(ProfilePoint::at_rest(q0), ProfilePoint::at_rest(q1), duration)
    }
    /// Shortest duration of a rest-to-rest quintic over `distance` keeping |q̇| ≤ `vmax` and
    /// |q̈| ≤ `amax`: T = max(15|Δ|/(8 v_max), sqrt(10|Δ|/(√3 a_max))). A limit of 0 or ∞
    /// is ignored.
    ///
    /// ```
    /// let t = denoc::simulate::Quintic::min_duration(1.0, 1.0, f64::INFINITY);
    /// assert!((t - 15.0 / 8.0).abs() < 1e-15);
    /// ```
    pub fn min_duration(distance: f64, vmax: f64, amax: f64) -> f64 {
        let d = distance.abs();
        let by_velocity = if vmax > 0.0 && vmax.is_finite() { 15.0 * d / (8.0 * vmax) } else { 0.0 };
        let by_acceleration =
            if amax > 0.0 && amax.is_finite() { (10.0 * d / (3f64.sqrt() * amax)).sqrt() } else { 0.0 };
        by_velocity.max(by_acceleration)
    }
    /// Duration T (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// Position, velocity and acceleration at time `t`: the polynomial on [0, T], the start
    /// state before 0 and the end state as given after T (a move that ends at rest holds its
    /// end position).
    pub fn sample(&self, t: f64) -> ProfilePoint {
        let big_t = self.duration;
        if t > big_t {
            return self.end;
        }
        // s clamped at 0: before the start the start state (c₀, c₁/T, 2c₂/T²) is returned
        let s = t.max(0.0) / big_t;
        let c = &self.coefficients;
        let q = c[0] + s * (c[1] + s * (c[2] + s * (c[3] + s * (c[4] + s * c[5]))));
        let dq = c[1] + s * (2.0 * c[2] + s * (3.0 * c[3] + s * (4.0 * c[4] + s * 5.0 * c[5])));
        let ddq = 2.0 * c[2] + s * (6.0 * c[3] + s * (12.0 * c[4] + s * 20.0 * c[5]));
        ProfilePoint { q, qd: dq / big_t, qdd: ddq / (big_t * big_t) }
    }
}

/// Trapezoidal-velocity profile, rest to rest: constant acceleration a to the cruise velocity
/// v, cruise, constant deceleration, over the duration T.
///
/// ```text
/// D = |q₁ − q₀|,  t_a = v / a
/// q(t) = q₀ + σ a t²/2                          0 ≤ t ≤ t_a
///      = q₀ + σ (v t − v²/(2a))                 t_a ≤ t ≤ T − t_a
///      = q₁ − σ a (T − t)²/2                    T − t_a ≤ t ≤ T         (σ = sign(q₁ − q₀))
/// ```
/// The shortest move under |q̇| ≤ v_max, |q̈| ≤ a_max takes T_min = D/v_max + v_max/a_max when
/// D ≥ v_max²/a_max (the velocity limit is reached), else T_min = 2 sqrt(D/a_max) (a triangle).
/// Given a longer T, the profile keeps a = a_max and lowers the cruise velocity to the root of
/// D = v (T − v/a): v = 2aD / (aT + sqrt(a²T² − 4aD)) (the cancellation-free form), so
/// v ≤ v_max holds for every T ≥ T_min.
///
/// ```
/// use denoc::simulate::Trapezoidal;
/// let p = Trapezoidal::new(0.0, 2.0, 1.0, 2.0, None).unwrap();
/// assert!((p.duration() - 2.5).abs() < 1e-15);       // 2/1 + 1/2
/// assert!((p.sample(1.25).qd - 1.0).abs() < 1e-15);   // cruising at v_max
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trapezoidal {
    q0: f64,
    q1: f64,
    /// Cruise speed v ≥ 0.
    velocity: f64,
    /// Acceleration magnitude a > 0 (or 0 for a move of zero length).
    acceleration: f64,
    /// Acceleration time t_a = v / a.
    blend: f64,
    duration: f64,
}

impl Trapezoidal {
    /// Shortest duration of a move over `distance` with |q̇| ≤ `vmax`, |q̈| ≤ `amax` (both > 0).
    ///
    /// ```
    /// // too short to reach the velocity limit: a triangle, 2 sqrt(D/a)
    /// let t = denoc::simulate::Trapezoidal::min_duration(0.5, 1.0, 2.0);
    /// assert!((t - 1.0).abs() < 1e-15);
    /// ```
    pub fn min_duration(distance: f64, vmax: f64, amax: f64) -> f64 {
        let d = distance.abs();
        if d >= vmax * vmax / amax {
            d / vmax + vmax / amax
        } else {
            2.0 * (d / amax).sqrt()
        }
    }
    /// The move from `q0` to `q1` under the velocity limit `vmax` and the acceleration
    /// `amax`, in the shortest time or in `duration` when given (and not shorter).
    ///
    /// # Errors
    /// [`Error::InvalidOption`] when a limit is not positive and finite; [`Error::Conflict`]
    /// when `duration` is shorter than [`Trapezoidal::min_duration`]; [`Error::NonFinite`] for
    /// a non-finite end.
    pub fn new(q0: f64, q1: f64, vmax: f64, amax: f64, duration: Option<f64>) -> Result<Self> {
        check_finite("trapezoidal profile ends", &[q0, q1])?;
        for (what, v) in [("velocity limit", vmax), ("acceleration limit", amax)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidOption {
                    what: format!("trapezoidal profile's {what}"),
                    value: round_trip(v),
                    reason: "must be a positive number".into(),
                });
            }
        }
        let d = (q1 - q0).abs();
        let t_min = Trapezoidal::min_duration(d, vmax, amax);
        let big_t = match duration {
            None => t_min,
            Some(t) => {
                check_duration(t)?;
                if t < t_min * (1.0 - 1e-12) {
                    return Err(Error::Conflict {
                        what: format!("a trapezoidal move of {d} in {t} s"),
                        reason: format!(
                            "it breaks the limits (velocity {vmax}, acceleration {amax}); it needs at least {t_min} s"
                        ),
                    });
                }
                t.max(t_min)
            }
        };
        if d == 0.0 {
            let duration = big_t.max(f64::MIN_POSITIVE);
            return Ok(Trapezoidal { q0, q1, velocity: 0.0, acceleration: 0.0, blend: 0.0, duration });
        }
        let a = amax;
        let disc = (a * a * big_t * big_t - 4.0 * a * d).max(0.0);
        let v = (2.0 * a * d / (a * big_t + disc.sqrt())).min(vmax);
        Ok(Trapezoidal { q0, q1, velocity: v, acceleration: a, blend: v / a, duration: big_t })
    }
    /// Duration T (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// Cruise speed v (≤ the velocity limit).
    pub fn cruise_velocity(&self) -> f64 {
        self.velocity
    }
    /// Acceleration time t_a = v/a (s).
    pub fn blend_time(&self) -> f64 {
        self.blend
    }
    /// Position, velocity and acceleration at time `t`.
    pub fn sample(&self, t: f64) -> ProfilePoint {
        let sigma = if self.q1 >= self.q0 { 1.0 } else { -1.0 };
        let (a, v, ta, big_t) = (self.acceleration, self.velocity, self.blend, self.duration);
        if t <= 0.0 || a == 0.0 {
            return ProfilePoint::at_rest(if t <= 0.0 { self.q0 } else { self.q1 });
        }
        if t >= big_t {
            return ProfilePoint::at_rest(self.q1);
        }
        if t < ta {
            ProfilePoint { q: self.q0 + sigma * 0.5 * a * t * t, qd: sigma * a * t, qdd: sigma * a }
        } else if t <= big_t - ta {
            ProfilePoint { q: self.q0 + sigma * (v * t - 0.5 * v * ta), qd: sigma * v, qdd: 0.0 }
        } else {
            let r = big_t - t;
            ProfilePoint { q: self.q1 - sigma * 0.5 * a * r * r, qd: sigma * a * r, qdd: -sigma * a }
        }
    }
}

/// One joint's profile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "profile", rename_all = "kebab-case")]
pub enum Profile {
    /// Quintic polynomial.
    Quintic(Quintic),
    /// Trapezoidal velocity.
    Trapezoidal(Trapezoidal),
}

impl Profile {
    /// Position, velocity and acceleration at time `t`.
    pub fn sample(&self, t: f64) -> ProfilePoint {
        match self {
            Profile::Quintic(p) => p.sample(t),
            Profile::Trapezoidal(p) => p.sample(t),
        }
    }
    /// Duration (s).
    pub fn duration(&self) -> f64 {
        match self {
            Profile::Quintic(p) => p.duration(),
            Profile::Trapezoidal(p) => p.duration(),
        }
    }
}

/// A synchronised point-to-point move of every joint: each joint has its own profile, all
/// start at t = 0 and arrive together at T.
///
/// ```
/// use denoc::simulate::{PointToPoint, Reference, ReferenceTrajectory};
/// let m = PointToPoint::quintic(&[0.0, 1.0], &[1.0, -1.0], 2.0).unwrap();
/// let mut r = Reference::zeros(2);
/// m.sample(2.0, &mut r);
/// assert!((r.q[0] - 1.0).abs() < 1e-15 && (r.q[1] + 1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointToPoint {
    start: Vec<f64>,
    goal: Vec<f64>,
    profiles: Vec<Profile>,
    duration: f64,
}

fn check_ends(start: &[f64], goal: &[f64]) -> Result<()> {
    if start.len() != goal.len() {
        return Err(Error::DimensionMismatch { what: "goal".into(), expected: start.len(), found: goal.len() });
    }
    check_finite("start", start)?;
    check_finite("goal", goal)
}

impl PointToPoint {
    /// Rest-to-rest quintics from `start` to `goal`, all joints in `duration` seconds.
    ///
    /// # Errors
    /// [`Error::DimensionMismatch`] when the lengths differ, [`Error::NonFinite`],
    /// [`Error::InvalidOption`] for a duration that is not positive.
    pub fn quintic(start: &[f64], goal: &[f64], duration: f64) -> Result<Self> {
        check_ends(start, goal)?;
        let profiles = start
            .iter()
            .zip(goal)
            .map(|(&a, &b)| Quintic::rest_to_rest(a, b, duration).map(Profile::Quintic))
            .collect::<Result<_>>()?;
        Ok(PointToPoint { start: start.to_vec(), goal: goal.to_vec(), profiles, duration })
    }
    /// Rest-to-rest quintics in the shortest common time that keeps every joint within its
    /// velocity and acceleration limits (the slowest joint sets T; see
    /// [`Quintic::min_duration`]), but not shorter than `min_duration`.
    ///
    /// # Errors
    /// As [`PointToPoint::quintic`]; [`Error::DimensionMismatch`] for limit vectors of the
    /// wrong length.
    pub fn quintic_within(start: &[f64], goal: &[f64], vmax: &[f64], amax: &[f64], min_duration: f64) -> Result<Self> {
        check_ends(start, goal)?;
        check_limits(start.len(), vmax, amax)?;
        let slowest = (0..start.len())
            .map(|i| Quintic::min_duration(goal[i] - start[i], vmax[i], amax[i]))
            .fold(min_duration, f64::max);
        PointToPoint::quintic(start, goal, slowest)
    }
    /// Trapezoidal-velocity moves from `start` to `goal`, synchronised: the common duration
    /// T is the longest of the joints' shortest times ([`Trapezoidal::min_duration`]) and of
    /// `duration` if given; every joint then keeps its own acceleration limit and slows its
    /// cruise velocity to arrive at T, so each joint respects its own limits.
    ///
    /// # Errors
    /// As [`PointToPoint::quintic`] and [`Trapezoidal::new`].
    ///
    /// ```
    /// use denoc::simulate::{PointToPoint, ReferenceTrajectory};
    /// let m = PointToPoint::trapezoidal(&[0.0, 0.0], &[2.0, 0.5], &[1.0, 1.0], &[2.0, 2.0], None).unwrap();
    /// assert!((m.duration() - 2.5).abs() < 1e-15); // joint 1 is the slowest
    /// ```
    pub fn trapezoidal(start: &[f64], goal: &[f64], vmax: &[f64], amax: &[f64], duration: Option<f64>) -> Result<Self> {
        check_ends(start, goal)?;
        check_limits(start.len(), vmax, amax)?;
        let mut big_t = duration.unwrap_or(0.0);
        for i in 0..start.len() {
            if !(vmax[i] > 0.0 && amax[i] > 0.0) {
                return Err(Error::InvalidOption {
                    what: format!("velocity and acceleration limits of joint {} for a trapezoidal move", i + 1),
                    value: format!("{} and {}", vmax[i], amax[i]),
                    reason: "must both be positive".into(),
                });
            }
            big_t = big_t.max(Trapezoidal::min_duration(goal[i] - start[i], vmax[i], amax[i]));
        }
        let big_t = if big_t > 0.0 { big_t } else { f64::MIN_POSITIVE };
        let profiles = (0..start.len())
            .map(|i| Trapezoidal::new(start[i], goal[i], vmax[i], amax[i], Some(big_t)).map(Profile::Trapezoidal))
            .collect::<Result<_>>()?;
        Ok(PointToPoint { start: start.to_vec(), goal: goal.to_vec(), profiles, duration: big_t })
    }
    /// Start positions.
    pub fn start(&self) -> &[f64] {
        &self.start
    }
    /// Goal positions.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }
    /// The joints' profiles.
    pub fn profiles(&self) -> &[Profile] {
        &self.profiles
    }
}

fn check_limits(n: usize, vmax: &[f64], amax: &[f64]) -> Result<()> {
    for (what, v) in [("velocity limits", vmax), ("acceleration limits", amax)] {
        if v.len() != n {
            return Err(Error::DimensionMismatch { what: what.into(), expected: n, found: v.len() });
        }
    }
    Ok(())
}

impl ReferenceTrajectory for PointToPoint {
    fn dof(&self) -> usize {
        self.profiles.len()
    }
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample(&self, t: f64, out: &mut Reference) {
        for (i, p) in self.profiles.iter().enumerate() {
            let s = p.sample(t);
            out.q[i] = s.q;
            out.qd[i] = s.qd;
            out.qdd[i] = s.qdd;
        }
    }
}

/// A constant reference (a step input when it differs from the initial state): q_ref = q*,
/// q̇_ref = q̈_ref = 0 at all times.
///
/// ```
/// use denoc::simulate::{Reference, ReferenceTrajectory, Setpoint};
/// let s = Setpoint::new(vec![0.5, -0.2]);
/// let mut r = Reference::zeros(2);
/// s.sample(3.0, &mut r);
/// assert_eq!(r.q, vec![0.5, -0.2]);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Setpoint {
    /// The set-point q* (rad, m).
    pub q: Vec<f64>,
}

impl Setpoint {
    /// Hold `q`.
    pub fn new(q: Vec<f64>) -> Self {
        Setpoint { q }
    }
}

impl ReferenceTrajectory for Setpoint {
    fn dof(&self) -> usize {
        self.q.len()
    }
    fn duration(&self) -> f64 {
        0.0
    }
    fn sample(&self, _t: f64, out: &mut Reference) {
        out.q.copy_from_slice(&self.q);
        out.qd.iter_mut().for_each(|v| *v = 0.0);
        out.qdd.iter_mut().for_each(|v| *v = 0.0);
    }
}

/// Duration (s) of every demo move.
pub const DEMO_DURATION: f64 = 2.0;

/// Start and goal of the demo move of each bundled arm: a reach across a good part of the
/// workspace that stays well inside every joint limit (checked by the tests).
const DEMOS: [(&str, &[f64], &[f64]); 9] = [
    ("planar-2r", &[-0.4, 0.8], &[0.9, -0.5]),
    ("planar-3r", &[-0.4, 0.8, -0.3], &[0.9, -0.5, 0.6]),
    // base turn, shoulder lift, elbow swing
    ("saha2006-fig3", &[0.0, 0.3, -0.6], &[1.2, 0.9, 0.5]),
    ("puma560", &[0.0, 0.4, -0.8, 0.0, 0.3, 0.0], &[1.0, 0.9, -0.2, 0.5, -0.4, 1.0]),
    // joint 3 prismatic (m)
    ("stanford", &[0.0, 0.3, 0.5, 0.0, 0.4, 0.0], &[0.9, -0.3, 0.9, 0.6, -0.3, 0.8]),
    // joint 3 prismatic (m)
    ("scara", &[-0.5, 0.8, 0.05, 0.0], &[0.6, -0.7, 0.15, 1.0]),
    ("ur5", &[0.0, -1.2, 1.0, -1.4, -1.57, 0.0], &[1.0, -0.8, 1.6, -2.0, -1.2, 0.8]),
    ("panda", &[0.0, -0.4, 0.0, -2.0, 0.0, 1.6, 0.8], &[0.8, 0.2, -0.4, -1.4, 0.5, 1.9, 0.2]),
    ("iiwa", &[0.0, 0.5, 0.0, -1.2, 0.0, 0.8, 0.0], &[0.9, 1.0, -0.4, -0.6, 0.5, 1.2, 0.6]),
];

/// The demo move of an arm: a rest-to-rest quintic over [`DEMO_DURATION`] seconds. For a
/// bundled arm (matched by [`Robot::name`] and joint count) a hand-picked reach well inside its
/// limits; for any other arm, a move from 30 % below to 30 % above the middle of each joint's
/// range (at most ±0.5 rad or ±0.05 m; revolute ranges clipped to [−π, π], a joint without
/// limits taken as [−π, π] or [0, 0.1] m).
///
/// # Errors
/// None in practice (the ends are finite); the `Result` is that of [`PointToPoint::quintic`].
///
/// ```
/// use denoc::simulate::{demo, ReferenceTrajectory};
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let m = demo(&robot).unwrap();
/// assert_eq!(m.dof(), 2);
/// assert_eq!(m.start(), &[-0.4, 0.8]);
/// ```
pub fn demo(robot: &Robot) -> Result<PointToPoint> {
    if let Some((_, start, goal)) = DEMOS.iter().find(|(name, s, _)| *name == robot.name() && s.len() == robot.dof()) {
        return PointToPoint::quintic(start, goal, DEMO_DURATION);
    }
    let (mut start, mut goal) = (Vec::with_capacity(robot.dof()), Vec::with_capacity(robot.dof()));
    for j in robot.joints() {
        let revolute = j.kind == crate::spatial::JointKind::Revolute;
        let (mut lo, mut hi) = match j.limits {
            Some(l) if l.lower.is_finite() && l.upper.is_finite() && l.lower < l.upper => (l.lower, l.upper),
            _ if revolute => (-std::f64::consts::PI, std::f64::consts::PI),
            _ => (0.0, 0.1),
        };
        if revolute {
            lo = lo.max(-std::f64::consts::PI);
            hi = hi.min(std::f64::consts::PI);
        }
        let cap = if revolute { 0.5 } else { 0.05 };
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let w = (0.3 * half).min(cap);
        start.push(mid - w);
        goal.push(mid + w);
    }
    PointToPoint::quintic(&start, &goal, DEMO_DURATION)
}

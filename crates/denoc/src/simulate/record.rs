//! The record of one simulation: sampled times, joint states, torques and the reference, the
//! limit events, written as CSV or (serde) JSON.

use super::integrator::IntegrationStats;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// A time series of joint-space vectors (one row of n values per sample), stored flat.
///
/// Serialized as nested arrays, one inner array per sample.
///
/// ```
/// let mut s = denoc::simulate::JointSeries::new(2);
/// s.push(&[1.0, 2.0]);
/// s.push(&[3.0, 4.0]);
/// assert_eq!(s.row(1), &[3.0, 4.0]);
/// assert_eq!(s.column(0).collect::<Vec<_>>(), vec![1.0, 3.0]);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "Vec<Vec<f64>>", try_from = "Vec<Vec<f64>>")]
pub struct JointSeries {
    dof: usize,
    data: Vec<f64>,
}

impl JointSeries {
    /// An empty series of `dof`-vectors.
    pub fn new(dof: usize) -> Self {
        JointSeries { dof, data: Vec::new() }
    }
    /// An empty series with room for `samples` rows (pushing that many does not allocate).
    pub fn with_capacity(dof: usize, samples: usize) -> Self {
        JointSeries { dof, data: Vec::with_capacity(dof * samples) }
    }
    /// Values per row.
    pub fn dof(&self) -> usize {
        self.dof
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len().checked_div(self.dof).unwrap_or(0)
    }
    /// No rows.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }
    /// Append a row (its length must be [`JointSeries::dof`]; extra values are ignored,
    /// missing ones are zero).
    pub fn push(&mut self, row: &[f64]) {
        for j in 0..self.dof {
            self.data.push(row.get(j).copied().unwrap_or(0.0));
        }
    }
    /// Row `k` (panics when k ≥ len).
    pub fn row(&self, k: usize) -> &[f64] {
        &self.data[k * self.dof..(k + 1) * self.dof]
    }
    /// Rows in order.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.data.chunks_exact(self.dof.max(1))
    }
    /// Joint `j`'s values over time.
    pub fn column(&self, j: usize) -> impl Iterator<Item = f64> + '_ {
        self.data.iter().skip(j).step_by(self.dof.max(1)).copied()
    }
    /// The last row, if any.
    pub fn last(&self) -> Option<&[f64]> {
        self.len().checked_sub(1).map(|k| self.row(k))
    }
}

impl From<JointSeries> for Vec<Vec<f64>> {
    fn from(s: JointSeries) -> Self {
        s.rows().map(<[f64]>::to_vec).collect()
    }
}

impl TryFrom<Vec<Vec<f64>>> for JointSeries {
    type Error = String;
    fn try_from(rows: Vec<Vec<f64>>) -> std::result::Result<Self, String> {
        let dof = rows.first().map_or(0, Vec::len);
        if let Some(k) = rows.iter().position(|r| r.len() != dof) {
            return Err(format!("row {k} has {} values, the first has {dof}", rows[k].len()));
        }
        Ok(JointSeries { dof, data: rows.concat() })
    }
}

/// What happened at a [`Event`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// The joint went below its lower position limit.
    LowerLimit,
    /// The joint went above its upper position limit.
    UpperLimit,
    /// The controller asked for more than the joint's torque limit; the torque was clipped.
    TorqueSaturation,
}

/// The first time a joint crossed one of its limits (limits are reported, not enforced).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Time (s). A position-limit crossing is located within the step by bisection on the
    /// integrator's interpolant (to 1e-9 of the step); a saturation is the first accepted step
    /// end or output sample at which the command exceeded the limit.
    pub time: f64,
    /// The joint, 0-based (joint `joint + 1` in human terms).
    pub joint: usize,
    /// Which limit.
    pub kind: EventKind,
    /// The limit's value (rad, m, N·m or N).
    pub limit: f64,
}

impl Event {
    /// A sentence for people, with the joint's name and 1-based number.
    ///
    /// ```
    /// use denoc::simulate::{Event, EventKind};
    /// let e = Event { time: 0.5, joint: 1, kind: EventKind::UpperLimit, limit: 1.2 };
    /// assert_eq!(e.describe(&["a".into(), "elbow".into()]), "t = 0.5 s: joint 2 (elbow) passed its upper limit 1.2");
    /// ```
    pub fn describe(&self, joint_names: &[String]) -> String {
        let name = joint_names.get(self.joint).map(String::as_str).unwrap_or("?");
        let what = match self.kind {
            EventKind::LowerLimit => "passed its lower limit",
            EventKind::UpperLimit => "passed its upper limit",
            EventKind::TorqueSaturation => "saturated at its torque limit",
        };
        format!("t = {} s: joint {} ({name}) {what} {}", self.time, self.joint + 1, self.limit)
    }
}

/// The record of one simulation, sampled at fixed output times (the last sample at the end
/// time). Row k of every series belongs to `time[k]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Name of the simulated arm.
    pub robot: String,
    /// Name of the controller ([`super::Controller::name`]).
    pub controller: String,
    /// Joint names, base to tip.
    pub joint_names: Vec<String>,
    /// Sample times (s).
    pub time: Vec<f64>,
    /// Joint positions q (rad, m).
    pub q: JointSeries,
    /// Joint velocities q̇ (rad/s, m/s).
    pub qd: JointSeries,
    /// Joint accelerations q̈ of the plant (rad/s², m/s²).
    pub qdd: JointSeries,
    /// Applied joint forces τ after saturation (N·m, N).
    pub tau: JointSeries,
    /// Reference positions q_ref.
    pub q_ref: JointSeries,
    /// Reference velocities q̇_ref.
    pub qd_ref: JointSeries,
    /// Reference accelerations q̈_ref.
    pub qdd_ref: JointSeries,
    /// First crossing of each position and torque limit, in time order.
    pub events: Vec<Event>,
    /// Work done by the integrator.
    pub stats: IntegrationStats,
}

/// Write `name` as a CSV field (quoted when it holds a comma, a quote or a line break).
fn csv_field(out: &mut impl Write, name: &str) -> std::io::Result<()> {
    if name.contains([',', '"', '\n', '\r']) {
        write!(out, "\"{}\"", name.replace('"', "\"\""))
    } else {
        write!(out, "{name}")
    }
}

impl Trajectory {
    /// An empty record for `joint_names.len()` joints with room for `samples` rows.
    pub fn with_capacity(robot: &str, controller: &str, joint_names: Vec<String>, samples: usize) -> Self {
        let n = joint_names.len();
        let series = || JointSeries::with_capacity(n, samples);
        Trajectory {
            robot: robot.to_string(),
            controller: controller.to_string(),
            joint_names,
            time: Vec::with_capacity(samples),
            q: series(),
            qd: series(),
            qdd: series(),
            tau: series(),
            q_ref: series(),
            qd_ref: series(),
            qdd_ref: series(),
            events: Vec::new(),
            stats: IntegrationStats::default(),
        }
    }
    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// The series in CSV column order, with their column prefixes.
    fn groups(&self) -> [(&'static str, &JointSeries); 7] {
        [
            ("q", &self.q),
            ("qd", &self.qd),
            ("qdd", &self.qdd),
            ("tau", &self.tau),
            ("q_ref", &self.q_ref),
            ("qd_ref", &self.qd_ref),
            ("qdd_ref", &self.qdd_ref),
        ]
    }
    /// Write the samples as CSV: a header `t, q_<joint>…, qd_<joint>…, qdd_<joint>…,
    /// tau_<joint>…, q_ref_<joint>…, qd_ref_<joint>…, qdd_ref_<joint>…` (joint names as in the
    /// model), then one line per sample. Numbers are written in Rust's shortest round-trip form,
    /// so reading them back gives the same `f64`s. Events are not in the CSV (see the JSON).
    ///
    /// # Errors
    /// The writer's I/O error.
    ///
    /// ```
    /// # use denoc::simulate::*;
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let reference = demo(&robot).unwrap();
    /// let options = SimulationOptions { duration: 0.1, output_step: 0.05, ..Default::default() };
    /// let run = simulate(&robot, &mut ZeroTorque, &reference, &[0.0, 0.0], &[0.0, 0.0], &options).unwrap();
    /// let mut csv = Vec::new();
    /// run.write_csv(&mut csv).unwrap();
    /// let text = String::from_utf8(csv).unwrap();
    /// assert!(text.starts_with("t,q_joint1,q_joint2,qd_joint1,"));
    /// assert_eq!(text.lines().count(), 1 + 3); // header, t = 0, 0.05, 0.1
    /// ```
    pub fn write_csv(&self, out: &mut impl Write) -> std::io::Result<()> {
        write!(out, "t")?;
        for (prefix, _) in self.groups() {
            for name in &self.joint_names {
                write!(out, ",")?;
                csv_field(out, &format!("{prefix}_{name}"))?;
            }
        }
        writeln!(out)?;
        for (k, t) in self.time.iter().enumerate() {
            write!(out, "{t}")?;
            for (_, series) in self.groups() {
                for v in series.row(k) {
                    write!(out, ",{v}")?;
                }
            }
            writeln!(out)?;
        }
        Ok(())
    }
    /// [`Trajectory::write_csv`] into a file.
    ///
    /// # Errors
    /// [`Error::Io`] naming the file.
    pub fn save_csv(&self, path: &Path) -> Result<()> {
        let io = |source| Error::Io { path: path.to_path_buf(), source };
        let mut file = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
        self.write_csv(&mut file).map_err(io)?;
        file.flush().map_err(io)
    }
    /// The record as pretty-printed JSON (every field, events and integrator statistics
    /// included; series as nested arrays, one per sample). Numbers are written in their
    /// shortest round-trip form; serde_json reads them back to within one unit in the last
    /// place (exactly with its `float_roundtrip` feature).
    ///
    /// ```
    /// # use denoc::simulate::*;
    /// let robot = denoc::model::bundled("planar-2r").unwrap();
    /// let reference = demo(&robot).unwrap();
    /// let options = SimulationOptions { duration: 0.1, output_step: 0.05, ..Default::default() };
    /// let run = simulate(&robot, &mut ZeroTorque, &reference, &[0.0, 0.0], &[0.0, 0.0], &options).unwrap();
    /// let back: Trajectory = serde_json::from_str(&run.to_json()).unwrap();
    /// assert_eq!((back.len(), &back.joint_names), (run.len(), &run.joint_names));
    /// let close = |a: &JointSeries, b: &JointSeries| {
    ///     a.rows().flatten().zip(b.rows().flatten()).all(|(x, y)| (x - y).abs() <= 1e-15 * x.abs().max(1e-300))
    /// };
    /// assert!(close(&back.q, &run.q) && close(&back.tau, &run.tau));
    /// ```
    pub fn to_json(&self) -> String {
        // a struct of strings, numbers and vectors always serializes
        crate::json::to_string_pretty(self).unwrap_or_default()
    }
    /// [`Trajectory::to_json`] into a file.
    ///
    /// # Errors
    /// [`Error::Io`] naming the file.
    pub fn save_json(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.to_json()).map_err(|source| Error::Io { path: path.to_path_buf(), source })
    }
}

//! Static balance as linear equations, and exact bounds on how much a GIM and a gravity
//! vector can vary.
//!
//! # Balance
//! The gravity torque `g_i(q)` of joint i is linear in the masses and first moments
//! `(m_k, h_k)` of the links k ≥ i (it is the derivative of the potential energy
//! `V = −Σ_k g·(m_k p_k + R_k h_k)`), and has degree ≤ 1 in every joint: trigonometric degree
//! for revolute joints, polynomial degree for prismatic ones (each rotation and each
//! displacement enters `p_k` and `R_k` once). So "g_i ≡ 0" is the homogeneous linear system
//! "every Fourier coefficient of g_i is zero, the constant one included". Column (k, p) of
//! that system is the gravity of the arm cut after link k with link k carrying the unit
//! parameter e_p alone, sampled on 3 angles per revolute joint and {−1, 1} m per prismatic
//! joint and transformed exactly, as [`super::analyze`] does for the whole arm. Inertia
//! columns are zero: gravity does not see them.
//!
//! # Exact bounds
//! [`exact_bounds`] transforms the new arm's own GIM and gravity samples (not the linear
//! system the design was solved with) and bounds `|M_ij(q) − M̄_ij|` by the sum of the
//! magnitudes of the non-constant coefficients of element (i, j), and `|g_i(q)|` by the sum
//! of all of its coefficients: bounds over the *whole* joint space, not over samples.

use super::fourier::{Axis, Grid};
use super::invariance::{unit_arm, RowKey};
use super::{check_grid_size, gim_columns, rest_positions, AnalyzeOptions, StandardParameter};
use crate::dynamics::{self, Workspace};
use crate::spatial::JointKind;
use crate::{Error, Result, Robot};
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// The linear system `B π = 0` whose solutions make chosen gravity torques identically zero
/// ([`balance_system`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BalanceSystem {
    /// The joints (0-based) whose gravity torque must vanish.
    pub joints: Vec<usize>,
    /// rows × 10n: `B π` are the Fourier coefficients of those torques for parameters π.
    pub b: DMatrix<f64>,
    /// Per row: the joint (1-based) and the basis function, e.g. `cos(q2)`.
    pub rows: Vec<(usize, String)>,
}

/// The balance system of `joints` (0-based; empty means every joint).
///
/// # Errors
/// [`Error::OutOfRange`] for a joint the arm does not have, [`Error::TooLarge`] for a grid larger than the
/// default limit of the numeric analysis.
///
/// ```
/// use denoc::analysis::balance_system;
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let sys = balance_system(&robot, &[]).unwrap();
/// let pi = denoc::analysis::standard_parameters(&robot);
/// // the arm in a vertical plane is not balanced: some coefficient is not zero
/// assert!((&sys.b * &pi).amax() > 1.0);
/// // only first moments and masses enter
/// assert!((0..20).filter(|j| j % 10 >= 4).all(|j| sys.b.column(j).amax() == 0.0));
/// ```
pub fn balance_system(robot: &Robot, joints: &[usize]) -> Result<BalanceSystem> {
    let n = robot.dof();
    let joints: Vec<usize> = if joints.is_empty() { (0..n).collect() } else { joints.to_vec() };
    if let Some(&k) = joints.iter().find(|&&k| k >= n) {
        return Err(Error::OutOfRange {
            what: "joint",
            index: k + 1,
            count: n,
            arm: format!("arm '{}'", robot.name()),
        });
    }
    let options = AnalyzeOptions::default();
    let mut entries: BTreeMap<RowKey, Vec<(usize, f64)>> = BTreeMap::new();
    for k in 0..n {
        let mass = unit_gravity(robot, k, StandardParameter::M, n, &options)?;
        for (p, &param) in StandardParameter::ALL.iter().enumerate().take(4) {
            let mut values = if p == 0 { mass.clone() } else { unit_gravity(robot, k, param, n, &options)? };
            if p > 0 {
                for (key, v) in &mass {
                    *values.entry(key.clone()).or_insert(0.0) -= v;
                }
            }
            let scale = values.values().fold(0.0f64, |a, v| a.max(v.abs()));
            for (key, v) in values {
                if joints.contains(&key.0) && v.abs() > options.tolerance * scale {
                    entries.entry(key).or_default().push((10 * k + p, v));
                }
            }
        }
    }
    let kinds: Vec<JointKind> = robot.joints().iter().map(|j| j.kind).collect();
    let mut b = DMatrix::zeros(entries.len(), 10 * n);
    let mut rows = Vec::with_capacity(entries.len());
    for (i, (key, cols)) in entries.iter().enumerate() {
        for &(j, v) in cols {
            b[(i, j)] = v;
        }
        let term = super::Term { index: key.2.clone(), wave: key.3, coefficient: 1.0 };
        rows.push((key.0 + 1, super::fourier::basis_text(&kinds, &term).unwrap_or_else(|| "1".to_string())));
    }
    Ok(BalanceSystem { joints, b, rows })
}

/// Gravity coefficients of the arm cut after link k, link k carrying `param` alone, keyed
/// as GIM rows are (row = column = the joint).
fn unit_gravity(
    robot: &Robot,
    k: usize,
    param: StandardParameter,
    n: usize,
    options: &AnalyzeOptions,
) -> Result<BTreeMap<RowKey, f64>> {
    let unit = unit_arm(robot, k, param);
    let grid = gravity_grid(&unit, options)?;
    let kinds: Vec<JointKind> = unit.joints().iter().map(|j| j.kind).collect();
    let mut out = BTreeMap::new();
    for i in 0..unit.dof() {
        let (poly, _) = grid.terms(i, &kinds, 0.0, |_| true);
        for t in poly.terms {
            let mut index = t.index;
            index.resize(n, 0);
            out.insert((i, i, index, t.wave), t.coefficient);
        }
    }
    Ok(out)
}

/// The gravity vector sampled on its exact grid and transformed to coefficients.
fn gravity_grid(robot: &Robot, options: &AnalyzeOptions) -> Result<Grid> {
    let mut grid = gravity_samples(robot, options)?;
    grid.transform();
    Ok(grid)
}

/// The gravity vector sampled on its exact grid: 3 angles per revolute joint, {−1, 1} m per
/// prismatic joint (degree ≤ 1 in every joint), not yet transformed.
pub(crate) fn gravity_samples(robot: &Robot, options: &AnalyzeOptions) -> Result<Grid> {
    let n = robot.dof();
    let axes: Vec<Axis> = (0..n).map(|k| Axis::for_joint(k, robot.joints()[k].kind, 1)).collect();
    check_grid_size(robot, &axes, options.max_grid_points, "gravity")?;
    let rest = rest_positions(robot);
    let mut ws = Workspace::new(robot);
    let mut failure = None;
    let grid = Grid::sample(axes, &rest, n, |positions, out| {
        match dynamics::gravity_from_positions(robot, &mut ws, positions) {
            Ok(g) => out.copy_from_slice(g),
            Err(e) => failure = Some(e),
        }
    });
    match failure {
        Some(e) => Err(e),
        None => Ok(grid),
    }
}

/// Bounds over the whole joint space from an arm's exact Fourier coefficients
/// ([`exact_bounds`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ExactBounds {
    /// The constant coefficient of every GIM element: its mean over the joint space
    /// (revolute joints over a turn, prismatic ones over [−1, 1] m).
    pub gim_mean: DMatrix<f64>,
    /// `gim_variation[(i, j)] ≥ max_q |M_ij(q) − gim_mean[(i, j)]|`: the sum of the
    /// magnitudes of the non-constant coefficients (prismatic joints over [−1, 1] m).
    pub gim_variation: DMatrix<f64>,
    /// `gravity[i] ≥ max_q |g_i(q)|` (same ranges): the sum of the magnitudes of all of its
    /// coefficients.
    pub gravity: Vec<f64>,
}

/// The exact-coefficient bounds of `robot`'s GIM and gravity (module documentation).
///
/// # Errors
/// [`Error::TooLarge`] for a grid larger than the default limit of the numeric analysis.
///
/// ```
/// let robot = denoc::model::bundled("planar-2r").unwrap();
/// let b = denoc::analysis::exact_bounds(&robot).unwrap();
/// // i11 = const + 2 m2 l1 c2x cos(q2): varies; i22 does not
/// assert!(b.gim_variation[(0, 0)] > 0.1 && b.gim_variation[(1, 1)] < 1e-14);
/// assert!(b.gravity[0] > 1.0); // a vertical planar arm is not balanced
/// ```
pub fn exact_bounds(robot: &Robot) -> Result<ExactBounds> {
    let n = robot.dof();
    let options = AnalyzeOptions::default();
    let kinds: Vec<JointKind> = robot.joints().iter().map(|j| j.kind).collect();
    let mut gim_mean = DMatrix::zeros(n, n);
    let mut gim_variation = DMatrix::zeros(n, n);
    for (c, column) in gim_columns(robot, options.max_grid_points, false)?.iter().enumerate() {
        for o in 0..column.grid.outputs {
            let (poly, _) = column.grid.terms(o, &kinds, 0.0, |_| true);
            let mean = poly.constant();
            let variation: f64 =
                poly.terms.iter().filter(|t| !t.is_constant()).map(|t| t.coefficient.abs()).sum::<f64>();
            let r = c + o;
            gim_mean[(r, c)] = mean;
            gim_mean[(c, r)] = mean;
            gim_variation[(r, c)] = variation;
            gim_variation[(c, r)] = variation;
        }
    }
    let grid = gravity_grid(robot, &options)?;
    let gravity = (0..n)
        .map(|i| grid.terms(i, &kinds, 0.0, |_| true).0.terms.iter().map(|t| t.coefficient.abs()).sum())
        .collect();
    Ok(ExactBounds { gim_mean, gim_variation, gravity })
}

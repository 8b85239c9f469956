//! The sampling grids of the numeric analysis: every column of the GIM on the product grid
//! of its joints and the gravity vector on its own grid, transformed to exact coefficients
//! (see the module documentation of [`super`]), with the best samples as starting points of
//! the extremum search.

use super::fourier::{self, Axis, Grid};
use super::summary::summarize;
use super::{balance, AnalyzeOptions, GravityAnalysis, TrigPoly};
use crate::dynamics::{self, Workspace};
use crate::spatial::JointKind;
use crate::spatial::JointPosition;
use crate::{Error, Result, Robot};

/// Starting points for the extremum search: the best grid samples.
#[derive(Clone, Debug, Default)]
pub(crate) struct Starts {
    pub(super) max: Vec<Vec<f64>>,
    pub(super) min: Vec<Vec<f64>>,
}

/// How many grid samples start the search for a maximum (and as many for a minimum).
const STARTS: usize = 4;

/// Column c of the GIM on its grid (joints c+1..n−1), transformed to coefficients.
pub(crate) struct Column {
    /// Outputs `o = r − c` for rows r = c..n−1.
    pub grid: Grid,
    /// Largest |sample| of each output, before the transform.
    pub max_abs: Vec<f64>,
    /// Starting points of each output's extremum search (empty unless asked).
    pub starts: Vec<Starts>,
}

impl Column {
    pub(super) fn max_abs(&self, o: usize) -> f64 {
        self.max_abs.get(o).copied().unwrap_or(0.0)
    }
}

/// The zero position of every joint.
pub(crate) fn rest_positions(robot: &Robot) -> Vec<JointPosition<f64>> {
    robot
        .joints()
        .iter()
        .map(|j| match j.kind {
            JointKind::Revolute => JointPosition::Angle { cos: 1.0, sin: 0.0 },
            JointKind::Prismatic => JointPosition::Displacement(0.0),
        })
        .collect()
}

/// Every column of the GIM sampled and transformed (see the module documentation).
///
/// One pass over the grid of column 0 (joints 1..n−1) serves every column: the grid of
/// column c (joints c+1..n−1) is its leading block, the points whose coordinates in joints
/// 1..=c are at their first sample — values on which column c does not depend.
pub(crate) fn gim_columns(robot: &Robot, max_grid_points: usize, with_starts: bool) -> Result<Vec<Column>> {
    let n = robot.dof();
    if n == 0 {
        return Ok(Vec::new());
    }
    let rest = rest_positions(robot);
    let axes_from =
        |c: usize| -> Vec<Axis> { (c + 1..n).map(|k| Axis::for_joint(k, robot.joints()[k].kind, 2)).collect() };
    let full = axes_from(0);
    check_grid_size(robot, &full, max_grid_points, "GIM")?;
    let mut grids: Vec<Grid> = (0..n).map(|c| Grid::zeros(axes_from(c), n - c)).collect();
    let mut ws = Workspace::new(robot);
    let mut failure = None;
    fourier::for_each_point(&full, &rest, |p, positions| {
        match dynamics::gim_from_positions(robot, &mut ws, positions) {
            Ok(gim) => {
                for (c, grid) in grids.iter_mut().enumerate().take_while(|(_, g)| p < g.points) {
                    for o in 0..n - c {
                        grid.set(o, p, gim.get(c + o, c));
                    }
                }
            }
            Err(e) => failure = Some(e),
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    for grid in &grids {
        for o in 0..grid.outputs {
            if let Some(p) = (0..grid.points).find(|&p| !grid.sample_value(o, p).is_finite()) {
                return Err(Error::NonFinite {
                    what: format!("{}: the GIM sampled on the analysis grid", robot.source()),
                    index: p,
                    value: grid.sample_value(o, p),
                });
            }
        }
    }
    Ok(grids
        .into_iter()
        .map(|mut grid| {
            let max_abs = (0..grid.outputs).map(|o| grid.max_abs_sample(o)).collect();
            let starts =
                if with_starts { (0..grid.outputs).map(|o| grid_starts(&grid, o, n)).collect() } else { Vec::new() };
            grid.transform();
            Column { grid, max_abs, starts }
        })
        .collect())
}

/// Starting points for the maximum (and minimum) of output `o`: the `STARTS` largest
/// (smallest) discrete local maxima (minima) of the samples over the grid's neighbours —
/// periodic along revolute axes — so that different basins are tried.
fn grid_starts(grid: &Grid, o: usize, n: usize) -> Starts {
    let values: Vec<f64> = (0..grid.points).map(|p| grid.sample_value(o, p)).collect();
    let eps = 1e-12 * values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    // stride of each axis (last fastest)
    let mut strides = vec![1usize; grid.axes.len()];
    for a in (0..grid.axes.len().saturating_sub(1)).rev() {
        strides[a] = strides[a + 1] * grid.axes[a + 1].len();
    }
    let pick = |sign: f64| -> Vec<Vec<f64>> {
        let v = |p: usize| sign * values[p];
        // q beats p when clearly larger, or equal within eps and earlier (one winner per plateau)
        let beats = |q: usize, p: usize| v(q) > v(p) + eps || ((v(q) - v(p)).abs() <= eps && q < p);
        let mut peaks: Vec<(f64, usize)> = (0..grid.points)
            .filter(|&p| {
                grid.axes.iter().zip(&strides).all(|(axis, &stride)| {
                    let len = axis.len();
                    let i = (p / stride) % len;
                    let periodic = axis.kind == JointKind::Revolute && len > 1;
                    let up = if i + 1 < len { Some(p + stride) } else { periodic.then(|| p - i * stride) };
                    let down = if i > 0 { Some(p - stride) } else { periodic.then(|| p + (len - 1) * stride) };
                    [up, down].iter().flatten().all(|&q| !beats(q, p))
                })
            })
            .map(|p| (v(p), p))
            .collect();
        peaks.sort_by(|a, b| b.0.total_cmp(&a.0));
        peaks.iter().take(STARTS).map(|&(_, p)| grid.point_values(p, n)).collect()
    };
    Starts { max: pick(1.0), min: pick(-1.0) }
}

/// Refuse grids larger than the limit, saying the size, the limit and what to do.
pub(crate) fn check_grid_size(robot: &Robot, axes: &[Axis], max_grid_points: usize, what: &str) -> Result<()> {
    let points = Grid::size(axes);
    if points > max_grid_points {
        return Err(Error::TooLarge {
            what: format!("{}: the numeric {what} analysis of this {}-joint arm", robot.source(), robot.dof()),
            size: points as u64,
            limit: max_grid_points as u64,
            unit: "grid points",
            hint: Some("analyse a sub-chain, raise the grid limit, or use the symbolic route".to_string()),
        });
    }
    Ok(())
}

/// The gravity vector on the grid of 3 angles per revolute joint and {−1, 1} m per prismatic
/// joint, with per-component scales `|g| m̃_i L` (revolute) and `|g| m̃_i` (prismatic).
pub(super) fn gravity_analysis(
    robot: &Robot,
    kinds: &[JointKind],
    limits: &[Option<(f64, f64)>],
    options: &AnalyzeOptions,
) -> Result<(Vec<GravityAnalysis>, usize)> {
    let n = robot.dof();
    let mut grid = balance::gravity_samples(robot, options)?;
    let starts: Vec<Starts> = (0..n).map(|o| grid_starts(&grid, o, n)).collect();
    grid.transform();
    // reach L: sum of joint offsets, the largest mass-centre offset, 1 m per prismatic joint
    let reach = robot.joints().iter().map(|j| j.placement.translation.norm()).sum::<f64>()
        + robot.links().iter().map(|l| l.inertial.com.norm()).fold(0.0, f64::max)
        + kinds.iter().filter(|&&k| k == JointKind::Prismatic).count() as f64;
    let g = robot.gravity().norm();
    let mut composite_mass = 0.0;
    let mut out = Vec::with_capacity(n);
    for i in (0..n).rev() {
        composite_mass += robot.links()[i].inertial.mass;
        let scale = g * composite_mass * if kinds[i] == JointKind::Revolute { reach } else { 1.0 };
        let (poly, _) = grid.terms(i, kinds, options.tolerance * scale, |_| true);
        let poly = if scale > 0.0 { poly } else { TrigPoly { kinds: kinds.to_vec(), terms: Vec::new() } };
        out.push(GravityAnalysis { joint: i + 1, value: summarize(poly, scale, limits, &starts[i]) });
    }
    out.reverse();
    Ok((out, grid.points))
}

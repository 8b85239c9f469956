//! The report's charts, built from its data: GIM sweeps, tracking errors, step responses
//! (under the shared gains and under each arm's own), and the trade-off curve of a redesign.

use super::design::DesignSection;
use super::plots::{LineChart, Series, Style};
use super::ReportData;
use crate::design::simplify::Pareto;
use crate::spatial::JointKind;
use crate::Robot;

/// `i21`, or `i10,3` when the arm has ten joints or more (1-based, row first).
pub fn element_name(row: usize, col: usize, dof: usize) -> String {
    if dof >= 10 {
        format!("i{},{}", row + 1, col + 1)
    } else {
        format!("i{}{}", row + 1, col + 1)
    }
}

/// Unit of a joint's position.
pub fn position_unit(robot: &Robot, joint: usize) -> &'static str {
    match robot.joints()[joint].kind {
        JointKind::Revolute => "rad",
        JointKind::Prismatic => "m",
    }
}

/// Unit of GIM element (r, c): kg·m² between revolute joints, kg·m across kinds, kg between
/// prismatic ones.
pub fn element_unit(robot: &Robot, row: usize, col: usize) -> &'static str {
    let prismatic = |j: usize| robot.joints()[j].kind == JointKind::Prismatic;
    match (prismatic(row), prismatic(col)) {
        (false, false) => "kg·m²",
        (true, true) => "kg",
        _ => "kg·m",
    }
}

/// Title of the sweep chart of element (r, c).
pub fn gim_title(row: usize, col: usize, dof: usize) -> String {
    format!("GIM element {} along each joint", element_name(row, col, dof))
}

/// Title of the tracking-error chart of `joint` under the controller named `law`.
pub fn tracking_title(joint: usize, law: &str) -> String {
    format!("Tracking error of joint {} under {law}", joint + 1)
}

/// Title of the step-response chart of `joint` for the arm `arm`.
pub fn step_title(joint: usize, configurations: usize, arm: &str) -> String {
    format!("Step responses of joint {} from {configurations} configurations: {arm}", joint + 1)
}

/// Human name of an independent-joint law.
pub fn law_name(kind: super::ControllerKind) -> &'static str {
    match kind {
        super::ControllerKind::Pd => "PD",
        super::ControllerKind::Pid => "PID",
        super::ControllerKind::PdGravity => "PD + gravity",
        super::ControllerKind::ComputedTorque => "computed torque",
        super::ControllerKind::Free => "no control",
    }
}

/// One chart per swept element: a line per joint it may depend on, solid for the first arm
/// and dashed (same colour) for the other. Mixed revolute and prismatic sweeps share a
/// normalised axis (0 = lower end of the range, 1 = upper end).
pub fn gim_charts(data: &ReportData<'_>) -> Vec<LineChart> {
    let first = data.arms[0];
    let n = first.dof();
    let mut charts = Vec::with_capacity(data.sweeps[0].len());
    for (e, sweep) in data.sweeps[0].iter().enumerate() {
        let kinds: Vec<JointKind> = sweep.lines.iter().map(|l| first.joints()[l.joint].kind).collect();
        let mixed = kinds.windows(2).any(|w| w[0] != w[1]);
        let x_label = match (mixed, kinds.first()) {
            (true, _) => "position in the joint's range (0 = lower end, 1 = upper end)".to_string(),
            (false, Some(JointKind::Prismatic)) => "joint position (m)".to_string(),
            _ => "joint angle (rad)".to_string(),
        };
        let mut series = Vec::new();
        for (a, sweeps) in data.sweeps.iter().enumerate() {
            for (l, line) in sweeps[e].lines.iter().enumerate() {
                let (lo, hi) = (line.positions[0], *line.positions.last().unwrap_or(&line.positions[0]));
                let x = |p: f64| if mixed && hi > lo { (p - lo) / (hi - lo) } else { p };
                series.push(Series {
                    label: format!("q{} · {}", line.joint + 1, data.arms[a].name()),
                    points: line.positions.iter().zip(&line.values).map(|(p, v)| (x(*p), *v)).collect(),
                    color: l,
                    style: if a > 0 { Style::Dashed } else { Style::Solid },
                });
            }
        }
        charts.push(LineChart {
            title: gim_title(sweep.row, sweep.col, n),
            x_label,
            y_label: format!(
                "{} ({})",
                element_name(sweep.row, sweep.col, n),
                element_unit(first, sweep.row, sweep.col)
            ),
            series,
            log_x: false,
        });
    }
    charts
}

/// One chart per joint: its tracking error e = q_ref − q over time for every arm, under the
/// shared-gain independent-joint law (`computed == false`) or under computed torque.
pub fn tracking_charts(data: &ReportData<'_>, computed: bool) -> Vec<LineChart> {
    let first = data.arms[0];
    let law = if computed { "computed torque" } else { law_name(data.tracking.controller) };
    (0..first.dof())
        .map(|j| LineChart {
            title: tracking_title(j, law),
            x_label: "time (s)".into(),
            y_label: format!("q_ref − q ({})", position_unit(first, j)),
            series: data
                .tracking
                .arms
                .iter()
                .enumerate()
                .map(|(a, arm)| {
                    let run = if computed { &arm.computed_torque.trajectory } else { &arm.independent.trajectory };
                    Series {
                        label: arm.name.clone(),
                        points: (0..run.len()).map(|k| (run.time[k], run.q_ref.row(k)[j] - run.q.row(k)[j])).collect(),
                        color: a,
                        style: if a > 0 { Style::Dashed } else { Style::Solid },
                    }
                })
                .collect(),
            log_x: false,
        })
        .collect()
}

/// The joint whose step responses differ most on the first arm.
pub fn worst_step_joint(data: &ReportData<'_>) -> usize {
    let spread = &data.steps[0].per_joint;
    (0..spread.len()).fold(0, |best, j| if spread[j] > spread[best] { j } else { best })
}

/// One chart per arm: the responses of [`worst_step_joint`] to its step from every test
/// configuration (one line each; coinciding lines mean a configuration-invariant arm).
pub fn step_charts(data: &ReportData<'_>) -> Vec<LineChart> {
    let j = worst_step_joint(data);
    let unit = position_unit(data.arms[0], j);
    data.steps
        .iter()
        .zip(&data.arms)
        .map(|(steps, arm)| LineChart {
            title: step_title(j, steps.configurations.len(), arm.name()),
            x_label: "time after the step (s)".into(),
            y_label: format!("q{} − q{}(0) ({unit})", j + 1, j + 1),
            series: steps.responses[j]
                .iter()
                .enumerate()
                .map(|(c, response)| Series {
                    label: String::new(),
                    points: steps.time.iter().copied().zip(response.iter().copied()).collect(),
                    color: c,
                    style: Style::Solid,
                })
                .collect(),
            log_x: false,
        })
        .collect()
}

/// Title of the own-gain step-response chart of `joint` for the arm `arm`.
pub fn own_gain_title(joint: usize, arm: &str) -> String {
    format!("Step responses of joint {} under its own gains: {arm}", joint + 1)
}

/// Title of the trade-off chart.
pub const TRADE_OFF_TITLE: &str = "Added mass against the GIM variation accepted";

/// Ratio of the largest to the smallest tolerance above which the trade-off chart's x axis
/// is logarithmic (two decades).
pub const LOG_AXIS_RATIO: f64 = 100.0;

/// The joint whose own-gain responses differ most between configurations on the first arm
/// (relative to the designed response's figures), the one [`own_gain_charts`] shows.
pub fn worst_own_gain_joint(data: &ReportData<'_>) -> usize {
    let Some(own) = &data.own_gains else { return 0 };
    let first = &own.arms[0];
    let v: Vec<f64> = (0..first.figures.len()).map(|j| first.variation(j, &own.designed)).collect();
    (0..v.len()).fold(0, |best, j| if v[j] > v[best] { j } else { best })
}

/// One chart per arm: the responses of [`worst_own_gain_joint`] (normalized by the step) under
/// the arm's own gains from every test configuration, and the designed response dashed.
pub fn own_gain_charts(data: &ReportData<'_>) -> Vec<LineChart> {
    let Some(own) = &data.own_gains else { return Vec::new() };
    let j = worst_own_gain_joint(data);
    own.arms
        .iter()
        .zip(&data.arms)
        .map(|(arm, robot)| {
            let step = match robot.joints()[j].kind {
                JointKind::Revolute => data.options.step_test.step_revolute,
                JointKind::Prismatic => data.options.step_test.step_prismatic,
            };
            let time = &arm.steps.time;
            let mut series: Vec<Series> = arm.steps.responses[j]
                .iter()
                .enumerate()
                .map(|(c, response)| Series {
                    label: if c == 0 {
                        format!("{} configurations, a line each", arm.steps.configurations.len())
                    } else {
                        String::new()
                    },
                    points: time.iter().zip(response).map(|(t, x)| (*t, x / step)).collect(),
                    color: c,
                    style: Style::Solid,
                })
                .collect();
            series.push(Series {
                label: "designed".into(),
                points: time.iter().copied().zip(own.designed_response.iter().copied()).collect(),
                color: 6,
                style: Style::Dashed,
            });
            LineChart {
                title: own_gain_title(j, robot.name()),
                x_label: "time after the step (s)".into(),
                y_label: format!("(q{} − q{}(0)) / step", j + 1, j + 1),
                series,
                log_x: false,
            }
        })
        .collect()
}

/// Whether the trade-off chart of `curve` has a logarithmic x axis: when the tolerances
/// span at least [`LOG_AXIS_RATIO`].
pub fn trade_off_log_axis(curve: &Pareto) -> bool {
    let t: Vec<f64> = curve.points.iter().filter_map(|p| p.tolerance).filter(|t| *t > 0.0).collect();
    let (lo, hi) = t.iter().fold((f64::INFINITY, 0.0_f64), |(a, b), x| (a.min(*x), b.max(*x)));
    lo.is_finite() && hi / lo >= LOG_AXIS_RATIO
}

/// Where the exact-constancy level is drawn on the trade-off chart's x axis, which has no
/// place for a variation of 0: left of the tightest tolerance (a third of it, or its value
/// less a third of the span on a linear axis).
fn exact_x(curve: &Pareto, log: bool) -> f64 {
    let t: Vec<f64> = curve.points.iter().filter_map(|p| p.tolerance).collect();
    let lo = t.iter().copied().fold(curve.original_variation, f64::min);
    if log {
        lo / 3.0
    } else {
        (lo - (curve.original_variation - lo) / 3.0).max(0.0)
    }
}

/// The trade-off chart of a redesign: the least added mass for each tolerance of the curve,
/// from the original arm at its own variation (0 kg) to the tightest tolerance (line through
/// dots), the exact design's mass as a dashed level, and the chosen design as a marker — at
/// its tolerance, or on the exact level's left end for an exact design.
pub fn trade_off_chart(design: &DesignSection, curve: &Pareto) -> LineChart {
    let log = trade_off_log_axis(curve);
    let left = exact_x(curve, log);
    let mut points = vec![(curve.original_variation, 0.0)];
    points.extend(curve.points.iter().filter_map(|p| Some((p.tolerance?, p.added_mass?))));
    let mut series = vec![Series {
        label: "least added mass (the original: 0 kg)".into(),
        points,
        color: 0,
        style: Style::LineAndDots,
    }];
    if let Some(exact) = curve.points.iter().find(|p| p.tolerance.is_none()).and_then(|p| p.added_mass) {
        series.push(Series {
            label: format!("exact constancy: {} kg", super::html::num(exact)),
            points: vec![(left, exact), (curve.original_variation, exact)],
            color: 6,
            style: Style::Dashed,
        });
    }
    let (x, what) = match design.tolerance {
        Some(t) => (t, format!("tolerance {}", super::html::num(t))),
        None => (left, "exact".to_string()),
    };
    series.push(Series {
        label: format!("chosen design: {what}, {} kg", super::html::num(design.design.added_mass)),
        points: vec![(x, design.design.added_mass)],
        color: 1,
        style: Style::Marker,
    });
    LineChart {
        title: TRADE_OFF_TITLE.into(),
        x_label: format!("GIM variation accepted (relative{})", if log { "; log scale" } else { "" }),
        y_label: "added mass (kg)".into(),
        series,
        log_x: log,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_units() {
        assert_eq!(element_name(1, 0, 3), "i21");
        assert_eq!(element_name(9, 2, 12), "i10,3");
        let scara = crate::model::bundled("scara").unwrap();
        assert_eq!(element_unit(&scara, 2, 2), "kg");
        assert_eq!(element_unit(&scara, 3, 2), "kg·m");
        assert_eq!(element_unit(&scara, 1, 0), "kg·m²");
        assert_eq!(position_unit(&scara, 2), "m");
        assert_eq!(tracking_title(0, "PD"), "Tracking error of joint 1 under PD");
    }
}

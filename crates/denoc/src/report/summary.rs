//! The opening section of a comparison report: the verdict on each arm, the price of going
//! from the first arm to the second ([`crate::design::price()`]), the redesign's part list and
//! trade-off curve when the report is about a design ([`super::DesignSection`]), and what the
//! control gains — each arm under PD tuned to its own GIM ([`super::own_gains`]).

use super::figures;
use super::html::{column, figures_block, num, table};
use super::own_gains::{OwnGainArm, OwnGains, StepFigures, SAME_RESPONSE_RTOL, SETTLING_BAND};
use super::plots::{svg, CHART_SIZE};
use super::ReportData;
use crate::design::{bom_rows, BeforeAfter, DesignMode, Part, Price, Range, BOM_COLUMNS};
use crate::text::{chop, column_scale, xml_escape, NumberStyle};
use crate::Result;
use std::fmt::Write;

/// Section: the summary, for a comparison of arms with the same kinematics (those with a price).
pub(super) fn summary(out: &mut String, data: &ReportData<'_>) -> Result<()> {
    let Some(price) = &data.price else { return Ok(()) };
    out.push_str("<h2>Summary</h2>\n");
    verdicts(out, data);
    price_table(out, data, price);
    design(out, data)?;
    if let Some(own) = &data.own_gains {
        control(out, data, own)?;
    }
    Ok(())
}

/// Whether each arm's GIM is constant (from the exact analysis).
fn verdicts(out: &mut String, data: &ReportData<'_>) {
    let verdicts: Vec<String> = data
        .arms
        .iter()
        .zip(&data.analyses)
        .map(|(arm, analysis)| {
            let verdict = match analysis {
                Ok(a) => {
                    let varying = a.elements.iter().filter(|e| e.value.class.as_str() == "varying").count();
                    if varying == 0 {
                        "its GIM is constant: no Coriolis or centrifugal terms, each motor sees a fixed inertia"
                            .to_string()
                    } else {
                        format!("{varying} of {} GIM elements vary with the configuration", a.elements.len())
                    }
                }
                Err(_) => "not analysed".to_string(),
            };
            format!("<li><b>{}</b>: {verdict}</li>", xml_escape(arm.name()))
        })
        .collect();
    let _ = writeln!(out, "<ul>{}</ul>", verdicts.join(""));
}

/// The price table: per joint, before → after, every column with its rounding noise as 0.
fn price_table(out: &mut String, data: &ReportData<'_>, price: &Price) {
    let added = column(&[&price.added_mass_per_link[..], &[price.added_mass]].concat());
    let (per_link, total) = added.split_at(price.added_mass_per_link.len());
    let nf = &price.natural_frequency;
    let frequency = column(&[nf.before, nf.after]);
    let _ = writeln!(
        out,
        "<h3>The price</h3><p class=\"note\">From {} to {}: added mass {} kg ({}); the first natural frequency under \
         the first arm's PD gains {} Hz → {} Hz. Per joint, over {} seeded configurations (holding torque: the largest \
         sampled |g_i|, and its bound from the exact Fourier coefficients); the demo move tracked by both arms with the \
         first arm's gains. A figure below {} of its column's largest is written 0.</p>",
        xml_escape(data.arms[0].name()),
        xml_escape(data.arms[1].name()),
        total[0],
        per_link.iter().enumerate().map(|(k, m)| format!("link {}: {m}", k + 1)).collect::<Vec<_>>().join(", "),
        frequency[0],
        frequency[1],
        price.samples,
        num(crate::text::NOISE),
    );
    let r = &price.reflected_inertia;
    let all = |v: &[Range]| v.iter().flat_map(|x| [x.mean, x.min, x.max]).collect::<Vec<_>>();
    let inertia_scale = column_scale([all(&r.before), all(&r.after)].concat());
    let range = |x: &Range| {
        let c = |v: f64| num(chop(v, inertia_scale));
        format!("{} ({} to {})", c(x.mean), c(x.min), c(x.max))
    };
    let pairs = |v: &BeforeAfter<Vec<f64>>| {
        let scale = column_scale(v.before.iter().chain(&v.after).copied());
        let c = |x: f64| num(chop(x, scale));
        v.before.iter().zip(&v.after).map(|(b, a)| format!("{} → {}", c(*b), c(*a))).collect::<Vec<_>>()
    };
    let mut columns = vec![pairs(&price.holding_torque), pairs(&price.holding_torque_bound)];
    let mut head: Vec<String> =
        ["joint", "motor inertia before: mean (min to max)", "after", "holding torque", "its bound"]
            .map(String::from)
            .to_vec();
    if let (Some(peak), Some(rms)) = (&price.demo_peak_torque, &price.demo_rms_torque) {
        columns.extend([pairs(peak), pairs(rms)]);
        head.extend(["demo peak torque".into(), "demo RMS torque".into()]);
    }
    let rows: Vec<(bool, Vec<String>)> = (0..r.before.len())
        .map(|i| {
            let mut row = vec![(i + 1).to_string(), range(&r.before[i]), range(&r.after[i])];
            row.extend(columns.iter().map(|c| c[i].clone()));
            (false, row)
        })
        .collect();
    table(out, &head, &rows);
}

/// The redesign: what it is, its part list and its trade-off curve.
fn design(out: &mut String, data: &ReportData<'_>) -> Result<()> {
    let Some(d) = &data.design else { return Ok(()) };
    let asked = match d.tolerance {
        Some(t) => format!("a GIM varying by at most {} (relative)", num(t)),
        None => "a constant GIM".to_string(),
    };
    let list: Vec<Part> = d.design.parts().cloned().collect();
    let total: f64 = list.iter().map(|p| p.mass).sum();
    let parts = match (list.len(), d.design.mode) {
        (0, DesignMode::Free) => "no parts: material was moved (free mode), see What changed per link".to_string(),
        (0, _) => "no parts: nothing had to be added".to_string(),
        (n, _) => format!("{n} parts of {}, {} kg in all", d.design.material, num(total)),
    };
    let _ = writeln!(
        out,
        "<h3>The design</h3><p class=\"note\">Asked for {asked}: {}; {parts}. The GIM variation it reaches over the \
         whole joint space is at most {} (relative to its largest mean entry, from its exact Fourier coefficients). \
         Parts in the compiled link frames (origin on the joint axis, z along it).</p>",
        d.design.mode,
        num(d.design.verification.exact_variation),
    );
    if !list.is_empty() {
        let header: Vec<String> = BOM_COLUMNS.iter().map(|c| c.to_string()).collect();
        let rows: Vec<(bool, Vec<String>)> =
            bom_rows(&list, NumberStyle::PAGE).into_iter().map(|r| (false, r.to_vec())).collect();
        table(out, &header, &rows);
    }
    out.push_str("<h3>The trade-off</h3>\n");
    match &d.curve {
        Ok(curve) => {
            let infeasible = curve.points.iter().filter(|p| !p.feasible).count();
            let ratio = num(figures::LOG_AXIS_RATIO);
            let axis = if figures::trade_off_log_axis(curve) {
                format!("The x axis is logarithmic: the tolerances span a factor of {ratio} or more.")
            } else {
                format!("The x axis is linear: the tolerances span less than a factor of {ratio}.")
            };
            let _ = writeln!(
                out,
                "<p class=\"note\">The least added mass for each GIM variation accepted, from the original's own \
                 variation {} (0 kg) down to a thousandth of it{}, and for exact constancy: the dashed level (a \
                 variation of 0 has no place on the axis, so an exact design is marked at the level's left end). The \
                 large marked point is this design. {axis}</p>",
                num(curve.original_variation),
                if infeasible > 0 {
                    format!(" ({infeasible} tolerance(s) infeasible, not drawn)")
                } else {
                    String::new()
                },
            );
            let chart = figures::trade_off_chart(d, curve);
            let _ = writeln!(out, "<div class=\"figs\"><figure>{}</figure></div>", svg(&chart, CHART_SIZE)?);
        }
        Err(why) => {
            let _ = writeln!(out, "<p class=\"note\">No trade-off curve: {}.</p>", xml_escape(why));
        }
    }
    Ok(())
}

/// `a – b`, or `a` alone when both read the same; `—` / `> T s` for missing figures.
fn span(lo: Option<f64>, hi: Option<f64>, missing: &str) -> String {
    let show = |v: Option<f64>| v.map(num).unwrap_or_else(|| missing.to_string());
    let (a, b) = (show(lo), show(hi));
    if a == b {
        a
    } else {
        format!("{a} – {b}")
    }
}

/// A fraction of the step as a percentage, rounding noise (below NOISE of the step) as 0.
fn percent(x: f64) -> String {
    format!("{} %", num(100.0 * chop(x, 1.0)))
}

/// The figures of one row: natural frequency, overshoot, settling time, other joints' motion.
fn figure_cells(
    omega: (Option<f64>, Option<f64>),
    overshoot: (f64, f64),
    settling: (Option<f64>, Option<f64>),
    coupling: (f64, f64),
    duration: f64,
) -> [String; 4] {
    let spans = |(a, b): (f64, f64)| {
        let (a, b) = (percent(a), percent(b));
        if a == b {
            a
        } else {
            format!("{} – {b}", a.trim_end_matches(" %"))
        }
    };
    [
        span(omega.0, omega.1, "—"),
        spans(overshoot),
        span(settling.0, settling.1, &format!("&gt; {}", num(duration))),
        spans(coupling),
    ]
}

/// The sentence on one arm under its own gains, from its measured figures.
fn verdict(arm: &OwnGainArm, own: &OwnGains, configurations: usize) -> String {
    let n = arm.figures.len();
    let d = &own.designed;
    let joints = |js: &[usize]| {
        let names: Vec<String> = js.iter().map(|j| (j + 1).to_string()).collect();
        format!("joint{} {}", if js.len() == 1 { "" } else { "s" }, names.join(", "))
    };
    let variation: Vec<f64> = (0..n).map(|j| arm.variation(j, d)).collect();
    let varying: Vec<usize> = (0..n).filter(|j| variation[*j] > SAME_RESPONSE_RTOL).collect();
    let name = xml_escape(&arm.name);
    if varying.is_empty() {
        let largest = variation.iter().copied().fold(0.0, f64::max);
        let deviation: Vec<f64> = (0..n).map(|j| arm.deviation(j, d)).collect();
        let (designed, off): (Vec<usize>, Vec<usize>) = (0..n).partition(|j| deviation[*j] <= SAME_RESPONSE_RTOL);
        let mut s = format!(
            "<b>{name}</b>: the same response at all {configurations} configurations (its figures differ by at most \
             {} between them)",
            num(largest)
        );
        if off.is_empty() {
            s += &format!(
                ", and it is the designed one on every joint (to within {})",
                num(deviation.iter().copied().fold(0.0, f64::max))
            );
        } else {
            if !designed.is_empty() {
                s += &format!("; the designed one on {}", joints(&designed));
            }
            let details: Vec<String> = off
                .iter()
                .map(|&j| {
                    let r = arm.range(j);
                    format!(
                        "joint {}: natural frequency {} rad/s, the other joints moved by {} of the step",
                        j + 1,
                        span(r.omega.0, r.omega.1, "—"),
                        percent(r.coupling.1)
                    )
                })
                .collect();
            let coupled = off.iter().any(|&j| arm.range(j).coupling.1 > SAME_RESPONSE_RTOL);
            s += &format!(
                "; not the designed one on {} ({}){}",
                joints(&off),
                details.join("; "),
                if coupled {
                    ": the joints move each other through the off-diagonal GIM entries, which per-joint gains do not see"
                } else {
                    ""
                }
            );
        }
        s + "."
    } else {
        let worst = varying.iter().copied().fold(varying[0], |b, j| if variation[j] > variation[b] { j } else { b });
        let r = arm.range(worst);
        let mut changes = Vec::new();
        if let (Some(lo), Some(hi)) = r.omega {
            changes.push(format!("natural frequency from {} to {} rad/s", num(lo), num(hi)));
        }
        if r.overshoot.1 - r.overshoot.0 > SAME_RESPONSE_RTOL {
            changes.push(format!("overshoot from {} to {}", percent(r.overshoot.0), percent(r.overshoot.1)));
        }
        changes.push(format!(
            "settling time from {} s",
            span(r.settling_time.0, r.settling_time.1, "not settled").replace(" – ", " to ")
        ));
        format!(
            "<b>{name}</b>: the response changes with the configuration on {} of {n} joints; on joint {}, over the \
             {configurations} configurations: {}.",
            varying.len(),
            worst + 1,
            changes.join(", ")
        )
    }
}

/// Section: each arm under PD (+ gravity) tuned to its own GIM, stepped from the report's
/// configurations.
fn control(out: &mut String, data: &ReportData<'_>, own: &OwnGains) -> Result<()> {
    let test = &data.options.step_test;
    let b = own.bandwidth;
    let configurations = own.arms[0].steps.configurations.len();
    let d: &StepFigures = &own.designed;
    let _ = writeln!(
        out,
        "<h3>What the control gains: each arm under its own gains</h3><p class=\"note\">Independent-joint PD{} with \
         K_p = ω² m_i, K_d = 2ζω m_i from each arm's OWN mean GIM diagonal m_i (for a constant GIM, its constant \
         diagonal), the same ω = {} rad/s, ζ = {} for both; each joint stepped by {} rad ({} m if prismatic) from \
         the {configurations} configurations of the step test below, {} s simulated. The designed response (a joint \
         alone with inertia m_i): natural frequency {} rad/s, overshoot {}, settling into ±{} of the step after {} s, \
         no motion of the other joints. Natural frequency: ω × the designed time to half the step over the \
         measured one. Ranges over the configurations; spread as in the step test.</p>",
        if test.gravity_compensation { " + gravity compensation" } else { "" },
        num(b.omega),
        num(b.zeta),
        num(test.step_revolute),
        num(test.step_prismatic),
        num(test.duration),
        d.omega.map(num).unwrap_or_else(|| "—".into()),
        percent(d.overshoot),
        percent(SETTLING_BAND),
        d.settling_time.map(num).unwrap_or_else(|| format!("more than {}", num(test.duration))),
    );
    let items: Vec<String> = own.arms.iter().map(|a| format!("<li>{}</li>", verdict(a, own, configurations))).collect();
    let _ = writeln!(out, "<ul>{}</ul>", items.join(""));
    let header: Vec<String> = [
        "joint",
        "arm",
        "m_i",
        "K_p",
        "K_d",
        "natural frequency (rad/s)",
        "overshoot",
        "settling time (s)",
        "other joints moved (of the step)",
        "spread (rad, m)",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = vec![(
        false,
        [
            vec!["every".to_string(), "designed".to_string(), "m_i".into(), "ω² m_i".into(), "2ζω m_i".into()],
            figure_cells(
                (d.omega, d.omega),
                (d.overshoot, d.overshoot),
                (d.settling_time, d.settling_time),
                (0.0, 0.0),
                test.duration,
            )
            .to_vec(),
            vec!["0".into()],
        ]
        .concat(),
    )];
    for j in 0..own.arms[0].figures.len() {
        for arm in &own.arms {
            let r = arm.range(j);
            let step = data.arms[0].joints()[j].kind;
            let step = match step {
                crate::spatial::JointKind::Revolute => test.step_revolute,
                crate::spatial::JointKind::Prismatic => test.step_prismatic,
            };
            let mut row = vec![
                (j + 1).to_string(),
                xml_escape(&arm.name),
                num(arm.inertia[j]),
                num(arm.gains.kp[j]),
                num(arm.gains.kd[j]),
            ];
            row.extend(figure_cells(r.omega, r.overshoot, r.settling_time, r.coupling, test.duration));
            row.push(num(chop(arm.steps.per_joint[j], step)));
            rows.push((arm.variation(j, d) > SAME_RESPONSE_RTOL, row));
        }
    }
    table(out, &header, &rows);
    let _ = writeln!(
        out,
        "<p class=\"note\">Rows in colour: responses that differ between configurations by more than {} (relative \
         to the designed natural frequency and settling time, in steps for the overshoot and the other joints' \
         motion). The plots: joint {}'s responses from every configuration, normalized by the step, and the \
         designed one dashed.</p>",
        num(SAME_RESPONSE_RTOL),
        figures::worst_own_gain_joint(data) + 1
    );
    figures_block(out, &figures::own_gain_charts(data))
}

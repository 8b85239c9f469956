//! The text of a `denoc.Simulation` (`str(run)`): a compact form of what `denoc simulate`
//! prints, numbers to 6 significant digits as the CLI's tables write them.

use denoc::simulate::Outcome;
use denoc::text::{significant, NumberStyle};

/// A number as the CLI's tables print it.
pub fn num(x: f64) -> String {
    significant(x, NumberStyle::TERMINAL)
}

/// The summary: what ran, one line per joint, the energy of free motion, the events and the
/// integrator's work.
pub fn render(outcome: &Outcome, source: &str, motion: &str) -> String {
    let (run, m) = (&outcome.trajectory, &outcome.metrics);
    let t_end = run.time.last().copied().unwrap_or(0.0);
    let mut out = format!("{} ({source}): {}, {} s simulated, {} samples\n", run.robot, motion, num(t_end), run.len());
    let free = outcome.energy_drift.is_some();
    out.push_str(if free {
        "  joint: RMS / peak displacement from the start (rad or m)\n"
    } else {
        "  joint: RMS / peak error (rad or m), peak / RMS torque (N·m or N), coupling share\n"
    });
    for (j, name) in run.joint_names.iter().enumerate() {
        out.push_str(&format!("  {} {name}: {} / {}", j + 1, num(m.rms_error[j]), num(m.peak_error[j])));
        if !free {
            out.push_str(&format!(
                ", {} / {}, {:.1} %",
                num(m.peak_torque[j]),
                num(m.rms_torque[j]),
                100.0 * outcome.coupling_share[j]
            ));
        }
        out.push('\n');
    }
    for line in notes(outcome) {
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// The lines under the table: energy drift, events, integrator work.
pub fn notes(outcome: &Outcome) -> Vec<String> {
    let run = &outcome.trajectory;
    let mut lines = Vec::new();
    if let Some(d) = outcome.energy_drift {
        lines.push(format!(
            "Energy E = T + V (J): E(0) = {}, peak kinetic energy {}, max |E - E(0)| = {}, drift {} (relative)",
            num(d.initial),
            num(d.peak_kinetic),
            num(d.max_abs),
            num(d.relative)
        ));
    }
    if run.events.is_empty() {
        lines.push("No joint-limit or torque-saturation event.".into());
    }
    lines.extend(run.events.iter().map(|e| e.describe(&run.joint_names)));
    let s = run.stats;
    lines.push(format!(
        "Integrator: {} accepted steps, {} rejected, {} evaluations",
        s.steps, s.rejected, s.evaluations
    ));
    lines
}

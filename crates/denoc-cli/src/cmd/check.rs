//! `denoc check MODEL [--deny-warnings]`: list every problem of a model.

use crate::format::{joints, problem_line};
use denoc::model::{load_spec, LoadOptions, Severity};
use denoc::text::terminal_safe;
use denoc::Robot;

/// Print every problem (errors, then warnings) to stdout, one a line, then a summary.
/// Returns `Ok(true)` when the model passes: no error, and no warning either when
/// `deny_warnings`; `Ok(false)` otherwise (exit 1). A file that cannot be read or parsed is an
/// error (exit 2), not a finding.
pub fn run(model: &str, options: &LoadOptions, deny_warnings: bool) -> anyhow::Result<bool> {
    let spec = load_spec(model, options)?;
    let mut problems = Robot::check(&spec);
    if problems.iter().all(|p| p.severity != Severity::Error) {
        // what only the dynamics show (a GIM singular everywhere)
        problems.extend(denoc::dynamics::check_dynamics(&Robot::new(spec.clone())?)?);
    }
    problems.sort_by_key(|p| p.severity != Severity::Error);
    for p in &problems {
        println!("{}", problem_line(&spec.source, p));
    }
    let errors = problems.iter().filter(|p| p.severity == Severity::Error).count();
    let warnings = problems.len() - errors;
    let source = terminal_safe(&spec.source);
    if problems.is_empty() {
        println!("{source}: ok: {}, no problem found", joints(spec.joints.len()));
    } else {
        let verdict = match (errors, deny_warnings) {
            (0, false) => "usable",
            (0, true) => "refused (--deny-warnings)",
            _ => "refused",
        };
        println!("{source}: {errors} error(s), {warnings} warning(s): {verdict}");
    }
    Ok(errors == 0 && (warnings == 0 || !deny_warnings))
}

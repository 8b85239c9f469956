//! Loading a model for the computing commands: refuse error-level problems, print warnings.

use crate::format::problem_line;
use denoc::model::{load_spec, LoadOptions, RobotSpec};
use denoc::Robot;

/// Read `model` (path or bundled name) and validate it. Warnings (e.g. a triangle-inequality
/// violation) go to stderr as `warning: ...` and the robot is returned anyway; error-level
/// problems come back as [`denoc::Error::InvalidModel`] (printed by `main` like `check`).
pub fn robot(model: &str, tip: Option<&str>) -> anyhow::Result<(RobotSpec, Robot)> {
    let spec = load_spec(model, &LoadOptions { tip: tip.map(str::to_string) }).map_err(with_flags)?;
    let robot = Robot::new(spec.clone())?;
    for w in robot.warnings() {
        crate::warning::print(problem_line(robot.source(), w));
    }
    Ok((spec, robot))
}

/// A loader error with the command line's flag for the library's "tip" named.
pub fn with_flags(e: denoc::Error) -> anyhow::Error {
    match e {
        denoc::Error::BranchingTree { .. } => anyhow::anyhow!("{e} (give it with --tip LINK)"),
        denoc::Error::Conflict { ref what, .. } if what.starts_with("tip link ") => {
            anyhow::anyhow!("--tip: {e}")
        }
        e => e.into(),
    }
}

//! `denoc convert MODEL --to urdf|toml [--out FILE]`.

use crate::format::{joints, triple};
use crate::warning;
use anyhow::bail;
use denoc::model::{toml_format, urdf};
use denoc::text::terminal_safe;
use denoc::Robot;
use std::path::Path;

/// Output format of `convert`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// URDF (XML): fixed base, one link per joint, inertials at the mass centres.
    Urdf,
    /// denoc's TOML model format (docs/model-format.md).
    Toml,
}

impl Format {
    fn name(self) -> &'static str {
        match self {
            Format::Urdf => "urdf",
            Format::Toml => "toml",
        }
    }
}

/// Write `robot` in `to` format to `out` (by [`denoc::file::write_atomic`]: atomically over a file,
/// streamed to a device) or to stdout.
///
/// # Errors
/// An `--out` whose extension names the other format, one [`denoc::file::write_atomic`] refuses (a
/// directory, a missing directory), an I/O error.
pub fn run(robot: &Robot, to: Format, out: Option<&Path>) -> anyhow::Result<()> {
    if let Some(path) = out {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
        let other = match to {
            Format::Urdf => ext == "toml",
            Format::Toml => ext == "urdf" || ext == "xml",
        };
        if other {
            bail!(
                "{}: the extension '.{ext}' names another format than --to {}; denoc reads a model's format from its extension",
                terminal_safe(&path.display().to_string()),
                to.name()
            );
        }
    }
    let g = robot.gravity();
    let standard = [0.0, 0.0, -denoc::model::samples::STANDARD_GRAVITY];
    if to == Format::Urdf && g.to_array() != standard {
        warning::print(format_args!(
            "warning: {}: URDF has no gravity; readers (denoc too) assume {} m/s², so this model's gravity {} m/s² \
             is lost (--to toml keeps it)",
            terminal_safe(robot.source()),
            triple(standard),
            triple(g.to_array())
        ));
    }
    let text = match to {
        Format::Urdf => urdf::to_string(robot),
        Format::Toml => toml_format::to_string(robot),
    };
    match out {
        None => print!("{text}"),
        Some(path) => {
            denoc::file::write_atomic(path, text.as_bytes())?;
            println!("wrote {} ({}, {})", terminal_safe(&path.display().to_string()), to.name(), joints(robot.dof()));
        }
    }
    Ok(())
}

//! `denoc report MODEL [--compare OTHER] --out report.html`.

use crate::MODEL_HELP;
use anyhow::bail;
use denoc::report::{render, ReportOptions};
use denoc::simulate::{setting, Bandwidth, ControllerKind};
use denoc::{Error, Robot};
use std::path::{Path, PathBuf};

/// The shared-gain controller of the report's tracking comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum LawArg {
    /// Independent-joint PD
    Pd,
    /// Independent-joint PID
    Pid,
    /// Independent-joint PD plus each arm's own gravity
    PdGravity,
}

/// The arguments of `report`.
#[derive(clap::Args)]
pub struct ReportArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// A second arm with the same joints (e.g. the simplified model written by `denoc simplify`)
    #[arg(long, value_name = "OTHER")]
    compare: Option<String>,
    /// The HTML file to write (.html or .htm)
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// The independent-joint law whose gains (from MODEL's mean GIM diagonal) both arms share
    #[arg(long, value_enum, default_value_t = LawArg::PdGravity)]
    controller: LawArg,
    /// Closed-loop natural frequency of every joint (rad/s)
    #[arg(long, value_name = "W", default_value_t = Bandwidth::default().omega, value_parser = positive, allow_negative_numbers = true)]
    omega: f64,
    /// Closed-loop damping ratio of every joint
    #[arg(long, value_name = "Z", default_value_t = Bandwidth::default().zeta, value_parser = positive, allow_negative_numbers = true)]
    zeta: f64,
}

fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(format!("'{text}' is not a positive number")),
    }
}

impl ReportArgs {
    /// The model argument.
    pub fn model(&self) -> &str {
        &self.model
    }
    /// The `--compare` argument.
    pub fn compare(&self) -> Option<&str> {
        self.compare.as_deref()
    }
}

/// Refuse an HTML output `path` (given by `flag`) without an .html or .htm extension.
pub(crate) fn check_html(path: &Path, flag: &str) -> anyhow::Result<()> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("html" | "htm") => Ok(()),
        _ => bail!("{}: {flag} must end in .html or .htm", path.display()),
    }
}

/// What a rendered page holds, as the commands say it: `N plots, K KiB`.
pub(crate) fn page_size(html: &str) -> String {
    format!("{} plots, {} KiB", html.matches("<svg").count(), html.len().div_ceil(1024))
}

/// A library error in the words of this command: the bandwidth settings named by their flags.
/// The report's sample counts and step test are not options of this command, so the library's
/// advice on them (a larger output step, fewer configurations) is dropped rather than shown
/// as if it could be followed here.
fn in_flags(mut e: Error) -> anyhow::Error {
    match &mut e {
        Error::InvalidOption { what, .. } => match what.as_str() {
            setting::OMEGA => *what = "--omega".into(),
            setting::ZETA => *what = "--zeta".into(),
            _ => {}
        },
        Error::TooLarge { hint, .. } => *hint = None,
        _ => {}
    }
    e.into()
}

/// Run `report`: compute, render, write atomically, say what was written.
///
/// # Errors
/// A bad `--out`, arms that cannot be compared, a failed simulation, an I/O error.
pub fn run(first: &Robot, other: Option<&Robot>, args: &ReportArgs) -> anyhow::Result<()> {
    check_html(&args.out, "--out")?;
    let options = ReportOptions {
        bandwidth: Bandwidth { omega: args.omega, zeta: args.zeta },
        controller: match args.controller {
            LawArg::Pd => ControllerKind::Pd,
            LawArg::Pid => ControllerKind::Pid,
            LawArg::PdGravity => ControllerKind::PdGravity,
        },
        ..ReportOptions::default()
    };
    let html = render(first, other, &options).map_err(in_flags)?;
    denoc::file::write_atomic(&args.out, html.as_bytes())?;
    println!("wrote {} ({})", args.out.display(), page_size(&html));
    Ok(())
}

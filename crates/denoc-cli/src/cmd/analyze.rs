//! `denoc analyze MODEL [--symbolic] [--json | --latex] [--set NAME=VALUE ...] [--max-memory SIZE]`.

use crate::format::problem_line;
use crate::MODEL_HELP;
use denoc::analysis::symbolic::DEFAULT_MAX_MEMORY_BYTES;
use denoc::analysis::{analyze, analyze_symbolic, AnalyzeOptions, SymbolicOptions};
use denoc::model::{load_spec_with_values, parse_set, LoadOptions, SymbolicModel};
use denoc::Robot;

/// The arguments of `analyze`.
#[derive(clap::Args)]
pub struct AnalyzeArgs {
    #[arg(help = MODEL_HELP)]
    model: String,
    /// Exact analysis in the model's named parameters (a model without symbols, e.g. a
    /// URDF, gets all its inertial parameters as symbols m1, d1x..d1z, I1xx..I1yz, ...)
    #[arg(long)]
    symbolic: bool,
    /// Print one JSON object instead of text
    #[arg(long, conflicts_with = "latex")]
    json: bool,
    /// Print the expressions and conditions as a LaTeX align* block
    #[arg(long)]
    latex: bool,
    /// Give a symbol a value (repeatable), e.g. --set a1=0
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = set_arg, allow_hyphen_values = true)]
    set: Vec<(String, f64)>,
    /// Largest memory the symbolic route may need, estimated before it starts (e.g. 4G,
    /// 500M; K, M, G, T are powers of 1024; default 2G)
    #[arg(long, value_name = "SIZE", value_parser = memory_arg, allow_hyphen_values = true)]
    max_memory: Option<u64>,
}

/// `4G`, `500M`, `64K`, `1T` or a plain number of bytes ([`denoc::text::parse_memory_size`]).
fn memory_arg(text: &str) -> Result<u64, String> {
    denoc::text::parse_memory_size(text).map_err(|e| match e {
        denoc::Error::InvalidOption { reason, .. } => reason,
        other => other.to_string(),
    })
}

fn set_arg(text: &str) -> Result<(String, f64), String> {
    parse_set(text).map_err(|e| e.to_string())
}

/// Run `analyze`: numeric by default (with the linear conditions in the standard
/// parameters), exact with `--symbolic`; `--latex` always renders the exact expressions
/// (in the numbers of the model unless `--symbolic`).
///
/// # Errors
/// Bad input (unknown model or symbol, invalid model) and library errors.
pub fn run(args: &AnalyzeArgs, tip: Option<&str>) -> anyhow::Result<bool> {
    let options = LoadOptions { tip: tip.map(str::to_string) };
    if args.symbolic || args.latex {
        let mut model = SymbolicModel::load(&args.model, &options)?;
        if args.symbolic && model.symbols.is_empty() {
            model.make_all_inertial_symbolic()?;
        }
        // the values must make a valid arm (e.g. no mass set to 0)
        if model.missing().is_empty() {
            warn(&model.substitute(&args.set)?);
        }
        let options = SymbolicOptions {
            set: args.set.clone(),
            max_memory_bytes: args.max_memory.unwrap_or(DEFAULT_MAX_MEMORY_BYTES),
        };
        let a = analyze_symbolic(&model, &options).map_err(with_flags)?;
        if args.json {
            println!("{}", denoc::json::to_string_pretty(&a.to_json())?);
        } else if args.latex {
            print!("{}", a.to_latex());
        } else {
            print!("{a}");
        }
        return Ok(true);
    }
    let spec = load_spec_with_values(&args.model, &options, &args.set)?;
    let robot = Robot::new(spec)?;
    warn(&robot);
    let a = analyze(&robot, &AnalyzeOptions { conditions: true, ..Default::default() }).map_err(with_flags)?;
    if args.json {
        println!("{}", a.to_json()?);
    } else {
        print!("{a}");
    }
    Ok(true)
}

/// Model warnings to stderr, as the other commands print them.
fn warn(robot: &Robot) {
    for w in robot.warnings() {
        crate::warning::print(problem_line(robot.source(), w));
    }
}

/// The library's error with the flags that address it (a size limit's hint in the
/// library's terms is replaced by the flags that raise or avoid it).
fn with_flags(e: denoc::Error) -> anyhow::Error {
    use denoc::Error;
    let limit = |what: &str, size: u64, limit: u64, unit: &str, advice: &str| {
        anyhow::anyhow!("{what}: {size} {unit} is more than the limit of {limit} {unit}; {advice}")
    };
    match &e {
        Error::TooLarge { what, size, limit: l, unit: unit @ "bytes", .. } => limit(
            what,
            *size,
            *l,
            unit,
            "pass --max-memory SIZE (e.g. --max-memory 8G) to allow more, give symbols values with --set NAME=VALUE, or analyse a sub-chain",
        ),
        Error::TooLarge { what, size, limit: l, unit: unit @ "grid points", .. } => {
            limit(what, *size, *l, unit, "use --symbolic for the exact route, or analyse a sub-chain")
        }
        Error::UnknownSymbol { .. } => anyhow::anyhow!("{e} (check the names given to --set)"),
        _ => e.into(),
    }
}

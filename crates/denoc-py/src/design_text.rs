//! `str(design)`: a compact text of a simplify result, built here from the library's values
//! and its `Display` texts (reasons, alternatives). The CLI's full tables
//! (`denoc-cli/src/cmd/simplify/text.rs`) are written with the CLI's table formatter and stay
//! there.

use denoc::design::simplify::options::options_text;
use denoc::design::SimplifyReport;
use denoc::text::{significant, NumberStyle};

fn num(x: f64) -> String {
    significant(x, NumberStyle::TERMINAL)
}

fn triple(v: [f64; 3]) -> String {
    let v = v.map(|x| if x.abs() < 1e-12 { 0.0 } else { x });
    format!("({}, {}, {})", num(v[0]), num(v[1]), num(v[2]))
}

/// The text: the outcome line, then the verification, the changes and the constant GIM of a
/// design, or the reason and the alternatives of an infeasible target.
pub fn text(r: &SimplifyReport) -> String {
    let head = format!("simplify {} --target {}", r.model, r.target);
    // the meshes `envelope="geometry"` could not read
    let warnings: String =
        r.envelope_sources.iter().flat_map(|s| &s.warnings).map(|w| format!("warning: {w}\n")).collect();
    format!("{}{warnings}", outcome(r, &head))
}

/// The outcome part of [`text`].
fn outcome(r: &SimplifyReport, head: &str) -> String {
    let Some(d) = r.design() else {
        let mut s = format!("{head}: INFEASIBLE\nreason: {}\n", r.reason().unwrap_or_default());
        for a in r.alternatives() {
            s += &format!("achievable instead: {a}\n");
            if let Some(o) = a.request().map(options_text) {
                s += &format!("  ask for it with: {o}\n");
            }
        }
        return s;
    };
    let v = &d.verification;
    let mut s = format!("{head}: feasible, {}\n", d.mode);
    s += &format!(
        "verified: GIM variation {} (relative, {} random configurations), exact bound {}, {} problem(s)\n",
        num(v.max_variation),
        v.samples,
        num(v.exact_variation),
        v.problems.len()
    );
    s += &format!("added mass: {} kg\n", num(d.added_mass));
    for c in &d.changes {
        s += &format!(
            "link {} {}: mass {} -> {} kg, com {} -> {} m{}\n",
            c.link + 1,
            c.name,
            num(c.mass[0]),
            num(c.mass[1]),
            triple(c.com[0].to_array()),
            triple(c.com[1].to_array()),
            if c.parts.is_empty() {
                String::new()
            } else {
                format!(", {} part(s), {} kg", c.parts.len(), num(c.parts.iter().map(|p| p.mass).sum()))
            }
        );
    }
    s += "constant GIM (kg·m²):\n";
    for i in 0..d.gim.nrows() {
        let row: Vec<String> = (0..d.gim.ncols()).map(|j| num(d.gim[(i, j)])).collect();
        s += &format!("  [{}]\n", row.join(", "));
    }
    s
}

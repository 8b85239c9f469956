//! Plain-text output: aligned tables, problem lines, triples of numbers.
//!
//! Numbers are `denoc::text::significant` with [`NumberStyle::TERMINAL`] (6 significant
//! digits); full precision is what `--json` is for. Every text that came from a file (names of
//! links, joints, models and files, the messages quoting them) is written through
//! `denoc::text::terminal_safe`, so a control character or an ESC sequence in a name cannot
//! move the cursor, colour the terminal or forge a line of `check`'s report; table cells are
//! also cut at [`MAX_CELL`] characters.

use denoc::model::{Problem, Severity};
use denoc::spatial::JointKind;
use denoc::text::{significant, terminal_safe, truncated, NumberStyle};

/// The longest table cell printed, in characters; a longer one (a name read from a file, say)
/// is cut and says how much is missing.
pub const MAX_CELL: usize = 120;

/// The longest name (of a link, joint or field) quoted in a problem line.
pub const MAX_NAME: usize = 200;

/// The longest message of a problem line (the library's message may quote the file).
pub const MAX_MESSAGE: usize = 1000;

/// `x` as the CLI's tables print it: `denoc::text::significant` with [`NumberStyle::TERMINAL`]
/// (6 significant digits), named once here because every command's table calls it.
pub fn num(x: f64) -> String {
    significant(x, NumberStyle::TERMINAL)
}

/// `(x, y, z)` with [`num`] entries.
pub fn triple(v: [f64; 3]) -> String {
    format!("({}, {}, {})", num(v[0]), num(v[1]), num(v[2]))
}

/// `"1 joint"`, `"6 joints"`.
pub fn joints(n: usize) -> String {
    format!("{n} joint{}", if n == 1 { "" } else { "s" })
}

/// `revolute` or `prismatic`.
pub fn kind(k: JointKind) -> &'static str {
    match k {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

/// One problem as `check` and every refusing command print it:
/// `error: FILE: link 'NAME', field FIELD: MESSAGE`, one line whatever the names hold (control
/// characters escaped, names cut at [`MAX_NAME`] and the message at [`MAX_MESSAGE`] characters).
pub fn problem_line(file: &str, p: &Problem) -> String {
    let severity = match p.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let line = format!(
        "{severity}: {file}: {} '{}', field {}: {}",
        p.kind,
        truncated(&p.name, MAX_NAME),
        truncated(&p.field, MAX_NAME),
        truncated(&p.message, MAX_MESSAGE)
    );
    terminal_safe(&line)
}

/// A table cell or header: control characters escaped, cut at [`MAX_CELL`] characters.
fn cell(text: &str) -> String {
    truncated(&terminal_safe(text), MAX_CELL)
}

/// Column alignment.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Text columns.
    Left,
    /// Number columns.
    Right,
}

/// A table of strings printed with aligned columns.
pub struct Table {
    headers: Vec<String>,
    align: Vec<Align>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these column headers and alignments.
    pub fn new(columns: &[(&str, Align)]) -> Table {
        Table {
            headers: columns.iter().map(|(h, _)| cell(h)).collect(),
            align: columns.iter().map(|(_, a)| *a).collect(),
            rows: Vec::new(),
        }
    }

    /// Append a row (one cell per column; missing cells are empty, extra ones dropped).
    pub fn row(&mut self, cells: Vec<String>) {
        debug_assert_eq!(cells.len(), self.headers.len());
        let mut cells: Vec<String> = cells.iter().map(|c| cell(c)).collect();
        cells.resize(self.headers.len(), String::new());
        self.rows.push(cells);
    }

    /// The table as text, two spaces between columns, a rule under the header, each line
    /// indented by two spaces and ending in a newline.
    pub fn render(&self) -> String {
        let widths: Vec<usize> = (0..self.headers.len())
            .map(|c| {
                self.rows
                    .iter()
                    .map(|r| r[c].chars().count())
                    .chain(std::iter::once(self.headers[c].chars().count()))
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: &[String]| {
            let parts: Vec<String> = cells
                .iter()
                .zip(&widths)
                .zip(&self.align)
                .map(|((s, &w), a)| {
                    // padded by hand: `format!`'s width is limited to u16::MAX and panics beyond
                    let pad = " ".repeat(w.saturating_sub(s.chars().count()));
                    match a {
                        Align::Left => format!("{s}{pad}"),
                        Align::Right => format!("{pad}{s}"),
                    }
                })
                .collect();
            format!("  {}\n", parts.join("  ").trim_end())
        };
        let mut out = line(&self.headers);
        let rule: Vec<String> = widths.iter().map(|&w| "-".repeat(w)).collect();
        out.push_str(&line(&rule));
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out
    }
}

/// An n x n matrix as a table whose rows and columns are labelled by joint names.
pub fn matrix(names: &[String], rows: &[Vec<f64>]) -> String {
    let mut columns: Vec<(&str, Align)> = vec![("", Align::Left)];
    columns.extend(names.iter().map(|n| (n.as_str(), Align::Right)));
    let mut t = Table::new(&columns);
    for (name, r) in names.iter().zip(rows) {
        let mut cells = vec![name.clone()];
        cells.extend(r.iter().map(|&x| num(x)));
        t.row(cells);
    }
    t.render()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_columns_align() {
        let mut t = Table::new(&[("name", Align::Left), ("mass", Align::Right)]);
        t.row(vec!["a".into(), "1.5".into()]);
        t.row(vec!["long".into(), "10".into()]);
        assert_eq!(t.render(), "  name  mass\n  ----  ----\n  a      1.5\n  long    10\n");
    }

    #[test]
    fn a_huge_cell_is_cut_and_does_not_panic() {
        let mut t = Table::new(&[("name", Align::Left), ("mass", Align::Right)]);
        t.row(vec!["x".repeat(70_000), "1".into()]);
        let out = t.render();
        assert!(out.len() < 1000, "{} bytes", out.len());
        assert!(out.contains(&format!("{}… ({} more characters)", "x".repeat(MAX_CELL), 70_000 - MAX_CELL)), "{out}");
    }

    #[test]
    fn control_characters_in_cells_and_problem_lines_are_escaped() {
        let mut t = Table::new(&[("a\u{1b}[2J", Align::Left)]);
        t.row(vec!["l1\nerror: forged".into()]);
        let out = t.render();
        assert!(!out.contains('\u{1b}') && out.lines().count() == 3, "{out}");
        assert!(out.contains("l1\\nerror: forged"), "{out}");
        let p = Problem {
            severity: Severity::Warning,
            kind: "link",
            name: "l1\nerror: x.urdf: link 'l1', field mass: forged".into(),
            field: "inertia".into(),
            message: "m".into(),
        };
        let line = problem_line("x.urdf", &p);
        assert_eq!(line.lines().count(), 1, "{line}");
        assert!(line.starts_with("warning: x.urdf: link 'l1\\nerror:"), "{line}");
    }
}

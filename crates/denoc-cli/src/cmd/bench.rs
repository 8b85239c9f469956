//! `denoc bench MODEL [--json] [--quick]`: median ns per call of each kernel.

use crate::format::{joints, Align, Table};
use denoc::bench::BenchReport;
use denoc::text::terminal_safe;
use serde_json::{json, Map, Value};

/// The JSON object: `model`, `dof`, `ns_per_call` and `calls_per_batch` (objects keyed by
/// kernel), `batches`.
pub fn to_json(r: &BenchReport) -> Value {
    let ns: Map<String, Value> = r.kernels.iter().map(|k| (k.kernel.to_string(), json!(k.ns_per_call))).collect();
    let calls: Map<String, Value> =
        r.kernels.iter().map(|k| (k.kernel.to_string(), json!(k.calls_per_batch))).collect();
    json!({
        "model": r.model,
        "dof": r.dof,
        "ns_per_call": ns,
        "batches": r.batches,
        "calls_per_batch": calls,
    })
}

/// The readable table.
pub fn render(r: &BenchReport) -> String {
    let mut t = Table::new(&[
        ("kernel", Align::Left),
        ("ns/call (median)", Align::Right),
        ("fastest batch", Align::Right),
        ("slowest batch", Align::Right),
        ("calls/batch", Align::Right),
    ]);
    for k in &r.kernels {
        t.row(vec![
            k.kernel.to_string(),
            format!("{:.1}", k.ns_per_call),
            format!("{:.1}", k.min_ns),
            format!("{:.1}", k.max_ns),
            k.calls_per_batch.to_string(),
        ]);
    }
    format!(
        "{}: {}, median of {} batches per kernel over 64 random states\n{}",
        terminal_safe(&r.model),
        joints(r.dof),
        r.batches,
        t.render()
    )
}

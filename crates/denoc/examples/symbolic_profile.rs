//! Where the time of a symbolic analysis goes: the phases of
//! `denoc::analysis::analyze_symbolic` (its `timings`) and the JSON output the CLI prints,
//! for a bundled model, a model file, or a seeded random revolute chain, every inertial
//! parameter a symbol (as `denoc analyze MODEL --symbolic`).
//!
//! `cargo run --release --example symbolic_profile -- iiwa`
//! `cargo run --release --example symbolic_profile -- random:8[:SEED]`

use denoc::analysis::{analyze_symbolic, SymbolicOptions};
use denoc::model::SymbolicModel;
use std::time::Instant;

fn main() {
    let arg = std::env::args().nth(1).expect("usage: symbolic_profile MODEL | random:N[:SEED]");
    let start = Instant::now();
    let mut model = match arg.strip_prefix("random:") {
        Some(rest) => {
            let mut it = rest.split(':').map(|x| x.parse::<u64>().expect("random:N[:SEED]"));
            let n = it.next().expect("random:N[:SEED]") as usize;
            let seed = it.next().unwrap_or(1);
            let robot = denoc::Robot::new(denoc::model::samples::random_chain(n, seed, 0.0)).unwrap();
            SymbolicModel::from_robot(&robot)
        }
        None => SymbolicModel::load(&arg, &Default::default()).unwrap(),
    };
    if model.symbols.is_empty() {
        model.make_all_inertial_symbolic().unwrap();
    }
    let load = start.elapsed();
    let t = Instant::now();
    let a = analyze_symbolic(&model, &SymbolicOptions { max_memory_bytes: u64::MAX, ..Default::default() }).unwrap();
    let analysis = t.elapsed();
    let t = Instant::now();
    let json = denoc::json::to_string_pretty(&a.to_json()).unwrap();
    let output = t.elapsed();
    let terms: usize = a.elements.iter().map(|e| e.poly.len()).sum();
    let largest = a.elements.iter().map(|e| e.poly.len()).max().unwrap_or(0);
    let harmonics: usize = a.elements.iter().map(|e| e.fourier.terms().count()).sum();
    println!(
        "{arg}: {} joints, {} symbols; GIM terms {terms} (largest element {largest}), harmonics {harmonics}, JSON {} bytes",
        a.dof,
        a.parameters.len(),
        json.len()
    );
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
    println!("{:<32} {:>10.1} ms", "load + make symbolic", ms(load));
    for (phase, d) in &a.timings {
        println!("{:<32} {:>10.1} ms {:>5.1} %", phase, ms(*d), 100.0 * d.as_secs_f64() / analysis.as_secs_f64());
    }
    println!("{:<32} {:>10.1} ms", "analyze_symbolic total", ms(analysis));
    println!("{:<32} {:>10.1} ms", "JSON output", ms(output));
}

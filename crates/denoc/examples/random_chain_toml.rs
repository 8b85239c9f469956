//! Print a seeded random serial chain (`denoc::model::samples::random_chain`) as denoc TOML,
//! for timing the CLI on it (`scripts/symbolic_growth.sh`).
//!
//! `cargo run --release --example random_chain_toml -- N [SEED] [PRISMATIC] > chain.toml`

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: random_chain_toml N [SEED] [PRISMATIC]";
    let n: usize = args.first().and_then(|a| a.parse().ok()).expect(usage);
    let seed: u64 = args.get(1).map_or(1, |a| a.parse().expect(usage));
    let prismatic: f64 = args.get(2).map_or(0.0, |a| a.parse().expect(usage));
    let spec = denoc::model::samples::random_chain(n, seed, prismatic);
    let robot = denoc::Robot::new(spec).expect("a random chain is a valid robot");
    print!("{}", denoc::model::toml_format::to_string(&robot));
}

//! Writes a generated graph as an edge list on standard output: a first line `n m`,
//! then one line `i j a_ij` per edge (`i < j`, 0-based). Used to hand the exact graphs
//! of the spectral benchmarks to other solvers.
//!
//! ```text
//! cargo run --release -p formation-consensus --example graph_edges -- rgg 10000 0.0303 28
//! cargo run --release -p formation-consensus --example graph_edges -- ring 10000
//! ```
//! `rgg n radius seed` is [`Graph::random_geometric_square`] on a ChaCha8 stream seeded
//! with `seed`; `ring n` is [`Graph::ring`]. The mean degree, and `λ₂` from
//! [`fiedler`](formation_consensus::spectrum::fiedler) with its solve count, go to
//! standard error.

use std::io::{BufWriter, Write};
use std::process::ExitCode;

use formation_consensus::graph::Graph;
use formation_consensus::spectrum::{EigenOptions, fiedler};
use rand::SeedableRng;

fn parse<T: std::str::FromStr>(arg: Option<&String>, what: &str) -> Result<T, String> {
    arg.ok_or_else(|| format!("missing {what}"))?
        .parse()
        .map_err(|_| format!("bad {what}"))
}

fn graph(args: &[String]) -> Result<Graph, String> {
    match args.first().map(String::as_str) {
        Some("rgg") => {
            let n = parse(args.get(1), "n")?;
            let radius = parse(args.get(2), "radius")?;
            let seed = parse(args.get(3), "seed")?;
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            Ok(Graph::random_geometric_square(n, radius, &mut rng))
        }
        Some("ring") => Ok(Graph::ring(parse(args.get(1), "n")?)),
        _ => Err("usage: graph_edges (rgg N RADIUS SEED | ring N)".into()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let g = match graph(&args) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    #[allow(clippy::cast_precision_loss)]
    let mean = 2.0 * g.edge_count() as f64 / g.len().max(1) as f64;
    eprintln!(
        "{} agents, {} edges, mean degree {mean:.2}, connected: {}",
        g.len(),
        g.edge_count(),
        g.is_connected()
    );
    match fiedler(&g, &EigenOptions::default()) {
        Ok(f) => eprintln!(
            "λ₂ = {:.15e} (relative error bound {:.1e}, {} solves)",
            f.lambda_2, f.relative_error_bound, f.solves
        ),
        Err(e) => eprintln!("λ₂: {e}"),
    }
    let mut out = BufWriter::new(std::io::stdout().lock());
    let written = writeln!(out, "{} {}", g.len(), g.edge_count())
        .and_then(|()| {
            g.edges()
                .try_for_each(|(i, j, w)| writeln!(out, "{i} {j} {w}"))
        })
        .and_then(|()| out.flush());
    if let Err(e) = written {
        eprintln!("{e}");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

//! `formation sweep`: one scenario over a grid of key values (`--grid law.k=0.5,1,2`,
//! repeatable: the cartesian product) and many seeds, run in parallel on the machine's
//! cores, tabulated one row per run in grid-point then seed order (the same rows, bit
//! for bit, for any number of workers), and written as CSV and Parquet on request.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use formation_sim::output::{Output, check_distinct};
use formation_sim::scenario::Override;
use formation_sim::sweep::{Axis, Sweep, SweepRun};

use super::{Failure, fail, load};

/// The arguments of `formation sweep`.
#[derive(clap::Args)]
pub(super) struct SweepArgs {
    /// Scenario file or bundled name.
    scenario: String,
    /// Number of seeds per grid point (the scenario's seed, then the next ones).
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
    /// Override a key of every run by its dotted path (`duration=5`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<Override>,
    /// A grid axis: a key path and its values (`law.k=0.5,1,2,4`); repeatable, the
    /// grid is the cartesian product of the axes (the first varying slowest).
    #[arg(long, value_name = "KEY=V1,V2,…")]
    grid: Vec<Axis>,
    /// Write one row per run (parameters and summary metrics) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Write the same table as Parquet.
    #[arg(long, value_name = "FILE.parquet")]
    parquet: Option<PathBuf>,
}

/// The outputs `paths` reserved (checked before any run), distinct from each other and
/// from the scenario file.
pub(super) fn reserve_all(
    source: &str,
    paths: &[(&'static str, Option<&Path>)],
) -> Result<Vec<Option<Output>>, Failure> {
    let mut out = Vec::new();
    for (role, path) in paths {
        out.push(match path {
            Some(p) => Some(Output::new(role, p).map_err(|e| fail(2, e.to_string()))?),
            None => None,
        });
    }
    let reserved: Vec<&Output> = out.iter().flatten().collect();
    let input = Path::new(source);
    check_distinct(&reserved, input.is_file().then_some(input))
        .map_err(|e| fail(2, e.to_string()))?;
    Ok(out)
}

pub(super) fn sweep(args: &SweepArgs) -> Result<(), Failure> {
    let source = args.scenario.as_str();
    let base = load(source, &[])?;
    let [csv, parquet]: [Option<Output>; 2] = reserve_all(
        source,
        &[
            ("--csv", args.csv.as_deref()),
            ("--parquet", args.parquet.as_deref()),
        ],
    )?
    .try_into()
    .map_err(|_| fail(1, "two outputs expected"))?;
    let set_up = Sweep::new(base.text(), &args.set, &args.grid, args.seeds)
        .map_err(|e| fail(if e.is_input() { 2 } else { 1 }, format!("{source}: {e}")))?;
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let workers = args
        .threads
        .map_or(cores, |t| usize::try_from(t).unwrap_or(usize::MAX))
        .clamp(1, set_up.len().max(1));
    let started = Instant::now();
    let runs = set_up
        .run(workers)
        .map_err(|e| fail(if e.is_input() { 2 } else { 1 }, format!("{source}: {e}")))?;
    eprintln!(
        "{} runs on {workers} threads in {:.3} s",
        runs.len(),
        started.elapsed().as_secs_f64()
    );
    let table = set_up.table(&runs);
    if let Some(out) = &csv {
        table
            .write_csv(out.partial())
            .map_err(|e| fail(1, format!("--csv {}: {e}", out.path().display())))?;
        out.commit().map_err(|e| fail(1, e.to_string()))?;
        eprintln!("{}: {} rows", out.path().display(), table.rows());
    }
    if let Some(out) = &parquet {
        table
            .write_parquet(out.partial())
            .map_err(|e| fail(1, format!("--parquet {}: {e}", out.path().display())))?;
        out.commit().map_err(|e| fail(1, e.to_string()))?;
        eprintln!("{}: {} rows", out.path().display(), table.rows());
    }
    print_table(set_up.paths(), &runs);
    Ok(())
}

/// The runs on stdout, one line each, and a line of totals.
fn print_table(paths: &[String], runs: &[SweepRun]) {
    let widths: Vec<usize> = paths.iter().map(|p| p.chars().count().max(8)).collect();
    let mut head = String::new();
    for (p, w) in paths.iter().zip(&widths) {
        let _ = std::fmt::Write::write_fmt(&mut head, format_args!("{p:>w$}  "));
    }
    out!(
        "{head}{:>20}  {:>14}  {:>14}  {:>12}  {:>12}",
        "seed",
        "Ψ(0)",
        "Ψ(end)",
        "t_rate [s]",
        "t_Ψ [s]"
    );
    let fmt_t = |t: Option<f64>| t.map_or_else(|| "never".to_owned(), |t| format!("{t:.3}"));
    let disagreement = |r: &SweepRun| r.summary.metric("disagreement").copied();
    for r in runs {
        let mut line = String::new();
        for (v, w) in r.values.iter().zip(&widths) {
            let _ = std::fmt::Write::write_fmt(&mut line, format_args!("{v:>w$}  "));
        }
        let d = disagreement(r);
        out!(
            "{line}{:>20}  {:>14.6e}  {:>14.6e}  {:>12}  {:>12}",
            r.seed,
            d.map_or(0.0, |m| m.initial),
            d.map_or(0.0, |m| m.last),
            fmt_t(r.summary.convergence.rate_time),
            fmt_t(r.summary.convergence.disagreement_time)
        );
    }
    let settled: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.summary.convergence.rate_time)
        .collect();
    #[allow(clippy::cast_precision_loss)]
    let n = settled.len() as f64;
    let mean = settled.iter().sum::<f64>() / n.max(1.0);
    let max = settled.iter().copied().fold(0.0, f64::max);
    let worst = runs
        .iter()
        .filter_map(|r| disagreement(r).map(|m| m.last))
        .fold(0.0, f64::max);
    out!(
        "converged (rate): {}/{}   t_rate mean {:.3} s, max {:.3} s   worst final Ψ {:.3e}",
        settled.len(),
        runs.len(),
        mean,
        max,
        worst
    );
}

//! `formation`: run, validate, list and sweep attitude-formation scenarios.
//!
//! Exit codes: 0 success, 2 a bad scenario or bad arguments (one line on stderr),
//! 1 any other failure.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand, ValueEnum};
use formation_sim::runner::RunHooks;
use formation_sim::sample::{AgentSample, NetworkSample};
use formation_sim::scenario::{BUNDLED, bundled};
use formation_sim::{Runner, Scenario, SimError, Summary};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

#[derive(Parser)]
#[command(
    name = "formation",
    version,
    about = "Attitude-formation scenarios: run, validate, list, sweep"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum TransportKind {
    /// In-process, all agents on this thread.
    Inproc,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (a file, or the name of a bundled scenario).
    Run {
        /// Scenario file or bundled name.
        scenario: String,
        /// Write an MCAP recording.
        #[arg(long, value_name = "FILE.mcap")]
        record: Option<PathBuf>,
        /// Write a plot (PNG or SVG by extension).
        #[arg(long, value_name = "FILE.png|svg")]
        plot: Option<PathBuf>,
        /// Write the summary as JSON.
        #[arg(long, value_name = "FILE.json")]
        summary: Option<PathBuf>,
        /// How agents exchange messages.
        #[arg(long, value_enum, default_value = "inproc")]
        transport: TransportKind,
    },
    /// List the bundled scenarios.
    List,
    /// Check a scenario without running it.
    Validate {
        /// Scenario file or bundled name.
        scenario: String,
    },
    /// Run a scenario over many seeds and tabulate convergence.
    Sweep {
        /// Scenario file or bundled name.
        scenario: String,
        /// Number of seeds (the scenario's seed, then the next ones).
        #[arg(long, default_value_t = 8)]
        seeds: u64,
        /// Worker threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
}

/// A failure and its exit code.
struct Failure {
    code: u8,
    message: String,
}

impl From<SimError> for Failure {
    fn from(e: SimError) -> Self {
        let code = match e {
            SimError::Scenario(_) | SimError::Config(_) => 2,
            _ => 1,
        };
        Self {
            code,
            message: e.to_string(),
        }
    }
}

fn fail(code: u8, message: impl Into<String>) -> Failure {
    Failure {
        code,
        message: message.into(),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Run {
            scenario,
            record,
            plot,
            summary,
            transport,
        } => run(
            &scenario,
            record.as_deref(),
            plot.as_deref(),
            summary.as_deref(),
            transport,
        ),
        Command::List => {
            list();
            Ok(())
        }
        Command::Validate { scenario } => validate(&scenario),
        Command::Sweep {
            scenario,
            seeds,
            threads,
        } => sweep(&scenario, seeds, threads),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

/// Reads a scenario file, or a bundled scenario by name; prefixes errors with the source.
fn load(source: &str) -> Result<Scenario, Failure> {
    let path = Path::new(source);
    let text = if path.is_file() {
        std::fs::read_to_string(path).map_err(|e| fail(2, format!("{source}: {e}")))?
    } else if let Some(t) = bundled(source) {
        t.to_owned()
    } else {
        return Err(fail(
            2,
            format!(
                "{source}: no such file, and no bundled scenario of that name (see `formation list`)"
            ),
        ));
    };
    Scenario::from_toml(&text).map_err(|e| fail(2, format!("{source}: {e}")))
}

fn prepare(source: &str, scenario: Scenario) -> Result<Runner, Failure> {
    Runner::new(scenario).map_err(|e| {
        let f = Failure::from(e);
        Failure {
            code: f.code,
            message: format!("{source}: {}", f.message),
        }
    })
}

fn list() {
    let width = BUNDLED.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
    for (name, text) in BUNDLED {
        let description = Scenario::from_toml(text)
            .map(|s| s.description)
            .unwrap_or_default();
        println!("{name:width$}  {description}");
    }
}

fn validate(source: &str) -> Result<(), Failure> {
    let scenario = load(source)?;
    let runner = prepare(source, scenario)?;
    let s = runner.scenario();
    println!(
        "{source}: ok — {} agents, {} edges, law {}, {} steps of {} s",
        s.agent_count(),
        runner.graph().edge_count(),
        runner.law_name(),
        s.steps(),
        s.step
    );
    Ok(())
}

/// Progress on stderr for runs longer than a second, only on a terminal; Ctrl-C stops
/// the run cleanly (the summary says `interrupted`).
struct CliHooks {
    bar: ProgressBar,
    shown: bool,
    start: Instant,
    interactive: bool,
    stop: Arc<AtomicBool>,
}

impl RunHooks for CliHooks {
    fn sample(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        let _ = (agents, network);
    }

    fn progress(&mut self, done: u64, total: u64) {
        if !self.interactive || (!done.is_multiple_of(64) && done != total) {
            return;
        }
        if !self.shown && self.start.elapsed() > Duration::from_secs(1) {
            self.bar.set_length(total);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(done);
    }

    fn cancelled(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

fn run(
    source: &str,
    record: Option<&Path>,
    plot: Option<&Path>,
    summary: Option<&Path>,
    transport: TransportKind,
) -> Result<(), Failure> {
    let scenario = load(source)?;
    let runner = prepare(source, scenario)?;
    let TransportKind::Inproc = transport;
    if record.is_some() {
        return Err(fail(
            1,
            "--record: MCAP recording is not available in this build yet",
        ));
    }
    if plot.is_some() {
        return Err(fail(
            1,
            "--plot: plotting is not available in this build yet",
        ));
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = Arc::clone(&stop);
        // A second handler (e.g. in a test harness) is not an error worth failing a run for.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} steps ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut hooks = CliHooks {
        bar,
        shown: false,
        start: Instant::now(),
        interactive: std::io::stderr().is_terminal(),
        stop,
    };
    let started = Instant::now();
    let result = runner.run(&mut hooks)?;
    hooks.bar.finish_and_clear();
    let elapsed = started.elapsed();
    let s = runner.scenario();
    let sum = Summary::new(s, runner.law_name(), runner.graph().edge_count(), &result);
    #[allow(clippy::cast_precision_loss)]
    let rate = (result.steps * u64::from(s.agent_count())) as f64 / elapsed.as_secs_f64().max(1e-9);
    eprintln!(
        "{}: {} steps × {} agents in {:.3} s ({rate:.3e} agent-steps/s)",
        s.name,
        result.steps,
        s.agent_count(),
        elapsed.as_secs_f64()
    );
    println!(
        "{}: disagreement {:.6e} → {:.6e}, rate error {:.6e} → {:.6e} rad/s, settled (rate ≤ {}) at {}",
        s.name,
        sum.initial.disagreement,
        sum.last.disagreement,
        sum.initial.rate_error,
        sum.last.rate_error,
        sum.convergence.rate_tolerance,
        sum.convergence
            .rate_time
            .map_or_else(|| "never".to_owned(), |t| format!("{t} s")),
    );
    if let Some(path) = summary {
        std::fs::write(path, sum.to_json() + "\n")
            .map_err(|e| fail(1, format!("{}: {e}", path.display())))?;
    }
    if result.interrupted {
        return Err(fail(130, "interrupted"));
    }
    Ok(())
}

/// One seed's outcome in a sweep.
struct Outcome {
    seed: u64,
    initial: f64,
    last: f64,
    rate_time: Option<f64>,
    dis_time: Option<f64>,
}

fn sweep(source: &str, seeds: u64, threads: Option<usize>) -> Result<(), Failure> {
    let base = load(source)?;
    // Check the law once on the scenario's own seed (bad gains fail here, exit 2).
    prepare(source, base.clone())?;
    let workers = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get))
        .clamp(1, usize::try_from(seeds.max(1)).unwrap_or(1));
    let next = std::sync::atomic::AtomicU64::new(0);
    let started = Instant::now();
    let mut outcomes: Vec<Outcome> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| -> Result<Vec<Outcome>, SimError> {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= seeds {
                            return Ok(out);
                        }
                        let mut s = base.clone();
                        s.seed = base.seed.wrapping_add(i);
                        let runner = Runner::new(s)?;
                        let run = runner.run(&mut formation_sim::runner::NoHooks)?;
                        let sum = Summary::new(
                            runner.scenario(),
                            runner.law_name(),
                            runner.graph().edge_count(),
                            &run,
                        );
                        out.push(Outcome {
                            seed: runner.scenario().seed,
                            initial: sum.initial.disagreement,
                            last: sum.last.disagreement,
                            rate_time: sum.convergence.rate_time,
                            dis_time: sum.convergence.disagreement_time,
                        });
                    }
                })
            })
            .collect();
        let mut all = Vec::new();
        for h in handles {
            match h.join() {
                Ok(r) => all.extend(r?),
                Err(_) => return Err(SimError::AgentThread(0)),
            }
        }
        Ok(all)
    })?;
    outcomes.sort_by_key(|o| o.seed);
    eprintln!(
        "{} runs on {workers} threads in {:.3} s",
        outcomes.len(),
        started.elapsed().as_secs_f64()
    );
    println!(
        "{:>20}  {:>14}  {:>14}  {:>12}  {:>12}",
        "seed", "Ψ(0)", "Ψ(end)", "t_rate [s]", "t_Ψ [s]"
    );
    let fmt_t = |t: Option<f64>| t.map_or_else(|| "never".to_owned(), |t| format!("{t:.3}"));
    for o in &outcomes {
        println!(
            "{:>20}  {:>14.6e}  {:>14.6e}  {:>12}  {:>12}",
            o.seed,
            o.initial,
            o.last,
            fmt_t(o.rate_time),
            fmt_t(o.dis_time)
        );
    }
    let settled: Vec<f64> = outcomes.iter().filter_map(|o| o.rate_time).collect();
    #[allow(clippy::cast_precision_loss)]
    let n = settled.len() as f64;
    let mean = settled.iter().sum::<f64>() / n.max(1.0);
    let max = settled.iter().copied().fold(0.0, f64::max);
    let worst = outcomes.iter().map(|o| o.last).fold(0.0, f64::max);
    println!(
        "converged (rate): {}/{}   t_rate mean {:.3} s, max {:.3} s   worst final Ψ {:.3e}",
        settled.len(),
        outcomes.len(),
        mean,
        max,
        worst
    );
    Ok(())
}

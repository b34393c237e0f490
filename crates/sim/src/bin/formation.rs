//! `formation`: run, validate, list and sweep attitude-formation scenarios.
//!
//! Exit codes: 0 success, 2 a bad scenario or bad arguments (one line on stderr),
//! 3 a design whose LMIs are infeasible (`formation design`: no gain), 1 any other
//! failure. A scenario argument `-` reads the scenario from standard input; `--quiet`
//! leaves out the progress bar and the report lines (errors are still printed).

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand, ValueEnum};
use formation_sim::output::{Output, check_distinct};
use formation_sim::plot::{self, PlotOptions};
use formation_sim::record::RecordErrorKind;
use formation_sim::runner::RunHooks;
use formation_sim::scenario::{ALIASES, BUNDLED, bundled};
use formation_sim::session::{Exchange, Session};
#[cfg(feature = "iceoryx2")]
use formation_sim::transport::iceoryx2::Domain;
#[cfg(feature = "iceoryx2")]
use formation_sim::transport::iceoryx2::run::{self as ipc_runs, IpcRun};
use formation_sim::{Runner, Scenario, SimError};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A line on standard output; a closed one (`| head`, a broken pipe) is no failure:
/// the command goes on and writes its files.
macro_rules! out {
    ($($t:tt)*) => {{
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// Set by `--quiet`: no progress bar, no report lines (`say!`, `note!`).
static QUIET: AtomicBool = AtomicBool::new(false);

/// A report line on standard output, left out under `--quiet`.
macro_rules! say {
    ($($t:tt)*) => {{
        if !QUIET.load(Ordering::Relaxed) {
            out!($($t)*);
        }
    }};
}

/// A report line on standard error, left out under `--quiet`.
macro_rules! note {
    ($($t:tt)*) => {{
        if !QUIET.load(Ordering::Relaxed) {
            eprintln!($($t)*);
        }
    }};
}

#[path = "formation/completions.rs"]
mod completions;
#[path = "formation/export.rs"]
mod export;
#[path = "formation/report.rs"]
mod report;
#[path = "formation/sweep.rs"]
mod sweep;
use formation_sim::scenario::Override;
use sweep::{SweepArgs, sweep};

/// The scenario argument that reads the scenario from standard input.
const STDIN: &str = "-";

#[derive(Parser)]
#[command(
    name = "formation",
    version,
    about = "Formation-control scenarios: run, validate, list, sweep, recover recordings"
)]
struct Cli {
    /// No progress bar and no report lines (errors are still printed).
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum TransportKind {
    /// In-process, all agents on this thread.
    Inproc,
    /// iceoryx2 shared memory: one node per agent, agents as threads (or processes with
    /// `--processes`). Only in builds with the `iceoryx2` feature (the default).
    Iceoryx2,
}

/// The synthesis of `formation design`.
#[cfg(feature = "synthesis")]
#[derive(Clone, Copy, Debug, ValueEnum)]
enum DesignMethod {
    /// Robust consensus: the vertex LMIs (5.20).
    Robust,
    /// H∞ consensus: the vertex LMI of the bounded-real lemma, γ minimized.
    Hinf,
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
        /// With `--transport iceoryx2`: one supervised process per agent.
        #[arg(long)]
        processes: bool,
        /// With `--transport iceoryx2`: the iceoryx2 domain (file prefix).
        #[arg(long, default_value = "formation_")]
        domain: String,
        /// Agent threads (agents dealt round-robin; the same result, bit for bit, as
        /// one thread). The recording streams as the run goes; Ctrl-C stops the run
        /// between steps (exit 130, the recording finished).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
        threads: u32,
        /// Override a key of the scenario by its dotted path (`law.k=2`,
        /// `duration=10`, `agents.inertia.values[1]=1.5`); repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<Override>,
    },
    /// One agent process of `run --transport iceoryx2 --processes` (internal).
    #[command(hide = true)]
    Agent {
        /// Scenario file or bundled name.
        scenario: String,
        /// The agent to run.
        #[arg(long)]
        agent: u32,
        /// The iceoryx2 domain.
        #[arg(long)]
        domain: String,
        /// The run's name.
        #[arg(long)]
        run: String,
        /// Where to write the agent's samples and events.
        #[arg(long)]
        log: PathBuf,
        /// The run's overrides.
        #[arg(long = "set")]
        set: Vec<Override>,
    },
    /// List the bundled scenarios.
    List,
    /// Check a scenario without running it.
    Validate {
        /// Scenario file or bundled name.
        scenario: String,
        /// Override a key of the scenario by its dotted path (`law.k=2`,
        /// `duration=10`, `agents.inertia.values[1]=1.5`); repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<Override>,
    },
    /// Design a consensus gain for linear agents by LMI from a polytope of models (a
    /// design file with `[polytope]` and `[network]`, or a scenario of the kind `lti`)
    /// and print it with its certificate; exit 3 if the LMIs are infeasible.
    #[cfg(feature = "synthesis")]
    Design {
        /// Design file or scenario.
        file: PathBuf,
        /// Robust consensus (5.20) or H∞ consensus.
        #[arg(long, value_enum, default_value = "robust")]
        method: DesignMethod,
        /// `k₂ = coupling · k₃/λ₂` (≥ 1).
        #[arg(long, default_value_t = 1.0)]
        coupling: f64,
        /// Also write the gain (a `[law]` table) and the certificate as TOML.
        #[arg(long, value_name = "FILE.toml")]
        out: Option<PathBuf>,
    },
    /// Rewrite a recording cut short (a killed run, a power loss) into a finished,
    /// indexed one holding its every complete chunk.
    Recover {
        /// The damaged recording.
        file: PathBuf,
        /// The recovered recording (default: `NAME.recovered.mcap` beside the input).
        #[arg(short, long, value_name = "OUT.mcap")]
        out: Option<PathBuf>,
    },
    /// Print the JSON Schema of scenario files (for TOML editors: a first line
    /// `#:schema path/to/scenario.schema.json`), or the scenario reference page.
    Schema {
        /// The reference page (Markdown: every key, type, default, unit, equation).
        #[arg(long)]
        reference: bool,
    },
    /// Print the completion script of a shell (bash, zsh, fish, elvish, powershell).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Run a scenario over a grid of key values and many seeds, in parallel, and
    /// tabulate convergence (one row per run; the same rows for any `--threads`).
    Sweep(SweepArgs),
    /// Write a recording's time series as tables: agent samples, network metrics
    /// and events as `agents.csv`, `network.csv` and `events.csv` in a directory, or
    /// one Parquet file of the agent samples with the network metrics joined in.
    Export(export::ExportArgs),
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

impl From<formation_sim::record::RecordError> for Failure {
    fn from(e: formation_sim::record::RecordError) -> Self {
        fail(1, e.to_string())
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
    QUIET.store(cli.quiet, Ordering::Relaxed);
    let result = match cli.command {
        Command::Run {
            scenario,
            record,
            plot,
            summary,
            transport,
            processes,
            domain,
            threads,
            set,
        } => run(
            &scenario,
            &set,
            &Outputs {
                record: record.as_deref(),
                plot: plot.as_deref(),
                summary: summary.as_deref(),
            },
            &ExchangeArgs {
                transport,
                processes,
                domain,
                threads,
            },
        ),
        Command::Agent {
            scenario,
            agent,
            domain,
            run,
            log,
            set,
        } => agent_process(&scenario, &set, agent, &domain, &run, &log),
        Command::List => {
            list();
            Ok(())
        }
        Command::Validate { scenario, set } => validate(&scenario, &set),
        Command::Recover { file, out } => recover(&file, out),
        Command::Schema { reference } => {
            use formation_sim::scenario::{reference, schema};
            if reference {
                print!("{}", reference::reference_markdown());
            } else {
                print!("{}", schema::scenario_schema_text());
            }
            Ok(())
        }
        Command::Completions { shell } => {
            completions::completions(shell);
            Ok(())
        }
        Command::Sweep(args) => sweep(&args),
        Command::Export(args) => export::export(&args),
        #[cfg(feature = "synthesis")]
        Command::Design {
            file,
            method,
            coupling,
            out,
        } => design(&file, method, coupling, out.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

/// `formation design`: reads the file, designs, prints, writes.
#[cfg(feature = "synthesis")]
fn design(
    file: &Path,
    method: DesignMethod,
    coupling: f64,
    out: Option<&Path>,
) -> Result<(), Failure> {
    use formation_sim::kinds::lti::design::{self, DesignFailure, Method};
    let source = file.display();
    let text = std::fs::read_to_string(file).map_err(|e| fail(2, format!("{source}: {e}")))?;
    let (model, network) =
        design::read_design_file(&text).map_err(|e| fail(2, format!("{source}: {e}")))?;
    let method = match method {
        DesignMethod::Robust => Method::Robust,
        DesignMethod::Hinf => Method::Hinf,
    };
    let d = design::design(&model, &network, method, coupling).map_err(|e| {
        let code = match e {
            DesignFailure::Infeasible(_) => 3,
            DesignFailure::Input(_) => 2,
            _ => 1,
        };
        fail(code, format!("{source}: {e}"))
    })?;
    print!("{}", d.report());
    if let Some(path) = out {
        std::fs::write(path, d.to_toml())
            .map_err(|e| fail(1, format!("{}: {e}", path.display())))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Reads a scenario file, a bundled scenario by name, or (`-`) standard input;
/// prefixes errors with the source (`stdin` for standard input).
fn load(source: &str, set: &[Override]) -> Result<Scenario, Failure> {
    if source == STDIN {
        let mut text = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut text)
            .map_err(|e| fail(2, format!("stdin: {e}")))?;
        return Scenario::from_toml_with(&text, set).map_err(|e| fail(2, format!("stdin: {e}")));
    }
    let path = Path::new(source);
    // A name with a directory or an extension is a file, never a bundled scenario.
    let file_like = path.extension().is_some() || path.components().count() > 1;
    let text = if path.is_file() {
        std::fs::read_to_string(path).map_err(|e| fail(2, format!("{source}: {e}")))?
    } else if file_like {
        return Err(fail(2, format!("{source}: no such file")));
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
    Scenario::from_toml_with(&text, set).map_err(|e| fail(2, format!("{source}: {e}")))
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
        let alias = ALIASES
            .iter()
            .find(|(_, n)| n == name)
            .map_or(String::new(), |(a, _)| format!(" (alias: {a})"));
        out!("{name:width$}  {description}{alias}");
    }
}

fn validate(source: &str, set: &[Override]) -> Result<(), Failure> {
    let scenario = load(source, set)?;
    let runner = prepare(source, scenario)?;
    let label = if source == STDIN { "stdin" } else { source };
    say!("{}", report::validated(label, &runner));
    Ok(())
}

/// `formation recover`: exit 2 if the input is missing or not an MCAP file.
fn recover(file: &Path, out: Option<PathBuf>) -> Result<(), Failure> {
    if !file.is_file() {
        return Err(fail(2, format!("{}: no such file", file.display())));
    }
    let out = out.unwrap_or_else(|| file.with_extension("recovered.mcap"));
    let out = Output::new("--out", &out).map_err(|e| fail(2, e.to_string()))?;
    check_distinct(&[&out], Some(file)).map_err(|e| fail(2, e.to_string()))?;
    let kept = formation_sim::record::recover(file, out.partial()).map_err(|e| {
        let _ = std::fs::remove_file(out.partial());
        let code = if matches!(e.kind, RecordErrorKind::Mcap(_)) {
            2
        } else {
            1
        };
        fail(code, e.to_string())
    })?;
    out.commit().map_err(|e| fail(1, e.to_string()))?;
    say!("{}: {kept} of {}", out.path().display(), file.display());
    Ok(())
}

/// Progress on stderr for runs longer than a second, only on a terminal.
struct Progress {
    bar: ProgressBar,
    shown: bool,
    start: Instant,
    interactive: bool,
    /// The next step worth drawing.
    next: u64,
}

impl RunHooks for Progress {
    fn progress(&mut self, done: u64, total: u64) {
        // At most one update per 64 steps (runners over threads and processes report
        // at their sample times, which need not be multiples of 64).
        if !self.interactive || (done < self.next && done != total) {
            return;
        }
        self.next = done.saturating_add(64);
        if !self.shown && self.start.elapsed() > Duration::from_secs(1) {
            self.bar.set_length(total);
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position(done);
    }
}

/// How the agents of a run exchange messages, as asked on the command line.
struct ExchangeArgs {
    transport: TransportKind,
    #[cfg_attr(not(feature = "iceoryx2"), allow(dead_code))]
    processes: bool,
    #[cfg_attr(not(feature = "iceoryx2"), allow(dead_code))]
    domain: String,
    /// Agent threads of an in-process run.
    threads: u32,
}

/// Why `--transport iceoryx2` fails in a build without the `iceoryx2` feature.
#[cfg(not(feature = "iceoryx2"))]
const NO_IPC: &str = "--transport iceoryx2: this formation binary was built without the \
     `iceoryx2` feature (rebuild formation-sim with `--features iceoryx2`)";

#[cfg(feature = "iceoryx2")]
fn ipc_run(domain: &str) -> Result<IpcRun, Failure> {
    let domain = Domain::new(domain).map_err(|e| fail(2, e.to_string()))?;
    Ok(IpcRun::new(domain))
}

/// The hidden `agent` subcommand: one agent of a process run.
#[cfg(feature = "iceoryx2")]
fn agent_process(
    source: &str,
    set: &[Override],
    agent: u32,
    domain: &str,
    run: &str,
    log: &Path,
) -> Result<(), Failure> {
    let runner = prepare(source, load(source, set)?)?;
    let mut ipc = ipc_run(domain)?;
    run.clone_into(&mut ipc.run);
    // A terminal's Ctrl-C reaches every process of the group: the agent then proposes
    // to stop, as its supervisor's request would have it do.
    let cancel = formation_sim::record::interrupt_flag()
        .unwrap_or_else(|_| Arc::new(AtomicBool::new(false)));
    ipc_runs::run_agent_process_until(&runner, &ipc, agent, log, &cancel)?;
    Ok(())
}

/// The hidden `agent` subcommand without the `iceoryx2` feature: always an error.
#[cfg(not(feature = "iceoryx2"))]
fn agent_process(
    _source: &str,
    _set: &[Override],
    _agent: u32,
    _domain: &str,
    _run: &str,
    _log: &Path,
) -> Result<(), Failure> {
    Err(fail(2, NO_IPC))
}

/// Whether this build has `transport` (checked before any output file is created).
#[cfg_attr(feature = "iceoryx2", allow(clippy::unnecessary_wraps))] // always Ok then
fn available(transport: TransportKind) -> Result<(), Failure> {
    #[cfg(not(feature = "iceoryx2"))]
    if matches!(transport, TransportKind::Iceoryx2) {
        return Err(fail(2, NO_IPC));
    }
    let _ = transport;
    Ok(())
}

/// The exchange of a run: in-process (threads), or iceoryx2 threads or processes.
#[cfg(feature = "iceoryx2")]
fn exchange_of(
    source: &str,
    text: &str,
    set: &[Override],
    exchange: &ExchangeArgs,
) -> Result<(Exchange, Option<tempfile::TempDir>), Failure> {
    if !matches!(exchange.transport, TransportKind::Iceoryx2) {
        return Ok((
            Exchange::Inproc {
                threads: exchange.threads,
            },
            None,
        ));
    }
    let ipc = ipc_run(&exchange.domain)?;
    let cleaned = ipc.domain.cleanup_stale().map_err(SimError::from)?;
    if cleaned > 0 {
        note!(
            "removed the stale resources of {}",
            formation_sim::number::count(
                u64::try_from(cleaned).unwrap_or(u64::MAX),
                "dead iceoryx2 node"
            )
        );
    }
    if !exchange.processes {
        return Ok((Exchange::Iceoryx2Threads { ipc }, None));
    }
    let exe = std::env::current_exe().map_err(|e| fail(1, e.to_string()))?;
    let dir = tempfile_dir()?;
    // The agent processes read the scenario again: one read from standard input is
    // handed to them as a file in the run's private directory.
    let source = if source == STDIN {
        let file = dir.path().join("scenario.toml");
        std::fs::write(&file, text).map_err(|e| fail(1, format!("{}: {e}", file.display())))?;
        file.to_string_lossy().into_owned()
    } else {
        source.to_owned()
    };
    let (source, prefix, run) = (source, ipc.domain.prefix().to_owned(), ipc.run.clone());
    let set: Vec<String> = set.iter().map(ToString::to_string).collect();
    Ok((
        Exchange::Iceoryx2Processes {
            ipc,
            dir: dir.path().to_path_buf(),
            timeout: Duration::from_secs(24 * 3600),
            command: Box::new(move |k, log| {
                let mut c = std::process::Command::new(&exe);
                c.arg("agent")
                    .arg(&source)
                    .args(["--agent", &k.to_string()])
                    .args(["--domain", &prefix])
                    .args(["--run", &run])
                    .arg("--log")
                    .arg(log);
                for o in &set {
                    c.arg("--set").arg(o);
                }
                c
            }),
        },
        Some(dir),
    ))
}

/// The exchange of a run without the `iceoryx2` feature: in-process only.
#[cfg(not(feature = "iceoryx2"))]
fn exchange_of(
    _source: &str,
    _text: &str,
    _set: &[Override],
    exchange: &ExchangeArgs,
) -> Result<(Exchange, Option<tempfile::TempDir>), Failure> {
    available(exchange.transport)?;
    Ok((
        Exchange::Inproc {
            threads: exchange.threads,
        },
        None,
    ))
}

/// A private directory for the agent processes' logs (mode 0700, an unpredictable
/// name, removed when the run ends).
#[cfg(feature = "iceoryx2")]
fn tempfile_dir() -> Result<tempfile::TempDir, Failure> {
    tempfile::Builder::new()
        .prefix("formation-")
        .tempdir()
        .map_err(|e| fail(1, format!("a directory for the agents' logs: {e}")))
}

/// The files a run writes.
struct Outputs<'a> {
    record: Option<&'a Path>,
    plot: Option<&'a Path>,
    summary: Option<&'a Path>,
}

/// Every output (recording, plot, summary) checked and reserved before the run (exit
/// 2), distinct from the others and from the scenario file: written under temporary
/// names, renamed when complete.
fn reserve(source: &str, paths: [Option<&Path>; 3]) -> Result<[Option<Output>; 3], Failure> {
    let roles = ["--record", "--plot", "--summary"];
    let mut out = [None, None, None];
    for ((slot, role), path) in out.iter_mut().zip(roles).zip(paths) {
        if let Some(p) = path {
            *slot = Some(Output::new(role, p).map_err(|e| fail(2, e.to_string()))?);
        }
    }
    let reserved: Vec<&Output> = out.iter().flatten().collect();
    let input = Path::new(source);
    check_distinct(&reserved, input.is_file().then_some(input))
        .map_err(|e| fail(2, e.to_string()))?;
    Ok(out)
}

fn run(
    source: &str,
    set: &[Override],
    out: &Outputs<'_>,
    exchange: &ExchangeArgs,
) -> Result<(), Failure> {
    let (record, plot_path, summary) = (out.record, out.plot, out.summary);
    available(exchange.transport)?;
    if exchange.processes && !matches!(exchange.transport, TransportKind::Iceoryx2) {
        return Err(fail(
            2,
            "--processes: agents run as processes only over shared memory; add \
             `--transport iceoryx2` (or leave out --processes)",
        ));
    }
    if let Some(p) = plot_path {
        plot::check_path(p).map_err(|e| fail(2, e.to_string()))?;
    }
    let scenario = load(source, set)?;
    let [record_out, plot_out, summary_out] = reserve(source, [record, plot_path, summary])?;
    let mut session = Session::new(scenario).map_err(|e| {
        let f = Failure::from(e);
        Failure {
            code: f.code,
            message: format!("{source}: {}", f.message),
        }
    })?;
    // Ctrl-C stops the run between steps; the recording is then finished and indexed.
    let stop = formation_sim::record::interrupt_flag()
        .unwrap_or_else(|_| Arc::new(AtomicBool::new(false)));
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} steps ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut progress = Progress {
        bar,
        next: 0,
        shown: false,
        start: Instant::now(),
        interactive: std::io::stderr().is_terminal() && !QUIET.load(Ordering::Relaxed),
    };
    let text = session.runner().scenario().text().to_owned();
    let (ex, tmp) = exchange_of(source, &text, set, exchange)?;
    let scenario = session.runner().scenario().clone();
    let law = session.runner().law_name();
    if let Some(out) = &record_out {
        session = session.record(out.partial());
    }
    let started = Instant::now();
    let result = session
        .plot(plot_path.is_some())
        .cancel_on(stop)
        .hooks(&mut progress)
        .run(&ex);
    drop(tmp);
    let commit = |out: &Output| out.commit().map_err(|e| fail(1, e.to_string()));
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            // The recording holds the run as far as it went: keep it.
            progress.bar.finish_and_clear();
            if let Some(out) = &record_out
                && std::fs::metadata(out.partial()).is_ok_and(|m| m.len() > 0)
            {
                commit(out)?;
            }
            return Err(e.into());
        }
    };
    progress.bar.finish_and_clear();
    for e in result.exits.iter().filter(|e| !e.succeeded()) {
        eprintln!("agent {} process ended abnormally: {:?}", e.agent, e.status);
    }
    let elapsed = started.elapsed();
    let s = &scenario;
    let sum = &result.summary;
    note!(
        "{}",
        report::timing(s, result.outcome.steps, elapsed.as_secs_f64())
    );
    if let (Some(out), Some(stats)) = (&record_out, result.record) {
        commit(out)?;
        note!(
            "{}: {}",
            out.path().display(),
            formation_sim::number::count(stats.messages, "message")
        );
    }
    if let Some(out) = &summary_out {
        std::fs::write(out.partial(), sum.to_json() + "\n")
            .map_err(|e| fail(1, format!("{}: {e}", out.path().display())))?;
        commit(out)?;
    }
    if let (Some(out), Some(data)) = (&plot_out, result.plot.as_ref()) {
        let options = PlotOptions {
            title: Some(format!("{} — {law}", s.name)),
            ..PlotOptions::default()
        };
        plot::render(data, out.partial(), &options).map_err(|e| fail(1, e.to_string()))?;
        commit(out)?;
        note!("{}: plot written", out.path().display());
    }
    // Last, so that a closed standard output (`| head`) loses only this line.
    say!("{}", report::summary_line(s, sum));
    if result.outcome.interrupted {
        return Err(fail(130, "interrupted"));
    }
    Ok(())
}

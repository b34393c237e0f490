//! One run session for the command line and Python alike: the scenario, where its
//! agents exchange their messages, what the run writes (a recording, a summary, a plot,
//! a log kept in memory), and its cancellation — run once, finished in one place.
//!
//! # Examples
//! ```
//! use formation_sim::scenario::{Scenario, bundled};
//! use formation_sim::session::{Exchange, Session};
//!
//! let mut scenario = Scenario::from_toml(bundled("tree13").unwrap())?;
//! scenario.duration = 0.2;
//! let dir = tempfile::tempdir()?;
//! let result = Session::new(scenario)?
//!     .record(dir.path().join("run.mcap"))
//!     .plot(true)
//!     .run(&Exchange::Inproc { threads: 1 })?;
//! assert!(!result.summary.interrupted);
//! assert!(result.record.is_some() && result.plot.is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::SimError;
use crate::plot::PlotBuffer;
use crate::record::{RecordOptions, RecordStats, Recorder};
use crate::runner::{Fanout, LogCollector, RunHooks, RunOutcome, Runner};
use crate::sample::RunLog;
use crate::scenario::Scenario;
use crate::summary::{Summary, SummaryBuilder};

/// Where the agents of a run exchange their messages.
#[non_exhaustive]
pub enum Exchange {
    /// In-process, on `threads` threads (1: all agents in turn on this thread).
    Inproc {
        /// Agent threads.
        threads: u32,
    },
    /// iceoryx2 shared memory, one node per agent, the agents as threads of this
    /// process.
    #[cfg(feature = "iceoryx2")]
    Iceoryx2Threads {
        /// The run's domain and name.
        ipc: crate::transport::iceoryx2::run::IpcRun,
    },
    /// iceoryx2 shared memory, one supervised process per agent.
    #[cfg(feature = "iceoryx2")]
    Iceoryx2Processes {
        /// The run's domain and name.
        ipc: crate::transport::iceoryx2::run::IpcRun,
        /// Where the agents write their logs.
        dir: PathBuf,
        /// How long the supervisor waits for the agents.
        timeout: std::time::Duration,
        /// Agent `k`'s command line, writing its log to the path given.
        command: AgentCommand,
    },
}

/// Builds agent `k`'s process, which writes its log to the path given.
pub type AgentCommand = Box<dyn Fn(u32, &Path) -> std::process::Command>;

impl std::fmt::Debug for Exchange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Inproc { threads } => f.debug_struct("Inproc").field("threads", threads).finish(),
            #[cfg(feature = "iceoryx2")]
            Self::Iceoryx2Threads { ipc } => {
                f.debug_struct("Iceoryx2Threads").field("ipc", ipc).finish()
            }
            #[cfg(feature = "iceoryx2")]
            Self::Iceoryx2Processes { ipc, dir, .. } => f
                .debug_struct("Iceoryx2Processes")
                .field("ipc", ipc)
                .field("dir", dir)
                .finish_non_exhaustive(),
        }
    }
}

/// What a session gives back.
#[derive(Debug)]
pub struct SessionResult {
    /// How the run ended.
    pub outcome: RunOutcome,
    /// Its summary.
    pub summary: Summary,
    /// What was recorded, if a recording was asked for.
    pub record: Option<RecordStats>,
    /// The plot's data, if asked for.
    pub plot: Option<PlotBuffer>,
    /// Everything, if asked for ([`Session::collect`]).
    pub log: Option<RunLog>,
    /// How the agent processes ended (iceoryx2 processes only).
    pub exits: Vec<crate::supervisor::AgentExit>,
}

/// One run of a scenario with what it writes. See the [module docs](self).
pub struct Session<'h> {
    runner: Runner,
    record: Option<PathBuf>,
    record_options: RecordOptions,
    plot: bool,
    collect: bool,
    cancel: Arc<AtomicBool>,
    hooks: Option<&'h mut dyn RunHooks>,
}

impl std::fmt::Debug for Session<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Session")
            .field("scenario", &self.runner.scenario().name)
            .field("record", &self.record)
            .field("plot", &self.plot)
            .field("collect", &self.collect)
            .finish_non_exhaustive()
    }
}

/// Stops the run when the flag is raised.
struct Cancel(Arc<AtomicBool>);

impl RunHooks for Cancel {
    fn cancelled(&mut self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl<'h> Session<'h> {
    /// A session of `scenario`.
    ///
    /// # Errors
    /// As [`Runner::new`].
    pub fn new(scenario: Scenario) -> Result<Self, SimError> {
        Ok(Self {
            runner: Runner::new(scenario)?,
            record: None,
            record_options: RecordOptions::default(),
            plot: false,
            collect: false,
            cancel: Arc::new(AtomicBool::new(false)),
            hooks: None,
        })
    }

    /// The runner (its scenario, graph, layout).
    pub fn runner(&self) -> &Runner {
        &self.runner
    }

    /// Records the run to the MCAP file `path`.
    #[must_use]
    pub fn record(mut self, path: impl Into<PathBuf>) -> Self {
        self.record = Some(path.into());
        self
    }

    /// How the recording is written.
    #[must_use]
    pub fn record_options(mut self, options: RecordOptions) -> Self {
        self.record_options = options;
        self
    }

    /// Keeps what the kind's figure needs ([`SessionResult::plot`]).
    #[must_use]
    pub fn plot(mut self, yes: bool) -> Self {
        self.plot = yes;
        self
    }

    /// Keeps every sample and event in memory ([`SessionResult::log`]).
    #[must_use]
    pub fn collect(mut self, yes: bool) -> Self {
        self.collect = yes;
        self
    }

    /// Stops the run between steps once `flag` is raised (a Ctrl-C handler's flag).
    #[must_use]
    pub fn cancel_on(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = flag;
        self
    }

    /// Further hooks of the caller's (a progress bar, an interrupt check).
    #[must_use]
    pub fn hooks(mut self, hooks: &'h mut dyn RunHooks) -> Self {
        self.hooks = Some(hooks);
        self
    }

    /// Runs the session over `exchange` and finishes what it writes.
    ///
    /// # Errors
    /// [`SimError`] from the run, [`SimError::Record`] if the recording fails (the
    /// recording is finished as far as it got).
    pub fn run(self, exchange: &Exchange) -> Result<SessionResult, SimError> {
        let runner = self.runner;
        let s = runner.scenario();
        let mut recorder = match &self.record {
            Some(path) => Some(Recorder::for_scenario(path, s, &self.record_options)?),
            None => None,
        };
        let mut summary = SummaryBuilder::new(s, runner.graph().edge_count());
        let mut plot = self.plot.then(|| PlotBuffer::new(runner.layout()));
        let mut collector = self
            .collect
            .then(|| LogCollector::new(s.agent_count() as usize));
        let mut cancel = Cancel(Arc::clone(&self.cancel));
        let mut extra = self.hooks;
        let mut list: Vec<&mut dyn RunHooks> = vec![&mut summary, &mut cancel];
        if let Some(r) = recorder.as_mut() {
            list.push(r);
        }
        if let Some(p) = plot.as_mut() {
            list.push(p);
        }
        if let Some(c) = collector.as_mut() {
            list.push(c);
        }
        if let Some(h) = extra.as_mut() {
            list.push(&mut **h);
        }
        let mut hooks = Fanout(list);
        #[cfg_attr(not(feature = "iceoryx2"), allow(unused_mut))]
        let mut exits = Vec::new();
        let outcome = match exchange {
            Exchange::Inproc { threads } if *threads <= 1 => runner.run(&mut hooks),
            Exchange::Inproc { threads } => runner.run_threaded_until(
                usize::try_from(*threads).unwrap_or(usize::MAX),
                &self.cancel,
                &mut hooks,
            ),
            #[cfg(feature = "iceoryx2")]
            Exchange::Iceoryx2Threads { ipc } => {
                crate::transport::iceoryx2::run::run_threads(&runner, ipc, &mut hooks)
            }
            #[cfg(feature = "iceoryx2")]
            Exchange::Iceoryx2Processes {
                ipc,
                dir,
                timeout,
                command,
            } => crate::transport::iceoryx2::run::run_processes(
                &runner, ipc, dir, *timeout, command, &mut hooks,
            )
            .map(|(o, e)| {
                exits = e;
                o
            }),
        };
        drop(hooks);
        // The recording is finished whatever happened, so that it holds the run as far
        // as it went.
        let record = recorder.map(Recorder::finish).transpose();
        let outcome = outcome?;
        let record = record?;
        Ok(SessionResult {
            summary: summary.finish(&outcome),
            outcome,
            record,
            plot,
            log: collector.map(|c| c.log),
            exits,
        })
    }
}

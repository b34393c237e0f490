//! `formation.sim`: simulator runs and recordings as numpy arrays.
//!
//! A run (or a recording read back) becomes a dict of time-major arrays named by the
//! agent kind's layout: `t` `(T,)`, `state` `(T, A, S)`, `command` `(T, A, C)`,
//! `estimates` `(T, A, K)`, `alive` `(T, A)` (false once an agent is gone: its words
//! are NaN there), `t_network` `(T',)` and `metrics` (a dict of `(T',)` arrays, one per
//! network metric), plus the names of every word, the kind, the law and the events.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use formation_sim::kinds::Layout;
use formation_sim::record::{RecordError, RecordErrorKind, read_recording};
use formation_sim::runner::RunHooks;
use formation_sim::sample::{AgentSample, Event, NetworkSample, RunLog};
use formation_sim::scenario::bundled;
use formation_sim::session::{Exchange, Session};
use formation_sim::{Scenario, SimError};
use numpy::IntoPyArray;
use numpy::ndarray::{ArrayD, IxDyn};
use pyo3::exceptions::{PyFileNotFoundError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::error::{RecordingError, ScenarioError};

/// Why samples cannot be laid out as arrays.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// A sample's vector has another length than the layout names.
    #[error(
        "agent {agent} sample at t = {time} has {got} {field} words, the layout names {expected}"
    )]
    Words {
        /// The agent.
        agent: u32,
        /// Its time \[s\].
        time: f64,
        /// `"state"`, `"command"` or `"estimates"`.
        field: &'static str,
        /// Its length.
        got: usize,
        /// The layout's length.
        expected: usize,
    },
    /// A sample of an agent the run does not have.
    #[error("a sample of agent {agent}, but the run has {agents} agents")]
    Agent {
        /// The agent index.
        agent: u32,
        /// The number of agents.
        agents: usize,
    },
    /// A network sample with another number of values than metrics.
    #[error("network sample at t = {time} has {got} values for {expected} metrics")]
    Metrics {
        /// Its time \[s\].
        time: f64,
        /// Its length.
        got: usize,
        /// The number of metrics.
        expected: usize,
    },
    /// Sample times that are not increasing.
    #[error("agent {agent} has a sample at t = {time} after one at t = {previous}")]
    Order {
        /// The agent.
        agent: u32,
        /// The sample's time \[s\].
        time: f64,
        /// The time before it \[s\].
        previous: f64,
    },
}

/// Samples laid out as flat time-major buffers, filled instant by instant. As
/// [`RunHooks`] it collects a run as it goes; [`Arrays::from_log`] lays out a log read
/// back from a recording.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Arrays {
    /// Agents `A`.
    pub agents: usize,
    /// Words per agent: state `S`, command `C`, estimates `K`.
    pub lens: [usize; 3],
    /// Metrics per network sample.
    pub metrics: usize,
    /// `T` times \[s\].
    pub t: Vec<f64>,
    /// `T·A·S` state words (NaN where an agent is absent).
    pub state: Vec<f64>,
    /// `T·A·C` command words.
    pub command: Vec<f64>,
    /// `T·A·K` estimate words.
    pub estimates: Vec<f64>,
    /// `T·A` presence flags.
    pub alive: Vec<bool>,
    /// `T'` network times \[s\].
    pub t_network: Vec<f64>,
    /// `T'·M` metric values.
    pub values: Vec<f64>,
    /// The events in time order.
    pub events: Vec<Event>,
    /// The first layout error met while collecting.
    pub error: Option<LayoutError>,
}

impl Arrays {
    /// Empty arrays for `agents` agents of `layout`.
    pub fn new(agents: usize, layout: &Layout) -> Self {
        Self {
            agents,
            lens: [
                layout.state.len(),
                layout.command.len(),
                layout.estimates.len(),
            ],
            metrics: layout.metrics.len(),
            ..Self::default()
        }
    }

    /// The number of instants `T`.
    pub fn steps(&self) -> usize {
        self.t.len()
    }

    /// Appends one instant: `time` with the samples present there.
    ///
    /// # Errors
    /// [`LayoutError`] if a sample's vectors do not have the layout's lengths, or it is
    /// of an agent out of range.
    pub fn push_instant<'a>(
        &mut self,
        time: f64,
        samples: impl IntoIterator<Item = &'a AgentSample>,
    ) -> Result<(), LayoutError> {
        let [s, c, k] = self.lens;
        let n = self.agents;
        let row = self.t.len();
        self.t.push(time);
        self.state.resize((row + 1) * n * s, f64::NAN);
        self.command.resize((row + 1) * n * c, f64::NAN);
        self.estimates.resize((row + 1) * n * k, f64::NAN);
        self.alive.resize((row + 1) * n, false);
        for sample in samples {
            let a = sample.agent as usize;
            if a >= n {
                return Err(LayoutError::Agent {
                    agent: sample.agent,
                    agents: n,
                });
            }
            let cell = row * n + a;
            for (field, src, dst, len) in [
                ("state", &sample.state, &mut self.state, s),
                ("command", &sample.command, &mut self.command, c),
                ("estimates", &sample.estimates, &mut self.estimates, k),
            ] {
                let words = dst.get_mut(cell * len..(cell + 1) * len);
                match words {
                    Some(w) if src.len() == len => w.copy_from_slice(src),
                    _ => {
                        return Err(LayoutError::Words {
                            agent: sample.agent,
                            time: sample.time,
                            field,
                            got: src.len(),
                            expected: len,
                        });
                    }
                }
            }
            if let Some(flag) = self.alive.get_mut(cell) {
                *flag = true;
            }
        }
        Ok(())
    }

    /// Appends one network sample.
    ///
    /// # Errors
    /// [`LayoutError::Metrics`] if it has another number of values than metrics.
    pub fn push_network(&mut self, sample: &NetworkSample) -> Result<(), LayoutError> {
        if sample.values.len() != self.metrics {
            return Err(LayoutError::Metrics {
                time: sample.time,
                got: sample.values.len(),
                expected: self.metrics,
            });
        }
        self.t_network.push(sample.time);
        self.values.extend_from_slice(&sample.values);
        Ok(())
    }

    /// Lays out a log of `agents` agents of `layout`: one row per distinct sample time
    /// (the times of all agents merged), NaN and `alive = false` where an agent has no
    /// sample (it was killed, or its recording ends early).
    ///
    /// # Errors
    /// [`LayoutError`] if a series is not in time order or a vector has another length
    /// than the layout.
    pub fn from_log(log: &RunLog, layout: &Layout) -> Result<Self, LayoutError> {
        let mut a = Self::new(log.agents.len(), layout);
        let mut times: Vec<f64> = Vec::new();
        for series in &log.agents {
            for pair in series.windows(2) {
                if let [p, q] = pair
                    && q.time.total_cmp(&p.time).is_le()
                {
                    return Err(LayoutError::Order {
                        agent: q.agent,
                        time: q.time,
                        previous: p.time,
                    });
                }
            }
            times.extend(series.iter().map(|s| s.time));
        }
        times.sort_by(f64::total_cmp);
        times.dedup_by(|x, y| x.to_bits() == y.to_bits());
        let mut next = vec![0usize; log.agents.len()];
        let mut row: Vec<&AgentSample> = Vec::with_capacity(log.agents.len());
        for &t in &times {
            row.clear();
            for (series, i) in log.agents.iter().zip(next.iter_mut()) {
                if let Some(s) = series.get(*i)
                    && s.time.to_bits() == t.to_bits()
                {
                    row.push(s);
                    *i += 1;
                }
            }
            a.push_instant(t, row.iter().copied())?;
        }
        for n in &log.network {
            a.push_network(n)?;
        }
        a.events.clone_from(&log.events);
        Ok(a)
    }

    /// The dict of numpy arrays (see the module documentation), words named by
    /// `layout`.
    ///
    /// # Errors
    /// If a Python object cannot be built.
    pub fn into_dict<'py>(self, py: Python<'py>, layout: &Layout) -> PyResult<Bound<'py, PyDict>> {
        let (t, n, [s, c, k]) = (self.steps(), self.agents, self.lens);
        let d = PyDict::new(py);
        d.set_item("t", array(py, &[t], self.t)?)?;
        d.set_item("state", array(py, &[t, n, s], self.state)?)?;
        d.set_item("command", array(py, &[t, n, c], self.command)?)?;
        d.set_item("estimates", array(py, &[t, n, k], self.estimates)?)?;
        let alive = ArrayD::from_shape_vec(IxDyn(&[t, n]), self.alive)
            .map_err(|e| PyRuntimeError::new_err(format!("internal shape error: {e}")))?;
        d.set_item("alive", alive.into_pyarray(py))?;
        let tn = self.t_network.len();
        d.set_item("t_network", array(py, &[tn], self.t_network.clone())?)?;
        let metrics = PyDict::new(py);
        let m = self.metrics.max(1);
        for (i, metric) in layout.metrics.iter().enumerate() {
            let column: Vec<f64> = self.values.iter().skip(i).step_by(m).copied().collect();
            metrics.set_item(&metric.name, array(py, &[tn], column)?)?;
        }
        d.set_item("metrics", metrics)?;
        d.set_item("state_names", &layout.state)?;
        d.set_item("command_names", &layout.command)?;
        d.set_item("estimate_names", &layout.estimates)?;
        d.set_item("metric_names", layout.metric_names())?;
        let events = PyList::empty(py);
        for e in &self.events {
            let ev = PyDict::new(py);
            ev.set_item("time", e.time)?;
            ev.set_item("agent", e.agent)?;
            ev.set_item("kind", &e.kind)?;
            ev.set_item("detail", &e.detail)?;
            events.append(ev)?;
        }
        d.set_item("events", events)?;
        Ok(d)
    }
}

impl RunHooks for Arrays {
    fn instant(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        if self.error.is_some() {
            return;
        }
        let result = self
            .push_instant(network.time, agents)
            .and_then(|()| self.push_network(network));
        if let Err(e) = result {
            self.error = Some(e);
        }
    }

    fn event(&mut self, event: &Event) {
        self.events.push(event.clone());
    }
}

fn array<'py>(py: Python<'py>, shape: &[usize], data: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    ArrayD::from_shape_vec(IxDyn(shape), data)
        .map(|a| a.into_pyarray(py).into_any())
        .map_err(|e| PyRuntimeError::new_err(format!("internal shape error: {e}")))
}

/// A recording error as a Python exception: `FileNotFoundError` for a missing file,
/// `RecordingError` (a `ValueError`) otherwise, with the Rust message.
pub fn record_err(e: &RecordError) -> PyErr {
    match &e.kind {
        RecordErrorKind::Io(io) if io.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        _ => RecordingError::new_err(e.to_string()),
    }
}

fn sim_err(e: &SimError) -> PyErr {
    match e {
        SimError::Scenario(_) | SimError::Config(_) => ScenarioError::new_err(e.to_string()),
        SimError::Record(r) => record_err(r),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// Reads an MCAP recording written by the simulator into the arrays of a run.
///
/// Returns the dict of :func:`formation.sim.read_recording`: the arrays, the names of
/// the words and metrics, ``kind`` and ``agent_names``.
#[pyfunction(name = "read_recording")]
#[pyo3(signature = (path, /))]
#[allow(clippy::missing_errors_doc)]
#[allow(clippy::needless_pass_by_value)]
pub fn read_recording_py(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let (rec, arrays) = py.detach(|| {
        let rec = read_recording(&path).map_err(|e| record_err(&e))?;
        let arrays = Arrays::from_log(&rec.log, &rec.layout.layout)
            .map_err(|e| RecordingError::new_err(format!("{}: {e}", path.display())))?;
        Ok::<_, PyErr>((rec, arrays))
    })?;
    let d = arrays.into_dict(py, &rec.layout.layout)?;
    d.set_item("kind", &rec.layout.kind)?;
    d.set_item("agent_names", &rec.layout.agents)?;
    Ok(d)
}

/// How often a run held by Python looks for a pending signal (Ctrl-C).
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Stops a run between steps when Python has a signal pending (Ctrl-C), keeping the
/// exception (`KeyboardInterrupt`) to raise once the run has wound down.
struct Signals {
    last: Instant,
    error: Option<PyErr>,
}

impl RunHooks for Signals {
    fn cancelled(&mut self) -> bool {
        if self.error.is_some() {
            return true;
        }
        if self.last.elapsed() < SIGNAL_POLL {
            return false;
        }
        self.last = Instant::now();
        #[allow(
            clippy::redundant_closure_for_method_calls,
            reason = "the method's lifetime is not general enough to pass it as a function"
        )]
        let pending = Python::attach(|py| py.check_signals());
        if let Err(e) = pending {
            self.error = Some(e);
            return true;
        }
        false
    }
}

/// Where a Python run exchanges its agents' messages.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Transport {
    Inproc,
    Iceoryx2 { domain: String },
}

/// What a scenario run hands back to Python.
struct Outcome {
    arrays: Arrays,
    layout: Layout,
    kind: &'static str,
    law: String,
    summary: String,
}

/// Runs `text` through a [`Session`] (like `formation run`), collecting the arrays.
fn run_inner(
    text: &str,
    record: Option<&std::path::Path>,
    transport: &Transport,
    threads: u32,
) -> PyResult<Outcome> {
    let scenario = Scenario::from_toml(text).map_err(|e| ScenarioError::new_err(e.to_string()))?;
    let mut session = Session::new(scenario).map_err(|e| sim_err(&e))?;
    let runner = session.runner();
    let layout = runner.layout().clone();
    let kind = runner.scenario().kind().name();
    let law = runner.law_name();
    let mut arrays = Arrays::new(runner.scenario().agent_count() as usize, &layout);
    let exchange = match transport {
        Transport::Inproc => Exchange::Inproc { threads },
        #[cfg(feature = "iceoryx2")]
        Transport::Iceoryx2 { domain } => {
            use formation_sim::transport::iceoryx2::Domain;
            use formation_sim::transport::iceoryx2::run::IpcRun;
            let domain = Domain::new(domain)
                .map_err(|e| PyValueError::new_err(format!("domain {domain:?}: {e}")))?;
            Exchange::Iceoryx2Threads {
                ipc: IpcRun::new(domain),
            }
        }
        #[cfg(not(feature = "iceoryx2"))]
        Transport::Iceoryx2 { .. } => {
            return Err(PyValueError::new_err(
                "transport 'iceoryx2': this build of formation has no iceoryx2 support",
            ));
        }
    };
    if let Some(path) = record {
        session = session.record(path);
    }
    let mut signals = Signals {
        last: Instant::now(),
        error: None,
    };
    let mut hooks = formation_sim::runner::Fanout(vec![&mut arrays, &mut signals]);
    let result = session.hooks(&mut hooks).run(&exchange);
    drop(hooks);
    if let Some(e) = signals.error.take() {
        return Err(e);
    }
    let result = result.map_err(|e| sim_err(&e))?;
    if let Some(e) = arrays.error.take() {
        return Err(PyRuntimeError::new_err(format!(
            "internal layout error: {e}"
        )));
    }
    Ok(Outcome {
        arrays,
        layout,
        kind,
        law,
        summary: result.summary.to_json(),
    })
}

/// Runs a scenario given as TOML text; optionally records it to MCAP.
///
/// Returns ``(arrays, summary_json)``: the dict of arrays of
/// :func:`formation.sim.read_recording` (plus ``law``) and the summary the
/// ``formation run --summary`` command writes. ``transport`` is ``"inproc"`` (on
/// ``threads`` threads) or ``"iceoryx2"`` (shared memory in ``domain``, one agent per
/// thread). Ctrl-C stops the run between steps and raises ``KeyboardInterrupt``.
#[pyfunction(name = "run_scenario")]
#[pyo3(signature = (toml, /, record = None, transport = "inproc", threads = 1, domain = "formation"))]
#[allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]
pub fn run_scenario_py<'py>(
    py: Python<'py>,
    toml: &str,
    record: Option<PathBuf>,
    transport: &str,
    threads: u32,
    domain: &str,
) -> PyResult<(Bound<'py, PyDict>, String)> {
    let transport = match transport {
        "inproc" => Transport::Inproc,
        "iceoryx2" => Transport::Iceoryx2 {
            domain: domain.to_owned(),
        },
        other => {
            return Err(PyValueError::new_err(format!(
                "transport {other:?}: expected 'inproc' or 'iceoryx2'"
            )));
        }
    };
    if threads == 0 {
        return Err(PyValueError::new_err(
            "threads = 0: at least one thread runs the agents",
        ));
    }
    let text = toml.to_owned();
    let out = py.detach(|| run_inner(&text, record.as_deref(), &transport, threads))?;
    let n = out.arrays.agents;
    let d = out.arrays.into_dict(py, &out.layout)?;
    d.set_item("kind", out.kind)?;
    d.set_item("law", out.law)?;
    d.set_item(
        "agent_names",
        (0..n).map(|k| format!("agent_{k}")).collect::<Vec<_>>(),
    )?;
    Ok((d, out.summary))
}

/// Validates a scenario given as TOML text without running it.
#[pyfunction(name = "validate_scenario")]
#[pyo3(signature = (toml, /))]
#[allow(clippy::missing_errors_doc)]
pub fn validate_scenario_py(toml: &str) -> PyResult<()> {
    let scenario = Scenario::from_toml(toml).map_err(|e| ScenarioError::new_err(e.to_string()))?;
    Session::new(scenario).map(|_| ()).map_err(|e| sim_err(&e))
}

/// The TOML text of a bundled scenario (with or without ``.toml``), or None.
#[pyfunction(name = "bundled_scenario")]
#[pyo3(signature = (name, /))]
pub fn bundled_scenario_py(name: &str) -> Option<&'static str> {
    bundled(name)
}

/// The names of the bundled scenarios.
#[pyfunction(name = "bundled_scenarios")]
pub fn bundled_scenarios_py() -> Vec<&'static str> {
    formation_sim::scenario::BUNDLED
        .iter()
        .map(|(n, _)| *n)
        .collect()
}

/// TOML text of a scenario given as JSON text (a Python dict through `json.dumps`).
#[pyfunction(name = "toml_from_json")]
#[pyo3(signature = (json, /))]
#[allow(clippy::missing_errors_doc)]
pub fn toml_from_json_py(json: &str) -> PyResult<String> {
    let value: serde_json::Value = serde_json::from_str(json)
        .map_err(|e| ScenarioError::new_err(format!("scenario dict: {e}")))?;
    let value = toml::Value::try_from(value).map_err(|e| {
        ScenarioError::new_err(format!("scenario dict cannot be written as TOML: {e}"))
    })?;
    toml::to_string(&value).map_err(|e| {
        ScenarioError::new_err(format!("scenario dict cannot be written as TOML: {e}"))
    })
}

/// Runs a sweep of a scenario given as TOML text: `set` (``KEY=VALUE`` strings) on every
/// run, the grid of `grid` (``(path, [values])`` pairs, first axis slowest) and `seeds`
/// seeds per grid point, on `workers` threads (default: all cores).
///
/// Returns the columns of ``formation sweep --csv`` in order, as a dict: numpy arrays
/// (``uint64`` for counts, indices and seeds; ``float64`` with NaN where a time never
/// came) and lists of strings for an axis whose values are not all numbers.
#[pyfunction(name = "sweep_scenario")]
#[pyo3(signature = (toml, /, grid, seeds = 1, set = Vec::new(), workers = None))]
#[allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]
pub fn sweep_scenario_py<'py>(
    py: Python<'py>,
    toml: &str,
    grid: Vec<(String, Vec<String>)>,
    seeds: u64,
    set: Vec<String>,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    use formation_sim::scenario::Override;
    use formation_sim::sweep::{Axis, Sweep};
    use formation_sim::table::Column;
    let set: Vec<Override> = set
        .iter()
        .map(|s| s.parse::<Override>())
        .collect::<Result<_, _>>()
        .map_err(|e| ScenarioError::new_err(e.to_string()))?;
    let axes: Vec<Axis> = grid
        .into_iter()
        .map(|(path, values)| Axis { path, values })
        .collect();
    if workers == Some(0) {
        return Err(PyValueError::new_err(
            "workers = 0: at least one worker runs the sweep",
        ));
    }
    let text = toml.to_owned();
    let table = py.detach(|| {
        let sweep = Sweep::new(&text, &set, &axes, seeds).map_err(|e| {
            if e.is_input() {
                ScenarioError::new_err(e.to_string())
            } else {
                PyRuntimeError::new_err(e.to_string())
            }
        })?;
        let workers = workers.unwrap_or_else(|| {
            std::thread::available_parallelism().map_or(1, std::num::NonZero::get)
        });
        let runs = sweep
            .run(workers)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok::<_, PyErr>(sweep.table(&runs))
    })?;
    let d = PyDict::new(py);
    for (name, column) in table.names.iter().zip(table.columns) {
        match column {
            Column::F64(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::OptF64(v) => d.set_item(
                name,
                v.into_iter()
                    .map(|x| x.unwrap_or(f64::NAN))
                    .collect::<Vec<_>>()
                    .into_pyarray(py),
            )?,
            Column::U64(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::Str(v) => d.set_item(name, PyList::new(py, v)?)?,
        }
    }
    Ok(d)
}

/// Registers the functions of this module.
///
/// # Errors
/// If registration fails.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_recording_py, m)?)?;
    m.add_function(wrap_pyfunction!(run_scenario_py, m)?)?;
    m.add_function(wrap_pyfunction!(toml_from_json_py, m)?)?;
    m.add_function(wrap_pyfunction!(validate_scenario_py, m)?)?;
    m.add_function(wrap_pyfunction!(bundled_scenario_py, m)?)?;
    m.add_function(wrap_pyfunction!(bundled_scenarios_py, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_scenario_py, m)?)?;
    Ok(())
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use formation_sim::kinds::Metric;

    use super::*;

    fn layout() -> Layout {
        Layout {
            state: vec!["x".into(), "y".into()],
            command: vec!["u".into()],
            estimates: Vec::new(),
            metrics: vec![Metric::new("m", "M", "")],
            panels: Vec::new(),
        }
    }

    fn sample(agent: u32, time: f64) -> AgentSample {
        AgentSample {
            agent,
            time,
            state: vec![f64::from(agent), time],
            command: vec![-time],
            estimates: Vec::new(),
        }
    }

    #[test]
    fn logs_lay_out_time_major() {
        let log = RunLog {
            agents: vec![
                vec![sample(0, 0.0), sample(0, 0.1)],
                vec![sample(1, 0.0), sample(1, 0.1)],
            ],
            network: vec![NetworkSample {
                time: 0.0,
                values: vec![2.0],
            }],
            events: vec![],
        };
        let a = Arrays::from_log(&log, &layout()).unwrap();
        assert_eq!((a.steps(), a.agents, a.lens), (2, 2, [2, 1, 0]));
        assert_eq!(a.state, vec![0.0, 0.0, 1.0, 0.0, 0.0, 0.1, 1.0, 0.1]);
        assert_eq!(a.alive, vec![true; 4]);
        assert_eq!(a.values, vec![2.0]);
    }

    #[test]
    fn a_killed_agent_leaves_nan_and_not_alive() {
        let log = RunLog {
            agents: vec![vec![sample(0, 0.0), sample(0, 0.1)], vec![sample(1, 0.0)]],
            ..RunLog::default()
        };
        let a = Arrays::from_log(&log, &layout()).unwrap();
        assert_eq!(a.alive, vec![true, true, true, false]);
        assert!(a.state.get(6..8).unwrap().iter().all(|v| v.is_nan()));
        assert_eq!(a.command.get(2), Some(&-0.1));
    }

    #[test]
    fn a_sample_of_the_wrong_length_is_named() {
        let mut bad = sample(1, 0.0);
        bad.state.push(3.0);
        let log = RunLog {
            agents: vec![vec![sample(0, 0.0)], vec![bad]],
            ..RunLog::default()
        };
        assert_eq!(
            Arrays::from_log(&log, &layout()).unwrap_err().to_string(),
            "agent 1 sample at t = 0 has 3 state words, the layout names 2"
        );
    }

    #[test]
    fn samples_out_of_order_are_rejected() {
        let log = RunLog {
            agents: vec![vec![sample(0, 0.1), sample(0, 0.0)]],
            ..RunLog::default()
        };
        assert!(matches!(
            Arrays::from_log(&log, &layout()),
            Err(LayoutError::Order { agent: 0, .. })
        ));
    }
}

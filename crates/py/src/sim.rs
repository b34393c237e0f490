//! `formation.sim`: simulator runs and recordings as numpy arrays.
//!
//! A [`RunLog`] (from a run or read back from an MCAP recording) becomes a dict of
//! time-major arrays: `t` `(T,)`, `quaternion` `(T, A, 4)`, `attitude` `(T, A, 3, 3)`,
//! `omega` `(T, A, 3)`, `torque` `(T, A, 3)`, `estimates` `(T, A, K)`, and the network
//! series `t_network`, `disagreement`, `lyapunov`, `rate_error` `(T',)`, plus `events`.

use std::path::PathBuf;

use formation_sim::record::{
    AgentChannel, RecordError, RecordErrorKind, RecordOptions, Recorder, read_recording,
};
use formation_sim::runner::RunHooks;
use formation_sim::sample::{AgentSample, NetworkSample, RunLog};
use formation_sim::scenario::bundled;
use formation_sim::{Runner, Scenario, SimError, Summary};
use formation_so3::SO3;
use formation_so3::nalgebra::Quaternion;
use numpy::IntoPyArray;
use numpy::ndarray::{ArrayD, IxDyn};
use pyo3::exceptions::PyFileNotFoundError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::put_mat;
use crate::error::{RecordingError, ScenarioError};

/// Why a run log cannot be laid out as arrays.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// Agents have different numbers of samples.
    #[error("agent {agent} has {got} samples, agent 0 has {expected}")]
    Ragged {
        /// The agent with a different count.
        agent: usize,
        /// Its sample count.
        got: usize,
        /// Agent 0's sample count.
        expected: usize,
    },
    /// Samples of one instant disagree on the time.
    #[error("agent {agent} sample {index} is at t = {got}, agent 0's at t = {expected}")]
    Misaligned {
        /// The agent.
        agent: usize,
        /// The sample index.
        index: usize,
        /// Its time \[s\].
        got: f64,
        /// Agent 0's time \[s\].
        expected: f64,
    },
    /// The estimate vectors do not all have the same length.
    #[error("agent {agent} has {got} estimates at sample {index}, expected {expected}")]
    Estimates {
        /// The agent.
        agent: usize,
        /// The sample index.
        index: usize,
        /// Its estimate count.
        got: usize,
        /// The count of the first sample.
        expected: usize,
    },
    /// A recorded attitude quaternion has zero or non-finite norm.
    #[error("agent {agent} sample {index} has an invalid attitude quaternion {q:?}")]
    Attitude {
        /// The agent.
        agent: usize,
        /// The sample index.
        index: usize,
        /// The quaternion `(w, x, y, z)`.
        q: [f64; 4],
    },
}

/// A run log laid out as flat time-major buffers.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunArrays {
    /// Number of samples `T`.
    pub steps: usize,
    /// Number of agents `A`.
    pub agents: usize,
    /// Estimates per agent `K`.
    pub estimates_len: usize,
    /// `T` times \[s\].
    pub t: Vec<f64>,
    /// `T·A·4` quaternions `(w, x, y, z)`.
    pub quaternion: Vec<f64>,
    /// `T·A·9` attitude matrices, row-major.
    pub attitude: Vec<f64>,
    /// `T·A·3` body rates \[rad/s\].
    pub omega: Vec<f64>,
    /// `T·A·3` torques \[N·m\].
    pub torque: Vec<f64>,
    /// `T·A·K` estimates.
    pub estimates: Vec<f64>,
    /// Network sample times \[s\].
    pub t_network: Vec<f64>,
    /// Disagreement per network sample.
    pub disagreement: Vec<f64>,
    /// Lyapunov value per network sample.
    pub lyapunov: Vec<f64>,
    /// Largest rate error per network sample \[rad/s\].
    pub rate_error: Vec<f64>,
}

impl RunArrays {
    /// Lays out `log`.
    ///
    /// # Errors
    /// [`LayoutError`] if the agents' series do not line up.
    pub fn from_log(log: &RunLog) -> Result<Self, LayoutError> {
        let agents = log.agents.len();
        let first = log.agents.first().map_or(&[][..], Vec::as_slice);
        let steps = first.len();
        let estimates_len = first.first().map_or(0, |s| s.estimates.len());
        let mut a = Self {
            steps,
            agents,
            estimates_len,
            ..Self::default()
        };
        a.t = first.iter().map(|s| s.time).collect();
        for (k, series) in log.agents.iter().enumerate() {
            if series.len() != steps {
                return Err(LayoutError::Ragged {
                    agent: k,
                    got: series.len(),
                    expected: steps,
                });
            }
        }
        let n = steps * agents;
        a.quaternion.reserve(4 * n);
        a.attitude.reserve(9 * n);
        a.omega.reserve(3 * n);
        a.torque.reserve(3 * n);
        a.estimates.reserve(estimates_len * n);
        for (i, &t) in a.t.iter().enumerate() {
            for (k, series) in log.agents.iter().enumerate() {
                let Some(s) = series.get(i) else { continue };
                if s.time.to_bits() != t.to_bits() {
                    return Err(LayoutError::Misaligned {
                        agent: k,
                        index: i,
                        got: s.time,
                        expected: t,
                    });
                }
                if s.estimates.len() != estimates_len {
                    return Err(LayoutError::Estimates {
                        agent: k,
                        index: i,
                        got: s.estimates.len(),
                        expected: estimates_len,
                    });
                }
                let [w, x, y, z] = s.attitude;
                let r = SO3::from_quaternion(&Quaternion::new(w, x, y, z)).map_err(|_| {
                    LayoutError::Attitude {
                        agent: k,
                        index: i,
                        q: s.attitude,
                    }
                })?;
                let mut m = [0.0; 9];
                put_mat(r.matrix(), &mut m);
                a.quaternion.extend_from_slice(&s.attitude);
                a.attitude.extend_from_slice(&m);
                a.omega.extend_from_slice(&s.omega);
                a.torque.extend_from_slice(&s.torque);
                a.estimates.extend_from_slice(&s.estimates);
            }
        }
        a.t_network = log.network.iter().map(|s| s.time).collect();
        a.disagreement = log.network.iter().map(|s| s.disagreement).collect();
        a.lyapunov = log.network.iter().map(|s| s.lyapunov).collect();
        a.rate_error = log.network.iter().map(|s| s.rate_error).collect();
        Ok(a)
    }
}

fn array<'py>(py: Python<'py>, shape: &[usize], data: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
    ArrayD::from_shape_vec(IxDyn(shape), data)
        .map(|a| a.into_pyarray(py).into_any())
        .map_err(|e| RecordingError::new_err(format!("internal shape error: {e}")))
}

/// The dict of numpy arrays of a run log (see the module documentation).
///
/// # Errors
/// `RecordingError` if the log's series do not line up.
pub fn log_to_dict<'py>(py: Python<'py>, log: &RunLog) -> PyResult<Bound<'py, PyDict>> {
    let a = py
        .detach(|| RunArrays::from_log(log))
        .map_err(|e| RecordingError::new_err(e.to_string()))?;
    let (t, n, k) = (a.steps, a.agents, a.estimates_len);
    let d = PyDict::new(py);
    d.set_item("t", array(py, &[t], a.t)?)?;
    d.set_item("quaternion", array(py, &[t, n, 4], a.quaternion)?)?;
    d.set_item("attitude", array(py, &[t, n, 3, 3], a.attitude)?)?;
    d.set_item("omega", array(py, &[t, n, 3], a.omega)?)?;
    d.set_item("torque", array(py, &[t, n, 3], a.torque)?)?;
    d.set_item("estimates", array(py, &[t, n, k], a.estimates)?)?;
    let tn = a.t_network.len();
    d.set_item("t_network", array(py, &[tn], a.t_network)?)?;
    d.set_item("disagreement", array(py, &[tn], a.disagreement)?)?;
    d.set_item("lyapunov", array(py, &[tn], a.lyapunov)?)?;
    d.set_item("rate_error", array(py, &[tn], a.rate_error)?)?;
    let events = PyList::empty(py);
    for e in &log.events {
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

/// Reads an MCAP recording written by the simulator into the arrays of a run.
///
/// Returns the dict of :func:`formation.sim.read_recording` plus ``agent_names`` and
/// ``estimate_names`` (per agent, in order).
#[pyfunction(name = "read_recording")]
#[pyo3(signature = (path, /))]
#[allow(clippy::missing_errors_doc)]
#[allow(clippy::needless_pass_by_value)]
pub fn read_recording_py(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let rec = py
        .detach(|| read_recording(&path))
        .map_err(|e| record_err(&e))?;
    let d = log_to_dict(py, &rec.log)?;
    let names: Vec<&str> = rec.agents.iter().map(|a| a.name.as_str()).collect();
    let estimates: Vec<&[String]> = rec
        .agents
        .iter()
        .map(|a| a.estimate_names.as_slice())
        .collect();
    d.set_item("agent_names", names)?;
    d.set_item("estimate_names", estimates)?;
    Ok(d)
}

/// Records samples as the run produces them, like the `formation run --record` command.
struct RecordHooks {
    recorder: Option<Recorder>,
    error: Option<RecordError>,
}

impl RunHooks for RecordHooks {
    fn sample(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        let (Some(rec), None) = (self.recorder.as_mut(), &self.error) else {
            return;
        };
        let result = agents
            .iter()
            .try_for_each(|a| rec.record_agent(a))
            .and_then(|()| rec.record_network(network));
        if let Err(e) = result {
            self.error = Some(e);
        }
    }
}

fn sim_err(e: &SimError) -> PyErr {
    match e {
        SimError::Scenario(_) | SimError::Config(_) => ScenarioError::new_err(e.to_string()),
        _ => pyo3::exceptions::PyRuntimeError::new_err(e.to_string()),
    }
}

/// What a scenario run returns to Python: the arrays, the summary JSON, the law name
/// and the estimate names.
struct Outcome {
    log: RunLog,
    summary: String,
    law: &'static str,
    estimate_names: Vec<String>,
}

fn run_inner(text: &str, record: Option<&std::path::Path>) -> PyResult<Outcome> {
    let scenario = Scenario::from_toml(text).map_err(|e| ScenarioError::new_err(e.to_string()))?;
    let runner = Runner::new(scenario).map_err(|e| sim_err(&e))?;
    let estimate_names = runner.estimate_names();
    let recorder = match record {
        Some(path) => {
            let channels: Vec<_> = (0..runner.scenario().agent_count())
                .map(|k| {
                    AgentChannel::new(format!("agent_{k}")).with_estimates(estimate_names.clone())
                })
                .collect();
            Some(
                Recorder::create(path, &channels, &RecordOptions::default())
                    .map_err(|e| record_err(&e))?,
            )
        }
        None => None,
    };
    let mut hooks = RecordHooks {
        recorder,
        error: None,
    };
    let run = runner.run(&mut hooks).map_err(|e| sim_err(&e))?;
    if let Some(rec) = hooks.recorder.take() {
        rec.finish().map_err(|e| record_err(&e))?;
    }
    if let Some(e) = hooks.error.take() {
        return Err(record_err(&e));
    }
    let s = runner.scenario();
    let summary = Summary::new(s, runner.law_name(), runner.graph().edge_count(), &run).to_json();
    Ok(Outcome {
        log: run.log,
        summary,
        law: runner.law_name(),
        estimate_names,
    })
}

/// Runs a scenario given as TOML text; optionally records it to MCAP.
///
/// Returns ``(arrays, summary_json)``: the dict of arrays of
/// :func:`formation.sim.read_recording` (plus ``law`` and ``estimate_names``) and the
/// summary the ``formation run --summary`` command writes.
#[pyfunction(name = "run_scenario")]
#[pyo3(signature = (toml, /, record = None))]
#[allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]
pub fn run_scenario_py<'py>(
    py: Python<'py>,
    toml: &str,
    record: Option<PathBuf>,
) -> PyResult<(Bound<'py, PyDict>, String)> {
    let text = toml.to_owned();
    let out = py.detach(|| run_inner(&text, record.as_deref()))?;
    let d = log_to_dict(py, &out.log)?;
    let n = out.log.agents.len();
    d.set_item("law", out.law)?;
    d.set_item(
        "agent_names",
        (0..n).map(|k| format!("agent_{k}")).collect::<Vec<_>>(),
    )?;
    d.set_item("estimate_names", vec![out.estimate_names; n])?;
    Ok((d, out.summary))
}

/// Validates a scenario given as TOML text without running it.
#[pyfunction(name = "validate_scenario")]
#[pyo3(signature = (toml, /))]
#[allow(clippy::missing_errors_doc)]
pub fn validate_scenario_py(toml: &str) -> PyResult<()> {
    let scenario = Scenario::from_toml(toml).map_err(|e| ScenarioError::new_err(e.to_string()))?;
    Runner::new(scenario).map(|_| ()).map_err(|e| sim_err(&e))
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
    Ok(())
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use formation_sim::sample::{AgentSample, NetworkSample};

    use super::*;

    fn sample(agent: u32, time: f64) -> AgentSample {
        AgentSample {
            agent,
            time,
            attitude: [1.0, 0.0, 0.0, 0.0],
            omega: [f64::from(agent), 0.0, time],
            torque: [0.0; 3],
            estimates: vec![1.0, 2.0],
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
                disagreement: 1.0,
                lyapunov: 2.0,
                rate_error: 3.0,
            }],
            events: vec![],
        };
        let a = RunArrays::from_log(&log).unwrap();
        assert_eq!((a.steps, a.agents, a.estimates_len), (2, 2, 2));
        assert_eq!(
            a.omega,
            vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.1, 1.0, 0.0, 0.1]
        );
        assert_eq!(
            a.attitude.get(..9),
            Some(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0][..])
        );
        assert_eq!(a.lyapunov, vec![2.0]);
    }

    #[test]
    fn ragged_and_misaligned_logs_are_rejected() {
        let ragged = RunLog {
            agents: vec![vec![sample(0, 0.0)], vec![]],
            ..RunLog::default()
        };
        assert_eq!(
            RunArrays::from_log(&ragged).unwrap_err().to_string(),
            "agent 1 has 0 samples, agent 0 has 1"
        );
        let skew = RunLog {
            agents: vec![vec![sample(0, 0.0)], vec![sample(1, 0.5)]],
            ..RunLog::default()
        };
        assert!(matches!(
            RunArrays::from_log(&skew),
            Err(LayoutError::Misaligned { agent: 1, .. })
        ));
    }
}

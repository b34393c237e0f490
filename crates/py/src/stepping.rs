//! `formation._formation.Stepper`: one simulator run stepped from Python, one agent
//! commanded from outside (the base of `formation.env`).

use std::sync::{Mutex, MutexGuard, PoisonError};

use formation_sim::sample::AgentSample;
use formation_sim::stepping::{Step, Stepper};
use formation_sim::{Scenario, SimError};
use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::error::ScenarioError;

/// A scenario stepped one step at a time, agent ``agent`` under the actions given to
/// :meth:`step`, the others under their laws (``formation.env`` builds on it).
#[pyclass(name = "Stepper", module = "formation._formation")]
#[derive(Debug)]
pub struct StepperPy {
    /// Behind a lock only so that the class is `Sync`; methods that step take
    /// `&mut self`, which Python's borrow checking already makes exclusive.
    inner: Mutex<Stepper>,
}

fn err(e: &SimError) -> PyErr {
    match e {
        SimError::Scenario(_) | SimError::Config(_) => ScenarioError::new_err(e.to_string()),
        _ => PyRuntimeError::new_err(e.to_string()),
    }
}

/// `(A, W)` words of every agent (NaN for an absent one), `W` words each.
fn words<'a>(
    agents: usize,
    width: usize,
    samples: impl IntoIterator<Item = &'a AgentSample>,
    pick: impl Fn(&AgentSample) -> &[f64],
) -> (Array2<f64>, Vec<bool>) {
    let mut out = Array2::from_elem((agents, width), f64::NAN);
    let mut alive = vec![false; agents];
    for s in samples {
        let k = s.agent as usize;
        if let (Some(mut row), Some(flag)) = (out.rows_mut().into_iter().nth(k), alive.get_mut(k)) {
            for (dst, src) in row.iter_mut().zip(pick(s)) {
                *dst = *src;
            }
            *flag = true;
        }
    }
    (out, alive)
}

impl StepperPy {
    fn get(&self) -> MutexGuard<'_, Stepper> {
        self.inner.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn get_mut(&mut self) -> &mut Stepper {
        self.inner.get_mut().unwrap_or_else(PoisonError::into_inner)
    }

    /// The state of every agent now and the metrics: the dict of `reset` and `step`.
    fn observe<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let inner = self.get_mut();
        let layout = inner.runner().layout().clone();
        let n = inner.runner().scenario().agent_count() as usize;
        let states: Vec<AgentSample> = inner.states().into_iter().flatten().collect();
        let (state, alive) = words(n, layout.state.len(), &states, |s| s.state.as_slice());
        #[allow(clippy::cast_precision_loss)]
        let t = inner.steps() as f64 * inner.runner().scenario().step;
        let steps = inner.steps();
        let network = inner.network();
        let d = PyDict::new(py);
        d.set_item("t", t)?;
        d.set_item("steps", steps)?;
        d.set_item("state", state.into_pyarray(py))?;
        d.set_item("alive", alive)?;
        let metrics = PyDict::new(py);
        for (m, v) in layout.metrics.iter().zip(&network.values) {
            metrics.set_item(&m.name, *v)?;
        }
        d.set_item("metrics", metrics)?;
        Ok(d)
    }
}

#[pymethods]
impl StepperPy {
    #[new]
    #[pyo3(signature = (toml, /, agent = 0))]
    fn new(py: Python<'_>, toml: &str, agent: u32) -> PyResult<Self> {
        let text = toml.to_owned();
        let inner = py.detach(|| {
            let scenario =
                Scenario::from_toml(&text).map_err(|e| ScenarioError::new_err(e.to_string()))?;
            Stepper::new(scenario, agent).map_err(|e| err(&e))
        })?;
        Ok(Self {
            inner: Mutex::new(inner),
        })
    }

    /// The controlled agent.
    #[getter]
    fn agent(&self) -> u32 {
        self.get().controlled()
    }

    /// The number of agents.
    #[getter]
    fn agents(&self) -> u32 {
        self.get().runner().scenario().agent_count()
    }

    /// The controlled agent's neighbours (ascending).
    #[getter]
    fn neighbours(&self) -> Vec<u32> {
        self.get().neighbours()
    }

    /// The number of steps of the run.
    #[getter]
    fn total_steps(&self) -> u64 {
        self.get().runner().scenario().steps()
    }

    /// The step ``h`` [s].
    #[getter]
    fn step_size(&self) -> f64 {
        self.get().runner().scenario().step
    }

    /// The scenario's name.
    #[getter]
    fn scenario(&self) -> String {
        self.get().runner().scenario().name.clone()
    }

    /// The agent kind.
    #[getter]
    fn kind(&self) -> &'static str {
        self.get().runner().scenario().kind().name()
    }

    /// The law's name.
    #[getter]
    fn law(&self) -> String {
        self.get().runner().law_name()
    }

    /// The names of the state words.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.get().runner().layout().state.clone()
    }

    /// The names of the command words (an action's words).
    #[getter]
    fn command_names(&self) -> Vec<String> {
        self.get().runner().layout().command.clone()
    }

    /// The names of the network metrics.
    #[getter]
    fn metric_names(&self) -> Vec<String> {
        self.get().runner().layout().metric_names()
    }

    /// Back to the initial state (reseeded with ``seed``, if given); the dict of
    /// :meth:`step` without its step fields.
    #[pyo3(signature = (seed = None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<Bound<'py, PyDict>> {
        let inner = self.get_mut();
        py.detach(|| inner.reset(seed)).map_err(|e| err(&e))?;
        self.observe(py)
    }

    /// One step, agent ``agent`` under ``action`` (its command words; None: its law).
    ///
    /// Returns a dict: ``t``, ``steps``, ``state`` ``(A, S)`` now (NaN for an agent that
    /// is gone), ``alive``, ``metrics`` (name → value now), ``command`` ``(A, C)`` the
    /// commands applied over the step, ``events``, ``ended`` (the kind's end
    /// condition), ``truncated`` (the duration reached), ``controlled_gone`` and
    /// ``diverged`` (the agent whose state stopped being finite, or None: then the
    /// stepper needs a reset).
    #[pyo3(signature = (action = None))]
    #[allow(
        clippy::needless_pass_by_value,
        reason = "pyo3 extracts the argument owned"
    )]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let inner = self.get_mut();
        let result = py.detach(|| inner.step(action.as_deref()));
        let (step, diverged) = match result {
            Ok(s) => (s, None),
            Err(SimError::Diverged { agent, .. }) => (
                {
                    #[allow(clippy::cast_precision_loss)]
                    let time = inner.steps() as f64 * inner.runner().scenario().step;
                    Step {
                        steps: inner.steps(),
                        time,
                        ..Step::default()
                    }
                },
                Some(agent),
            ),
            Err(SimError::Config(m)) => return Err(PyValueError::new_err(m)),
            Err(e) => return Err(err(&e)),
        };
        let d = if diverged.is_some() {
            let d = PyDict::new(py);
            d.set_item("t", step.time)?;
            d.set_item("steps", step.steps)?;
            d
        } else {
            self.observe(py)?
        };
        let (n, c) = {
            let inner = self.get();
            (
                inner.runner().scenario().agent_count() as usize,
                inner.runner().layout().command.len(),
            )
        };
        let (command, _) = words(n, c, &step.applied, |s| s.command.as_slice());
        d.set_item("command", command.into_pyarray(py))?;
        let events = PyList::empty(py);
        for e in &step.events {
            let ev = PyDict::new(py);
            ev.set_item("time", e.time)?;
            ev.set_item("agent", e.agent)?;
            ev.set_item("kind", &e.kind)?;
            ev.set_item("detail", &e.detail)?;
            events.append(ev)?;
        }
        d.set_item("events", events)?;
        d.set_item("ended", step.ended)?;
        d.set_item("truncated", step.truncated)?;
        d.set_item("controlled_gone", step.controlled_gone)?;
        d.set_item("diverged", diverged)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let inner = self.get();
        format!(
            "Stepper(scenario={:?}, kind={:?}, agent={} of {}, step {} of {})",
            inner.runner().scenario().name,
            inner.runner().scenario().kind().name(),
            inner.controlled(),
            inner.runner().scenario().agent_count(),
            inner.steps(),
            inner.runner().scenario().steps()
        )
    }
}

//! One Python class for every extremum-seeking and camouflage law: built from the same
//! `[law]` table a scenario has (the simulator's parser and the core's builders), called
//! through one generic adapter over [`AgentLaw`] on flat word arrays, and run closed loop
//! on one vehicle in a field.

use std::any::Any;

use formation_consensus::linear::SingleIntegrator;
use formation_extremum::adaptive::AdaptiveSeeker;
use formation_extremum::camouflage::{CamouflageChaser, CamouflageSeeker, SpatialCamouflageSeeker};
use formation_extremum::field::Field;
use formation_extremum::gradient::GradientSeeker;
use formation_extremum::newton::NewtonSeeker;
use formation_extremum::sensing::{Sensed, SensingLaw};
use formation_extremum::spatial::{SpatialSourceSeeking, SpatialVehicle};
use formation_extremum::unicycle::{SourceSeeking, Unicycle};
use formation_law::integrator::{closed_loop_step, rk4_with};
use formation_law::{AgentLaw, Manifold, Neighbor, Plant};
use formation_sim::kinds::camouflage::{self, ChaserLaw};
use formation_sim::kinds::cooperative::LawSpec;
use formation_sim::kinds::field::SimField;
use formation_sim::kinds::holonomic_seeker::{self, HolonomicLaw};
use formation_sim::kinds::{spatial_seeker, unicycle_seeker};
use formation_so3::nalgebra::SVector;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::field::{Callable, FieldPy, Held};
use super::words::{Words, words};

/// The names of a law's words.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Names {
    /// The state (what the law measures of its vehicle).
    pub state: Vec<String>,
    /// The exogenous input (a field reading, the evader's position and velocity).
    pub input: Vec<String>,
    /// The estimates.
    pub estimate: Vec<String>,
    /// The message.
    pub message: Vec<String>,
    /// The command.
    pub command: Vec<String>,
}

/// A closed-loop run of one vehicle: samples every `every` steps and the last.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// State words, sample after sample.
    pub state: Vec<f64>,
    /// Command words.
    pub command: Vec<f64>,
    /// Estimate words.
    pub estimate: Vec<f64>,
    /// The field reading at the sensor.
    pub reading: Vec<f64>,
}

/// How long and how finely a run goes.
#[derive(Clone, Copy, Debug)]
pub struct RunSpec {
    /// Steps.
    pub steps: u64,
    /// `h` \[s\].
    pub step: f64,
    /// Sample every this many steps.
    pub every: u64,
    /// The vehicle's speed \[m/s\] (unicycles and vehicles in space).
    pub speed: Option<f64>,
}

/// A law behind the Python class: every call on words.
pub trait Agent: Send + Sync {
    /// The law's name.
    fn kind(&self) -> &'static str;
    /// Its words' names.
    fn names(&self) -> &Names;
    /// `(command, estimate rate)` at `t`.
    ///
    /// # Errors
    /// A message naming the argument whose words are wrong.
    fn output(
        &self,
        t: f64,
        state: &[f64],
        input: &[f64],
        estimate: &[f64],
        heard: &[(f64, &[f64])],
    ) -> Result<(Vec<f64>, Vec<f64>), String>;
    /// One step of the agent's computer from `t` over `h` \[s\]: the command at `t`
    /// and the estimates at `t + h`, integrated by RK4 with the state, the input and
    /// the neighbours' messages held over the step (what a vehicle that samples its
    /// sensor every `h` runs).
    ///
    /// # Errors
    /// As [`Agent::output`]; a message naming `step` unless `h` is finite and
    /// positive.
    fn step(
        &self,
        t: f64,
        h: f64,
        state: &[f64],
        input: &[f64],
        estimate: &[f64],
        heard: &[(f64, &[f64])],
    ) -> Result<(Vec<f64>, Vec<f64>), String>;
    /// The message at `state` (with the reading `input` for a sensing law).
    ///
    /// # Errors
    /// As [`Agent::output`].
    fn broadcast(&self, state: &[f64], estimate: &[f64], input: &[f64])
    -> Result<Vec<f64>, String>;
    /// The estimates at rest on the first input (`guess`: the initial estimate of the
    /// extremum where the law has one).
    ///
    /// # Errors
    /// As [`Agent::output`].
    fn start(
        &self,
        state: &[f64],
        input: &[f64],
        guess: Option<&[f64]>,
        heard: &[(f64, &[f64])],
    ) -> Result<Vec<f64>, String>;
    /// One vehicle under the law in `field`, from `state` (and `estimate`, or at rest).
    ///
    /// # Errors
    /// `ValueError` for words of the wrong length, a field of another dimension, a law
    /// that does not read a field; the callable's own error.
    fn run(
        &self,
        py: Python<'_>,
        field: &FieldPy,
        state: &[f64],
        estimate: Option<&[f64]>,
        spec: &RunSpec,
    ) -> PyResult<Trace>;
}

type StartFn<L> = fn(
    &L,
    f64,
    &<L as AgentLaw<f64>>::State,
    &<L as AgentLaw<f64>>::Input,
    Option<&[f64]>,
    &[Neighbor<f64, <L as AgentLaw<f64>>::Message>],
) -> Result<<L as AgentLaw<f64>>::Estimate, String>;
type BroadcastFn<L> = fn(
    &L,
    &<L as AgentLaw<f64>>::State,
    &<L as AgentLaw<f64>>::Input,
    &<L as AgentLaw<f64>>::Estimate,
) -> <L as AgentLaw<f64>>::Message;
type RunFn<L> = fn(
    &Adapter<L>,
    Python<'_>,
    &FieldPy,
    &<L as AgentLaw<f64>>::State,
    Option<&<L as AgentLaw<f64>>::Estimate>,
    &RunSpec,
) -> PyResult<Trace>;

/// The one adapter: a law and what differs between laws (their initial estimates, how
/// a sensing law broadcasts, which vehicle carries it).
struct Adapter<L: AgentLaw<f64>> {
    law: L,
    kind: &'static str,
    names: Names,
    /// A law's extra start parameter (Newton's `γ₀`).
    extra: f64,
    start: StartFn<L>,
    broadcast: BroadcastFn<L>,
    run: Option<RunFn<L>>,
}

fn read<W: Words>(name: &str, w: &[f64], finite: bool) -> Result<W, String> {
    if finite && !w.iter().copied().all(f64::is_finite) {
        return Err(format!("{name} has a NaN or infinite entry"));
    }
    W::read(w).ok_or_else(|| {
        format!(
            "{name} must have {} words, got {}{}",
            W::LEN,
            w.len(),
            if W::LEN == w.len() {
                " (a zero quaternion)"
            } else {
                ""
            }
        )
    })
}

fn heard<M: Words>(heard: &[(f64, &[f64])]) -> Result<Vec<Neighbor<f64, M>>, String> {
    heard
        .iter()
        .enumerate()
        .map(|(k, (weight, w))| {
            if !(weight.is_finite() && *weight >= 0.0) {
                return Err(format!(
                    "weights[{k}] = {weight}, expected a finite weight ≥ 0"
                ));
            }
            Ok(Neighbor {
                weight: *weight,
                message: read(&format!("neighbours[{k}]"), w, true)?,
            })
        })
        .collect()
}

impl<L> Agent for Adapter<L>
where
    L: AgentLaw<f64> + Send + Sync,
    L::State: Words,
    L::Input: Words,
    L::Estimate: Words + Manifold<f64, Tangent = L::Estimate>,
    L::Message: Words,
    L::Command: Words,
{
    fn kind(&self) -> &'static str {
        self.kind
    }

    fn names(&self) -> &Names {
        &self.names
    }

    fn output(
        &self,
        t: f64,
        state: &[f64],
        input: &[f64],
        estimate: &[f64],
        neighbours: &[(f64, &[f64])],
    ) -> Result<(Vec<f64>, Vec<f64>), String> {
        let x = read::<L::State>("state", state, true)?;
        let u = read::<L::Input>("input", input, false)?;
        let e = read::<L::Estimate>("estimate", estimate, true)?;
        let n = heard::<L::Message>(neighbours)?;
        let out = self.law.output(t, &x, &u, &e, &n);
        Ok((words(&out.command), words(&out.estimate_rate)))
    }

    fn step(
        &self,
        t: f64,
        h: f64,
        state: &[f64],
        input: &[f64],
        estimate: &[f64],
        neighbours: &[(f64, &[f64])],
    ) -> Result<(Vec<f64>, Vec<f64>), String> {
        if !(h.is_finite() && h > 0.0) {
            return Err(format!("step = {h}: expected a finite step > 0 in s"));
        }
        if !t.is_finite() {
            return Err(format!("t = {t}: expected a finite time in s"));
        }
        let x = read::<L::State>("state", state, true)?;
        let u = read::<L::Input>("input", input, false)?;
        let e = read::<L::Estimate>("estimate", estimate, true)?;
        let n = heard::<L::Message>(neighbours)?;
        let (mut next, command) = rk4_with(&e, t, h, |t, e| {
            let out = self.law.output(t, &x, &u, e, &n);
            (out.estimate_rate, out.command)
        });
        self.law.constrain(&mut next);
        Ok((words(&command), words(&next)))
    }

    fn broadcast(
        &self,
        state: &[f64],
        estimate: &[f64],
        input: &[f64],
    ) -> Result<Vec<f64>, String> {
        let x = read::<L::State>("state", state, true)?;
        let u = read::<L::Input>("input", input, false)?;
        let e = read::<L::Estimate>("estimate", estimate, true)?;
        Ok(words(&(self.broadcast)(&self.law, &x, &u, &e)))
    }

    fn start(
        &self,
        state: &[f64],
        input: &[f64],
        guess: Option<&[f64]>,
        neighbours: &[(f64, &[f64])],
    ) -> Result<Vec<f64>, String> {
        let x = read::<L::State>("state", state, true)?;
        let u = read::<L::Input>("input", input, false)?;
        let n = heard::<L::Message>(neighbours)?;
        Ok(words(&(self.start)(
            &self.law, self.extra, &x, &u, guess, &n,
        )?))
    }

    fn run(
        &self,
        py: Python<'_>,
        field: &FieldPy,
        state: &[f64],
        estimate: Option<&[f64]>,
        spec: &RunSpec,
    ) -> PyResult<Trace> {
        let Some(run) = self.run else {
            return Err(PyValueError::new_err(format!(
                "{} reads no field: run it in a scenario (formation.sim.run)",
                self.kind
            )));
        };
        let err = |e: String| PyValueError::new_err(e);
        let x = read::<L::State>("state", state, true).map_err(err)?;
        let e = estimate
            .map(|w| read::<L::Estimate>("estimate", w, true).map_err(err))
            .transpose()?;
        run(self, py, field, &x, e.as_ref(), spec)
    }
}

/// One vehicle under a sensing law in `field`, with the field read at every RK4 stage;
/// without `e0` the estimates start at rest on the first reading.
fn run_sensing<L, P, const N: usize>(
    a: &Adapter<L>,
    plant: &P,
    py: Python<'_>,
    field: &FieldPy,
    x0: &L::State,
    e0: Option<&L::Estimate>,
    spec: &RunSpec,
) -> PyResult<Trace>
where
    L: SensingLaw<f64, N> + Clone + Send + Sync,
    L::State: Words + Manifold<f64> + Send + Sync,
    L::Estimate: Words + Manifold<f64, Tangent = L::Estimate> + Send + Sync,
    L::Command: Words + Copy,
    P: Plant<f64, State = L::State, Input = L::Command> + Sync,
{
    let (law, start, extra) = (&a.law, a.start, a.extra);
    let e0 = e0.copied();
    let rest = move |x: &L::State, reading: f64| match e0 {
        Some(e) => Ok(e),
        None => start(law, extra, x, &reading, None, &[]),
    };
    let wrong = |d: usize| {
        PyValueError::new_err(format!(
            "the law seeks in {N} coordinates, the field has {d}"
        ))
    };
    match &field.held {
        Held::Plane(f) => {
            let f = (f as &dyn Any)
                .downcast_ref::<SimField<N>>()
                .ok_or_else(|| wrong(2))?;
            py.detach(|| closed_loop(law, plant, f, x0, rest, spec))
                .map_err(PyValueError::new_err)
        }
        Held::Space(f) => {
            let f = (f as &dyn Any)
                .downcast_ref::<SimField<N>>()
                .ok_or_else(|| wrong(3))?;
            py.detach(|| closed_loop(law, plant, f, x0, rest, spec))
                .map_err(PyValueError::new_err)
        }
        Held::Callable { f, dimension } => {
            if *dimension != N {
                return Err(wrong(*dimension));
            }
            let callable = Callable::<N>::new(f.bind(py).clone());
            let trace = closed_loop(law, plant, &callable, x0, rest, spec);
            if let Some(e) = callable.take_error() {
                return Err(e);
            }
            trace.map_err(PyValueError::new_err)
        }
    }
}

fn closed_loop<L, P, F, const N: usize>(
    law: &L,
    plant: &P,
    field: &F,
    x0: &L::State,
    rest: impl Fn(&L::State, f64) -> Result<L::Estimate, String>,
    spec: &RunSpec,
) -> Result<Trace, String>
where
    L: SensingLaw<f64, N> + Clone,
    L::State: Words + Manifold<f64>,
    L::Estimate: Words + Manifold<f64, Tangent = L::Estimate>,
    L::Command: Words + Copy,
    P: Plant<f64, State = L::State, Input = L::Command>,
    F: Field<f64, N>,
{
    let agent = Sensed::new(law.clone(), field);
    let (mut x, mut e) = (*x0, rest(x0, agent.reading(x0))?);
    let mut trace = Trace::default();
    let record = |trace: &mut Trace, t: f64, x: &L::State, e: &L::Estimate, u: &L::Command| {
        trace.t.push(t);
        x.write(&mut trace.state);
        e.write(&mut trace.estimate);
        u.write(&mut trace.command);
        trace.reading.push(agent.reading(x));
    };
    #[allow(clippy::cast_precision_loss)]
    for k in 0..spec.steps {
        let t = k as f64 * spec.step;
        let s = closed_loop_step(
            plant,
            &agent,
            t,
            spec.step,
            &x,
            &e,
            &[],
            |x| *x,
            |_| (),
            |_, u| *u,
        );
        if k % spec.every.max(1) == 0 {
            record(&mut trace, t, &x, &e, &s.first.command);
        }
        if !(Manifold::is_finite(&s.state) && Manifold::is_finite(&s.estimate)) {
            return Err(format!("the run diverged at t = {} s", t + spec.step));
        }
        (x, e) = (s.state, s.estimate);
    }
    #[allow(clippy::cast_precision_loss)]
    let t = spec.steps as f64 * spec.step;
    let last = agent.output(t, &x, &(), &e, &[]).command;
    record(&mut trace, t, &x, &e, &last);
    Ok(trace)
}

fn axes(n: usize, prefix: &str) -> Vec<String> {
    ["x", "y", "z"]
        .iter()
        .take(n)
        .map(|a| {
            if prefix.is_empty() {
                (*a).to_owned()
            } else {
                format!("{prefix}_{a}")
            }
        })
        .collect()
}

fn matrix(n: usize, prefix: &str) -> Vec<String> {
    let a = ["x", "y", "z"];
    a.iter()
        .take(n)
        .flat_map(|r| a.iter().take(n).map(move |c| format!("{prefix}_{r}{c}")))
        .collect()
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

/// The initial estimate of the extremum: `g`, or the position.
fn guess<const N: usize>(
    own: &SVector<f64, N>,
    g: Option<&[f64]>,
) -> Result<SVector<f64, N>, String> {
    match g {
        Some(w) => read::<SVector<f64, N>>("guess", w, true),
        None => Ok(*own),
    }
}

fn holonomic<const N: usize>(law: HolonomicLaw<N>) -> Box<dyn Agent> {
    let base = |estimate: Vec<String>| Names {
        state: axes(N, ""),
        input: names(&["reading"]),
        estimate,
        message: axes(N, "theta"),
        command: axes(N, "u"),
    };
    match law {
        HolonomicLaw::Gradient(l) => Box::new(Adapter::<GradientSeeker<f64, N>> {
            law: l,
            kind: "gradient",
            names: base([axes(N, "theta"), names(&["y_low"]), axes(N, "g")].concat()),
            extra: 0.0,
            start: |l, _, x, y, g, _| Ok(l.initial_estimate(x, *y, &guess(x, g)?)),
            broadcast: |l, x, _, e| l.broadcast(x, e),
            run: Some(|a, py, f, x, e, s| {
                run_sensing::<_, _, N>(a, &SingleIntegrator::<N>, py, f, x, e, s)
            }),
        }),
        HolonomicLaw::Newton(l, scale) => Box::new(Adapter::<NewtonSeeker<f64, N>> {
            law: l,
            kind: "newton",
            names: base(
                [
                    axes(N, "theta"),
                    names(&["y_low"]),
                    matrix(N, "h"),
                    matrix(N, "gamma"),
                ]
                .concat(),
            ),
            extra: scale,
            start: |l, scale, x, y, g, _| Ok(l.initial_estimate(x, *y, &guess(x, g)?, scale)),
            broadcast: |l, x, _, e| l.broadcast(x, e),
            run: Some(|a, py, f, x, e, s| {
                run_sensing::<_, _, N>(a, &SingleIntegrator::<N>, py, f, x, e, s)
            }),
        }),
        HolonomicLaw::Adaptive(l) => Box::new(Adapter::<AdaptiveSeeker<f64, N>> {
            law: l,
            kind: "adaptive",
            names: base([names(&["eta_low", "m_low"]), axes(N, "v"), axes(N, "theta")].concat()),
            extra: 0.0,
            start: |l, _, x, y, g, _| Ok(l.initial_estimate(x, *y, &guess(x, g)?)),
            broadcast: |l, x, _, e| l.broadcast(x, e),
            run: Some(|a, py, f, x, e, s| {
                run_sensing::<_, _, N>(a, &SingleIntegrator::<N>, py, f, x, e, s)
            }),
        }),
    }
}

fn speed(s: &RunSpec) -> PyResult<f64> {
    s.speed.ok_or_else(|| {
        PyValueError::new_err("speed: a vehicle at constant speed needs its speed in m/s")
    })
}

fn unicycle(law: SourceSeeking<f64>) -> Box<dyn Agent> {
    Box::new(Adapter::<SourceSeeking<f64>> {
        law,
        kind: "source_seeking",
        names: Names {
            state: names(&["x", "y", "theta"]),
            input: names(&["reading"]),
            estimate: names(&["w_field", "w_formation"]),
            message: names(&["point_x", "point_y", "innovation"]),
            command: names(&["omega"]),
        },
        extra: 0.0,
        start: |l, _, x, y, _, n| Ok(l.initial_estimate(x, *y, n)),
        broadcast: |l, x, y, e| l.broadcast_measured(x, y, e),
        run: Some(|a, py, f, x, e, s| {
            let plant =
                Unicycle::try_new(speed(s)?).map_err(|e| PyValueError::new_err(e.to_string()))?;
            run_sensing::<_, _, 2>(a, &plant, py, f, x, e, s)
        }),
    })
}

fn spatial(law: SpatialSourceSeeking<f64>) -> Box<dyn Agent> {
    Box::new(Adapter::<SpatialSourceSeeking<f64>> {
        law,
        kind: "spatial_source_seeking",
        names: Names {
            state: names(&["x", "y", "z", "q_w", "q_x", "q_y", "q_z"]),
            input: names(&["reading"]),
            estimate: names(&["w_field", "w_formation"]),
            message: names(&["point_x", "point_y", "point_z", "innovation"]),
            command: names(&["u", "v"]),
        },
        extra: 0.0,
        start: |l, _, x, y, _, n| Ok(l.initial_estimate(x, *y, n)),
        broadcast: |l, x, y, e| l.broadcast_measured(x, y, e),
        run: Some(|a, py, f, x, e, s| {
            let plant = SpatialVehicle::try_new(speed(s)?)
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
            run_sensing::<_, _, 3>(a, &plant, py, f, x, e, s)
        }),
    })
}

fn chaser(law: ChaserLaw) -> Box<dyn Agent> {
    let planar = |estimate: &[&str]| Names {
        state: names(&["x", "y", "theta"]),
        input: names(&["target_x", "target_y", "target_vx", "target_vy"]),
        estimate: names(estimate),
        message: Vec::new(),
        command: names(&["omega"]),
    };
    match law {
        ChaserLaw::Seeker(l) => Box::new(Adapter::<CamouflageSeeker<f64>> {
            law: l,
            kind: "camouflage_seeker",
            names: planar(&["cost_low"]),
            extra: 0.0,
            start: |l, _, x, target, _, _| Ok(l.initial_estimate(x, target)),
            broadcast: |l, x, _, e| l.broadcast(x, e),
            run: None,
        }),
        ChaserLaw::Analytic(l) => Box::new(Adapter::<CamouflageChaser<f64>> {
            law: l,
            kind: "camouflage_chaser",
            names: planar(&[]),
            extra: 0.0,
            start: |_, _, _, _, _, _| Ok(()),
            broadcast: |l, x, _, e| l.broadcast(x, e),
            run: None,
        }),
        ChaserLaw::Spatial(l) => Box::new(Adapter::<SpatialCamouflageSeeker<f64>> {
            law: l,
            kind: "spatial_camouflage_seeker",
            names: Names {
                state: names(&["x", "y", "z", "q_w", "q_x", "q_y", "q_z"]),
                input: names(&[
                    "target_x",
                    "target_y",
                    "target_z",
                    "target_vx",
                    "target_vy",
                    "target_vz",
                ]),
                estimate: names(&["cost_low"]),
                message: Vec::new(),
                command: names(&["u", "v"]),
            },
            extra: 0.0,
            start: |l, _, x, target, _, _| Ok(l.initial_estimate(x, target)),
            broadcast: |l, x, _, e| l.broadcast(x, e),
            run: None,
        }),
    }
}

/// What a `[law]` table builds, for agent `agent` (its dither, its offset).
pub struct LawOptions {
    /// The vehicle's dimension: 2 or 3.
    pub dimension: usize,
    /// The agent's index among the table's per-agent entries.
    pub agent: u32,
    /// Without a field sensor (cooperative seeking).
    pub blind: bool,
    /// The chaser's speed \[m/s\] (camouflage).
    pub speed: Option<f64>,
    /// The evader's speed \[m/s\] (the analytic camouflage laws).
    pub evader_speed: Option<f64>,
}

/// The law of the `[law]` table `spec` (JSON).
///
/// # Errors
/// The key path and message of the first problem.
pub fn build(spec: &str, o: &LawOptions) -> Result<Box<dyn Agent>, String> {
    let value: serde_json::Value = serde_json::from_str(spec).map_err(|e| format!("law: {e}"))?;
    let kind = value
        .get("kind")
        .and_then(serde_json::Value::as_str)
        .unwrap_or("")
        .to_owned();
    let parse = |e: serde_json::Error| format!("law: {e}");
    let keyed = |(k, e): (String, String)| format!("{k}: {e}");
    match (kind.as_str(), o.dimension) {
        ("gradient" | "newton" | "adaptive", 2) => {
            let law: holonomic_seeker::Law = serde_json::from_value(value).map_err(parse)?;
            Ok(holonomic(law.for_agent::<2>(o.agent).map_err(keyed)?))
        }
        ("gradient" | "newton" | "adaptive", 3) => {
            let law: holonomic_seeker::Law = serde_json::from_value(value).map_err(parse)?;
            Ok(holonomic(law.for_agent::<3>(o.agent).map_err(keyed)?))
        }
        ("source_seeking", 2) => {
            let unicycle_seeker::Law::SourceSeeking(g) =
                serde_json::from_value(value).map_err(parse)?;
            Ok(unicycle(g.law(o.agent, o.blind)?))
        }
        ("source_seeking", 3) => {
            let spatial_seeker::Law::SourceSeeking(g) =
                serde_json::from_value(value).map_err(parse)?;
            Ok(spatial(g.law(o.agent, o.blind)?))
        }
        ("seeking" | "analytic", d) => {
            let law: camouflage::Law = serde_json::from_value(value).map_err(parse)?;
            let vc = o
                .speed
                .ok_or("speed: the chaser's speed in m/s is part of its law")?;
            Ok(chaser(law.chaser(d, vc, o.evader_speed.unwrap_or(0.0))?))
        }
        (k, d) => Err(format!(
            "law.kind = {k:?} in dimension {d}: expected \"gradient\", \"newton\", \"adaptive\" \
             (2 or 3), \"source_seeking\" (2: unicycles, 3: vehicles in space), \"seeking\" or \
             \"analytic\" (camouflage)"
        )),
    }
}

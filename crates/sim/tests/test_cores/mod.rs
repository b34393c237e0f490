//! Runs a scenario with agent dynamics built by the test instead of by its kind: a
//! rigid body (3.4)–(3.5) under any attitude law in either attitude form, with the
//! words and the wire message of the kind `rigid_body`, driven through the runner's own
//! agent slices, transport, observer and assembly into the run's hooks.
#![allow(dead_code, clippy::unwrap_used)]

use std::fmt::Debug;
use std::marker::PhantomData;
use std::sync::{Arc, mpsc};

use formation_law::AgentLaw;
use formation_sim::Runner;
use formation_sim::agent::{AgentCore, AgentRunner, Record};
use formation_sim::kinds::MessageSchema;
use formation_sim::kinds::disturbance::Disturbance;
use formation_sim::kinds::vehicle::{Model, Vehicle};
use formation_sim::runner::{RunHooks, RunOutcome};
use formation_sim::transport::inproc::InprocBus;
use formation_so3::SO3;
use formation_so3::nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use formation_so3::plant::{BodyState, RigidBody};
use formation_so3::rigid_body::{Attitude, RigidBodyState};
use formation_so3::sync::Inertia;

/// A rigid body under the law `L`, which reads attitudes in the form `A`.
pub struct Body<L, A> {
    /// Whether the estimates `Ĵ` are recorded (row by row).
    pub adaptive: bool,
    /// The wire layout (the kind `rigid_body`'s).
    pub schema: MessageSchema,
    form: PhantomData<fn() -> (L, A)>,
}

impl<L, A> Body<L, A> {
    /// The model with the message layout `schema`.
    pub fn new(adaptive: bool, schema: MessageSchema) -> Self {
        Self {
            adaptive,
            schema,
            form: PhantomData,
        }
    }
}

impl<L, A> Debug for Body<L, A> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Body")
            .field("adaptive", &self.adaptive)
            .finish_non_exhaustive()
    }
}

impl<L, A> Model for Body<L, A>
where
    L: AgentLaw<
            f64,
            State = RigidBodyState<f64, A>,
            Input = (),
            Estimate = Matrix3<f64>,
            Message = RigidBodyState<f64, A>,
            Command = Vector3<f64>,
        > + Send
        + Sync
        + Debug
        + 'static,
    A: Attitude<f64> + Send + Sync + Debug + 'static,
{
    type Plant = RigidBody<f64>;
    type Law = L;
    type Source = ();

    fn measure(&self, _t: f64, (q, omega): &BodyState<f64>) -> RigidBodyState<f64, A> {
        RigidBodyState {
            attitude: A::from_unit_quaternion(q.quaternion()),
            omega: *omega,
        }
    }

    fn input(&self, _source: &mut (), _t: f64) {}

    fn actuate(&self, _t: f64, torque: &Vector3<f64>, disturbance: &Vector3<f64>) -> Vector3<f64> {
        torque + disturbance
    }

    fn schema(&self) -> MessageSchema {
        self.schema
    }

    fn encode(
        &self,
        _law: &L,
        _t: f64,
        (q, omega): &BodyState<f64>,
        _estimate: &Matrix3<f64>,
        words: &mut [f64],
    ) {
        for (w, x) in words
            .iter_mut()
            .zip([q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z])
        {
            *w = x;
        }
    }

    fn decode(&self, words: &[f64]) -> RigidBodyState<f64, A> {
        RigidBodyState {
            attitude: A::from_unit_quaternion(&Quaternion::new(
                words[0], words[1], words[2], words[3],
            )),
            omega: Vector3::new(words[4], words[5], words[6]),
        }
    }

    fn state_words(&self, _t: f64, (q, omega): &BodyState<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(&[q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z]);
    }

    fn command_words(&self, u: &Vector3<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(u.as_slice());
    }

    fn estimate_words(&self, j_hat: &Matrix3<f64>, out: &mut Vec<f64>) {
        if self.adaptive {
            out.extend_from_slice(j_hat.transpose().as_slice());
        }
    }
}

/// Where one rigid body starts.
#[derive(Clone, Copy, Debug)]
pub struct Start {
    /// `J`.
    pub inertia: Matrix3<f64>,
    /// `R(0)`.
    pub attitude: SO3<f64>,
    /// `Ω(0)` \[rad/s\].
    pub rate: Vector3<f64>,
    /// `Ĵ(0)`.
    pub estimate: Matrix3<f64>,
}

/// One agent's dynamics: `model` with `law`, from `start`, under `disturbance`.
pub fn body_core<L, A>(
    model: Body<L, A>,
    law: L,
    start: &Start,
    disturbance: Disturbance,
) -> Box<dyn AgentCore>
where
    Body<L, A>: Model<Plant = RigidBody<f64>, Law = L, Source = ()>,
    L: AgentLaw<
            f64,
            State = RigidBodyState<f64, A>,
            Input = (),
            Estimate = Matrix3<f64>,
            Message = RigidBodyState<f64, A>,
            Command = Vector3<f64>,
        > + Send
        + Sync
        + Debug
        + 'static,
    A: Attitude<f64> + Send + Sync + Debug + 'static,
{
    let inertia = Inertia::try_new(start.inertia).unwrap();
    Box::new(Vehicle::new(
        Arc::new(model),
        RigidBody::new(&inertia),
        Arc::new(law),
        (),
        disturbance,
        (
            UnitQuaternion::new_unchecked(start.attitude.quaternion()),
            start.rate,
        ),
        start.estimate,
        Vector3::zeros(),
        4,
    ))
}

/// How [`run_cores`] drives the agents.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drive {
    /// All in turn on this thread, in index order.
    InTurn,
    /// One thread per agent, each running its own loop ([`AgentRunner::run`]).
    Threads,
}

/// Runs `runner`'s scenario (without link faults or kills) with agent `k`'s dynamics
/// `core(k)` in place of its kind's, streaming to `hooks` through the runner's
/// assembly (its observer's network metrics, its events).
pub fn run_cores(
    runner: &Runner,
    drive: Drive,
    core: &(dyn Fn(u32) -> Box<dyn AgentCore> + Sync),
    hooks: &mut dyn RunHooks,
) -> RunOutcome {
    let s = runner.scenario();
    assert!(s.faults.kill.is_empty() && s.fault_plan().is_clean());
    let n = s.agent_count();
    let every = s.record.every.max(1);
    let steps = s.steps();
    let agent = |bus: &Arc<InprocBus>, k: u32| {
        let mut cfg = runner.agent_config(k).unwrap();
        cfg.core = core(k);
        let endpoint = bus.endpoint(k, cfg.listens_to());
        AgentRunner::new(cfg, endpoint).unwrap()
    };
    let mut assembler = runner.assembler(hooks);
    match drive {
        Drive::InTurn => {
            let bus = InprocBus::sequential(n as usize);
            let mut agents: Vec<_> = (0..n).map(|k| agent(&bus, k)).collect();
            for a in &mut agents {
                a.start().unwrap();
            }
            for _ in 0..steps {
                for a in &mut agents {
                    a.step().unwrap();
                    let k = a.index();
                    for e in a.take_events() {
                        assembler.push(k, Record::Event(e));
                    }
                    if (a.steps_done() - 1).is_multiple_of(every) {
                        assembler.push(k, Record::Sample(a.last_sample()));
                    }
                }
            }
            for a in &mut agents {
                let k = a.index();
                let last = a.final_sample().unwrap();
                for e in a.take_events() {
                    assembler.push(k, Record::Event(e));
                }
                assembler.push(k, Record::Sample(last));
                a.finish(None, &mut |r| assembler.push(k, r));
            }
        }
        Drive::Threads => {
            let bus = InprocBus::new(n as usize);
            let (tx, rx) = mpsc::sync_channel::<(u32, Record)>(64);
            std::thread::scope(|scope| {
                for k in 0..n {
                    let (tx, bus, agent) = (tx.clone(), &bus, &agent);
                    scope.spawn(move || {
                        let mut a = agent(bus, k);
                        a.run(every, None, |r| tx.send((k, r)).unwrap()).unwrap();
                    });
                }
                drop(tx);
                for (k, r) in rx {
                    assembler.push(k, r);
                }
            });
        }
    }
    let done = assembler.finish();
    RunOutcome {
        steps,
        interrupted: false,
        ended: done.ended,
        instants: done.instants,
        events: done.events,
        counts: done.counts,
    }
}

//! One agent: its model, its law, its integrator and its per-agent step loop.
//!
//! [`AgentRunner`] is everything one vehicle runs, and nothing more: its own slice of
//! the scenario ([`AgentConfig`]) and one [`Transport`] endpoint. The sequential
//! runner drives many of them in turn on one thread; the threaded runner gives each
//! its own thread; a shared-memory transport can give each its own process. The
//! arithmetic is the same in all three, so the results are bit-identical.
//!
//! # One agent per thread or per process
//! A process that runs only agent `k` builds the same slice from the scenario and `k`
//! ([`crate::runner::Runner::agent_config`]) and drives it through its own endpoint:
//! ```
//! use formation_sim::agent::AgentRunner;
//! use formation_sim::scenario::bundled;
//! use formation_sim::transport::inproc::InprocBus;
//! use formation_sim::{Runner, Scenario};
//!
//! let mut scenario = Scenario::from_toml(bundled("tree13").unwrap()).unwrap();
//! scenario.duration = 0.05;
//! let runner = Runner::new(scenario).unwrap();
//! let bus = InprocBus::new(13);
//! let finals: Vec<_> = std::thread::scope(|s| {
//!     let handles: Vec<_> = (0..13)
//!         .map(|k| {
//!             let cfg = runner.agent_config(k).unwrap();
//!             let endpoint = bus.endpoint(k, cfg.neighbors.iter().map(|l| l.agent).collect());
//!             s.spawn(move || {
//!                 let mut agent = AgentRunner::new(cfg, endpoint).unwrap();
//!                 let mut last = None;
//!                 agent.run(10, |sample| last = Some(sample)).unwrap();
//!                 last.unwrap()
//!             })
//!         })
//!         .collect();
//!     handles.into_iter().map(|h| h.join().unwrap()).collect()
//! });
//! // the same bits as the sequential runner
//! let seq = runner.run(&mut formation_sim::runner::NoHooks).unwrap();
//! for (k, f) in finals.iter().enumerate() {
//!     assert_eq!(seq.log.agents[k].last(), Some(f));
//! }
//! ```
//!
//! # Exchange timing (zero-order hold)
//! Step `k` (from `t_{k−1} = (k−1)h` to `t_k = kh`) reads the neighbours' messages of
//! exchange `k − 1` (their states at `t_{k−1}`) and holds them constant over all four
//! RK4 stages; only the agent's own state moves within the step. This is what a
//! vehicle broadcasting at `1/h` Hz sees.
//!
//! # Integrator
//! Runge–Kutta–Munthe-Kaas of order 4 on `SO(3) × ℝ³ × ℝᵖ`: the attitude moves as
//! `R exp(Θ)` with the stage increments `Θ` mapped through the inverse right Jacobian
//! `dexp⁻¹(Θ, Ω) = Ω + ½ Θ×Ω + (1/12) Θ×(Θ×Ω)` (enough for order 4), the body rate
//! `Ω` and the estimates with classical RK4, so `R` stays on the group to rounding.
//! The attitude is carried as its unit quaternion `q` (`R exp(Θ)` is `q ⊗ exp(Θ)`,
//! [`SO3::exp_quaternion`], renormalized each step), which is also what the message
//! carries. A law that reads quaternions ([`AttitudeLaw::reads_quaternions`], the
//! half-angle laws) gets the stage quaternions and its neighbours' as received; any
//! other law gets rotation matrices.

use std::sync::Arc;

use formation_so3::SO3;
use formation_so3::law::Attitude;
use formation_so3::law::{Neighbor, RigidBodyState};
use formation_so3::nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use formation_wire::StateMessage;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use crate::error::SimError;
use crate::graph::Link;
use crate::sample::AgentSample;
use crate::transport::Transport;

/// Most estimate words a law may integrate per agent (the message payload size).
pub const MAX_ESTIMATES: usize = formation_wire::PAYLOAD_LEN;

/// A rigid-body attitude law as the simulator drives it: one agent's view, pure.
///
/// Implementations wrap a law of `formation-so3` (its gains validated by the core's
/// `try_new`) and do no more than convert between the simulator's flat estimate
/// words and the law's own types. The simulator never computes a law itself.
pub trait AttitudeLaw: Send + Sync + core::fmt::Debug {
    /// Short name of the law for reports, e.g. `"(3.67)+(3.73)"`.
    fn name(&self) -> &'static str;

    /// Number of estimate words this law integrates (≤ [`MAX_ESTIMATES`]).
    fn estimate_len(&self) -> usize;

    /// The torque `u` \[N·m\] of the law for one agent, writing the time derivative of its
    /// estimates into `estimate_rate` (length [`AttitudeLaw::estimate_len`]).
    fn torque(
        &self,
        time: f64,
        own: &RigidBodyState<f64>,
        estimates: &[f64],
        neighbors: &[Neighbor<f64>],
        estimate_rate: &mut [f64],
    ) -> Vector3<f64>;

    /// Whether the law reads attitudes as unit quaternions: then the runner hands it
    /// the quaternions it integrates and receives through
    /// [`AttitudeLaw::torque_quaternion`] (no conversion to matrices), else the
    /// matrices through [`AttitudeLaw::torque`]. The default is `false`.
    fn reads_quaternions(&self) -> bool {
        false
    }

    /// [`AttitudeLaw::torque`] with the attitudes as unit quaternions, for a law whose
    /// [`AttitudeLaw::reads_quaternions`] is `true`. The default converts them to
    /// matrices (collecting the neighbours into a new list) and calls `torque`.
    fn torque_quaternion(
        &self,
        time: f64,
        own: &RigidBodyState<f64, UnitQuaternion<f64>>,
        estimates: &[f64],
        neighbors: &[QuaternionNeighbor],
        estimate_rate: &mut [f64],
    ) -> Vector3<f64> {
        torque_through_matrices(self, time, own, estimates, neighbors, estimate_rate)
    }

    /// The law's Lyapunov function of the whole network, evaluated by the observer with
    /// the global view (true inertias known to it, not to the law): `states`,
    /// `inertias` and `estimates` (`Ĵ` per agent, for laws that have one, else empty)
    /// indexed by agent, adjacency `weight(k, j) = a_kj`.
    fn lyapunov(
        &self,
        states: &[RigidBodyState<f64>],
        inertias: &[Matrix3<f64>],
        estimates: &[Matrix3<f64>],
        weight: &dyn Fn(usize, usize) -> f64,
    ) -> f64;

    /// Whether the law's theorem needs a connected graph (all synchronization laws do).
    fn needs_connected_graph(&self) -> bool {
        true
    }

    /// The body angular acceleration `Ω̇` of the plant under the total torque
    /// `torque` (control plus disturbance) \[N·m\], given the estimate words and their
    /// rates. The default is the constant-inertia rigid body (3.4),
    /// `J Ω̇ = (JΩ)×Ω + u + δ`; a law for an agent kind with a time-varying inertia
    /// whose signals it integrates among its words (for example `ψ` of (3.92))
    /// overrides it.
    fn body_acceleration(
        &self,
        inertia: &Matrix3<f64>,
        inertia_inv: &Matrix3<f64>,
        omega: &Vector3<f64>,
        torque: &Vector3<f64>,
        estimates: &[f64],
        estimate_rate: &[f64],
    ) -> Vector3<f64> {
        let _ = (estimates, estimate_rate);
        inertia_inv * ((inertia * omega).cross(omega) + torque)
    }

    /// `(Ω̇, u)` at one integration stage: [`AttitudeLaw::torque`], then
    /// [`AttitudeLaw::body_acceleration`] under it plus the disturbance `delta`
    /// \[N·m\]. The runner calls this one method per stage (the default, compiled per
    /// law, lets both calls inline); a law has no reason to override it.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn stage(
        &self,
        time: f64,
        own: &RigidBodyState<f64>,
        estimates: &[f64],
        neighbors: &[Neighbor<f64>],
        delta: &Vector3<f64>,
        inertia: &Matrix3<f64>,
        inertia_inv: &Matrix3<f64>,
        estimate_rate: &mut [f64],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let torque = self.torque(time, own, estimates, neighbors, estimate_rate);
        let plant = (inertia, inertia_inv, &own.omega);
        (
            accelerate(self, plant, &torque, delta, estimates, estimate_rate),
            torque,
        )
    }

    /// [`AttitudeLaw::stage`] through [`AttitudeLaw::torque_quaternion`].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn stage_quaternion(
        &self,
        time: f64,
        own: &RigidBodyState<f64, UnitQuaternion<f64>>,
        estimates: &[f64],
        neighbors: &[QuaternionNeighbor],
        delta: &Vector3<f64>,
        inertia: &Matrix3<f64>,
        inertia_inv: &Matrix3<f64>,
        estimate_rate: &mut [f64],
    ) -> (Vector3<f64>, Vector3<f64>) {
        let torque = self.torque_quaternion(time, own, estimates, neighbors, estimate_rate);
        let plant = (inertia, inertia_inv, &own.omega);
        (
            accelerate(self, plant, &torque, delta, estimates, estimate_rate),
            torque,
        )
    }

    /// Called on the estimate words after each integration step (for example to put
    /// a projected estimate back on its set after the step's truncation error).
    fn after_step(&self, estimates: &mut [f64]) {
        let _ = estimates;
    }

    /// The network metrics `(disagreement, Lyapunov, rate error)` of a law that
    /// defines its own (a tracking law: its tracking errors), from every agent's
    /// sample; `None` (the default) for the observer's synchronization metrics.
    fn network_metrics(&self, samples: &[AgentSample]) -> Option<(f64, f64, f64)> {
        let _ = samples;
        None
    }
}

/// [`AttitudeLaw::body_acceleration`] of `law` under the control `torque` plus the
/// disturbance `delta`, for the plant `(J, J⁻¹, Ω)`.
#[inline]
fn accelerate<L: AttitudeLaw + ?Sized>(
    law: &L,
    (inertia, inertia_inv, omega): (&Matrix3<f64>, &Matrix3<f64>, &Vector3<f64>),
    torque: &Vector3<f64>,
    delta: &Vector3<f64>,
    estimates: &[f64],
    estimate_rate: &[f64],
) -> Vector3<f64> {
    law.body_acceleration(
        inertia,
        inertia_inv,
        omega,
        &(torque + delta),
        estimates,
        estimate_rate,
    )
}

/// A neighbour's message as a law that reads quaternions sees it.
pub type QuaternionNeighbor = Neighbor<f64, UnitQuaternion<f64>>;

/// [`AttitudeLaw::torque`] of `law` for quaternion inputs, through rotation matrices.
pub fn torque_through_matrices<L: AttitudeLaw + ?Sized>(
    law: &L,
    time: f64,
    own: &RigidBodyState<f64, UnitQuaternion<f64>>,
    estimates: &[f64],
    neighbors: &[QuaternionNeighbor],
    estimate_rate: &mut [f64],
) -> Vector3<f64> {
    let own = RigidBodyState {
        attitude: own.attitude.to_so3(),
        omega: own.omega,
    };
    let neighbors: Vec<_> = neighbors
        .iter()
        .map(|n| Neighbor {
            weight: n.weight,
            attitude: n.attitude.to_so3(),
            omega: n.omega,
        })
        .collect();
    law.torque(time, &own, estimates, &neighbors, estimate_rate)
}

/// The neighbours' messages of a step, in the form the agent's law reads.
#[derive(Debug)]
enum Heard {
    Matrices(Vec<Neighbor<f64>>),
    Quaternions(Vec<QuaternionNeighbor>),
}

/// An external torque `δ(t)` \[N·m\] on one agent, added to the control torque.
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    /// None.
    None,
    /// `δ = c`.
    Constant(Vector3<f64>),
    /// `δ = a sin(ω t + φ)` per component.
    Sinusoidal {
        /// Amplitude `a` \[N·m\] per body axis.
        amplitude: Vector3<f64>,
        /// Angular frequency `ω` \[rad/s\].
        frequency: f64,
        /// Phase `φ` \[rad\].
        phase: f64,
    },
    /// Uniform in the ball `‖δ‖ ≤ bound`, redrawn at the start of every step and held
    /// over the step, from this agent's own seeded stream.
    BoundedRandom {
        /// Radius of the ball \[N·m\].
        bound: f64,
        /// The agent's disturbance stream.
        rng: Box<ChaCha8Rng>,
    },
}

impl Disturbance {
    /// A bounded random disturbance on the stream of `agent` under `seed`.
    pub fn bounded_random(bound: f64, seed: u64, agent: u32) -> Self {
        Self::BoundedRandom {
            bound,
            rng: Box::new(crate::scenario::stream(
                seed,
                crate::scenario::Purpose::Disturbance,
                agent,
            )),
        }
    }

    /// The disturbance held over the step starting at `time` (advances the random stream).
    fn for_step(&mut self, time: f64) -> Vector3<f64> {
        match self {
            Self::None | Self::Sinusoidal { .. } => Vector3::zeros(),
            Self::Constant(c) => *c,
            Self::BoundedRandom { bound, rng } => {
                let _ = time;
                // Rejection from the cube: uniform in the unit ball, ≈1.9 draws per value.
                loop {
                    let v = Vector3::new(
                        rng.random::<f64>() * 2.0 - 1.0,
                        rng.random::<f64>() * 2.0 - 1.0,
                        rng.random::<f64>() * 2.0 - 1.0,
                    );
                    if v.norm_squared() <= 1.0 {
                        return v * *bound;
                    }
                }
            }
        }
    }

    /// The disturbance at stage time `t`, given the held per-step value.
    fn at(&self, held: &Vector3<f64>, t: f64) -> Vector3<f64> {
        match self {
            Self::Sinusoidal {
                amplitude,
                frequency,
                phase,
            } => amplitude * (frequency * t + phase).sin(),
            _ => *held,
        }
    }
}

/// One agent's slice of a scenario: everything its step loop needs, nothing global.
#[derive(Debug)]
pub struct AgentConfig {
    /// Index of the agent.
    pub index: u32,
    /// True inertia `J` \[kg·m²\], symmetric positive definite (the model, not the law).
    pub inertia: Matrix3<f64>,
    /// Initial attitude.
    pub attitude: SO3<f64>,
    /// Initial body rate \[rad/s\].
    pub omega: Vector3<f64>,
    /// Initial estimates (length = the law's `estimate_len`).
    pub estimates: Vec<f64>,
    /// The agent's neighbours and weights (from the start).
    pub neighbors: Vec<Link>,
    /// Topology switches: from the step starting at exchange `.0` on, the agent's
    /// neighbours are `.1` (ascending in `.0`; empty for a fixed graph).
    pub switches: Vec<(u64, Vec<Link>)>,
    /// The agent's law (shared with the observer, which evaluates its Lyapunov term).
    pub law: Arc<dyn AttitudeLaw>,
    /// The external torque on this agent.
    pub disturbance: Disturbance,
    /// Step `h` \[s\].
    pub step: f64,
    /// Number of steps of the run.
    pub steps: u64,
}

impl AgentConfig {
    /// Every agent this one ever reads (the union over its topologies), ascending: the
    /// set its transport endpoint must listen to.
    pub fn listens_to(&self) -> Vec<u32> {
        let mut all: Vec<u32> = self
            .neighbors
            .iter()
            .chain(self.switches.iter().flat_map(|(_, l)| l))
            .map(|l| l.agent)
            .collect();
        all.sort_unstable();
        all.dedup();
        all
    }

    /// The neighbours of the step that starts at exchange `step`.
    pub fn neighbors_at(&self, step: u64) -> &[Link] {
        self.switches
            .iter()
            .rev()
            .find(|(s, _)| *s <= step)
            .map_or(&self.neighbors, |(_, l)| l)
    }
}

/// The state one agent integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Attitude `R`, the rotation of [`BodyState::quaternion`].
    pub attitude: SO3<f64>,
    /// The attitude as the unit quaternion the integrator carries (`w ≥ 0`).
    pub quaternion: Quaternion<f64>,
    /// Body rate `Ω` \[rad/s\].
    pub omega: Vector3<f64>,
    /// Estimates, the first `estimate_len` words meaningful.
    pub estimates: [f64; MAX_ESTIMATES],
}

/// An agent's step loop: its config, its state, and its transport endpoint.
#[derive(Debug)]
pub struct AgentRunner<T: Transport> {
    config: AgentConfig,
    inertia_inv: Matrix3<f64>,
    n_est: usize,
    /// The state at the start of the last step (`states[1 - current]`) and the
    /// current one (`states[current]`): a step writes the other slot and flips, so the
    /// sampled state is never copied.
    states: [BodyState; 2],
    current: usize,
    transport: T,
    neighbors: Heard,
    step: u64,
    /// Torque at the start of the last step (what a sample shows).
    sample_torque: Vector3<f64>,
    missed: u64,
}

/// `dexp⁻¹` of the right trivialization, truncated after the Θ² term (order 4).
#[inline]
fn dexpinv(theta: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
    let tw = theta.cross(w);
    w + tw * 0.5 + theta.cross(&tw) * (1.0 / 12.0)
}

impl<T: Transport> AgentRunner<T> {
    /// Builds the loop of one agent.
    ///
    /// # Errors
    /// [`SimError::Config`] if the inertia is not invertible or the estimate vector does
    /// not match the law.
    pub fn new(config: AgentConfig, transport: T) -> Result<Self, SimError> {
        let inertia_inv = config.inertia.try_inverse().ok_or_else(|| {
            SimError::Config(format!("agent {}: inertia is singular", config.index))
        })?;
        let n_est = config.law.estimate_len();
        if n_est > MAX_ESTIMATES || config.estimates.len() != n_est {
            return Err(SimError::Config(format!(
                "agent {}: law {} integrates {n_est} estimate words, {} given (at most {MAX_ESTIMATES})",
                config.index,
                config.law.name(),
                config.estimates.len()
            )));
        }
        let mut estimates = [0.0; MAX_ESTIMATES];
        estimates[..n_est].copy_from_slice(&config.estimates);
        let quaternion = config.attitude.quaternion();
        let state = BodyState {
            attitude: SO3::from_unit_quaternion_unchecked(&quaternion),
            quaternion,
            omega: config.omega,
            estimates,
        };
        let most = config
            .switches
            .iter()
            .map(|(_, l)| l.len())
            .fold(config.neighbors.len(), usize::max);
        let neighbors = if config.law.reads_quaternions() {
            Heard::Quaternions(Vec::with_capacity(most))
        } else {
            Heard::Matrices(Vec::with_capacity(most))
        };
        Ok(Self {
            inertia_inv,
            n_est,
            states: [state, state],
            current: 0,
            transport,
            neighbors,
            step: 0,
            sample_torque: Vector3::zeros(),
            missed: 0,
            config,
        })
    }

    /// The agent's transport endpoint.
    pub fn transport(&self) -> &T {
        &self.transport
    }

    /// The agent's transport endpoint, mutably (to collect its events).
    pub fn transport_mut(&mut self) -> &mut T {
        &mut self.transport
    }

    /// The agent's index.
    pub fn index(&self) -> u32 {
        self.config.index
    }

    /// The agent's config (its scenario slice).
    pub fn config(&self) -> &AgentConfig {
        &self.config
    }

    /// The current state (at `t = step · h`).
    pub fn state(&self) -> &BodyState {
        &self.states[self.current & 1]
    }

    /// The state at the start of the last step (the current one before any step).
    fn sampled(&self) -> &BodyState {
        if self.step == 0 {
            self.state()
        } else {
            &self.states[(self.current + 1) & 1]
        }
    }

    /// The exchange index of [`Self::sampled`].
    fn sample_step(&self) -> u64 {
        self.step.saturating_sub(1)
    }

    /// Steps done.
    pub fn steps_done(&self) -> u64 {
        self.step
    }

    /// Neighbour messages that had not arrived when a step needed them.
    pub fn missed_messages(&self) -> u64 {
        self.missed
    }

    /// The message of the current state for exchange `step`.
    fn message(&self) -> StateMessage {
        let state = self.state();
        let q = state.quaternion;
        // The estimate words beyond `n_est` are zero in the state, so the whole array
        // is the payload.
        StateMessage {
            agent: self.config.index,
            payload_len: u32::try_from(self.n_est).unwrap_or(0),
            step: self.step,
            sequence: 0,
            time: self.time_of(self.step),
            attitude: [q.w, q.i, q.j, q.k],
            omega: [state.omega.x, state.omega.y, state.omega.z],
            payload: state.estimates,
        }
    }

    /// `t_k = k h` (computed, never accumulated).
    #[allow(clippy::cast_precision_loss)]
    fn time_of(&self, step: u64) -> f64 {
        step as f64 * self.config.step
    }

    /// Publishes exchange 0 (the initial state). Call once before the first [`Self::step`].
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn start(&mut self) -> Result<(), SimError> {
        self.transport.publish(&self.message())?;
        Ok(())
    }

    /// Waits for and reads the neighbours' messages of the exchange `self.step`.
    fn gather(&mut self) -> Result<(), SimError> {
        let k = self.step;
        self.transport.barrier(k)?;
        let links = self.config.neighbors_at(k);
        let transport = &mut self.transport;
        let got = match &mut self.neighbors {
            Heard::Matrices(out) => read_into(transport, links, k, out, neighbor_from_message),
            Heard::Quaternions(out) => {
                read_into(transport, links, k, out, quaternion_neighbor_from_message)
            }
        }?;
        self.missed += links.len() as u64 - got;
        Ok(())
    }

    /// `(Ω̇, u)` at a stage, writing the estimate rates into `rate` (first `n_est` words).
    fn deriv(
        &self,
        t: f64,
        attitude: &Quaternion<f64>,
        omega: &Vector3<f64>,
        est: &[f64],
        delta: &Vector3<f64>,
        rate: &mut [f64],
    ) -> (Vector3<f64>, Vector3<f64>) {
        stage(
            &self.config,
            &self.inertia_inv,
            &self.neighbors,
            t,
            attitude,
            omega,
            est.get(..self.n_est).unwrap_or(&[]),
            delta,
            rate.get_mut(..self.n_est).unwrap_or(&mut []),
        )
    }

    /// One step: barrier on and read exchange `k − 1`, evaluate the law, integrate the
    /// own state over `h` (RKMK4, neighbours held), publish exchange `k`.
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails, [`SimError::Diverged`] when
    /// the new state is not finite (a step too large for the gains, for example).
    pub fn step(&mut self) -> Result<(), SimError> {
        self.gather()?;
        let Self {
            config,
            inertia_inv,
            n_est,
            states,
            current,
            neighbors,
            ..
        } = self;
        let n = *n_est;
        let h = config.step;
        #[allow(clippy::cast_precision_loss)]
        let t0 = self.step as f64 * h;
        let held = config.disturbance.for_step(t0);
        let config = &*config;
        let dist = |t: f64| config.disturbance.at(&held, t);
        // The current state is read in place; the step writes the other slot.
        let [first, second] = states;
        let (s0, new) = if *current & 1 == 0 {
            (&*first, second)
        } else {
            (&*second, first)
        };
        let (q0, w0) = (s0.quaternion, s0.omega);
        // The attitude of a stage, R exp(Θ), as the quaternion q ⊗ exp(Θ).
        let turn = |theta: &Vector3<f64>| q0 * SO3::exp_quaternion(theta);
        let e0 = s0.estimates.get(..n).unwrap_or(&[]);
        // Stage rates of the estimates, and the estimates at the next stage (`se`), on
        // the stack: hot in cache, where a buffer per agent of a large network is not.
        let mut rates = [[0.0; MAX_ESTIMATES]; 5];
        let [r1, r2, r3, r4, se] = &mut rates;
        let [r1, r2, r3, r4, se] = [r1, r2, r3, r4, se].map(|r| r.get_mut(..n).unwrap_or(&mut []));
        let axpy = |h: f64, r: &[f64], out: &mut [f64]| {
            for ((o, e), r) in out.iter_mut().zip(e0).zip(r) {
                *o = e + h * r;
            }
        };
        let deriv =
            |t: f64, q: Quaternion<f64>, omega: Vector3<f64>, est: &[f64], rate: &mut [f64]| {
                stage(
                    config,
                    inertia_inv,
                    neighbors,
                    t,
                    &q,
                    &omega,
                    est,
                    &dist(t),
                    rate,
                )
            };
        let (half, th) = (0.5 * h, t0 + 0.5 * h);
        // stage 1 at (R, Ω, E)
        let (a1, u1) = deriv(t0, q0, w0, e0, r1);
        let k1 = w0;
        // stage 2 at R exp(h/2 K1)
        let th2 = k1 * half;
        let w2 = w0 + a1 * half;
        axpy(half, r1, se);
        let (a2, _) = deriv(th, turn(&th2), w2, se, r2);
        let k2 = dexpinv(&th2, &w2);
        // stage 3 at R exp(h/2 K2)
        let th3 = k2 * half;
        let w3 = w0 + a2 * half;
        axpy(half, r2, se);
        let (a3, _) = deriv(th, turn(&th3), w3, se, r3);
        let k3 = dexpinv(&th3, &w3);
        // stage 4 at R exp(h K3)
        let th4 = k3 * h;
        let w4 = w0 + a3 * h;
        axpy(h, r3, se);
        let (a4, _) = deriv(t0 + h, turn(&th4), w4, se, r4);
        let k4 = dexpinv(&th4, &w4);

        let sixth = h / 6.0;
        let theta = (k1 + (k2 + k3) * 2.0 + k4) * sixth;
        let omega = w0 + (a1 + (a2 + a3) * 2.0 + a4) * sixth;
        // q ⊗ exp(Θ), back on the unit sphere by one Newton step for 1/‖q‖ (the norm
        // is off by rounding only, so that is exact to rounding), with w ≥ 0.
        let q = q0 * SO3::exp_quaternion(&theta);
        let q = q * ((3.0 - q.norm_squared()) * 0.5);
        let q = if q.w < 0.0 { -q } else { q };
        new.attitude = SO3::from_unit_quaternion_unchecked(&q);
        new.quaternion = q;
        new.omega = omega;
        let estimates = new.estimates.get_mut(..n).unwrap_or(&mut []);
        for ((((e, e0), r1), (r2, r3)), r4) in estimates
            .iter_mut()
            .zip(e0)
            .zip(&*r1)
            .zip(r2.iter().zip(&*r3))
            .zip(&*r4)
        {
            *e = e0 + sixth * (r1 + 2.0 * (r2 + r3) + r4);
        }
        config.law.after_step(estimates);
        // The attitude is finite when its rotation vector is (the factors are on the
        // group).
        let finite3 = |v: &Vector3<f64>| v.x.is_finite() && v.y.is_finite() && v.z.is_finite();
        let finite = finite3(&omega) && finite3(&theta) && estimates.iter().all(|x| x.is_finite());
        if !finite {
            return Err(SimError::Diverged {
                agent: config.index,
                time: self.time_of(self.step + 1),
            });
        }
        *current = (*current + 1) & 1;
        self.sample_torque = u1;
        self.step += 1;
        self.transport.publish(&self.message())?;
        Ok(())
    }

    /// The sample at the start of the last step: state at `t_{k−1}` and the torque
    /// applied there.
    pub fn last_sample(&self) -> AgentSample {
        make_sample(
            self.config.index,
            self.time_of(self.sample_step()),
            self.sampled(),
            &self.sample_torque,
            self.n_est,
        )
    }

    /// Reads the final exchange and evaluates the law once more, to sample the final
    /// state with its torque (no integration).
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn final_sample(&mut self) -> Result<AgentSample, SimError> {
        self.gather()?;
        let t = self.time_of(self.step);
        let s = *self.state();
        let mut rate = [0.0; MAX_ESTIMATES];
        let (_, torque) = self.deriv(
            t,
            &s.quaternion,
            &s.omega,
            &s.estimates,
            &Vector3::zeros(),
            &mut rate,
        );
        Ok(make_sample(self.config.index, t, &s, &torque, self.n_est))
    }

    /// Runs the whole loop of this agent alone (one thread or one process per agent):
    /// start, `steps` steps, then the final sample; `on_sample` receives the samples
    /// every `every` steps, and the final one.
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn run(&mut self, every: u64, on_sample: impl FnMut(AgentSample)) -> Result<(), SimError> {
        self.run_until(every, None, on_sample).map(|_| ())
    }

    /// [`Self::run`], but stopping for good (no final sample) once `kill_after` steps
    /// are done — the scenario's killed agent. Returns whether it stopped so.
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn run_until(
        &mut self,
        every: u64,
        kill_after: Option<u64>,
        mut on_sample: impl FnMut(AgentSample),
    ) -> Result<bool, SimError> {
        self.start()?;
        for _ in 0..self.config.steps {
            if kill_after == Some(self.step) {
                return Ok(true);
            }
            self.step()?;
            if self.sample_step().is_multiple_of(every.max(1)) {
                on_sample(self.last_sample());
            }
        }
        on_sample(self.final_sample()?);
        Ok(false)
    }
}

/// Reads the messages of exchange `step` on `links` into `out` (cleared first), as
/// `convert` makes them; returns how many arrived.
#[inline]
fn read_into<T: Transport, A>(
    transport: &mut T,
    links: &[Link],
    step: u64,
    out: &mut Vec<Neighbor<f64, A>>,
    convert: fn(&StateMessage, f64) -> Neighbor<f64, A>,
) -> Result<u64, SimError> {
    out.clear();
    let mut got = 0;
    for link in links {
        got += u64::from(transport.receive_with(link.agent, step, &mut |m| {
            out.push(convert(m, link.weight));
        })?);
    }
    Ok(got)
}

/// `(Ω̇, u)` of one agent at one RK stage: the law's torque (and the estimate rates into
/// `rate`), then the plant's acceleration under it plus the disturbance `delta`.
/// Inlined into the step (one call less per stage: measured ≈ 6 % faster steps).
#[allow(clippy::too_many_arguments, clippy::inline_always)]
#[inline(always)]
fn stage(
    config: &AgentConfig,
    inertia_inv: &Matrix3<f64>,
    neighbors: &Heard,
    t: f64,
    attitude: &Quaternion<f64>,
    omega: &Vector3<f64>,
    est: &[f64],
    delta: &Vector3<f64>,
    rate: &mut [f64],
) -> (Vector3<f64>, Vector3<f64>) {
    let (law, inertia) = (&config.law, &config.inertia);
    // (3.4) J Ω̇ = (JΩ)×Ω + u + δ, unless the law's plant says otherwise
    match neighbors {
        Heard::Matrices(n) => {
            let own = RigidBodyState {
                attitude: SO3::from_unit_quaternion_unchecked(attitude),
                omega: *omega,
            };
            law.stage(t, &own, est, n, delta, inertia, inertia_inv, rate)
        }
        Heard::Quaternions(n) => {
            let own = RigidBodyState {
                attitude: UnitQuaternion::new_unchecked(*attitude),
                omega: *omega,
            };
            law.stage_quaternion(t, &own, est, n, delta, inertia, inertia_inv, rate)
        }
    }
}

fn make_sample(
    agent: u32,
    time: f64,
    s: &BodyState,
    torque: &Vector3<f64>,
    n_est: usize,
) -> AgentSample {
    let q = s.quaternion;
    AgentSample {
        agent,
        time,
        attitude: [q.w, q.i, q.j, q.k],
        omega: [s.omega.x, s.omega.y, s.omega.z],
        torque: [torque.x, torque.y, torque.z],
        estimates: s.estimates[..n_est].to_vec(),
    }
}

/// What a law sees of a neighbour's message: weight, attitude, rate.
pub fn neighbor_from_message(m: &StateMessage, weight: f64) -> Neighbor<f64> {
    let [w, x, y, z] = m.attitude;
    Neighbor {
        weight,
        attitude: SO3::from_unit_quaternion_unchecked(&Quaternion::new(w, x, y, z)),
        omega: Vector3::new(m.omega[0], m.omega[1], m.omega[2]),
    }
}

/// [`neighbor_from_message`] for a law that reads quaternions (no conversion).
pub fn quaternion_neighbor_from_message(m: &StateMessage, weight: f64) -> QuaternionNeighbor {
    let [w, x, y, z] = m.attitude;
    Neighbor {
        weight,
        attitude: UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)),
        omega: Vector3::new(m.omega[0], m.omega[1], m.omega[2]),
    }
}

/// The attitude of a recorded sample.
pub fn attitude_of(sample: &AgentSample) -> SO3<f64> {
    let [w, x, y, z] = sample.attitude;
    SO3::from_unit_quaternion_unchecked(&Quaternion::new(w, x, y, z))
}

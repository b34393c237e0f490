//! One agent: its model, its law, its integrator and its per-agent step loop.
//!
//! [`AgentRunner`] is everything one vehicle runs, and nothing more: its own slice of
//! the scenario ([`AgentConfig`]) and one [`Transport`] endpoint. The sequential
//! runner drives many of them in turn on one thread; the threaded runner gives each
//! its own thread; a shared-memory transport can give each its own process. The
//! arithmetic is the same in all three, so the results are bit-identical.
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

use std::sync::Arc;

use formation_so3::SO3;
use formation_so3::law::{Neighbor, RigidBodyState};
use formation_so3::nalgebra::{Matrix3, Quaternion, Vector3};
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

    /// The torque `u` [N·m] of the law for one agent, writing the time derivative of its
    /// estimates into `estimate_rate` (length [`AttitudeLaw::estimate_len`]).
    fn torque(
        &self,
        time: f64,
        own: &RigidBodyState<f64>,
        estimates: &[f64],
        neighbors: &[Neighbor<f64>],
        estimate_rate: &mut [f64],
    ) -> Vector3<f64>;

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
}

/// An external torque `δ(t)` [N·m] on one agent, added to the control torque.
#[derive(Clone, Debug, PartialEq)]
pub enum Disturbance {
    /// None.
    None,
    /// `δ = c`.
    Constant(Vector3<f64>),
    /// `δ = a sin(ω t + φ)` per component.
    Sinusoidal {
        /// Amplitude `a` [N·m] per body axis.
        amplitude: Vector3<f64>,
        /// Angular frequency `ω` [rad/s].
        frequency: f64,
        /// Phase `φ` [rad].
        phase: f64,
    },
    /// Uniform in the ball `‖δ‖ ≤ bound`, redrawn at the start of every step and held
    /// over the step, from this agent's own seeded stream.
    BoundedRandom {
        /// Radius of the ball [N·m].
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
    /// True inertia `J` [kg·m²], symmetric positive definite (the model, not the law).
    pub inertia: Matrix3<f64>,
    /// Initial attitude.
    pub attitude: SO3<f64>,
    /// Initial body rate [rad/s].
    pub omega: Vector3<f64>,
    /// Initial estimates (length = the law's `estimate_len`).
    pub estimates: Vec<f64>,
    /// The agent's neighbours and weights.
    pub neighbors: Vec<Link>,
    /// The agent's law (shared with the observer, which evaluates its Lyapunov term).
    pub law: Arc<dyn AttitudeLaw>,
    /// The external torque on this agent.
    pub disturbance: Disturbance,
    /// Step `h` [s].
    pub step: f64,
    /// Number of steps of the run.
    pub steps: u64,
}

/// The state one agent integrates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Attitude `R`.
    pub attitude: SO3<f64>,
    /// Body rate `Ω` [rad/s].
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
    state: BodyState,
    transport: T,
    neighbors: Vec<Neighbor<f64>>,
    step: u64,
    /// State, time and torque at the start of the last step (what a sample shows).
    sample_state: BodyState,
    sample_torque: Vector3<f64>,
    sample_step: u64,
    missed: u64,
}

/// The time derivative of one agent's state: body rate (for `R`), `Ω̇`, estimate rates.
struct Deriv {
    omega: Vector3<f64>,
    omega_dot: Vector3<f64>,
    est: [f64; MAX_ESTIMATES],
    torque: Vector3<f64>,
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
        let state = BodyState {
            attitude: config.attitude,
            omega: config.omega,
            estimates,
        };
        let neighbors = Vec::with_capacity(config.neighbors.len());
        Ok(Self {
            inertia_inv,
            n_est,
            state,
            transport,
            neighbors,
            step: 0,
            sample_state: state,
            sample_torque: Vector3::zeros(),
            sample_step: 0,
            missed: 0,
            config,
        })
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
        &self.state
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
        let q = self.state.attitude.quaternion();
        let mut payload = [0.0; formation_wire::PAYLOAD_LEN];
        payload[..self.n_est].copy_from_slice(&self.state.estimates[..self.n_est]);
        StateMessage {
            agent: self.config.index,
            payload_len: u32::try_from(self.n_est).unwrap_or(0),
            step: self.step,
            sequence: 0,
            time: self.time_of(self.step),
            attitude: [q.w, q.i, q.j, q.k],
            omega: [self.state.omega.x, self.state.omega.y, self.state.omega.z],
            payload,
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
        self.neighbors.clear();
        for link in &self.config.neighbors {
            match self.transport.receive(link.agent, k)? {
                Some(m) => self.neighbors.push(neighbor_from_message(&m, link.weight)),
                None => self.missed += 1,
            }
        }
        Ok(())
    }

    fn deriv(&self, t: f64, s: &BodyState, delta: &Vector3<f64>) -> Deriv {
        let own = RigidBodyState {
            attitude: s.attitude,
            omega: s.omega,
        };
        let mut est = [0.0; MAX_ESTIMATES];
        let torque = self.config.law.torque(
            t,
            &own,
            &s.estimates[..self.n_est],
            &self.neighbors,
            &mut est[..self.n_est],
        );
        let j = &self.config.inertia;
        // (3.4): J Ω̇ = (JΩ) × Ω + u + δ
        let omega_dot = self.inertia_inv * ((j * s.omega).cross(&s.omega) + torque + delta);
        Deriv {
            omega: s.omega,
            omega_dot,
            est,
            torque,
        }
    }

    fn stage(&self, base: &BodyState, theta: &Vector3<f64>, h: f64, d: &Deriv) -> BodyState {
        let mut est = base.estimates;
        for (e, r) in est.iter_mut().zip(d.est.iter()).take(self.n_est) {
            *e += h * r;
        }
        BodyState {
            attitude: base.attitude * SO3::exp(theta),
            omega: base.omega + d.omega_dot * h,
            estimates: est,
        }
    }

    /// One step: barrier on and read exchange `k − 1`, evaluate the law, integrate the
    /// own state over `h` (RKMK4, neighbours held), publish exchange `k`.
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.gather()?;
        let h = self.config.step;
        let t0 = self.time_of(self.step);
        let held = self.config.disturbance.for_step(t0);
        let dist = |t: f64| self.config.disturbance.at(&held, t);
        let s0 = self.state;
        let d1 = self.deriv(t0, &s0, &dist(t0));
        let k1 = d1.omega;
        let th2 = k1 * (0.5 * h);
        let s2 = self.stage(&s0, &th2, 0.5 * h, &d1);
        let d2 = self.deriv(t0 + 0.5 * h, &s2, &dist(t0 + 0.5 * h));
        let k2 = dexpinv(&th2, &d2.omega);
        let th3 = k2 * (0.5 * h);
        let s3 = self.stage(&s0, &th3, 0.5 * h, &d2);
        let d3 = self.deriv(t0 + 0.5 * h, &s3, &dist(t0 + 0.5 * h));
        let k3 = dexpinv(&th3, &d3.omega);
        let th4 = k3 * h;
        let s4 = self.stage(&s0, &th4, h, &d3);
        let d4 = self.deriv(t0 + h, &s4, &dist(t0 + h));
        let k4 = dexpinv(&th4, &d4.omega);

        let sixth = h / 6.0;
        let theta = (k1 + (k2 + k3) * 2.0 + k4) * sixth;
        let mut est = s0.estimates;
        for (i, e) in est.iter_mut().enumerate().take(self.n_est) {
            *e += sixth * (d1.est[i] + 2.0 * (d2.est[i] + d3.est[i]) + d4.est[i]);
        }
        self.state = BodyState {
            attitude: s0.attitude * SO3::exp(&theta),
            omega: s0.omega
                + (d1.omega_dot + (d2.omega_dot + d3.omega_dot) * 2.0 + d4.omega_dot) * sixth,
            estimates: est,
        };
        self.sample_state = s0;
        self.sample_torque = d1.torque;
        self.sample_step = self.step;
        self.step += 1;
        self.transport.publish(&self.message())?;
        Ok(())
    }

    /// The sample at the start of the last step: state at `t_{k−1}` and the torque
    /// applied there.
    pub fn last_sample(&self) -> AgentSample {
        make_sample(
            self.config.index,
            self.time_of(self.sample_step),
            &self.sample_state,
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
        let s = self.state;
        let d = self.deriv(t, &s, &Vector3::zeros());
        Ok(make_sample(self.config.index, t, &s, &d.torque, self.n_est))
    }

    /// Runs the whole loop of this agent alone (one thread or one process per agent):
    /// start, `steps` steps, then the final sample; `on_sample` receives the samples
    /// every `every` steps, and the final one.
    ///
    /// # Errors
    /// [`SimError::Transport`] when the transport fails.
    pub fn run(
        &mut self,
        every: u64,
        mut on_sample: impl FnMut(AgentSample),
    ) -> Result<(), SimError> {
        self.start()?;
        for _ in 0..self.config.steps {
            self.step()?;
            if self.sample_step.is_multiple_of(every.max(1)) {
                on_sample(self.last_sample());
            }
        }
        on_sample(self.final_sample()?);
        Ok(())
    }
}

fn make_sample(
    agent: u32,
    time: f64,
    s: &BodyState,
    torque: &Vector3<f64>,
    n_est: usize,
) -> AgentSample {
    let q = s.attitude.quaternion();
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

/// The attitude of a recorded sample.
pub fn attitude_of(sample: &AgentSample) -> SO3<f64> {
    let [w, x, y, z] = sample.attitude;
    SO3::from_unit_quaternion_unchecked(&Quaternion::new(w, x, y, z))
}

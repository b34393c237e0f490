//! Shared pieces of the shared-memory tests: a reference in-process transport, a
//! kinematic attitude-consensus agent, graphs and metrics.
#![allow(dead_code, clippy::unwrap_used, clippy::cast_precision_loss)]

use std::sync::{Arc, Barrier, Mutex, OnceLock};

use formation_sim::Scenario;
use formation_sim::kinds::MessageSchema;
use formation_sim::sample::AgentSample;
use formation_sim::scenario::bundled;
use formation_sim::supervisor::StepAgent;
use formation_sim::transport::iceoryx2::{Domain, IpcOptions};
use formation_sim::transport::{Transport, TransportError};
use formation_so3::SO3;
use formation_so3::nalgebra::{Quaternion, Vector3};
use formation_wire::StateMessage;

/// Step size \[s\] and gain of the test agent.
pub const DT: f64 = 0.01;
pub const GAIN: f64 = 1.0;

/// The wire layout of the test agents' messages: the kind `rigid_body`'s
/// (`q_w, q_x, q_y, q_z, Ω₁, Ω₂, Ω₃`, unit quaternion checked).
pub fn schema() -> MessageSchema {
    static SCHEMA: OnceLock<MessageSchema> = OnceLock::new();
    *SCHEMA.get_or_init(|| {
        Scenario::from_toml(bundled("tree13").unwrap())
            .unwrap()
            .kind()
            .message_schema()
    })
}

/// Lockstep options of run `run` in `domain` for the test agents' messages.
pub fn lockstep(domain: Domain, run: &str) -> IpcOptions {
    IpcOptions::lockstep(domain, run, schema())
}

/// The 13-agent tree of 1 + 3 + 9 nodes.
pub fn tree13() -> Vec<(u32, u32)> {
    let mut edges = vec![(0, 1), (0, 2), (0, 3)];
    for parent in 1..=3 {
        for c in 0..3 {
            edges.push((parent, 4 + (parent - 1) * 3 + c));
        }
    }
    edges
}

/// A ring of `n` agents.
pub fn ring(n: u32) -> Vec<(u32, u32)> {
    (0..n).map(|i| (i, (i + 1) % n)).collect()
}

pub fn neighbour_lists(n: usize, edges: &[(u32, u32)]) -> Vec<Vec<u32>> {
    let mut lists = vec![Vec::new(); n];
    for &(a, b) in edges {
        lists[a as usize].push(b);
        lists[b as usize].push(a);
    }
    for l in &mut lists {
        l.sort_unstable();
    }
    lists
}

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    ((*state >> 11) as f64) / ((1u64 << 53) as f64)
}

/// Kinematic attitude consensus: `Ω_i = k Σ_j log(R_iᵀ R_j)`, `R_i ← R_i exp(h Ω_i)`.
pub struct ConsensusAgent {
    pub index: u32,
    pub attitude: SO3<f64>,
    /// A misbehaving agent publishes NaN and garbage instead of its state.
    pub garbage: bool,
}

impl ConsensusAgent {
    pub fn new(index: u32, seed: u64) -> Self {
        let mut s = seed ^ (u64::from(index) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let v = Vector3::new(lcg(&mut s) - 0.5, lcg(&mut s) - 0.5, lcg(&mut s) - 0.5) * 1.2;
        Self {
            index,
            attitude: SO3::exp(&v),
            garbage: false,
        }
    }

    fn message(&self, step: u64, omega: Vector3<f64>) -> StateMessage {
        let q = self.attitude.quaternion();
        let schema = schema();
        #[allow(clippy::cast_precision_loss)]
        let time = step as f64 * DT;
        let mut msg = StateMessage {
            agent: self.index,
            kind: schema.kind,
            schema: schema.version,
            len: schema.len,
            step,
            sequence: step + 1,
            time,
            ..StateMessage::default()
        };
        msg.words[..7].copy_from_slice(&[q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z]);
        if self.garbage {
            match step % 4 {
                0 => msg.words[..4].copy_from_slice(&[f64::NAN; 4]),
                1 => msg.words[..4].copy_from_slice(&[3.0, 0.0, 0.0, 0.0]),
                2 => msg.words[5] = f64::INFINITY,
                _ => msg.len = 1000,
            }
        }
        msg
    }
}

/// The attitude of a message of the test agents (its first four words).
pub fn attitude_of(msg: &StateMessage) -> SO3<f64> {
    let [w, x, y, z] = [msg.words[0], msg.words[1], msg.words[2], msg.words[3]];
    SO3::from_unit_quaternion_unchecked(&Quaternion::new(w, x, y, z))
}

/// The attitude `(w, x, y, z)` of a sample of the test agents (its first four state
/// words).
pub fn sample_attitude(s: &AgentSample) -> [f64; 4] {
    [s.state[0], s.state[1], s.state[2], s.state[3]]
}

impl StepAgent for ConsensusAgent {
    fn initial(&self) -> StateMessage {
        self.message(0, Vector3::zeros())
    }

    fn step(
        &mut self,
        step: u64,
        _own: &StateMessage,
        neighbours: &[StateMessage],
    ) -> (StateMessage, AgentSample) {
        let mut omega = Vector3::zeros();
        for m in neighbours {
            omega += (self.attitude.inverse() * attitude_of(m)).log() * GAIN;
        }
        self.attitude = self.attitude * SO3::exp(&(omega * DT));
        let msg = self.message(step, omega);
        let q = self.attitude.quaternion();
        let sample = AgentSample {
            agent: self.index,
            time: msg.time,
            state: vec![q.w, q.i, q.j, q.k, omega.x, omega.y, omega.z],
            command: vec![0.0; 3],
            estimates: Vec::new(),
        };
        (msg, sample)
    }
}

/// Largest pairwise angle \[rad\] among the given attitudes.
pub fn disagreement(attitudes: &[[f64; 4]]) -> f64 {
    let rs: Vec<SO3<f64>> = attitudes
        .iter()
        .map(|&[w, x, y, z]| SO3::from_unit_quaternion_unchecked(&Quaternion::new(w, x, y, z)))
        .collect();
    let mut worst = 0.0_f64;
    for (i, a) in rs.iter().enumerate() {
        for b in &rs[i + 1..] {
            worst = worst.max(a.angle_to(b));
        }
    }
    worst
}

/// A reference in-process transport: a shared table of every message, a global
/// barrier; `latest` returns the newest message of a step up to the last barrier.
#[derive(Clone)]
pub struct Shared {
    table: Arc<Mutex<Vec<Vec<StateMessage>>>>,
    barrier: Arc<Barrier>,
}

impl Shared {
    pub fn new(n: usize) -> Self {
        Self {
            table: Arc::new(Mutex::new(vec![Vec::new(); n])),
            barrier: Arc::new(Barrier::new(n)),
        }
    }

    pub fn endpoint(&self, agent: u32) -> InProc {
        InProc {
            agent,
            shared: self.clone(),
            done: None,
        }
    }
}

pub struct InProc {
    agent: u32,
    shared: Shared,
    done: Option<u64>,
}

impl Transport for InProc {
    fn agent(&self) -> u32 {
        self.agent
    }

    fn publish(&mut self, msg: &StateMessage) -> Result<(), TransportError> {
        self.shared.table.lock().unwrap()[self.agent as usize].push(*msg);
        Ok(())
    }

    fn latest(&mut self, neighbor: u32) -> Result<Option<StateMessage>, TransportError> {
        let Some(done) = self.done else {
            return Ok(None);
        };
        Ok(self.shared.table.lock().unwrap()[neighbor as usize]
            .iter()
            .rev()
            .find(|m| m.step <= done)
            .copied())
    }

    fn receive(
        &mut self,
        neighbor: u32,
        step: u64,
    ) -> Result<Option<StateMessage>, TransportError> {
        Ok(self.shared.table.lock().unwrap()[neighbor as usize]
            .iter()
            .find(|m| m.step == step)
            .copied())
    }

    fn barrier(&mut self, step: u64) -> Result<(), TransportError> {
        self.shared.barrier.wait();
        self.done = Some(step);
        Ok(())
    }

    fn is_alive(&self, _neighbor: u32) -> bool {
        true
    }
}

/// A fresh iceoryx2 domain that is released when the test ends (its dead nodes' and
/// management segment's shared memory removed), so tests leave nothing behind.
pub struct TestDomain(Domain);

impl TestDomain {
    /// A unique domain starting with `stem`.
    pub fn unique(stem: &str) -> Self {
        Self(Domain::unique(stem).unwrap())
    }
}

impl std::ops::Deref for TestDomain {
    type Target = Domain;
    fn deref(&self) -> &Domain {
        &self.0
    }
}

impl Drop for TestDomain {
    fn drop(&mut self) {
        let _ = self.0.release();
    }
}

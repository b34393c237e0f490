//! A minimal closed-loop harness for the synchronization laws (test code only).
//!
//! All agents live in one loop. One step is a fixed-step Runge–Kutta–Munthe-Kaas RK4
//! of the full network state `(Rₖ, Ωₖ, Ĵₖ)`: each `Rₖ` is advanced on the group as
//! `Rₖ exp(uₖ)` with `u̇ = J_r⁻¹(u) Ω` (the core's `integrator::right_jacobian_inv`), `Ωₖ` by
//! `JΩ̇ = (JΩ)×Ω + u + δ` (3.4, the core's `dynamics::angular_acceleration`), `Ĵₖ` by
//! the law's estimate rate. Every
//! stage recomputes every agent's torque from the stage states of its neighbours (one
//! exchange per stage).
#![allow(
    dead_code,
    missing_docs,
    clippy::pedantic,
    clippy::unwrap_used,
    clippy::too_many_arguments,
    clippy::type_complexity
)]

use formation_so3::dynamics::{Inertia, angular_acceleration};
use formation_so3::integrator::right_jacobian_inv;
use formation_so3::rigid_body::{AgentLaw, AttitudeNeighbor, RigidBodyState, neighbor};
use formation_so3::{Real, SO3};
use nalgebra::{Matrix3, Vector3};

/// An estimate the harness can integrate.
pub trait Integrable<T: Real>: Copy {
    fn add_scaled(&self, d: &Self, h: T) -> Self;
}
impl<T: Real> Integrable<T> for () {
    fn add_scaled(&self, _: &(), _: T) {}
}
impl<T: Real> Integrable<T> for Matrix3<T> {
    fn add_scaled(&self, d: &Self, h: T) -> Self {
        self + d * h
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Agent<T: Real, E> {
    pub state: RigidBodyState<T>,
    pub inertia: Matrix3<T>,
    pub estimate: E,
}

/// The network: agents, symmetric adjacency lists `(j, a_kj)`, time.
#[derive(Clone, Debug)]
pub struct Net<T: Real, E> {
    pub agents: Vec<Agent<T, E>>,
    pub adjacency: Vec<Vec<(usize, T)>>,
    pub t: T,
}

pub type Disturbance<'a, T> = &'a dyn Fn(usize, T) -> Vector3<T>;

impl<T: Real, E: Integrable<T>> Net<T, E> {
    pub fn states(&self) -> Vec<RigidBodyState<T>> {
        self.agents.iter().map(|a| a.state).collect()
    }
    pub fn inertias(&self) -> Vec<Matrix3<T>> {
        self.agents.iter().map(|a| a.inertia).collect()
    }
    pub fn estimates(&self) -> Vec<E> {
        self.agents.iter().map(|a| a.estimate).collect()
    }
    /// `a_kj` as a closure for the analysis functions.
    pub fn weight(&self) -> impl Fn(usize, usize) -> T + '_ {
        move |k, j| {
            self.adjacency
                .get(k)
                .and_then(|l| l.iter().find(|(i, _)| *i == j))
                .map_or(T::zero(), |(_, a)| *a)
        }
    }

    /// The messages agent `k` receives, with each attitude passed through `recv`.
    fn messages(
        &self,
        k: usize,
        stage: &[RigidBodyState<T>],
        recv: &mut dyn FnMut(SO3<T>) -> SO3<T>,
    ) -> Vec<AttitudeNeighbor<T>> {
        self.adjacency[k]
            .iter()
            .map(|&(j, a)| neighbor(a, recv(stage[j].attitude), stage[j].omega))
            .collect()
    }

    /// Derivatives `(u̇ₖ, Ω̇ₖ, Ė)` at stage `(uₖ, states, estimates)`, and the torques.
    fn rates<L>(
        &self,
        laws: &[L],
        t: T,
        u: &[Vector3<T>],
        stage: &[RigidBodyState<T>],
        est: &[E],
        dist: Disturbance<'_, T>,
        recv: &mut dyn FnMut(SO3<T>) -> SO3<T>,
    ) -> (Vec<Vector3<T>>, Vec<Vector3<T>>, Vec<E>, Vec<Vector3<T>>)
    where
        L: AgentLaw<
                T,
                State = RigidBodyState<T>,
                Input = (),
                Message = RigidBodyState<T>,
                Estimate = E,
                Command = Vector3<T>,
            >,
    {
        let m = self.agents.len();
        let (mut du, mut dw, mut de, mut tq) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for k in 0..m {
            let msgs = self.messages(k, stage, recv);
            let out = laws[k].output(t, &stage[k], &(), &est[k], &msgs);
            let j = self.agents[k].inertia;
            let w = stage[k].omega;
            let torque = out.command + dist(k, t);
            let wdot = angular_acceleration(&Inertia::try_new(j).unwrap(), &w, &torque);
            du.push(right_jacobian_inv(&u[k], &w));
            dw.push(wdot);
            de.push(out.estimate_rate);
            tq.push(out.command);
        }
        (du, dw, de, tq)
    }

    /// One RKMK4 step of size `h`; returns the torques of the first stage.
    pub fn step<L>(
        &mut self,
        laws: &[L],
        h: T,
        dist: Disturbance<'_, T>,
        recv: &mut dyn FnMut(SO3<T>) -> SO3<T>,
    ) -> Vec<Vector3<T>>
    where
        L: AgentLaw<
                T,
                State = RigidBodyState<T>,
                Input = (),
                Message = RigidBodyState<T>,
                Estimate = E,
                Command = Vector3<T>,
            >,
    {
        let m = self.agents.len();
        let r0: Vec<SO3<T>> = self.agents.iter().map(|a| a.state.attitude).collect();
        let w0: Vec<Vector3<T>> = self.agents.iter().map(|a| a.state.omega).collect();
        let e0: Vec<E> = self.estimates();
        let zero_u = vec![Vector3::zeros(); m];
        let stage_of = |u: &[Vector3<T>], w: &[Vector3<T>]| -> Vec<RigidBodyState<T>> {
            (0..m)
                .map(|k| RigidBodyState {
                    attitude: r0[k] * SO3::exp(&u[k]),
                    omega: w[k],
                })
                .collect()
        };
        let half = T::lit(0.5);
        let t0 = self.t;
        let st1 = stage_of(&zero_u, &w0);
        let (u1, w1, e1, tq) = self.rates(laws, t0, &zero_u, &st1, &e0, dist, recv);
        let mk = |a: f64, du: &[Vector3<T>], dw: &[Vector3<T>], de: &[E]| {
            let c = h * T::lit(a);
            let u: Vec<_> = (0..m).map(|k| du[k] * c).collect();
            let w: Vec<_> = (0..m).map(|k| w0[k] + dw[k] * c).collect();
            let e: Vec<_> = (0..m).map(|k| e0[k].add_scaled(&de[k], c)).collect();
            (u, w, e)
        };
        let (ua, wa, ea) = mk(0.5, &u1, &w1, &e1);
        let (u2, w2, e2, _) = self.rates(
            laws,
            t0 + h * half,
            &ua,
            &stage_of(&ua, &wa),
            &ea,
            dist,
            recv,
        );
        let (ub, wb, eb) = mk(0.5, &u2, &w2, &e2);
        let (u3, w3, e3, _) = self.rates(
            laws,
            t0 + h * half,
            &ub,
            &stage_of(&ub, &wb),
            &eb,
            dist,
            recv,
        );
        let (uc, wc, ec) = mk(1.0, &u3, &w3, &e3);
        let (u4, w4, e4, _) = self.rates(laws, t0 + h, &uc, &stage_of(&uc, &wc), &ec, dist, recv);
        let sixth = h / T::lit(6.0);
        let two = T::lit(2.0);
        for k in 0..m {
            let du = (u1[k] + u2[k] * two + u3[k] * two + u4[k]) * sixth;
            let dw = (w1[k] + w2[k] * two + w3[k] * two + w4[k]) * sixth;
            let a = &mut self.agents[k];
            // Project onto SO(3) (through the quaternion) so that rounding does not
            // accumulate a non-orthogonal part, which the laws (skew parts only)
            // cannot see and the disagreement measures would.
            a.state.attitude = SO3::from_matrix((r0[k] * SO3::exp(&du)).matrix()).unwrap();
            a.state.omega = w0[k] + dw;
            a.estimate = e0[k]
                .add_scaled(&e1[k], sixth)
                .add_scaled(&e2[k], sixth * two)
                .add_scaled(&e3[k], sixth * two)
                .add_scaled(&e4[k], sixth);
        }
        self.t = t0 + h;
        tq
    }
}

pub fn no_disturbance<T: Real>(_: usize, _: T) -> Vector3<T> {
    Vector3::zeros()
}

pub fn identity_recv<T: Real>(r: SO3<T>) -> SO3<T> {
    r
}

/// xorshift64*: a seeded, dependency-free stream for initial conditions.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in `[-1, 1]`.
    pub fn sym(&mut self) -> f64 {
        2.0 * self.next_f64() - 1.0
    }
    pub fn vec3(&mut self) -> Vector3<f64> {
        Vector3::new(self.sym(), self.sym(), self.sym())
    }
    pub fn bool(&mut self) -> bool {
        self.next_f64() < 0.5
    }
}

/// Symmetric unit-weight adjacency lists from an edge list.
pub fn graph<T: Real>(m: usize, edges: &[(usize, usize)]) -> Vec<Vec<(usize, T)>> {
    let mut adj = vec![Vec::new(); m];
    for &(a, b) in edges {
        adj[a].push((b, T::one()));
        adj[b].push((a, T::one()));
    }
    adj
}

pub fn complete(m: usize) -> Vec<(usize, usize)> {
    let mut e = Vec::new();
    for a in 0..m {
        for b in a + 1..m {
            e.push((a, b));
        }
    }
    e
}

pub fn line(m: usize) -> Vec<(usize, usize)> {
    (1..m).map(|k| (k - 1, k)).collect()
}

/// The tree of Fig. 3.10(a): a root, 3 children, 3 grandchildren each (13 nodes).
pub fn tree13() -> Vec<(usize, usize)> {
    let mut e = vec![(0, 1), (0, 2), (0, 3)];
    for c in 1..4 {
        for g in 0..3 {
            e.push((c, 4 + 3 * (c - 1) + g));
        }
    }
    e
}

/// Diagonal inertia of agent `k`: principal moments in `(0.5, 1]` with `J₁ ≤ J₂ ≤ J₃`
/// and `λ_max ≤ 1` (the `λ_{K,M} = 1` of Fig. 3.8).
pub fn inertia<T: Real>(k: usize) -> Matrix3<T> {
    let f = (k % 5) as f64 * 0.05;
    Matrix3::from_diagonal(&Vector3::new(0.55 + f, 0.7 + f, 0.8 + f).map(T::lit))
}

/// `Rₖ(0) = exp(scale · ξₖ)`, `ξₖ` seeded uniform in the unit cube.
pub fn attitudes(seed: u64, m: usize, scale: f64) -> Vec<SO3<f64>> {
    let mut rng = Rng(seed);
    (0..m).map(|_| SO3::exp(&(rng.vec3() * scale))).collect()
}

pub fn to_t<T: Real>(r: &SO3<f64>) -> SO3<T> {
    SO3::from_matrix_unchecked(r.matrix().map(T::lit))
}

/// A network with the given attitudes, rates `Ω(0)`, the inertias of [`inertia`] and
/// the initial estimate `est(k)`.
pub fn network<T: Real, E>(
    att: &[SO3<f64>],
    omega0: &[Vector3<f64>],
    edges: &[(usize, usize)],
    est: impl Fn(usize) -> E,
) -> Net<T, E> {
    let m = att.len();
    let agents = (0..m)
        .map(|k| Agent {
            state: RigidBodyState {
                attitude: to_t(&att[k]),
                omega: omega0[k].map(T::lit),
            },
            inertia: inertia::<T>(k),
            estimate: est(k),
        })
        .collect();
    Net {
        agents,
        adjacency: graph(m, edges),
        t: T::zero(),
    }
}

/// Max over agents of `‖Ωₖ − Ω_d‖`.
pub fn rate_error<T: Real, E: Integrable<T>>(net: &Net<T, E>, omega_d: &Vector3<T>) -> T {
    net.agents
        .iter()
        .map(|a| (a.state.omega - omega_d).norm())
        .fold(T::zero(), |a, b| a.max(b))
}

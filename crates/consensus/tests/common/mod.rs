//! A small network runner for the claims: every agent a single integrator moving on a
//! given path, its estimator integrated with `closed_loop_step`, messages exchanged
//! once per step (each receiver keeps the last message it got from each neighbour).
#![allow(dead_code)]

use formation_consensus::graph::Graph;
use formation_consensus::linear::SingleIntegrator;
use formation_law::integrator::closed_loop_step;
use formation_law::{AgentLaw, Certificate, Manifold, Neighbor, Real};
use nalgebra::SVector;

/// A network of agents running `L` at positions in ℝᴺ.
pub struct Network<T: Real, L: AgentLaw<T>, const N: usize> {
    pub graph: Graph,
    pub laws: Vec<L>,
    pub positions: Vec<SVector<T, N>>,
    pub estimates: Vec<L::Estimate>,
    /// `heard[i][k]`: what agent `i` last heard from its `k`-th neighbour.
    pub heard: Vec<Vec<Neighbor<T, L::Message>>>,
    pub t: T,
    /// What the law measures of the plant state.
    pub measure: fn(&SVector<T, N>) -> L::State,
}

impl<T, L, const N: usize> Network<T, L, N>
where
    T: Real,
    L: AgentLaw<T>,
    L::Estimate: Manifold<T, Tangent = L::Estimate>,
    L::Message: Copy,
{
    pub fn new(
        graph: Graph,
        laws: Vec<L>,
        positions: Vec<SVector<T, N>>,
        estimates: Vec<L::Estimate>,
        measure: fn(&SVector<T, N>) -> L::State,
    ) -> Self {
        let heard = (0..graph.len())
            .map(|i| {
                graph
                    .neighbors(i)
                    .iter()
                    .map(|l| {
                        let j = l.agent as usize;
                        Neighbor {
                            weight: nalgebra::convert(l.weight),
                            message: laws[j].broadcast(&measure(&positions[j]), &estimates[j]),
                        }
                    })
                    .collect()
            })
            .collect();
        Self {
            graph,
            laws,
            positions,
            estimates,
            heard,
            t: T::zero(),
            measure,
        }
    }

    /// One exchange, then one RK4 step of every agent. `dropped(i, j)` says whether
    /// the message from `j` to `i` is lost this step.
    pub fn step(
        &mut self,
        h: T,
        velocity: impl Fn(usize, T) -> SVector<T, N>,
        input: impl Fn(usize, T) -> L::Input,
        mut dropped: impl FnMut(usize, usize) -> bool,
    ) {
        let sent: Vec<L::Message> = (0..self.laws.len())
            .map(|j| {
                self.laws[j].broadcast(&(self.measure)(&self.positions[j]), &self.estimates[j])
            })
            .collect();
        for i in 0..self.laws.len() {
            for (k, l) in self.graph.neighbors(i).iter().enumerate() {
                let j = l.agent as usize;
                if !dropped(i, j) {
                    self.heard[i][k].message = sent[j];
                }
            }
        }
        for i in 0..self.laws.len() {
            let s = closed_loop_step(
                &SingleIntegrator::<N>,
                &self.laws[i],
                self.t,
                h,
                &self.positions[i],
                &self.estimates[i],
                &self.heard[i],
                self.measure,
                |t| input(i, t),
                |t, _| velocity(i, t),
            );
            self.positions[i] = s.state;
            self.estimates[i] = s.estimate;
        }
        self.t += h;
    }

    /// The certificate's figures with the observer's view `agent(i)` of each agent.
    pub fn figures<C, A>(&self, certificate: &C, agent: A) -> formation_law::Figures<T>
    where
        C: Certificate<T>,
        A: Fn(usize) -> C::Agent,
    {
        let agents: Vec<C::Agent> = (0..self.laws.len()).map(&agent).collect();
        let mut sums = C::Sums::default();
        for (i, own) in agents.iter().enumerate() {
            let nb = self.graph.neighbors(i).iter().map(|l| {
                (
                    nalgebra::convert::<f64, T>(l.weight),
                    &agents[l.agent as usize],
                )
            });
            certificate.accumulate(&mut sums, own, nb);
        }
        certificate.figures(&sums)
    }
}

/// Agents that do not move (their `State` is `()`-like and ignored): velocity zero.
pub fn still<T: Real, const N: usize>(_: usize, _: T) -> SVector<T, N> {
    SVector::zeros()
}

/// A seeded connected Erdős–Rényi graph: `G(n, p)` drawn until connected.
pub fn connected_random(n: usize, p: f64, rng: &mut rand_chacha::ChaCha8Rng) -> Graph {
    loop {
        let g = Graph::random(n, p, rng);
        if g.is_connected() {
            return g;
        }
    }
}

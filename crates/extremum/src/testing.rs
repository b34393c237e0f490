//! A closed-loop harness for tests, examples and benchmarks (feature `test-util`):
//! networks of agents on a graph stepped with
//! [`formation_law::integrator::closed_loop_step`], and a pursuit of
//! an evader whose plan the chaser does not know.
//!
//! Exchange timing: every step, each agent broadcasts from its state at the start of
//! the step, and its neighbours hold that message over the whole step (zero-order
//! hold), as a vehicle that hears its neighbours once per step. Within the step each
//! agent's law, plant and estimates are integrated together by RK4 (RKMK4 on groups),
//! and a [`Sensed`](crate::sensing::Sensed) law reads its field at every stage.
//! Agents are stepped in index order; the order does not matter, since every message
//! of a step is made before any agent moves.

use formation_consensus::graph::Graph;
use formation_law::integrator::{closed_loop_step, rk4};
use formation_law::{AgentLaw, Certificate, Figures, Manifold, Neighbor, Plant, Real};

/// `N` agents, each a plant, a law, a state and its estimates, on a graph.
#[derive(Clone, Debug)]
pub struct Network<T: Real, P: Plant<T>, L: AgentLaw<T>> {
    /// The plants, one per agent.
    pub plants: Vec<P>,
    /// The laws, one per agent.
    pub laws: Vec<L>,
    /// The plant states.
    pub states: Vec<P::State>,
    /// The estimates.
    pub estimates: Vec<L::Estimate>,
    /// Who hears whom, with the weights `aᵢⱼ`.
    pub graph: Graph,
    step: f64,
    count: u64,
    messages: Vec<L::Message>,
    heard: Vec<Neighbor<T, L::Message>>,
}

/// The harness refused its set-up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum HarnessError {
    /// The plants, laws, states, estimates and the graph do not all have one entry per
    /// agent.
    Length,
    /// The step is not finite and positive.
    Step,
}

impl core::fmt::Display for HarnessError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Length => write!(
                f,
                "plants, laws, states, estimates and graph differ in length"
            ),
            Self::Step => write!(f, "step, expected a finite value > 0"),
        }
    }
}

impl core::error::Error for HarnessError {}

fn lit<T: Real>(x: f64) -> T {
    T::lit(x)
}

impl<T, P, L> Network<T, P, L>
where
    T: Real,
    P: Plant<T>,
    L: AgentLaw<T>,
    L::Estimate: Manifold<T, Tangent = L::Estimate>,
    L::Message: Copy,
{
    /// The network at time 0, stepped by `step` \[s\].
    ///
    /// # Errors
    /// [`HarnessError::Length`] unless every vector has one entry per agent of the
    /// graph; [`HarnessError::Step`].
    pub fn new(
        plants: Vec<P>,
        laws: Vec<L>,
        states: Vec<P::State>,
        estimates: Vec<L::Estimate>,
        graph: Graph,
        step: f64,
    ) -> Result<Self, HarnessError> {
        let n = graph.len();
        if plants.len() != n || laws.len() != n || states.len() != n || estimates.len() != n {
            return Err(HarnessError::Length);
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(HarnessError::Step);
        }
        Ok(Self {
            plants,
            laws,
            states,
            estimates,
            graph,
            step,
            count: 0,
            messages: Vec::with_capacity(n),
            heard: Vec::new(),
        })
    }

    /// The time \[s\]: steps taken times the step.
    #[allow(clippy::cast_precision_loss)]
    pub fn time(&self) -> T {
        lit(self.count as f64 * self.step)
    }

    /// The number of agents.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Whether there are no agents.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// One step of every agent: `measure` turns a plant state into the law's state,
    /// `input(i, t)` is agent `i`'s exogenous input at stage time `t`, `actuate` turns
    /// a command into the plant's input.
    pub fn step_with<M, I, A>(&mut self, measure: M, mut input: I, actuate: A)
    where
        M: Fn(&P::State) -> L::State,
        I: FnMut(usize, T) -> L::Input,
        A: Fn(T, &L::Command) -> P::Input,
    {
        let t = self.time();
        let h: T = lit(self.step);
        self.messages.clear();
        for ((law, x), e) in self.laws.iter().zip(&self.states).zip(&self.estimates) {
            self.messages.push(law.broadcast(&measure(x), e));
        }
        for (i, ((plant, law), (x, e))) in self
            .plants
            .iter()
            .zip(&self.laws)
            .zip(self.states.iter_mut().zip(self.estimates.iter_mut()))
            .enumerate()
        {
            self.heard.clear();
            for link in self.graph.neighbors(i) {
                if let Some(m) = self.messages.get(link.agent as usize) {
                    self.heard.push(Neighbor {
                        weight: lit(link.weight),
                        message: *m,
                    });
                }
            }
            let s = closed_loop_step(
                plant,
                law,
                t,
                h,
                x,
                e,
                &self.heard,
                &measure,
                |t| input(i, t),
                &actuate,
            );
            *x = s.state;
            *e = s.estimate;
        }
        self.count += 1;
    }

    /// One step of agents whose law reads the plant state as it is, takes no input
    /// and commands the plant's input directly.
    pub fn step(&mut self)
    where
        L: AgentLaw<T, State = P::State, Input = (), Command = P::Input>,
        P::Input: Copy,
        P::State: Copy,
    {
        self.step_with(|x| *x, |_, _| (), |_, u| *u);
    }

    /// The messages the agents would broadcast now.
    pub fn messages<M>(&self, measure: M) -> Vec<L::Message>
    where
        M: Fn(&P::State) -> L::State,
    {
        self.laws
            .iter()
            .zip(&self.states)
            .zip(&self.estimates)
            .map(|((law, x), e)| law.broadcast(&measure(x), e))
            .collect()
    }

    /// The neighbours agent `i` hears, given everyone's messages.
    pub fn neighbours_of(&self, i: usize, messages: &[L::Message]) -> Vec<Neighbor<T, L::Message>> {
        self.graph
            .neighbors(i)
            .iter()
            .filter_map(|l| {
                messages.get(l.agent as usize).map(|m| Neighbor {
                    weight: lit(l.weight),
                    message: *m,
                })
            })
            .collect()
    }

    /// A certificate's figures over the network: `view(i)` is what the observer knows
    /// of agent `i`; neighbours in index order.
    pub fn figures<C, V>(&self, certificate: &C, view: V) -> Figures<T>
    where
        C: Certificate<T>,
        V: Fn(usize) -> C::Agent,
    {
        let agents: Vec<C::Agent> = (0..self.len()).map(view).collect();
        let mut sums = C::Sums::default();
        for (i, own) in agents.iter().enumerate() {
            let links = self.graph.neighbors(i);
            certificate.accumulate(
                &mut sums,
                own,
                links.iter().filter_map(|l| {
                    agents
                        .get(l.agent as usize)
                        .map(|a| (lit::<T>(l.weight), a))
                }),
            );
        }
        certificate.figures(&sums)
    }
}

/// A chaser under its law pursuing an evader that follows its own plan; the chaser
/// observes the evader (its exogenous input) at every stage of its step, the evader's
/// state integrated exactly to the stage time.
#[derive(Clone, Debug)]
pub struct Pursuit<T: Real, P: Plant<T>, L: AgentLaw<T>, E: Plant<T>, U, O> {
    /// The chaser's plant.
    pub plant: P,
    /// The chaser's law.
    pub law: L,
    /// The chaser's state.
    pub chaser: P::State,
    /// The chaser's estimates.
    pub estimate: L::Estimate,
    /// The evader's plant.
    pub evader_plant: E,
    /// The evader's state.
    pub evader: E::State,
    /// The evader's plan: its input at time `t`.
    pub plan: U,
    /// What the chaser measures of an evader at time `t` in a state.
    pub observe: O,
    step: f64,
    count: u64,
}

impl<T, P, L, E, U, O> Pursuit<T, P, L, E, U, O>
where
    T: Real,
    P: Plant<T>,
    L: AgentLaw<T, State = P::State, Command = P::Input, Message = ()>,
    L::Estimate: Manifold<T, Tangent = L::Estimate>,
    P::State: Copy,
    P::Input: Copy,
    E: Plant<T>,
    U: Fn(T) -> E::Input,
    O: Fn(T, &E::State) -> L::Input,
{
    /// The pursuit at time 0, stepped by `step` \[s\].
    ///
    /// # Errors
    /// [`HarnessError::Step`] unless the step is finite and positive.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        plant: P,
        law: L,
        chaser: P::State,
        estimate: L::Estimate,
        evader_plant: E,
        evader: E::State,
        plan: U,
        observe: O,
        step: f64,
    ) -> Result<Self, HarnessError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(HarnessError::Step);
        }
        Ok(Self {
            plant,
            law,
            chaser,
            estimate,
            evader_plant,
            evader,
            plan,
            observe,
            step,
            count: 0,
        })
    }

    /// The time \[s\].
    #[allow(clippy::cast_precision_loss)]
    pub fn time(&self) -> T {
        lit(self.count as f64 * self.step)
    }

    /// What the chaser measures now.
    pub fn observation(&self) -> L::Input {
        (self.observe)(self.time(), &self.evader)
    }

    /// The evader's state at `t0 + dt` from its state at `t0` (one RK4 step).
    fn evader_at(&self, t0: T, dt: T) -> E::State {
        if dt == T::zero() {
            return self.evader;
        }
        rk4(&self.evader, t0, dt, |t, x| {
            self.evader_plant.derivative(t, x, &(self.plan)(t))
        })
    }

    /// One step of the chaser and the evader.
    pub fn step(&mut self) {
        let t = self.time();
        let h: T = lit(self.step);
        let s = closed_loop_step(
            &self.plant,
            &self.law,
            t,
            h,
            &self.chaser,
            &self.estimate,
            &[],
            |x| *x,
            |tau| (self.observe)(tau, &self.evader_at(t, tau - t)),
            |_, u| *u,
        );
        self.evader = self.evader_at(t, h);
        self.chaser = s.state;
        self.estimate = s.estimate;
        self.count += 1;
    }
}

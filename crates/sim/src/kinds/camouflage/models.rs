//! The chaser's and the evader's dynamics in the simulator: the vehicle of each
//! dimension, the chaser's law reading its target from the evader's broadcast, and the
//! evader's open-loop plan.

use std::fmt::Debug;
use std::marker::PhantomData;
use std::sync::Arc;

use formation_extremum::camouflage::Target;
use formation_extremum::spatial::{SpatialState, SpatialVehicle, heading};
use formation_extremum::unicycle::{Unicycle, UnicycleState};
use formation_law::{AgentLaw, Manifold, Neighbor, Output, Plant, VectorSpace};
use formation_so3::nalgebra::{SVector, Vector2, Vector3};

use super::{SCHEMA, TurnSpec};
use crate::agent::{AgentCore, Ending};
use crate::kinds::MessageSchema;
use crate::kinds::disturbance::Disturbance;
use crate::kinds::vehicle::{Model, Vehicle};

/// A constant-speed vehicle of the pursuit, in `ℝᴺ`.
pub trait Body<const N: usize>: Send + Sync + Debug + 'static {
    /// Its plant.
    type Plant: Plant<f64, State = Self::State, Input = Self::Command> + Copy + Send + Sync + Debug;
    /// Its state.
    type State: Manifold<f64, Tangent: Send> + Send + Debug;
    /// Its turning rates.
    type Command: VectorSpace<f64> + Send + Debug;

    /// The position \[m\].
    fn position(x: &Self::State) -> SVector<f64, N>;
    /// The unit heading.
    fn heading(x: &Self::State) -> SVector<f64, N>;
    /// Appends the state words.
    fn state_words(x: &Self::State, out: &mut Vec<f64>);
    /// Appends the command words.
    fn command_words(u: &Self::Command, out: &mut Vec<f64>);
    /// The evader's plan at `t`.
    fn plan(turns: &[TurnSpec; 2], t: f64) -> Self::Command;

    /// What a chaser measures of a vehicle at `x` moving at `speed`.
    fn target(x: &Self::State, speed: f64) -> Target<f64, N> {
        Target {
            position: Self::position(x),
            velocity: Self::heading(x) * speed,
        }
    }
}

/// The unicycle of (4.130).
#[derive(Debug)]
pub struct Planar;

impl Body<2> for Planar {
    type Plant = Unicycle<f64>;
    type State = UnicycleState<f64>;
    type Command = f64;

    fn position(x: &UnicycleState<f64>) -> Vector2<f64> {
        x.0
    }

    fn heading(x: &UnicycleState<f64>) -> Vector2<f64> {
        let (s, c) = x.1.0.sin_cos();
        Vector2::new(c, s)
    }

    fn state_words(x: &UnicycleState<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(&[x.0.x, x.0.y, x.1.0]);
    }

    fn command_words(u: &f64, out: &mut Vec<f64>) {
        out.push(*u);
    }

    fn plan(turns: &[TurnSpec; 2], t: f64) -> f64 {
        turns[0].at(t)
    }
}

/// The natural-frame vehicle in space.
#[derive(Debug)]
pub struct Spatial;

impl Body<3> for Spatial {
    type Plant = SpatialVehicle<f64>;
    type State = SpatialState<f64>;
    type Command = Vector2<f64>;

    fn position(x: &SpatialState<f64>) -> Vector3<f64> {
        x.0
    }

    fn heading(x: &SpatialState<f64>) -> Vector3<f64> {
        heading(&x.1)
    }

    fn state_words((p, q): &SpatialState<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(&[p.x, p.y, p.z, q.w, q.i, q.j, q.k]);
    }

    fn command_words(u: &Vector2<f64>, out: &mut Vec<f64>) {
        out.extend_from_slice(u.as_slice());
    }

    fn plan(turns: &[TurnSpec; 2], t: f64) -> Vector2<f64> {
        Vector2::new(turns[0].at(t), turns[1].at(t))
    }
}

/// What a vehicle of the pursuit broadcasts: its position and velocity at `time`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sighting<const N: usize> {
    /// \[m\]
    pub position: SVector<f64, N>,
    /// \[m/s\]
    pub velocity: SVector<f64, N>,
    /// When \[s\].
    pub time: f64,
}

/// A chaser law whose target is the evader's latest broadcast, dead-reckoned to the
/// time of each evaluation.
#[derive(Debug)]
pub struct Observing<L, B, const N: usize> {
    law: L,
    speed: f64,
    body: PhantomData<fn() -> B>,
}

impl<L, B, const N: usize> AgentLaw<f64> for Observing<L, B, N>
where
    B: Body<N>,
    L: AgentLaw<f64, State = B::State, Input = Target<f64, N>, Message = (), Command = B::Command>,
    L::Estimate: VectorSpace<f64>,
{
    type State = B::State;
    type Input = ();
    type Estimate = L::Estimate;
    type Message = Sighting<N>;
    type Command = B::Command;

    #[inline]
    fn output(
        &self,
        t: f64,
        own: &B::State,
        _input: &(),
        estimate: &L::Estimate,
        neighbours: &[Neighbor<f64, Sighting<N>>],
    ) -> Output<B::Command, L::Estimate> {
        match neighbours.first() {
            Some(n) => {
                let m = &n.message;
                let target = Target {
                    position: m.position + m.velocity * (t - m.time),
                    velocity: m.velocity,
                };
                self.law.output(t, own, &target, estimate, &[])
            }
            None => Output {
                command: VectorSpace::zeros(),
                estimate_rate: VectorSpace::zeros(),
            },
        }
    }

    #[inline]
    fn broadcast(&self, own: &B::State, _estimate: &L::Estimate) -> Sighting<N> {
        Sighting {
            position: B::position(own),
            velocity: B::heading(own) * self.speed,
            time: 0.0,
        }
    }

    fn constrain(&self, estimate: &mut L::Estimate) {
        self.law.constrain(estimate);
    }
}

/// The evader's open-loop plan.
#[derive(Debug)]
pub struct Plan<B, const N: usize> {
    turns: [TurnSpec; 2],
    speed: f64,
    body: PhantomData<fn() -> B>,
}

impl<B: Body<N>, const N: usize> AgentLaw<f64> for Plan<B, N> {
    type State = B::State;
    type Input = ();
    type Estimate = ();
    type Message = Sighting<N>;
    type Command = B::Command;

    #[inline]
    fn output(
        &self,
        t: f64,
        _own: &B::State,
        _input: &(),
        _estimate: &(),
        _neighbours: &[Neighbor<f64, Sighting<N>>],
    ) -> Output<B::Command, ()> {
        Output {
            command: B::plan(&self.turns, t),
            estimate_rate: (),
        }
    }

    #[inline]
    fn broadcast(&self, own: &B::State, _estimate: &()) -> Sighting<N> {
        Sighting {
            position: B::position(own),
            velocity: B::heading(own) * self.speed,
            time: 0.0,
        }
    }
}

/// How the estimates of a pursuit's agent are written.
pub trait FilterWords {
    /// Appends the words.
    fn words(&self, out: &mut Vec<f64>);
}

impl FilterWords for () {
    fn words(&self, _out: &mut Vec<f64>) {}
}

impl FilterWords for formation_extremum::camouflage::CamouflageFilter<f64> {
    fn words(&self, out: &mut Vec<f64>) {
        out.push(self.cost);
    }
}

/// The glue of either agent: its body, its law, the wire words
/// `(position, velocity, time)` padded to ℝ³.
pub struct PursuitModel<L, B, const N: usize> {
    /// Whether the pair records a filter word the evader fills with 0.
    pad_filter: bool,
    /// The chaser's capture radius \[m\] (none for the evader).
    capture_radius: Option<f64>,
    law: PhantomData<fn() -> (L, B)>,
}

impl<L, B, const N: usize> Debug for PursuitModel<L, B, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PursuitModel")
            .field("pad_filter", &self.pad_filter)
            .field("capture_radius", &self.capture_radius)
            .finish()
    }
}

impl<L, B, const N: usize> Model for PursuitModel<L, B, N>
where
    B: Body<N>,
    L: AgentLaw<f64, State = B::State, Input = (), Message = Sighting<N>, Command = B::Command>
        + Send
        + Sync
        + Debug
        + 'static,
    L::Estimate: FilterWords,
{
    type Plant = B::Plant;
    type Law = L;
    type Source = ();

    #[inline]
    fn measure(&self, _t: f64, x: &B::State) -> B::State {
        *x
    }

    #[inline]
    fn input(&self, _source: &mut (), _t: f64) {}

    #[inline]
    fn actuate(&self, _t: f64, u: &B::Command, _disturbance: &Vector3<f64>) -> B::Command {
        *u
    }

    fn schema(&self) -> MessageSchema {
        SCHEMA
    }

    fn encode(&self, law: &L, t: f64, x: &B::State, e: &L::Estimate, words: &mut [f64]) {
        let m = law.broadcast(x, e);
        let [p, v] = [m.position, m.velocity].map(|w| {
            let mut out = [0.0; 3];
            for (o, c) in out.iter_mut().zip(w.iter()) {
                *o = *c;
            }
            out
        });
        for (w, c) in words.iter_mut().zip(p.into_iter().chain(v).chain([t])) {
            *w = c;
        }
    }

    fn decode(&self, words: &[f64]) -> Sighting<N> {
        let w = |i: usize| words.get(i).copied().unwrap_or(0.0);
        Sighting {
            position: SVector::from_fn(|i, _| w(i)),
            velocity: SVector::from_fn(|i, _| w(3 + i)),
            time: w(6),
        }
    }

    fn state_words(&self, _t: f64, x: &B::State, out: &mut Vec<f64>) {
        B::state_words(x, out);
    }

    fn command_words(&self, u: &B::Command, out: &mut Vec<f64>) {
        B::command_words(u, out);
    }

    fn estimate_words(&self, e: &L::Estimate, out: &mut Vec<f64>) {
        let before = out.len();
        e.words(out);
        if self.pad_filter && out.len() == before {
            out.push(0.0);
        }
    }

    /// Capture: the chaser within its capture radius of the evader, whose position it
    /// knows as it steers by it (the last broadcast, dead-reckoned to `t`).
    fn ending(&self, t: f64, x: &B::State, heard: &[Neighbor<f64, Sighting<N>>]) -> Option<Ending> {
        let radius = self.capture_radius?;
        let m = &heard.first()?.message;
        let evader = m.position + m.velocity * (t - m.time);
        let distance = (B::position(x) - evader).norm();
        (distance < radius).then(|| Ending {
            kind: CAPTURED,
            detail: format!(
                "the chaser is {distance:.6} m from the evader, within the capture radius {radius} m"
            ),
        })
    }
}

/// The event of a capture.
pub const CAPTURED: &str = "captured";

/// The chaser: `law` (its target the evader's broadcast) on `plant` at `state`,
/// ending the run once within `capture_radius` \[m\] of the evader.
pub fn chaser<B, L, const N: usize>(
    plant: B::Plant,
    law: L,
    (speed, capture_radius): (f64, f64),
    state: B::State,
    estimate: L::Estimate,
) -> Box<dyn AgentCore>
where
    B: Body<N>,
    L: AgentLaw<f64, State = B::State, Input = Target<f64, N>, Message = (), Command = B::Command>
        + Send
        + Sync
        + Debug
        + 'static,
    L::Estimate: VectorSpace<f64>
        + Manifold<f64, Tangent = L::Estimate>
        + FilterWords
        + Send
        + Debug
        + 'static,
{
    Box::new(Vehicle::new(
        Arc::new(PursuitModel::<Observing<L, B, N>, B, N> {
            pad_filter: false,
            capture_radius: Some(capture_radius),
            law: PhantomData,
        }),
        plant,
        Arc::new(Observing {
            law,
            speed,
            body: PhantomData,
        }),
        (),
        Disturbance::None,
        state,
        estimate,
        VectorSpace::zeros(),
        1,
    ))
}

/// The evader on `plant` at `state`, turning by `turns`; `pad_filter`: it records a 0
/// where the chaser records its filter.
pub fn evader<B: Body<N>, const N: usize>(
    plant: B::Plant,
    speed: f64,
    turns: [TurnSpec; 2],
    state: B::State,
    pad_filter: bool,
) -> Box<dyn AgentCore> {
    Box::new(Vehicle::new(
        Arc::new(PursuitModel::<Plan<B, N>, B, N> {
            pad_filter,
            capture_radius: None,
            law: PhantomData,
        }),
        plant,
        Arc::new(Plan {
            turns,
            speed,
            body: PhantomData,
        }),
        (),
        Disturbance::None,
        state,
        (),
        VectorSpace::zeros(),
        1,
    ))
}

//! Laws that measure a field, and the adapter that reads the field for them.
//!
//! A seeking law takes its field reading as its exogenous input
//! ([`formation_law::AgentLaw::Input`] `= T`): on a vehicle the reading comes from the
//! sensor. [`SensingLaw`] adds where that sensor is ([`SensingLaw::sensor`]) and, for
//! laws whose message carries something of the reading, how to broadcast with it
//! ([`SensingLaw::broadcast_measured`]).
//!
//! [`Sensed`] pairs a law with a [`Field`]: it is itself an `AgentLaw` with no input,
//! which evaluates the field at the sensor for every call, so a simulator or the
//! closed-loop integrator ([`formation_law::integrator::closed_loop_step`]) reads the
//! field at every Runge–Kutta stage, in continuous time, and the broadcast carries the
//! reading at the state it is made from.
//!
//! # NaN policy
//! An agent without a sensor reads NaN; so does a field that returns a non-finite
//! value. Every seeking law of the crate treats a non-finite reading as a dropout
//! (documented on each law): the command stays finite.

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::SVector;

use crate::field::Field;

/// A law whose input is a field reading taken by a sensor at a point of `ℝᴺ`.
pub trait SensingLaw<T: Real, const N: usize>: AgentLaw<T, Input = T> {
    /// Where the sensor is when the agent is at `own`; `None` for an agent without one.
    fn sensor(&self, own: &Self::State) -> Option<SVector<T, N>>;

    /// The message, given the reading too. The default is
    /// [`AgentLaw::broadcast`], for laws whose message does not depend on the reading.
    fn broadcast_measured(
        &self,
        own: &Self::State,
        reading: &T,
        estimate: &Self::Estimate,
    ) -> Self::Message {
        let _ = reading;
        self.broadcast(own, estimate)
    }
}

/// A [`SensingLaw`] reading a [`Field`] at its sensor: an `AgentLaw` with no input.
///
/// # Examples
/// ```
/// use formation_extremum::field::Quadratic;
/// use formation_extremum::{Goal, gradient::GradientSeeker};
/// use formation_extremum::dither::{Dither, Tone};
/// use formation_extremum::sensing::Sensed;
/// use formation_law::AgentLaw;
/// use nalgebra::Vector2;
///
/// let dither = Dither::try_new([Some(Tone::sine(0.1, 30.0)?), Some(Tone::cosine(0.1, 30.0)?)])?;
/// let law = GradientSeeker::<f64, 2>::builder(1.0, Goal::Maximize, dither).build()?;
/// let agent = Sensed::new(law, Quadratic::<f64, 2>::thesis_example());
/// let own = Vector2::zeros();
/// let estimate = agent.law.initial_estimate(&own, 0.0, &Vector2::zeros());
/// let out = agent.output(0.0, &own, &(), &estimate, &[]);
/// assert!(out.command.iter().all(|u| u.is_finite()));
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensed<L, F, const N: usize> {
    /// The law.
    pub law: L,
    /// The field it reads.
    pub field: F,
}

impl<L, F, const N: usize> Sensed<L, F, N> {
    /// `law` reading `field`.
    pub fn new(law: L, field: F) -> Self {
        Self { law, field }
    }
}

impl<L, F, const N: usize> Sensed<L, F, N> {
    /// The reading at the sensor of an agent at `own` (NaN without a sensor).
    #[inline]
    pub fn reading<T: Real>(&self, own: &L::State) -> T
    where
        L: SensingLaw<T, N>,
        F: Field<T, N>,
    {
        match self.law.sensor(own) {
            Some(p) => self.field.value(&p),
            None => T::lit(f64::NAN),
        }
    }
}

impl<T: Real, L: SensingLaw<T, N>, F: Field<T, N>, const N: usize> AgentLaw<T> for Sensed<L, F, N> {
    type State = L::State;
    type Input = ();
    type Estimate = L::Estimate;
    type Message = L::Message;
    type Command = L::Command;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &L::State,
        _input: &(),
        estimate: &L::Estimate,
        neighbours: &[Neighbor<T, L::Message>],
    ) -> Output<L::Command, L::Estimate> {
        self.law
            .output(t, own, &self.reading(own), estimate, neighbours)
    }

    #[inline]
    fn broadcast(&self, own: &L::State, estimate: &L::Estimate) -> L::Message {
        self.law
            .broadcast_measured(own, &self.reading(own), estimate)
    }

    #[inline]
    fn constrain(&self, estimate: &mut L::Estimate) {
        self.law.constrain(estimate);
    }
}

//! Cooperative source seeking with spatial vehicles.

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::{Vector2, Vector3};

use super::{SpatialState, heading};
use crate::cooperative::{
    Core, CostPoint, FormationCost, SeekingFilters, SeekingMessage, SignalFilter,
    SourceSeekingError, seeking_certificate,
};
use crate::error::positive;
use crate::saturation::saturate;
use crate::seeker::Goal;
use crate::sensing::SensingLaw;

/// The cooperative source seeking of [`SourceSeeking`](crate::unicycle::SourceSeeking)
/// on a [`SpatialVehicle`](super::SpatialVehicle): the measured signal, the formation
/// cost and the distributed filter are the same (4.118)–(4.120), with the sensor `q`
/// ahead along the heading; each of the two turning rates carries its own heading
/// dither, at two distinct frequencies so that the demodulations tell the directions
/// apart:
/// ```text
/// u = a₁ω₁ cos(ω₁t) + (c − d ξ) ξ sin(ω₁t)       towards y   [rad/s]
/// v = a₂ω₂ cos(ω₂t) + (c − d ξ) ξ sin(ω₂t)       towards z
/// ```
/// To first order the heading moves by `a₁ sin(ω₁t) y + a₂ sin(ω₂t) z`, so the sensor
/// reads `q ∇f · (a₁ sin(ω₁t) y + a₂ sin(ω₂t) z)` on top of the slow signal, and each
/// demodulation turns the heading towards the gradient's component on its axis.
///
/// # NaN policy
/// As the planar law: a non-finite reading is a dropout.
///
/// # Examples
/// ```
/// use formation_extremum::spatial::SpatialSourceSeeking;
/// let law = SpatialSourceSeeking::<f64>::builder([1.0, 1.0], [60.0, 73.0], 20.0, 1.0)
///     .sensor_offset(0.1)
///     .build()?;
/// assert!(SpatialSourceSeeking::<f64>::builder([1.0, 1.0], [60.0, 60.0], 20.0, 1.0).build().is_err());
/// # Ok::<(), formation_extremum::unicycle::SourceSeekingError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialSourceSeeking<T> {
    core: Core<T, 3>,
    amplitude: [T; 2],
    frequency: [T; 2],
    turn_limit: Option<T>,
}

/// Builds a [`SpatialSourceSeeking`] law.
#[derive(Clone, Copy, Debug)]
pub struct SpatialSourceSeekingBuilder<T> {
    law: SpatialSourceSeeking<T>,
}

impl<T: Real> SpatialSourceSeekingBuilder<T> {
    /// The damping gain `d ≥ 0` (default 0).
    #[must_use]
    pub fn damping(mut self, d: T) -> Self {
        self.law.core.damping = d;
        self
    }

    /// The goal (default [`Goal::Maximize`]).
    #[must_use]
    pub fn goal(mut self, goal: Goal) -> Self {
        self.law.core.goal = goal;
        self
    }

    /// The sensor's distance `q ≥ 0` \[m\] ahead of the centre (default 0).
    #[must_use]
    pub fn sensor_offset(mut self, q: T) -> Self {
        self.law.core.offset = q;
        self
    }

    /// An agent without a field sensor.
    #[must_use]
    pub fn blind(mut self) -> Self {
        self.law.core.sighted = false;
        self
    }

    /// The derivative filter with bandwidth `b` in place of the high-pass filter.
    #[must_use]
    pub fn derivative(mut self, bandwidth: T) -> Self {
        self.law.core.filter = SignalFilter::Derivative { bandwidth };
        self
    }

    /// The formation cost (default none).
    #[must_use]
    pub fn formation(mut self, cost: FormationCost<T, 3>) -> Self {
        self.law.core.formation = cost;
        self
    }

    /// Where the formation cost is evaluated (default [`CostPoint::Sensor`]).
    #[must_use]
    pub fn cost_point(mut self, point: CostPoint) -> Self {
        self.law.core.cost_point = point;
        self
    }

    /// Saturate each turning rate at `±limit` \[rad/s\].
    #[must_use]
    pub fn turn_limit(mut self, limit: T) -> Self {
        self.law.turn_limit = Some(limit);
        self
    }

    /// The law.
    ///
    /// # Errors
    /// As [`SourceSeekingBuilder::build`](crate::unicycle::SourceSeekingBuilder::build);
    /// [`SourceSeekingError::SameFrequency`] if the two frequencies are equal.
    pub fn build(self) -> Result<SpatialSourceSeeking<T>, SourceSeekingError> {
        let mut law = self.law;
        law.core = law.core.validate()?;
        for a in law.amplitude {
            positive("amplitude", a)?;
        }
        for w in law.frequency {
            positive("frequency", w)?;
        }
        let [w1, w2] = law.frequency;
        if (w1 - w2).abs() <= w1.max(w2) * T::lit(1e-6) {
            return Err(SourceSeekingError::SameFrequency {
                frequency: crate::error::to_f64(w1),
            });
        }
        law.turn_limit = law
            .turn_limit
            .map(|v| positive("turn_limit", v))
            .transpose()?;
        Ok(law)
    }
}

impl<T: Real> SpatialSourceSeeking<T> {
    /// A builder with the two heading dithers (amplitudes `a₁, a₂ > 0` \[rad\],
    /// frequencies `ω₁ ≠ ω₂` \[rad/s\]), the steering gain `c > 0` and the high-pass
    /// filter's cutoff `h > 0` \[rad/s\].
    pub fn builder(
        amplitude: [T; 2],
        frequency: [T; 2],
        steering: T,
        high_pass: T,
    ) -> SpatialSourceSeekingBuilder<T> {
        SpatialSourceSeekingBuilder {
            law: Self {
                core: Core {
                    steering,
                    damping: T::zero(),
                    goal: Goal::Maximize,
                    filter: SignalFilter::HighPass { cutoff: high_pass },
                    offset: T::zero(),
                    sighted: true,
                    formation: FormationCost::None,
                    cost_point: CostPoint::Sensor,
                },
                amplitude,
                frequency,
                turn_limit: None,
            },
        }
    }

    /// The point `r + q x` ahead of the centre.
    #[inline]
    pub fn sensor_point(&self, own: &SpatialState<T>) -> Vector3<T> {
        own.0 + heading(&own.1) * self.core.offset
    }

    /// The filters at rest on the first reading and the formation cost.
    pub fn initial_estimate(
        &self,
        own: &SpatialState<T>,
        reading: T,
        neighbours: &[Neighbor<T, SeekingMessage<T, 3>>],
    ) -> SeekingFilters<T> {
        self.core
            .at_rest(&own.0, &self.sensor_point(own), reading, neighbours)
    }
}

impl<T: Real> AgentLaw<T> for SpatialSourceSeeking<T> {
    type State = SpatialState<T>;
    type Input = T;
    type Estimate = SeekingFilters<T>;
    type Message = SeekingMessage<T, 3>;
    type Command = Vector2<T>;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &SpatialState<T>,
        reading: &T,
        filters: &SeekingFilters<T>,
        neighbours: &[Neighbor<T, SeekingMessage<T, 3>>],
    ) -> Output<Vector2<T>, SeekingFilters<T>> {
        let s = self.core.signals(
            &own.0,
            &self.sensor_point(own),
            *reading,
            filters,
            neighbours,
        );
        let [a1, a2] = self.amplitude;
        let [w1, w2] = self.frequency;
        let mut turn = Vector2::new(
            self.core.turn(a1, w1, t, s.xi),
            self.core.turn(a2, w2, t, s.xi),
        );
        if let Some(l) = self.turn_limit {
            turn = turn.map(|x| saturate(x, l));
        }
        Output {
            command: turn,
            estimate_rate: s.rates,
        }
    }

    /// The message without a reading (zero field innovation); a vehicle broadcasts
    /// with [`SensingLaw::broadcast_measured`].
    #[inline]
    fn broadcast(
        &self,
        own: &SpatialState<T>,
        _filters: &SeekingFilters<T>,
    ) -> SeekingMessage<T, 3> {
        self.core.message(&own.0, T::zero())
    }
}

impl<T: Real> SensingLaw<T, 3> for SpatialSourceSeeking<T> {
    #[inline]
    fn sensor(&self, own: &SpatialState<T>) -> Option<Vector3<T>> {
        self.core.sighted.then(|| self.sensor_point(own))
    }

    #[inline]
    fn broadcast_measured(
        &self,
        own: &SpatialState<T>,
        reading: &T,
        filters: &SeekingFilters<T>,
    ) -> SeekingMessage<T, 3> {
        self.core
            .message(&own.0, self.core.field_innovation(*reading, filters.field))
    }
}

seeking_certificate!(SpatialSourceSeeking, 3);

//! Cooperative source seeking with unicycles (4.118)–(4.120).

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::Vector2;

use super::UnicycleState;
use crate::cooperative::{
    Core, CostPoint, FormationCost, SeekingFilters, SeekingMessage, SignalFilter,
    SourceSeekingError, seeking_certificate,
};
use crate::error::positive;
use crate::saturation::saturate;
use crate::seeker::Goal;
use crate::sensing::SensingLaw;

/// Cooperative extremum seeking of one unicycle at constant speed, steered by its
/// turning rate only, with a field sensor `q` ahead of its centre, a distributed
/// high-pass filter and a formation cost (4.118)–(4.120):
/// ```text
/// ṙᵢ = U e^{jθᵢ}
/// θ̇ᵢ = aω cos(ωt) + (c − d ξᵢ) ξᵢ sin(ωt)                         [rad/s]
/// Jᵢ = f(rᵢ + q e^{jθᵢ}) − β Σⱼ aᵢⱼ φ(pᵢ, rⱼ)                      (4.119)
/// ξᵢ = Jᵢ − wᵢ,   ẇᵢ = h ξᵢ + Σⱼ aᵢⱼ (ξᵢ − ξⱼ)                      (4.120)
/// ```
/// The thesis's `eᵢ` is `wᵢ − f^ext`; `f(·)` is the measured field, for (4.119)
/// `f^ext − α‖p − r^ext‖²`. The field term runs through the distributed filter and
/// its innovation is broadcast; the formation term through the same filter without
/// the consensus sum (see [`SeekingFilters`]). The vehicle is the
/// [`Unicycle`](super::Unicycle).
///
/// Averaged (4.121)–(4.127) for one vehicle in the isotropic field
/// `f* − α‖r − r*‖²`, it circles the source at the radius
/// `ρ = √(U J₀(a) / (2cαq J₁(a)))` (4.128), stable when `d > 0` satisfies the
/// conditions of [`orbit`](super::orbit); with `d = 0` the linearized averaged system
/// is only a centre and the vehicle wanders around the source.
///
/// Options: [`Goal::Minimize`] turns the law to a minimum; a blind agent (no field
/// sensor, Fig. 4.9) follows through the formation cost; with the sensor at the centre
/// (`q = 0`, Fig. 4.11) use [`SignalFilter::Derivative`]; the formation cost can be
/// evaluated at the centre, as (4.118) writes, or at the sensor point (the default,
/// see [`CostPoint`]).
///
/// # Misprints
/// - (4.118) writes the measured cost with `‖rᵢ + q e^{jθᵢ} + r^ext‖²`, (4.119) with
///   `− r^ext`: it is `‖rᵢ + q e^{jθᵢ} − r^ext‖`, the distance from the sensor to the
///   source.
/// - (4.123) drops the overall minus sign of `ξᵢ` that (4.118) has.
/// - (4.126): the third average is `−J₁(a) sin θ̃`, not `−J₁(a)`; (4.127) then carries
///   the `sin θ̃`.
/// - (4.127): the damping term reads `c + 2d(α(q² + ρ²) + e)`, not
///   `c + 2d(α(q² + ρ²)) + e`, and the whole bracket of `ė` is multiplied by `h`.
///
/// # NaN policy
/// Gains are validated by the builder. A non-finite reading is a dropout: the field
/// innovation is zero, the field filter holds, the formation term still acts.
///
/// # Examples
/// ```
/// use formation_extremum::unicycle::{SourceSeeking, UnicycleState};
/// use formation_law::{AgentLaw, Circle};
/// use nalgebra::Vector2;
/// // Section 4.5: sin(60t), q = 0.1 m, filter constant 1
/// let law = SourceSeeking::<f64>::builder(1.0, 60.0, 20.0, 1.0).sensor_offset(0.1).build()?;
/// let own: UnicycleState<f64> = (Vector2::zeros(), Circle(0.0));
/// let filters = law.initial_estimate(&own, 0.5, &[]);
/// let turn = law.output(0.0, &own, &0.5, &filters, &[]).command;
/// assert_eq!(turn, 60.0); // aω cos 0, no innovation yet
/// # Ok::<(), formation_extremum::unicycle::SourceSeekingError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceSeeking<T> {
    core: Core<T, 2>,
    amplitude: T,
    frequency: T,
    turn_limit: Option<T>,
}

/// Builds a [`SourceSeeking`] law.
#[derive(Clone, Copy, Debug)]
pub struct SourceSeekingBuilder<T> {
    core: Core<T, 2>,
    amplitude: T,
    frequency: T,
    turn_limit: Option<T>,
}

impl<T: Real> SourceSeekingBuilder<T> {
    /// The damping gain `d ≥ 0` of `−d ξ² sin(ωt)` (default 0).
    #[must_use]
    pub fn damping(mut self, d: T) -> Self {
        self.core.damping = d;
        self
    }

    /// The goal (default [`Goal::Maximize`], a source).
    #[must_use]
    pub fn goal(mut self, goal: Goal) -> Self {
        self.core.goal = goal;
        self
    }

    /// The sensor's distance `q ≥ 0` \[m\] ahead of the centre (default 0).
    #[must_use]
    pub fn sensor_offset(mut self, q: T) -> Self {
        self.core.offset = q;
        self
    }

    /// An agent without a field sensor: it seeks through the formation cost only.
    #[must_use]
    pub fn blind(mut self) -> Self {
        self.core.sighted = false;
        self
    }

    /// The derivative filter with bandwidth `b` in place of the high-pass filter.
    #[must_use]
    pub fn derivative(mut self, bandwidth: T) -> Self {
        self.core.filter = SignalFilter::Derivative { bandwidth };
        self
    }

    /// The formation cost (default none).
    #[must_use]
    pub fn formation(mut self, cost: FormationCost<T, 2>) -> Self {
        self.core.formation = cost;
        self
    }

    /// Where the formation cost is evaluated (default [`CostPoint::Sensor`]).
    #[must_use]
    pub fn cost_point(mut self, point: CostPoint) -> Self {
        self.core.cost_point = point;
        self
    }

    /// Saturate the turning rate at `±limit` \[rad/s\] (an actuator limit; it clips
    /// the dither too).
    #[must_use]
    pub fn turn_limit(mut self, limit: T) -> Self {
        self.turn_limit = Some(limit);
        self
    }

    /// The law.
    ///
    /// # Errors
    /// [`SourceSeekingError::Parameter`] naming the first bad parameter: `amplitude`,
    /// `frequency`, `steering`, `high_pass` (or `bandwidth`), `turn_limit` must be
    /// finite and positive; `damping`, `sensor_offset`, `formation_weight`,
    /// `formation_distance` not negative; `formation_offset` finite.
    pub fn build(self) -> Result<SourceSeeking<T>, SourceSeekingError> {
        Ok(SourceSeeking {
            core: self.core.validate()?,
            amplitude: positive("amplitude", self.amplitude)?,
            frequency: positive("frequency", self.frequency)?,
            turn_limit: self
                .turn_limit
                .map(|v| positive("turn_limit", v))
                .transpose()?,
        })
    }
}

impl<T: Real> SourceSeeking<T> {
    /// A builder with the heading dither `a sin(ωt)`: amplitude `a > 0` \[rad\] and
    /// frequency `ω > 0` \[rad/s\], the steering gain `c > 0` and the high-pass
    /// filter's cutoff `h > 0` \[rad/s\].
    pub fn builder(
        amplitude: T,
        frequency: T,
        steering: T,
        high_pass: T,
    ) -> SourceSeekingBuilder<T> {
        SourceSeekingBuilder {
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
        }
    }

    /// The dither amplitude `a` \[rad\].
    pub fn amplitude(&self) -> T {
        self.amplitude
    }

    /// The dither frequency `ω` \[rad/s\].
    pub fn frequency(&self) -> T {
        self.frequency
    }

    /// The sensor's offset `q` \[m\].
    pub fn sensor_offset(&self) -> T {
        self.core.offset
    }

    /// The point `r + q e^{jθ}` ahead of the centre.
    #[inline]
    pub fn sensor_point(&self, own: &UnicycleState<T>) -> Vector2<T> {
        let (s, c) = own.1.0.sin_cos();
        own.0 + Vector2::new(c, s) * self.core.offset
    }

    /// The filters at rest on the first reading and the formation cost with the
    /// neighbours' first messages.
    pub fn initial_estimate(
        &self,
        own: &UnicycleState<T>,
        reading: T,
        neighbours: &[Neighbor<T, SeekingMessage<T, 2>>],
    ) -> SeekingFilters<T> {
        self.core
            .at_rest(&own.0, &self.sensor_point(own), reading, neighbours)
    }
}

impl<T: Real> AgentLaw<T> for SourceSeeking<T> {
    type State = UnicycleState<T>;
    type Input = T;
    type Estimate = SeekingFilters<T>;
    type Message = SeekingMessage<T, 2>;
    type Command = T;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &UnicycleState<T>,
        reading: &T,
        filters: &SeekingFilters<T>,
        neighbours: &[Neighbor<T, SeekingMessage<T, 2>>],
    ) -> Output<T, SeekingFilters<T>> {
        let s = self.core.signals(
            &own.0,
            &self.sensor_point(own),
            *reading,
            filters,
            neighbours,
        );
        let turn = self.core.turn(self.amplitude, self.frequency, t, s.xi);
        Output {
            command: match self.turn_limit {
                Some(l) => saturate(turn, l),
                None => turn,
            },
            estimate_rate: s.rates,
        }
    }

    /// The message without a reading: the field innovation is sent as zero. A vehicle
    /// broadcasts with [`SensingLaw::broadcast_measured`].
    #[inline]
    fn broadcast(
        &self,
        own: &UnicycleState<T>,
        _filters: &SeekingFilters<T>,
    ) -> SeekingMessage<T, 2> {
        self.core.message(&own.0, T::zero())
    }
}

impl<T: Real> SensingLaw<T, 2> for SourceSeeking<T> {
    #[inline]
    fn sensor(&self, own: &UnicycleState<T>) -> Option<Vector2<T>> {
        self.core.sighted.then(|| self.sensor_point(own))
    }

    #[inline]
    fn broadcast_measured(
        &self,
        own: &UnicycleState<T>,
        reading: &T,
        filters: &SeekingFilters<T>,
    ) -> SeekingMessage<T, 2> {
        self.core
            .message(&own.0, self.core.field_innovation(*reading, filters.field))
    }
}

seeking_certificate!(SourceSeeking, 2);

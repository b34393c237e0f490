//! Motion camouflage by extremum seeking (Fig. 4.18, planar; Fig. 4.22, spatial).

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Real};
use nalgebra::{SVector, Vector2, Vector3};

use super::chaser::pursuit_figures;
use super::{CamouflageError, Target, camouflage_index};
use crate::ParameterError;
use crate::error::{positive, to_f64};
use crate::filter::HighPass;
use crate::space::linear_space;
use crate::spatial::{SpatialState, heading};
use crate::unicycle::UnicycleState;

/// The cost the chaser seeks to minimize.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CamouflageCost {
    /// The index `I = 1 − P²` of (4.131), as the thesis: zero at both camouflage
    /// states, approaching (`P = −1`) and receding (`P = +1`), so the search may settle
    /// on either.
    Index,
    /// `1 + P`: zero only when approaching along the line of sight (`I = (1 − P)(1 + P)`
    /// vanishes with it). In space the receding state attracts the search on `I`
    /// often enough that this is the default there.
    Approach,
}

impl CamouflageCost {
    /// The cost of a relative position and velocity, `None` where the index is
    /// undefined.
    #[inline]
    fn of<T: Real, const N: usize>(self, r: &SVector<T, N>, v: &SVector<T, N>) -> Option<T> {
        let m = camouflage_index(r, v).ok()?;
        Some(match self {
            Self::Index => m.index,
            Self::Approach => T::one() + m.alignment,
        })
    }
}

/// The high-pass filter state of a camouflage seeker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CamouflageFilter<T> {
    /// The low-passed cost.
    pub cost: T,
}
linear_space!(CamouflageFilter<T> { cost });

/// The loop shared by the planar and the spatial seeker.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Loop<T> {
    gain: T,
    filter: HighPass<T>,
    chaser_speed: T,
    cost: CamouflageCost,
}

impl<T: Real> Loop<T> {
    fn try_new(
        gain: T,
        high_pass: T,
        chaser_speed: T,
        cost: CamouflageCost,
    ) -> Result<Self, ParameterError> {
        Ok(Self {
            gain: positive("gain", gain)?,
            filter: HighPass::try_new(positive("high_pass", high_pass)?)?,
            chaser_speed: positive("chaser_speed", chaser_speed)?,
            cost,
        })
    }

    /// `ξ` (the high-passed cost, zero where it is undefined) and the filter's rate.
    #[inline]
    fn signal<const N: usize>(
        &self,
        position: &SVector<T, N>,
        velocity: &SVector<T, N>,
        target: &Target<T, N>,
        state: &CamouflageFilter<T>,
    ) -> (T, CamouflageFilter<T>) {
        match self
            .cost
            .of(&(position - target.position), &(velocity - target.velocity))
        {
            Some(j) => (
                self.filter.output(&state.cost, &j),
                CamouflageFilter {
                    cost: self.filter.rate(&state.cost, &j),
                },
            ),
            None => (T::zero(), CamouflageFilter { cost: T::zero() }),
        }
    }

    /// `aω cos(ωt) − k ξ sin(ωt)`: the heading dither (its rate's amplitude `aω`
    /// given) and the descent on the cost.
    #[inline]
    fn turn(&self, rate_amplitude: T, frequency: T, t: T, xi: T) -> T {
        let (s, c) = (frequency * t).sin_cos();
        rate_amplitude * c - self.gain * xi * s
    }

    fn at_rest<const N: usize>(
        &self,
        position: &SVector<T, N>,
        velocity: &SVector<T, N>,
        target: &Target<T, N>,
    ) -> CamouflageFilter<T> {
        CamouflageFilter {
            cost: self
                .cost
                .of(&(position - target.position), &(velocity - target.velocity))
                .unwrap_or_else(T::zero),
        }
    }
}

/// Motion camouflage by extremum seeking on a unicycle chaser (Fig. 4.18): the chaser
/// measures the camouflage cost (the index `I` of (4.131) from its relative position
/// and velocity, or `1 + P`, [`CamouflageCost`]), high-passes it and demodulates it
/// with its own heading dither, descending on the cost as a function of its heading:
/// ```text
/// θ̇_c = aω cos(ωt) − k ξ sin(ωt),   ξ = s/(s + h) I(θ_c, …)      [rad/s]
/// ```
/// With everything but the heading frozen, the cost is a static map of `θ_c` with its
/// minimum at the heading that points `ṙ̂` along `−r̂`; the loop is the classic
/// perturbation seeker on that map (the heading integrates the estimate's rate), and
/// tracks the minimum as the geometry moves. It needs neither the evader's plan nor
/// its speed. The thesis does not give the loop's constants; the tests state theirs.
///
/// `State`: the chaser's [`UnicycleState`]; `Input`: the evader's [`Target`];
/// `Estimate`: [`CamouflageFilter`]; `Command`: the turning rate \[rad/s\].
///
/// # NaN policy
/// Gains are validated by the builder. Where the index is undefined (capture, no
/// relative motion, a non-finite measurement) the cost is a dropout: `ξ = 0` and the
/// filter holds, so only the dither turns the chaser.
///
/// # Examples
/// ```
/// use formation_extremum::camouflage::CamouflageSeeker;
/// let law = CamouflageSeeker::<f64>::builder(0.3, 10.0, 60.0, 1.0, 0.2).build()?;
/// # Ok::<(), formation_extremum::camouflage::CamouflageError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CamouflageSeeker<T> {
    inner: Loop<T>,
    /// `aω`.
    rate_amplitude: T,
    frequency: T,
}

/// Builds a [`CamouflageSeeker`].
#[derive(Clone, Copy, Debug)]
pub struct CamouflageSeekerBuilder<T> {
    amplitude: T,
    frequency: T,
    gain: T,
    high_pass: T,
    chaser_speed: T,
    cost: CamouflageCost,
}

impl<T: Real> CamouflageSeekerBuilder<T> {
    /// The cost (default [`CamouflageCost::Index`], as the thesis).
    #[must_use]
    pub fn cost(mut self, cost: CamouflageCost) -> Self {
        self.cost = cost;
        self
    }

    /// The law.
    ///
    /// # Errors
    /// [`CamouflageError::Parameter`] naming the first of `amplitude`, `frequency`,
    /// `gain`, `high_pass`, `chaser_speed` that is not finite and positive.
    pub fn build(self) -> Result<CamouflageSeeker<T>, CamouflageError> {
        let (a, w) = (
            positive("amplitude", self.amplitude)?,
            positive("frequency", self.frequency)?,
        );
        Ok(CamouflageSeeker {
            rate_amplitude: a * w,
            frequency: w,
            inner: Loop::try_new(self.gain, self.high_pass, self.chaser_speed, self.cost)?,
        })
    }
}

impl<T: Real> CamouflageSeeker<T> {
    /// A builder with the heading dither `a sin(ωt)` (`a` \[rad\], `ω` \[rad/s\]), the
    /// gain `k > 0`, the high-pass cutoff `h > 0` \[rad/s\] and the chaser's speed
    /// `v_c` \[m/s\].
    pub fn builder(
        amplitude: T,
        frequency: T,
        gain: T,
        high_pass: T,
        chaser_speed: T,
    ) -> CamouflageSeekerBuilder<T> {
        CamouflageSeekerBuilder {
            amplitude,
            frequency,
            gain,
            high_pass,
            chaser_speed,
            cost: CamouflageCost::Index,
        }
    }

    /// The chaser's velocity `v_c (cos θ, sin θ)`.
    #[inline]
    pub fn velocity(&self, own: &UnicycleState<T>) -> Vector2<T> {
        let (s, c) = own.1.0.sin_cos();
        Vector2::new(c, s) * self.inner.chaser_speed
    }

    /// The filter at rest on the first measurement.
    pub fn initial_estimate(
        &self,
        own: &UnicycleState<T>,
        target: &Target<T, 2>,
    ) -> CamouflageFilter<T> {
        self.inner.at_rest(&own.0, &self.velocity(own), target)
    }
}

impl<T: Real> AgentLaw<T> for CamouflageSeeker<T> {
    type State = UnicycleState<T>;
    type Input = Target<T, 2>;
    type Estimate = CamouflageFilter<T>;
    type Message = ();
    type Command = T;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &UnicycleState<T>,
        target: &Target<T, 2>,
        filter: &CamouflageFilter<T>,
        _neighbours: &[Neighbor<T, ()>],
    ) -> Output<T, CamouflageFilter<T>> {
        let (xi, rate) = self
            .inner
            .signal(&own.0, &self.velocity(own), target, filter);
        Output {
            command: self.inner.turn(self.rate_amplitude, self.frequency, t, xi),
            estimate_rate: rate,
        }
    }

    #[inline]
    fn broadcast(&self, _own: &UnicycleState<T>, _filter: &CamouflageFilter<T>) {}
}

/// The certificate of the seeker: the cost it descends as the Lyapunov function
/// (averaged), the index `I` as the disagreement.
impl<T: Real> Certificate<T> for CamouflageSeeker<T> {
    type Agent = super::Pursuit<T>;
    type Sums = (T, T);

    fn accumulate<'a, I>(&self, sums: &mut (T, T), own: &'a super::Pursuit<T>, _neighbours: I)
    where
        I: Iterator<Item = (T, &'a super::Pursuit<T>)> + Clone,
    {
        let (p, i) = pursuit_figures(
            &(own.chaser.0 - own.target.position),
            &(self.velocity(&own.chaser) - own.target.velocity),
        );
        sums.0 += match self.inner.cost {
            CamouflageCost::Index => i,
            CamouflageCost::Approach => p,
        };
        sums.1 += i;
    }

    fn figures(&self, sums: &(T, T)) -> Figures<T> {
        Figures {
            lyapunov: sums.0,
            disagreement: sums.1,
        }
    }
}

/// Motion camouflage by extremum seeking in space (Fig. 4.22): the chaser is a
/// [`SpatialVehicle`](crate::spatial::SpatialVehicle) whose two turning rates carry
/// heading dithers at two distinct frequencies, each demodulating the same
/// high-passed cost:
/// ```text
/// u = a₁ω₁ cos(ω₁t) − k ξ sin(ω₁t),   v = a₂ω₂ cos(ω₂t) − k ξ sin(ω₂t)
/// ```
/// The two frequencies probe the two directions the heading can turn — the extra
/// excitation the thesis credits them with. The default cost is
/// [`CamouflageCost::Approach`] (see there why).
///
/// `State`: [`SpatialState`]; `Input`: the evader's [`Target`] in `ℝ³`; `Estimate`:
/// [`CamouflageFilter`]; `Command`: `(u, v)` \[rad/s\].
///
/// # NaN policy
/// As [`CamouflageSeeker`].
///
/// # Examples
/// ```
/// use formation_extremum::camouflage::SpatialCamouflageSeeker;
/// let law = SpatialCamouflageSeeker::<f64>::builder([0.2, 0.2], [10.0, 13.0], 200.0, 1.0, 0.2).build()?;
/// # Ok::<(), formation_extremum::camouflage::CamouflageError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialCamouflageSeeker<T> {
    inner: Loop<T>,
    /// `[a₁ω₁, a₂ω₂]`.
    rate_amplitude: [T; 2],
    frequency: [T; 2],
}

/// Builds a [`SpatialCamouflageSeeker`].
#[derive(Clone, Copy, Debug)]
pub struct SpatialCamouflageSeekerBuilder<T> {
    amplitude: [T; 2],
    frequency: [T; 2],
    gain: T,
    high_pass: T,
    chaser_speed: T,
    cost: CamouflageCost,
}

impl<T: Real> SpatialCamouflageSeekerBuilder<T> {
    /// The cost (default [`CamouflageCost::Approach`]).
    #[must_use]
    pub fn cost(mut self, cost: CamouflageCost) -> Self {
        self.cost = cost;
        self
    }

    /// The law.
    ///
    /// # Errors
    /// [`CamouflageError::Parameter`] naming the first of `amplitude`, `frequency`,
    /// `gain`, `high_pass`, `chaser_speed` that is not finite and positive;
    /// [`CamouflageError::SameFrequency`] if the two frequencies are equal.
    pub fn build(self) -> Result<SpatialCamouflageSeeker<T>, CamouflageError> {
        for a in self.amplitude {
            positive("amplitude", a)?;
        }
        for w in self.frequency {
            positive("frequency", w)?;
        }
        let ([a1, a2], [w1, w2]) = (self.amplitude, self.frequency);
        if (w1 - w2).abs() <= w1.max(w2) * T::lit(1e-6) {
            return Err(CamouflageError::SameFrequency {
                frequency: to_f64(w1),
            });
        }
        Ok(SpatialCamouflageSeeker {
            inner: Loop::try_new(self.gain, self.high_pass, self.chaser_speed, self.cost)?,
            rate_amplitude: [a1 * w1, a2 * w2],
            frequency: self.frequency,
        })
    }
}

impl<T: Real> SpatialCamouflageSeeker<T> {
    /// A builder with the two heading dithers (amplitudes \[rad\], distinct
    /// frequencies \[rad/s\]), the gain `k > 0`, the high-pass cutoff `h > 0` \[rad/s\]
    /// and the chaser's speed `v_c` \[m/s\].
    pub fn builder(
        amplitude: [T; 2],
        frequency: [T; 2],
        gain: T,
        high_pass: T,
        chaser_speed: T,
    ) -> SpatialCamouflageSeekerBuilder<T> {
        SpatialCamouflageSeekerBuilder {
            amplitude,
            frequency,
            gain,
            high_pass,
            chaser_speed,
            cost: CamouflageCost::Approach,
        }
    }

    /// The chaser's velocity `v_c x`.
    #[inline]
    pub fn velocity(&self, own: &SpatialState<T>) -> Vector3<T> {
        heading(&own.1) * self.inner.chaser_speed
    }

    /// The filter at rest on the first measurement.
    pub fn initial_estimate(
        &self,
        own: &SpatialState<T>,
        target: &Target<T, 3>,
    ) -> CamouflageFilter<T> {
        self.inner.at_rest(&own.0, &self.velocity(own), target)
    }
}

impl<T: Real> AgentLaw<T> for SpatialCamouflageSeeker<T> {
    type State = SpatialState<T>;
    type Input = Target<T, 3>;
    type Estimate = CamouflageFilter<T>;
    type Message = ();
    type Command = Vector2<T>;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &SpatialState<T>,
        target: &Target<T, 3>,
        filter: &CamouflageFilter<T>,
        _neighbours: &[Neighbor<T, ()>],
    ) -> Output<Vector2<T>, CamouflageFilter<T>> {
        let (xi, rate) = self
            .inner
            .signal(&own.0, &self.velocity(own), target, filter);
        let [a1, a2] = self.rate_amplitude;
        let [w1, w2] = self.frequency;
        Output {
            command: Vector2::new(
                self.inner.turn(a1, w1, t, xi),
                self.inner.turn(a2, w2, t, xi),
            ),
            estimate_rate: rate,
        }
    }

    #[inline]
    fn broadcast(&self, _own: &SpatialState<T>, _filter: &CamouflageFilter<T>) {}
}

/// What an observer knows of a spatial pursuit.
#[derive(Clone, Copy, Debug)]
pub struct SpatialPursuit<T> {
    /// The chaser.
    pub chaser: SpatialState<T>,
    /// The evader.
    pub target: Target<T, 3>,
}

/// As the planar seeker's certificate.
impl<T: Real> Certificate<T> for SpatialCamouflageSeeker<T> {
    type Agent = SpatialPursuit<T>;
    type Sums = (T, T);

    fn accumulate<'a, I>(&self, sums: &mut (T, T), own: &'a SpatialPursuit<T>, _neighbours: I)
    where
        I: Iterator<Item = (T, &'a SpatialPursuit<T>)> + Clone,
    {
        let (p, i) = pursuit_figures(
            &(own.chaser.0 - own.target.position),
            &(self.velocity(&own.chaser) - own.target.velocity),
        );
        sums.0 += match self.inner.cost {
            CamouflageCost::Index => i,
            CamouflageCost::Approach => p,
        };
        sums.1 += i;
    }

    fn figures(&self, sums: &(T, T)) -> Figures<T> {
        Figures {
            lyapunov: sums.0,
            disagreement: sums.1,
        }
    }
}

//! Perturbation-based (gradient) extremum seeking for holonomic agents in `ℝᴺ`, alone
//! or in a network that splits its dithers across agents: (4.113)–(4.117).
//!
//! Each agent probes its field around its estimate `θ̂ᵢ` with its dither `Sᵢ(t)`,
//! demodulates the (optionally high-passed) reading with `Mᵢ(t)` and integrates the
//! gradient estimate, blended with its neighbours' estimates:
//! ```text
//! θᵢ = θ̂ᵢ + Sᵢ(t)                                  the point probed [m]
//! yₕ = s/(s + ω_h) f(θᵢ)                            optional high-pass
//! Gᵢ = ω_l/(s + ω_l) Mᵢ(t) yₕ                       optional low-pass
//! θ̂̇ᵢ = σ K Gᵢ − κ Σⱼ aᵢⱼ (θ̂ᵢ − θ̂ⱼ)                 σ = +1 maximize, −1 minimize
//! ```
//! Averaged over the dither periods, near a quadratic extremum with Hessian `H`
//! (4.115): `θ̃̇ᵢ = σK Πᵢ H θ̃ᵢ − κ Σⱼ aᵢⱼ (θ̃ᵢ − θ̃ⱼ)` with `Πᵢ = avg Mᵢ Sᵢᵀ` diagonal,
//! one where agent `i` dithers. The network converges when `Σᵢ Πᵢ > 0` (4.117): no
//! agent needs to probe every coordinate.
//!
//! A vehicle carries the sensor to `θᵢ`: the command is the velocity
//! `u = θ̂̇ + Ṡ(t) + k_p (θ̂ + S(t) − r)` of a single integrator `ṙ = u`, so `r = θᵢ`
//! once the position has converged (exactly, from `r(0) = θᵢ(0)`, with `k_p = 0`).
//!
//! The classic one-parameter loop (demodulation `sin ωt`, gain `k`) is `K = k a/2`
//! here (the demodulation `(2/a) sin ωt` normalizes `Π` to one); its averaged rate is
//! `k a f''/2` and, on a cubic, its equilibrium is biased by `−a² f'''/(8 f'')`.
//!
//! # Misprints
//! - (4.113) prints `θ̂ = K M f(…)` for the update `θ̂̇`.
//! - (4.113)–(4.114) define `f = f* + θ̃ᵀHθ̃` and expand it with the factor ½; the
//!   averaged system (4.115) `K Π H θ̃` holds for `f = f* + ½ θ̃ᵀHθ̃`, `H` the Hessian:
//!   the reading adopted.
//! - (4.116) prints the orthogonality `avg mₖ sₗ = 0` "for `l ≠ 0`"; it is `l ≠ k`.
//! - The sign of `K` chooses a maximum or a minimum; here `K > 0` and [`Goal`] chooses.
//!
//! [`Goal`]: crate::Goal
//!
//! # NaN policy
//! Gains are validated by the builder. A non-finite reading is a dropout: the
//! high-pass filter holds its state and sees a zero output, so the gradient estimate
//! gets no innovation (the low-pass state decays towards zero) and the command stays
//! finite.

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::SVector;

use crate::dither::{Dither, DitherSignals};
use crate::error::{non_negative, positive};
use crate::filter::{HighPass, LowPass};
use crate::saturation::{EstimateBox, saturate_norm};
use crate::seeker::{Goal, SeekerError, estimate_certificate};
use crate::sensing::SensingLaw;
use crate::space::linear_space;

/// The estimates of a [`GradientSeeker`] agent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradientEstimate<T, const N: usize> {
    /// `θ̂`, the estimate of the extremum \[m\].
    pub parameter: SVector<T, N>,
    /// The high-pass filter's state (the reading's low-passed part).
    pub measurement: T,
    /// The low-pass filter's state (the filtered gradient estimate).
    pub gradient: SVector<T, N>,
}
linear_space!(GradientEstimate<T, const N: usize> { parameter, measurement, gradient });

/// Gradient extremum seeking of one holonomic agent, (4.113)–(4.117): see the
/// [module documentation](self).
///
/// `State`: the position `r` \[m\]; `Input`: the field reading; `Estimate`:
/// [`GradientEstimate`]; `Message`: `θ̂`; `Command`: the velocity \[m/s\].
///
/// # Examples
/// One agent climbing the field of Section 4.5 with a sine and a cosine:
/// ```
/// use formation_consensus::linear::SingleIntegrator;
/// use formation_extremum::dither::{Dither, Tone};
/// use formation_extremum::field::{Field, Quadratic};
/// use formation_extremum::{Goal, gradient::GradientSeeker};
/// use formation_extremum::sensing::Sensed;
/// use formation_law::integrator::closed_loop_step;
/// use nalgebra::Vector2;
///
/// let field = Quadratic::<f64, 2>::thesis_example();
/// let dither = Dither::try_new([Some(Tone::sine(0.1, 20.0)?), Some(Tone::cosine(0.1, 20.0)?)])?;
/// let law = GradientSeeker::builder(1.0, Goal::Maximize, dither).high_pass(1.0).tracking(5.0).build()?;
/// let mut r = Vector2::new(0.0, 0.1); // θ̂(0) + S(0)
/// let mut e = law.initial_estimate(&r, field.value(&r), &Vector2::zeros());
/// let agent = Sensed::new(law, field);
/// let h = 1e-2;
/// for k in 0..3000 {
///     let s = closed_loop_step(&SingleIntegrator::<2>, &agent, f64::from(k) * h, h, &r, &e, &[],
///         |r| *r, |_| (), |_, u| *u);
///     (r, e) = (s.state, s.estimate);
/// }
/// assert!((e.parameter - Vector2::new(1.0, 1.0)).norm() < 0.02);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradientSeeker<T, const N: usize> {
    gain: T,
    goal: Goal,
    dither: Dither<T, N>,
    high_pass: Option<HighPass<T>>,
    low_pass: Option<LowPass<T>>,
    consensus: T,
    tracking: T,
    bounds: Option<EstimateBox<T, N>>,
    speed_limit: Option<T>,
}

/// Builds a [`GradientSeeker`]; every option defaults to off.
#[derive(Clone, Copy, Debug)]
pub struct GradientSeekerBuilder<T, const N: usize> {
    gain: T,
    goal: Goal,
    dither: Dither<T, N>,
    high_pass: Option<T>,
    low_pass: Option<T>,
    consensus: T,
    tracking: T,
    bounds: Option<EstimateBox<T, N>>,
    speed_limit: Option<T>,
}

impl<T: Real, const N: usize> GradientSeekerBuilder<T, N> {
    /// The high-pass filter `s/(s + ω_h)` on the reading, cutoff `ω_h` \[rad/s\]
    /// (off: the reading is demodulated as it is, as in (4.113)).
    #[must_use]
    pub fn high_pass(mut self, cutoff: T) -> Self {
        self.high_pass = Some(cutoff);
        self
    }

    /// The low-pass filter `ω_l/(s + ω_l)` on the demodulated gradient, cutoff `ω_l`
    /// \[rad/s\].
    #[must_use]
    pub fn low_pass(mut self, cutoff: T) -> Self {
        self.low_pass = Some(cutoff);
        self
    }

    /// The consensus gain `κ ≥ 0` \[1/s\] on the neighbours' estimates (4.113).
    #[must_use]
    pub fn consensus(mut self, gain: T) -> Self {
        self.consensus = gain;
        self
    }

    /// The position feedback `k_p ≥ 0` \[1/s\] that brings the vehicle to `θ̂ + S`.
    #[must_use]
    pub fn tracking(mut self, gain: T) -> Self {
        self.tracking = gain;
        self
    }

    /// Keep `θ̂` in a box, with conditional integration (anti-windup).
    #[must_use]
    pub fn estimate_box(mut self, bounds: EstimateBox<T, N>) -> Self {
        self.bounds = Some(bounds);
        self
    }

    /// Saturate the commanded speed at `limit > 0` \[m/s\].
    #[must_use]
    pub fn speed_limit(mut self, limit: T) -> Self {
        self.speed_limit = Some(limit);
        self
    }

    /// The law.
    ///
    /// # Errors
    /// [`SeekerError::Parameter`] naming the first gain that is not finite and
    /// positive (`gain`, `high_pass`, `low_pass`, `speed_limit`) or is negative
    /// (`consensus`, `tracking`).
    pub fn build(self) -> Result<GradientSeeker<T, N>, SeekerError> {
        Ok(GradientSeeker {
            gain: positive("gain", self.gain)?,
            goal: self.goal,
            dither: self.dither,
            high_pass: self
                .high_pass
                .map(|c| positive("high_pass", c).and_then(HighPass::try_new))
                .transpose()?,
            low_pass: self
                .low_pass
                .map(|c| positive("low_pass", c).and_then(LowPass::try_new))
                .transpose()?,
            consensus: non_negative("consensus", self.consensus)?,
            tracking: non_negative("tracking", self.tracking)?,
            bounds: self.bounds,
            speed_limit: self
                .speed_limit
                .map(|v| positive("speed_limit", v))
                .transpose()?,
        })
    }
}

impl<T: Real, const N: usize> GradientSeeker<T, N> {
    /// A builder with the gain `K > 0`, the goal and the agent's dither.
    pub fn builder(gain: T, goal: Goal, dither: Dither<T, N>) -> GradientSeekerBuilder<T, N> {
        GradientSeekerBuilder {
            gain,
            goal,
            dither,
            high_pass: None,
            low_pass: None,
            consensus: T::zero(),
            tracking: T::zero(),
            bounds: None,
            speed_limit: None,
        }
    }

    /// The gain `K`.
    pub fn gain(&self) -> T {
        self.gain
    }

    /// The goal.
    pub fn goal(&self) -> Goal {
        self.goal
    }

    /// The dither.
    pub fn dither(&self) -> &Dither<T, N> {
        &self.dither
    }

    /// The consensus gain `κ`.
    pub fn consensus(&self) -> T {
        self.consensus
    }

    /// The estimates at rest: `θ̂ = θ̂₀`, the high-pass filter settled on the first
    /// reading (a non-finite reading leaves it at zero), no gradient yet.
    pub fn initial_estimate(
        &self,
        _own: &SVector<T, N>,
        reading: T,
        parameter: &SVector<T, N>,
    ) -> GradientEstimate<T, N> {
        GradientEstimate {
            parameter: *parameter,
            measurement: if reading.is_finite() {
                reading
            } else {
                T::zero()
            },
            gradient: SVector::zeros(),
        }
    }

    /// The diagonal of `Πᵢ` of (4.115) with the high-pass filter's in-phase gain on
    /// each tone, `ω²/(ω² + ω_h²)` (exact for sine tones, for the fundamental of a
    /// square wave): the averaged error moves as `θ̃̇ = σ K diag(π) H θ̃` near an
    /// extremum with Hessian `H` (no low-pass filter, no consensus).
    pub fn averaged_gain(&self) -> SVector<T, N> {
        let mut out = self.dither.demodulation_gain();
        if let Some(hp) = self.high_pass {
            for (o, tone) in out.iter_mut().zip(self.dither.tones().iter()) {
                if let Some(tone) = tone {
                    let w2 = tone.frequency() * tone.frequency();
                    *o *= w2 / (w2 + hp.cutoff() * hp.cutoff());
                }
            }
        }
        out
    }

    /// The high-passed reading and the measurement filter's rate (zero and zero for a
    /// dropout).
    #[inline]
    fn high_passed(&self, reading: T, state: T) -> (T, T) {
        if !reading.is_finite() {
            return (T::zero(), T::zero());
        }
        match self.high_pass {
            Some(hp) => (hp.output(&state, &reading), hp.rate(&state, &reading)),
            None => (reading, T::zero()),
        }
    }
}

/// `−κ Σⱼ aᵢⱼ (θ̂ᵢ − θ̂ⱼ)`.
#[inline]
pub(crate) fn consensus_term<T: Real, const N: usize>(
    gain: T,
    own: &SVector<T, N>,
    neighbours: &[Neighbor<T, SVector<T, N>>],
) -> SVector<T, N> {
    let mut sum = SVector::<T, N>::zeros();
    if gain > T::zero() {
        for n in neighbours {
            sum += (own - n.message) * n.weight;
        }
    }
    sum * -gain
}

/// The holonomic command `θ̂̇ + Ṡ + k_p (θ̂ + S − r)`, saturated.
#[inline]
pub(crate) fn holonomic_command<T: Real, const N: usize>(
    signals: &DitherSignals<T, N>,
    tracking: T,
    speed_limit: Option<T>,
    position: &SVector<T, N>,
    parameter: &SVector<T, N>,
    rate: &SVector<T, N>,
) -> SVector<T, N> {
    let mut u = rate + signals.rate;
    if tracking > T::zero() {
        u += (parameter + signals.probe - position) * tracking;
    }
    match speed_limit {
        Some(v) => saturate_norm(&u, v),
        None => u,
    }
}

impl<T: Real, const N: usize> AgentLaw<T> for GradientSeeker<T, N> {
    type State = SVector<T, N>;
    type Input = T;
    type Estimate = GradientEstimate<T, N>;
    type Message = SVector<T, N>;
    type Command = SVector<T, N>;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &SVector<T, N>,
        reading: &T,
        estimate: &GradientEstimate<T, N>,
        neighbours: &[Neighbor<T, SVector<T, N>>],
    ) -> Output<SVector<T, N>, GradientEstimate<T, N>> {
        let (y, measurement_rate) = self.high_passed(*reading, estimate.measurement);
        let signals = self.dither.signals(t);
        let raw = signals.demodulation * y;
        let (gradient, gradient_rate) = match self.low_pass {
            Some(lp) => (estimate.gradient, lp.rate(&estimate.gradient, &raw)),
            None => (raw, SVector::zeros()),
        };
        let mut rate = gradient * (self.goal.sign::<T>() * self.gain)
            + consensus_term(self.consensus, &estimate.parameter, neighbours);
        if let Some(b) = &self.bounds {
            rate = b.clamp_rate(&estimate.parameter, &rate);
        }
        Output {
            command: holonomic_command(
                &signals,
                self.tracking,
                self.speed_limit,
                own,
                &estimate.parameter,
                &rate,
            ),
            estimate_rate: GradientEstimate {
                parameter: rate,
                measurement: measurement_rate,
                gradient: gradient_rate,
            },
        }
    }

    #[inline]
    fn broadcast(&self, _own: &SVector<T, N>, estimate: &GradientEstimate<T, N>) -> SVector<T, N> {
        estimate.parameter
    }

    #[inline]
    fn constrain(&self, estimate: &mut GradientEstimate<T, N>) {
        if let Some(b) = &self.bounds {
            estimate.parameter = b.project(&estimate.parameter);
        }
    }
}

impl<T: Real, const N: usize> SensingLaw<T, N> for GradientSeeker<T, N> {
    /// The sensor rides at the vehicle's position.
    #[inline]
    fn sensor(&self, own: &SVector<T, N>) -> Option<SVector<T, N>> {
        Some(*own)
    }
}

estimate_certificate!(GradientSeeker);

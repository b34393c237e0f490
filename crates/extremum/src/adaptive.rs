//! Extremum seeking by adaptive localization: a holonomic agent that measures its
//! squared distance to a source (or an isotropic quadratic field) identifies the
//! source with a filtered linear regression and steers towards the estimate,
//! (4.83)–(4.112). Alone it is the loop of Fig. 4.5; in a network, a consensus term
//! blends the estimates and the dithers may be split across agents (4.106)–(4.112).
//!
//! With the squared distance `d² = ‖r − r*‖²`, `½d² = ½‖r‖² − rᵀr* + ½‖r*‖²` is linear
//! in the source `r*`. The same first-order high-pass filter `s/(s + α)` on its three
//! parts removes the constant (4.86):
//! ```text
//! η = s/(s+α) ½d²,   m = s/(s+α) ½‖r‖²,   V = s/(s+α) r,   η = m − Vᵀ r*
//! ```
//! and the estimator and the vehicle are (4.87)–(4.88), (4.106)–(4.107):
//! ```text
//! r̂̇ᵢ = −γ Vᵢ (Vᵢᵀ r̂ᵢ + ηᵢ − mᵢ) − κ Σⱼ aᵢⱼ (r̂ᵢ − r̂ⱼ)
//! ṙᵢ = −K (rᵢ − r̂ᵢ) + ζᵢ(t)                          K = diag(k₁ … k_N), ζᵢ the dither [m/s]
//! ```
//! With the filters started at rest ([`AdaptiveSeeker::initial_estimate`]) the identity
//! `η = m − Vᵀr*` holds at all times, so the error `r̃ᵢ = r̂ᵢ − r*` obeys
//! `r̃̇ᵢ = −γ VᵢVᵢᵀ r̃ᵢ − κ Σⱼ aᵢⱼ (r̃ᵢ − r̃ⱼ)` exactly: `V = ½ Σᵢ ‖r̃ᵢ‖²` never increases
//! (the certificate), whatever the dither.
//!
//! # Averaged rate
//! The dither `aₖ sin(ωₖt + φₖ)` on the velocity of coordinate `k` moves the position by
//! `1/(s + kₖ)` of it, and `V` sees `s/(s + α)` of that: an oscillation of amplitude
//! `Aₖ = aₖ ωₖ / √((kₖ² + ωₖ²)(α² + ωₖ²))`. At the equilibrium the slow part of `V` is
//! zero, so the averaged, linearized estimator is
//! ```text
//! r̃̇ᵢ = −γ χ̄ᵢ r̃ᵢ − κ Σⱼ aᵢⱼ (r̃ᵢ − r̃ⱼ),   χ̄ᵢ = diag(Aₖ²/2)   (sine tones)
//! ```
//! — (4.112) with the filters — decaying at `γ aₖ² ωₖ² / (2 (kₖ² + ωₖ²)(α² + ωₖ²))` on a
//! single agent ([`AdaptiveSeeker::averaged_rate`]). A network converges when
//! `Σᵢ χ̄ᵢ > 0` on a connected graph: every coordinate dithered by some agent.
//!
//! # Misprints
//! - (4.87) drops the regressor: the update is `r̂̇ = −γ V (Vᵀr̂ + η − m)`, as (4.88)
//!   (`r̃̇ = −γ V Vᵀ r̃`) shows.
//! - (4.91) and (4.93) drop the amplitudes `αₓ`, `α_y` on their right-hand sides (the
//!   time-domain responses are of `s/(s + α)` applied to `αₓ sin ωt`).
//! - (4.96), (4.99) and (4.100) are garbled (a factor `ωπ(1 + α²)` where the filtered
//!   dither's mean square belongs; `α²ω²` in the denominator of (4.100)). (4.89)–(4.93)
//!   treat `αₓ sin ωt` as a position offset while (4.88) adds it to the velocity; the
//!   rate above is derived for (4.88) as printed and checked by simulation. (Were the
//!   dither a position offset, the rate would be `γ a² ω² / (2 (α² + ω²))`.)
//! - (4.103)–(4.106) use the velocity itself as the regressor (a derivative of the
//!   measurement); the law uses the filters of (4.86) for the network too, as the
//!   single-agent section does "since using the differential of signals in the design
//!   might not be practical".
//!
//! # NaN policy
//! Gains are validated by the builder. A non-finite reading is a dropout: the
//! measurement filter holds and the estimator sees a zero prediction error.

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::SVector;

use crate::dither::{Dither, Waveform};
use crate::error::{all_positive, non_negative, positive};
use crate::filter::HighPass;
use crate::gradient::consensus_term;
use crate::saturation::{EstimateBox, saturate_norm};
use crate::seeker::{SeekerError, estimate_certificate};
use crate::sensing::SensingLaw;
use crate::space::linear_space;

/// What the agent measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measurement<T> {
    /// The squared distance `d²` \[m²\] to the source (4.83).
    SquaredDistance,
    /// An isotropic quadratic field `f = f* + (κ/2) ‖r − r*‖²` with a known curvature
    /// `κ ≠ 0` \[1/m²\] and an unknown peak `f*` (the filters remove it): `½d² = f/κ + c`.
    Isotropic {
        /// `κ`, negative at a maximum.
        curvature: T,
    },
}

/// The estimates of an [`AdaptiveSeeker`] agent: the three filter states (each the
/// low-passed part of its input; the thesis's `z₁, z₂, z₃` times `α`) and the source
/// estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveEstimate<T, const N: usize> {
    /// The low-passed `½d²` (the thesis's `α z₁`).
    pub measurement: T,
    /// The low-passed `½‖r‖²` (`α z₂`).
    pub norm: T,
    /// The low-passed position `r` (`α z₃`) \[m\].
    pub position: SVector<T, N>,
    /// `r̂`, the source estimate \[m\].
    pub source: SVector<T, N>,
}
linear_space!(AdaptiveEstimate<T, const N: usize> { measurement, norm, position, source });

/// Adaptive-localization extremum seeking of one holonomic agent: see the
/// [module documentation](self).
///
/// `State`: the position `r` \[m\]; `Input`: the reading (`d²` or the field);
/// `Estimate`: [`AdaptiveEstimate`]; `Message`: `r̂`; `Command`: the velocity \[m/s\].
///
/// # Examples
/// The single vehicle of Fig. 4.5 with the sine and cosine dither of (4.88):
/// ```
/// use formation_consensus::linear::SingleIntegrator;
/// use formation_extremum::adaptive::{AdaptiveSeeker, Measurement};
/// use formation_extremum::dither::{Dither, Tone};
/// use formation_extremum::field::{Field, FromFn};
/// use formation_extremum::sensing::Sensed;
/// use formation_law::integrator::closed_loop_step;
/// use nalgebra::Vector2;
///
/// let source = Vector2::new(2.0, -1.0);
/// let squared_distance = FromFn(move |r: &Vector2<f64>| (r - source).norm_squared());
/// let dither = Dither::try_new([Some(Tone::sine(2.0, 10.0)?), Some(Tone::cosine(2.0, 10.0)?)])?;
/// let law = AdaptiveSeeker::builder(50.0, 1.0, Vector2::repeat(1.0), dither, Measurement::SquaredDistance).build()?;
/// let mut r = Vector2::zeros();
/// let mut e = law.initial_estimate(&r, squared_distance.value(&r), &Vector2::zeros());
/// // the sensor reads d² at every stage of the step
/// let agent = Sensed::new(law, squared_distance);
/// let h = 1e-2;
/// for k in 0..3000 {
///     let s = closed_loop_step(&SingleIntegrator::<2>, &agent, f64::from(k) * h, h, &r, &e, &[],
///         |r| *r, |_| (), |_, u| *u);
///     (r, e) = (s.state, s.estimate);
/// }
/// assert!((e.source - source).norm() < 1e-6);
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveSeeker<T, const N: usize> {
    adaptation: T,
    filter: HighPass<T>,
    position_gain: SVector<T, N>,
    dither: Dither<T, N>,
    scale: T,
    consensus: T,
    bounds: Option<EstimateBox<T, N>>,
    speed_limit: Option<T>,
}

/// Builds an [`AdaptiveSeeker`]; every option defaults to off.
#[derive(Clone, Copy, Debug)]
pub struct AdaptiveSeekerBuilder<T, const N: usize> {
    adaptation: T,
    cutoff: T,
    position_gain: SVector<T, N>,
    dither: Dither<T, N>,
    measurement: Measurement<T>,
    consensus: T,
    bounds: Option<EstimateBox<T, N>>,
    speed_limit: Option<T>,
}

impl<T: Real, const N: usize> AdaptiveSeekerBuilder<T, N> {
    /// The consensus gain `κ ≥ 0` \[1/s\] on the neighbours' estimates (4.106).
    #[must_use]
    pub fn consensus(mut self, gain: T) -> Self {
        self.consensus = gain;
        self
    }

    /// Keep `r̂` in a box, with conditional integration (anti-windup).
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
    /// [`SeekerError::Parameter`] naming the first bad parameter: `adaptation`,
    /// `cutoff`, `position_gain` (each component), `speed_limit` must be finite and
    /// positive, `consensus` not negative, `curvature` finite and nonzero.
    pub fn build(self) -> Result<AdaptiveSeeker<T, N>, SeekerError> {
        let scale = match self.measurement {
            Measurement::SquaredDistance => T::lit(0.5),
            Measurement::Isotropic { curvature } => {
                if !(curvature.is_finite() && curvature != T::zero()) {
                    return Err(crate::ParameterError::NotFinite {
                        name: "curvature",
                        value: crate::error::to_f64(curvature),
                    }
                    .into());
                }
                T::one() / curvature
            }
        };
        all_positive("position_gain", &self.position_gain)?;
        Ok(AdaptiveSeeker {
            adaptation: positive("adaptation", self.adaptation)?,
            filter: HighPass::try_new(positive("cutoff", self.cutoff)?)?,
            position_gain: self.position_gain,
            dither: self.dither,
            scale,
            consensus: non_negative("consensus", self.consensus)?,
            bounds: self.bounds,
            speed_limit: self
                .speed_limit
                .map(|v| positive("speed_limit", v))
                .transpose()?,
        })
    }
}

impl<T: Real, const N: usize> AdaptiveSeeker<T, N> {
    /// A builder with the adaptation gain `γ > 0`, the filter cutoff `α > 0` \[rad/s\],
    /// the position gains `K` \[1/s\], the agent's velocity dither `ζ` (amplitudes in
    /// \[m/s\]; [`Dither::none`] for an agent that does not probe) and what it
    /// measures.
    pub fn builder(
        adaptation: T,
        cutoff: T,
        position_gain: SVector<T, N>,
        dither: Dither<T, N>,
        measurement: Measurement<T>,
    ) -> AdaptiveSeekerBuilder<T, N> {
        AdaptiveSeekerBuilder {
            adaptation,
            cutoff,
            position_gain,
            dither,
            measurement,
            consensus: T::zero(),
            bounds: None,
            speed_limit: None,
        }
    }

    /// The dither.
    pub fn dither(&self) -> &Dither<T, N> {
        &self.dither
    }

    /// The consensus gain `κ`.
    pub fn consensus(&self) -> T {
        self.consensus
    }

    /// The estimates with every filter at rest on the first reading at `own` (so
    /// `η = m − Vᵀr*` holds from the start) and `r̂ = r̂₀`. A non-finite reading leaves
    /// the measurement filter at zero (the identity then holds up to a transient
    /// decaying as `e^{−αt}`).
    pub fn initial_estimate(
        &self,
        own: &SVector<T, N>,
        reading: T,
        source: &SVector<T, N>,
    ) -> AdaptiveEstimate<T, N> {
        AdaptiveEstimate {
            measurement: if reading.is_finite() {
                reading * self.scale
            } else {
                T::zero()
            },
            norm: own.norm_squared() * T::lit(0.5),
            position: *own,
            source: *source,
        }
    }

    /// The averaged rate `γ Aₖ²/2` of each coordinate's estimation error on a single
    /// agent at the equilibrium (see the [module documentation](self)), `Aₖ` the
    /// amplitude of the filtered dither in `V`; zero where the agent does not dither.
    /// Exact for sine tones; for a square wave, the sum over its odd harmonics.
    pub fn averaged_rate(&self) -> SVector<T, N> {
        let alpha = self.filter.cutoff();
        let mut out = SVector::<T, N>::zeros();
        for ((o, tone), k) in out
            .iter_mut()
            .zip(self.dither.tones().iter())
            .zip(self.position_gain.iter())
        {
            let Some(tone) = tone else { continue };
            // mean square of a w(ωt) through |G(jω)|² = ω² / ((k² + ω²)(α² + ω²)).
            let gain2 = |w: T| w * w / ((*k * *k + w * w) * (alpha * alpha + w * w));
            let a = tone.amplitude();
            let w = tone.frequency();
            let ms = match tone.waveform() {
                Waveform::Sine => a * a * T::lit(0.5) * gain2(w),
                Waveform::Square => {
                    // sq = (4/π) Σ sin((2n+1)x)/(2n+1): harmonic mean squares 8/(π²(2n+1)²).
                    let mut s = T::zero();
                    for n in 0..200_u16 {
                        let m = T::lit(f64::from(2 * n + 1));
                        s += gain2(w * m) * T::lit(8.0) / (T::pi() * T::pi() * m * m);
                    }
                    a * a * s
                }
            };
            *o = self.adaptation * ms;
        }
        out
    }
}

impl<T: Real, const N: usize> AgentLaw<T> for AdaptiveSeeker<T, N> {
    type State = SVector<T, N>;
    type Input = T;
    type Estimate = AdaptiveEstimate<T, N>;
    type Message = SVector<T, N>;
    type Command = SVector<T, N>;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &SVector<T, N>,
        reading: &T,
        estimate: &AdaptiveEstimate<T, N>,
        neighbours: &[Neighbor<T, SVector<T, N>>],
    ) -> Output<SVector<T, N>, AdaptiveEstimate<T, N>> {
        let f = &self.filter;
        let half_norm = own.norm_squared() * T::lit(0.5);
        let v = f.output(&estimate.position, own);
        let m = f.output(&estimate.norm, &half_norm);
        let predicted = v.dot(&estimate.source) - m;
        // The prediction error Vᵀr̂ + η − m, zero for a dropout.
        let (error, measurement_rate) = if reading.is_finite() {
            let half_d2 = *reading * self.scale;
            (
                predicted + f.output(&estimate.measurement, &half_d2),
                f.rate(&estimate.measurement, &half_d2),
            )
        } else {
            (T::zero(), T::zero())
        };
        let mut rate = v * (-self.adaptation * error)
            + consensus_term(self.consensus, &estimate.source, neighbours);
        if let Some(b) = &self.bounds {
            rate = b.clamp_rate(&estimate.source, &rate);
        }
        let mut u =
            (estimate.source - own).component_mul(&self.position_gain) + self.dither.probe(t);
        if let Some(limit) = self.speed_limit {
            u = saturate_norm(&u, limit);
        }
        Output {
            command: u,
            estimate_rate: AdaptiveEstimate {
                measurement: measurement_rate,
                norm: f.rate(&estimate.norm, &half_norm),
                position: f.rate(&estimate.position, own),
                source: rate,
            },
        }
    }

    #[inline]
    fn broadcast(&self, _own: &SVector<T, N>, estimate: &AdaptiveEstimate<T, N>) -> SVector<T, N> {
        estimate.source
    }

    #[inline]
    fn constrain(&self, estimate: &mut AdaptiveEstimate<T, N>) {
        if let Some(b) = &self.bounds {
            estimate.source = b.project(&estimate.source);
        }
    }
}

impl<T: Real, const N: usize> SensingLaw<T, N> for AdaptiveSeeker<T, N> {
    /// The sensor rides at the vehicle's position.
    #[inline]
    fn sensor(&self, own: &SVector<T, N>) -> Option<SVector<T, N>> {
        Some(*own)
    }
}

// The certificate `V = ½ Σᵢ ‖r̂ᵢ − r*‖²`, non-increasing along the closed loop (exactly,
// not only on average) with the filters started at rest.
estimate_certificate!(AdaptiveSeeker);

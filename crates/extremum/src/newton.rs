//! Newton-based extremum seeking (Remark 4.6), following Ghaffari, Krstić and Nešić,
//! "Multivariable Newton-based extremum seeking", Automatica 48 (2012): the Hessian is
//! estimated by a second demodulation and its inverse by a Riccati filter, so the
//! averaged error decays at the rate `K` the user picks, whatever the Hessian.
//!
//! ```text
//! θᵢ = θ̂ᵢ + S(t)                                   the point probed [m]
//! yₕ = s/(s + ω_h) f(θᵢ)                             optional high-pass
//! Ĥ̇ = ω_H (N(t) yₕ − Ĥ)                             Hessian estimate, low-passed
//! Γ̇ = ω_R (Γ − Γ Ĥ Γ)                              Riccati filter, Γ → Ĥ⁻¹
//! θ̂̇ᵢ = −K Γ M(t) yₕ − κ Σⱼ aᵢⱼ (θ̂ᵢ − θ̂ⱼ)
//! ```
//! with `M(t)` and `N(t)` of [`Dither::demodulation`] and
//! [`Dither::hessian_demodulation`]. Averaged near an extremum with Hessian `H`,
//! `avg N y = H` and `avg M y = H θ̃`, so `Γ → H⁻¹` (the Riccati filter's linearization
//! is `−ω_R` at `H⁻¹` for either sign of `H`) and `θ̃̇ = −K θ̃`.
//!
//! The update is the same for a maximum and a minimum; the [`Goal`] picks the sign of
//! the initial inverse `Γ(0) = ±γ₀ I` ([`NewtonSeeker::initial_estimate`]): the
//! Riccati filter keeps `Γ` on its side of singular matrices, so it converges to `H⁻¹`
//! when `H` has the definiteness of the goal (negative at a maximum).
//!
//! # NaN policy
//! Gains are validated by the builder, the dither by
//! [`Dither::check_hessian_estimation`]. A non-finite reading is a dropout (the filters
//! hold, the innovations are zero). `constrain` keeps `Ĥ` and `Γ` symmetric.
//!
//! [`Goal`]: crate::Goal

use formation_law::{AgentLaw, Neighbor, Output, Real};
use nalgebra::{SMatrix, SVector};

use crate::dither::Dither;
use crate::error::{non_negative, positive};
use crate::filter::HighPass;
use crate::gradient::{consensus_term, holonomic_command};
use crate::saturation::EstimateBox;
use crate::seeker::{Goal, SeekerError, estimate_certificate};
use crate::sensing::SensingLaw;
use crate::space::linear_space;

/// The estimates of a [`NewtonSeeker`] agent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonEstimate<T, const N: usize> {
    /// `θ̂`, the estimate of the extremum \[m\].
    pub parameter: SVector<T, N>,
    /// The high-pass filter's state.
    pub measurement: T,
    /// `Ĥ`, the Hessian estimate.
    pub hessian: SMatrix<T, N, N>,
    /// `Γ`, the estimate of `Ĥ⁻¹`.
    pub inverse: SMatrix<T, N, N>,
}
linear_space!(NewtonEstimate<T, const N: usize> { parameter, measurement, hessian, inverse });

/// Newton-based extremum seeking of one holonomic agent: see the
/// [module documentation](self).
///
/// `State`: the position `r` \[m\]; `Input`: the field reading; `Estimate`:
/// [`NewtonEstimate`]; `Message`: `θ̂`; `Command`: the velocity \[m/s\].
///
/// # Examples
/// ```
/// use formation_extremum::dither::{Dither, Tone};
/// use formation_extremum::newton::NewtonSeeker;
/// use formation_extremum::Goal;
/// let dither = Dither::try_new([Some(Tone::sine(0.1_f64, 13.0)?), Some(Tone::sine(0.1, 19.0)?)])?;
/// let law = NewtonSeeker::builder(0.5, Goal::Maximize, dither, 1.0, 1.0).build()?;
/// let e = law.initial_estimate(&Default::default(), 0.0, &Default::default(), 0.5);
/// assert_eq!(e.inverse[(0, 0)], -0.5); // a maximum: Γ(0) < 0
/// # Ok::<(), Box<dyn core::error::Error>>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSeeker<T, const N: usize> {
    gain: T,
    goal: Goal,
    dither: Dither<T, N>,
    high_pass: Option<HighPass<T>>,
    hessian_cutoff: T,
    riccati_rate: T,
    consensus: T,
    tracking: T,
    bounds: Option<EstimateBox<T, N>>,
    speed_limit: Option<T>,
}

/// Builds a [`NewtonSeeker`]; every option defaults to off.
#[derive(Clone, Copy, Debug)]
pub struct NewtonSeekerBuilder<T, const N: usize> {
    law: NewtonSeeker<T, N>,
    high_pass: Option<T>,
}

impl<T: Real, const N: usize> NewtonSeekerBuilder<T, N> {
    /// The high-pass filter `s/(s + ω_h)` on the reading, cutoff `ω_h` \[rad/s\].
    #[must_use]
    pub fn high_pass(mut self, cutoff: T) -> Self {
        self.high_pass = Some(cutoff);
        self
    }

    /// The consensus gain `κ ≥ 0` \[1/s\] on the neighbours' estimates.
    #[must_use]
    pub fn consensus(mut self, gain: T) -> Self {
        self.law.consensus = gain;
        self
    }

    /// The position feedback `k_p ≥ 0` \[1/s\] that brings the vehicle to `θ̂ + S`.
    #[must_use]
    pub fn tracking(mut self, gain: T) -> Self {
        self.law.tracking = gain;
        self
    }

    /// Keep `θ̂` in a box, with conditional integration (anti-windup).
    #[must_use]
    pub fn estimate_box(mut self, bounds: EstimateBox<T, N>) -> Self {
        self.law.bounds = Some(bounds);
        self
    }

    /// Saturate the commanded speed at `limit > 0` \[m/s\].
    #[must_use]
    pub fn speed_limit(mut self, limit: T) -> Self {
        self.law.speed_limit = Some(limit);
        self
    }

    /// The law.
    ///
    /// # Errors
    /// [`SeekerError::Parameter`] naming the first bad gain (`gain`,
    /// `hessian_cutoff`, `riccati_rate`, `high_pass`, `speed_limit` must be finite
    /// and positive, `consensus`, `tracking` not negative);
    /// [`SeekerError::Dither`] if the dither fails
    /// [`Dither::check_hessian_estimation`].
    pub fn build(self) -> Result<NewtonSeeker<T, N>, SeekerError> {
        let mut law = self.law;
        law.gain = positive("gain", law.gain)?;
        law.hessian_cutoff = positive("hessian_cutoff", law.hessian_cutoff)?;
        law.riccati_rate = positive("riccati_rate", law.riccati_rate)?;
        law.consensus = non_negative("consensus", law.consensus)?;
        law.tracking = non_negative("tracking", law.tracking)?;
        law.high_pass = self
            .high_pass
            .map(|c| positive("high_pass", c).and_then(HighPass::try_new))
            .transpose()?;
        law.speed_limit = law
            .speed_limit
            .map(|v| positive("speed_limit", v))
            .transpose()?;
        law.dither.check_hessian_estimation()?;
        Ok(law)
    }
}

impl<T: Real, const N: usize> NewtonSeeker<T, N> {
    /// A builder with the rate `K > 0` \[1/s\], the goal, the dither (a sine on every
    /// coordinate), the Hessian filter's cutoff `ω_H > 0` and the Riccati filter's rate
    /// `ω_R > 0` \[rad/s\].
    pub fn builder(
        gain: T,
        goal: Goal,
        dither: Dither<T, N>,
        hessian_cutoff: T,
        riccati_rate: T,
    ) -> NewtonSeekerBuilder<T, N> {
        NewtonSeekerBuilder {
            law: Self {
                gain,
                goal,
                dither,
                high_pass: None,
                hessian_cutoff,
                riccati_rate,
                consensus: T::zero(),
                tracking: T::zero(),
                bounds: None,
                speed_limit: None,
            },
            high_pass: None,
        }
    }

    /// The rate `K` \[1/s\].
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

    /// The estimates at rest: `θ̂ = θ̂₀`, the high-pass filter settled on the first
    /// reading, `Γ(0) = ±γ₀ I` with the sign of the goal (`+` to minimize, `−` to
    /// maximize) and `Ĥ(0) = Γ(0)⁻¹`. A non-positive or non-finite `γ₀` is taken as 1.
    pub fn initial_estimate(
        &self,
        _own: &SVector<T, N>,
        reading: T,
        parameter: &SVector<T, N>,
        inverse_scale: T,
    ) -> NewtonEstimate<T, N> {
        let g = if inverse_scale.is_finite() && inverse_scale > T::zero() {
            inverse_scale
        } else {
            T::one()
        };
        let s = -self.goal.sign::<T>();
        NewtonEstimate {
            parameter: *parameter,
            measurement: if reading.is_finite() {
                reading
            } else {
                T::zero()
            },
            hessian: SMatrix::identity() * (s / g),
            inverse: SMatrix::identity() * (s * g),
        }
    }
}

impl<T: Real, const N: usize> AgentLaw<T> for NewtonSeeker<T, N> {
    type State = SVector<T, N>;
    type Input = T;
    type Estimate = NewtonEstimate<T, N>;
    type Message = SVector<T, N>;
    type Command = SVector<T, N>;

    #[inline]
    fn output(
        &self,
        t: T,
        own: &SVector<T, N>,
        reading: &T,
        estimate: &NewtonEstimate<T, N>,
        neighbours: &[Neighbor<T, SVector<T, N>>],
    ) -> Output<SVector<T, N>, NewtonEstimate<T, N>> {
        let (y, measurement_rate) = if reading.is_finite() {
            match self.high_pass {
                Some(hp) => (
                    hp.output(&estimate.measurement, reading),
                    hp.rate(&estimate.measurement, reading),
                ),
                None => (*reading, T::zero()),
            }
        } else {
            (T::zero(), T::zero())
        };
        let signals = self.dither.signals(t);
        let gradient = signals.demodulation * y;
        let hessian_rate = (self.dither.hessian_demodulation_of(&signals.demodulation) * y
            - estimate.hessian)
            * self.hessian_cutoff;
        let g = &estimate.inverse;
        let inverse_rate = (g - g * estimate.hessian * g) * self.riccati_rate;
        let mut rate = g * gradient * -self.gain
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
            estimate_rate: NewtonEstimate {
                parameter: rate,
                measurement: measurement_rate,
                hessian: hessian_rate,
                inverse: inverse_rate,
            },
        }
    }

    #[inline]
    fn broadcast(&self, _own: &SVector<T, N>, estimate: &NewtonEstimate<T, N>) -> SVector<T, N> {
        estimate.parameter
    }

    #[inline]
    fn constrain(&self, estimate: &mut NewtonEstimate<T, N>) {
        let half = T::lit(0.5);
        estimate.hessian = (estimate.hessian + estimate.hessian.transpose()) * half;
        estimate.inverse = (estimate.inverse + estimate.inverse.transpose()) * half;
        if let Some(b) = &self.bounds {
            estimate.parameter = b.project(&estimate.parameter);
        }
    }
}

impl<T: Real, const N: usize> SensingLaw<T, N> for NewtonSeeker<T, N> {
    /// The sensor rides at the vehicle's position.
    #[inline]
    fn sensor(&self, own: &SVector<T, N>) -> Option<SVector<T, N>> {
        Some(*own)
    }
}

estimate_certificate!(NewtonSeeker);

//! The analytic motion-camouflage laws (4.139) and (4.142)–(4.143).

use core::fmt;

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Real};
use nalgebra::Vector2;

use super::{Target, camouflage_index};
use crate::ParameterError;
use crate::error::{positive, to_f64};
use crate::unicycle::UnicycleState;

/// How the law bounds the effect of the evader's unknown turning rate `u_e`,
/// `|u_e| ≤ ū` \[rad/s\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Robustness<T> {
    /// None: `u_c = −k₁ s` (for an evader that goes straight).
    None,
    /// The sign term of (4.139), `−k₂ ν(1 + ν) ū sgn(s)`, with `k₂ ≥ 1/(1 − ν)`.
    Sign {
        /// `k₂`.
        gain: T,
        /// `ū` \[rad/s\].
        bound: T,
    },
    /// The smooth term of (4.142)–(4.143), `Ṗ` within `ε` of the bound of (4.141).
    Smooth {
        /// `ū` \[rad/s\].
        bound: T,
        /// `ε` \[1/s\].
        epsilon: T,
    },
}

/// The camouflage law refused its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum CamouflageError {
    /// A scalar parameter.
    Parameter(ParameterError),
    /// The evader must be slower than the chaser: `0 ≤ v_e < v_c`.
    SpeedRatio {
        /// `v_c` \[m/s\].
        chaser: f64,
        /// `v_e` \[m/s\].
        evader: f64,
    },
    /// `k₂ < 1/(1 − ν)`: the sign term does not dominate the evader's turning (4.140).
    RobustGain {
        /// `k₂`.
        gain: f64,
        /// `1/(1 − ν)`.
        minimum: f64,
    },
    /// The spatial seeker's two heading dithers share a frequency.
    SameFrequency {
        /// The frequency \[rad/s\].
        frequency: f64,
    },
}

impl fmt::Display for CamouflageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter(e) => e.fmt(f),
            Self::SpeedRatio { chaser, evader } => write!(
                f,
                "evader_speed = {evader}, expected 0 ≤ evader_speed < chaser_speed = {chaser}"
            ),
            Self::RobustGain { gain, minimum } => {
                write!(f, "robust gain = {gain}, expected ≥ 1/(1 − ν) = {minimum}")
            }
            Self::SameFrequency { frequency } => write!(
                f,
                "both heading dithers at {frequency} rad/s, expected two distinct frequencies"
            ),
        }
    }
}

impl core::error::Error for CamouflageError {}

impl From<ParameterError> for CamouflageError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

/// Checks `0 ≤ v_e < v_c`, returns `ν = v_e/v_c`.
pub(super) fn speed_ratio<T: Real>(chaser: T, evader: T) -> Result<T, CamouflageError> {
    positive("chaser_speed", chaser)?;
    if !(evader.is_finite() && evader >= T::zero() && evader < chaser) {
        return Err(CamouflageError::SpeedRatio {
            chaser: to_f64(chaser),
            evader: to_f64(evader),
        });
    }
    Ok(evader / chaser)
}

/// The analytic motion-camouflage law of a unicycle chaser, (4.139) or (4.142)–(4.143),
/// in physical units (the thesis normalizes the chaser's speed to 1).
///
/// With the chaser at speed `v_c` and heading `x_c`, the evader at speed `v_e < v_c`,
/// `ν = v_e/v_c`, `R` the rotation by `+π/2`, `s = r̂ᵀRṙ̂/‖r̂‖` \[m/s\] (so
/// `(s/‖ṙ̂‖)² = 1 − P²`) and `c = x_cᵀx_e`, the alignment moves as (4.138)
/// ```text
/// Ṗ = s²/(‖r̂‖‖ṙ̂‖) + (s/‖ṙ̂‖³) [v_c u_c (v_c − v_e c) + v_e u_e (v_e − v_c c)]
/// ```
/// and the law is `u_c = −k₁ s + u_r` \[rad/s\], `k₁` \[1/m\], with the robust term
/// ```text
/// (4.139)  u_r = −k₂ ν(1 + ν) ū sgn(s),                    k₂ ≥ 1/(1 − ν)
/// (4.142)  u_r = −(ν(ν − c)/(1 − νc)) ū² α / (ū|α| + ε),   α = s v_e (v_e − v_c c)/‖ṙ̂‖³  (4.143)
/// ```
/// Then (4.141), (4.144)–(4.145):
/// `Ṗ ≤ −v_c (1 − P²) [k₁(1 − ν)/(1 + ν) − (1 + ν)/‖r̂‖] (+ ε)`: outside
/// `ρ* = (1 + ν)²/(k₁(1 − ν))` the alignment decreases towards `−1` (approach); see
/// [`bound`](super::bound) for the gain and the time bounds.
///
/// `State`: the chaser's [`UnicycleState`]; `Input`: the evader's [`Target`];
/// `Command`: the chaser's turning rate \[rad/s\]. No estimates, no message.
///
/// # Misprints
/// - (4.133) writes `ṫ_e = v_e u_e n_c` and `ṅ_e = −v_e u_e t_c`: the evader's frame is
///   `(t_e, n_e)`.
/// - (4.135) ends with a factor `‖r̂‖` that does not belong: the second term is
///   `(r̈̂ᵀ/‖ṙ̂‖)(r̂/‖r̂‖ − P ṙ̂/‖ṙ̂‖)`.
/// - (4.142) is one factor `ū` short: with `ū α/(ū|α| + ε)` the bound of (4.144)
///   `ū|α| − ū α²/(ū|α| + ε)` is not below `ε` unless `ū ≥ 1`; with `ū² α/(ū|α| + ε)`
///   it is `ū|α| ε/(ū|α| + ε) < ε`. (4.144) also writes `αū + ε` for `ū|α| + ε`.
///
/// # NaN policy
/// Parameters are validated by [`CamouflageChaser::try_new`]. At capture (`r̂ = 0`)
/// `s = 0` and the command is zero; `c` is clamped to `[−1, 1]` (a measured evader
/// velocity above `v_e` cannot make `1 − νc` vanish); `sgn(0) = 0`.
///
/// # Examples
/// ```
/// use formation_extremum::camouflage::{CamouflageChaser, Robustness, Target};
/// use formation_law::{AgentLaw, Circle};
/// use nalgebra::Vector2;
/// let law = CamouflageChaser::try_new(2.0, 0.2, 0.1, Robustness::Sign { gain: 2.0, bound: 1.0 })?;
/// // evader dead ahead, both heading +x: s = 0, no turn
/// let target = Target { position: Vector2::new(5.0, 0.0), velocity: Vector2::new(0.1, 0.0) };
/// let u = law.output(0.0, &(Vector2::zeros(), Circle(0.0)), &target, &(), &[]).command;
/// assert_eq!(u, 0.0);
/// # Ok::<(), formation_extremum::camouflage::CamouflageError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CamouflageChaser<T> {
    gain: T,
    chaser_speed: T,
    evader_speed: T,
    ratio: T,
    robustness: Robustness<T>,
}

impl<T: Real> CamouflageChaser<T> {
    /// The law with `k₁ > 0` \[1/m\], the chaser's and the evader's speeds
    /// `0 ≤ v_e < v_c` \[m/s\] and the robust term.
    ///
    /// # Errors
    /// [`CamouflageError::Parameter`] (`gain`, `chaser_speed`, `robust_gain`, `bound`,
    /// `epsilon` must be finite and positive); [`CamouflageError::SpeedRatio`];
    /// [`CamouflageError::RobustGain`] if `k₂ < 1/(1 − ν)`.
    pub fn try_new(
        gain: T,
        chaser_speed: T,
        evader_speed: T,
        robustness: Robustness<T>,
    ) -> Result<Self, CamouflageError> {
        let gain = positive("gain", gain)?;
        let ratio = speed_ratio(chaser_speed, evader_speed)?;
        match robustness {
            Robustness::None => {}
            Robustness::Sign { gain: k2, bound } => {
                positive("robust_gain", k2)?;
                positive("bound", bound)?;
                let minimum = T::one() / (T::one() - ratio);
                if k2 < minimum {
                    return Err(CamouflageError::RobustGain {
                        gain: to_f64(k2),
                        minimum: to_f64(minimum),
                    });
                }
            }
            Robustness::Smooth { bound, epsilon } => {
                positive("bound", bound)?;
                positive("epsilon", epsilon)?;
            }
        }
        Ok(Self {
            gain,
            chaser_speed,
            evader_speed,
            ratio,
            robustness,
        })
    }

    /// `k₁` \[1/m\].
    pub fn gain(&self) -> T {
        self.gain
    }

    /// `v_c` \[m/s\].
    pub fn chaser_speed(&self) -> T {
        self.chaser_speed
    }

    /// `v_e` \[m/s\].
    pub fn evader_speed(&self) -> T {
        self.evader_speed
    }

    /// `ρ* = (1 + ν)² / (k₁ (1 − ν))` \[m\]: beyond it the alignment `P` does not
    /// increase (4.141), (4.145) (within `ε` for the smooth term).
    pub fn decrease_radius(&self) -> T {
        let one = T::one();
        (one + self.ratio) * (one + self.ratio) / (self.gain * (one - self.ratio))
    }

    /// The chaser's velocity `v_c x_c`.
    #[inline]
    pub fn velocity(&self, own: &UnicycleState<T>) -> Vector2<T> {
        let (s, c) = own.1.0.sin_cos();
        Vector2::new(c, s) * self.chaser_speed
    }
}

/// `s = r̂ᵀRṙ̂/‖r̂‖` (zero at `r̂ = 0`), `R` the rotation by `+π/2`.
#[inline]
pub(super) fn lateral<T: Real>(r: &Vector2<T>, v: &Vector2<T>) -> T {
    let rho = r.norm();
    if rho > T::zero() {
        (r.y * v.x - r.x * v.y) / rho
    } else {
        T::zero()
    }
}

impl<T: Real> AgentLaw<T> for CamouflageChaser<T> {
    type State = UnicycleState<T>;
    type Input = Target<T, 2>;
    type Estimate = ();
    type Message = ();
    type Command = T;

    #[inline]
    fn output(
        &self,
        _t: T,
        own: &UnicycleState<T>,
        target: &Target<T, 2>,
        _estimate: &(),
        _neighbours: &[Neighbor<T, ()>],
    ) -> Output<T, ()> {
        let r = own.0 - target.position;
        let own_velocity = self.velocity(own);
        let v = own_velocity - target.velocity;
        let s = lateral(&r, &v);
        let one = T::one();
        let nu = self.ratio;
        let robust = match self.robustness {
            Robustness::None => T::zero(),
            Robustness::Sign { gain, bound } => {
                let sign = if s > T::zero() {
                    one
                } else if s < T::zero() {
                    -one
                } else {
                    T::zero()
                };
                -gain * nu * (one + nu) * bound * sign
            }
            Robustness::Smooth { bound, epsilon } => {
                let w = v.norm();
                let c = if self.evader_speed > T::zero() {
                    (own_velocity.dot(&target.velocity) / (self.chaser_speed * self.evader_speed))
                        .max(-one)
                        .min(one)
                } else {
                    T::zero()
                };
                let alpha = if w > T::zero() {
                    s * self.evader_speed * (self.evader_speed - self.chaser_speed * c)
                        / (w * w * w)
                } else {
                    T::zero()
                };
                -(nu * (nu - c) / (one - nu * c)) * bound * bound * alpha
                    / (bound * alpha.abs() + epsilon)
            }
        };
        Output {
            command: -self.gain * s + robust,
            estimate_rate: (),
        }
    }

    #[inline]
    fn broadcast(&self, _own: &UnicycleState<T>, _estimate: &()) {}
}

/// What an observer knows of a planar pursuit: the chaser's state and the evader.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pursuit<T> {
    /// The chaser.
    pub chaser: UnicycleState<T>,
    /// The evader.
    pub target: Target<T, 2>,
}

/// `(1 + P, I)`, with the documented values `(0, 0)` at capture and `(1, 1)` without
/// relative motion.
pub(super) fn pursuit_figures<T: Real, const N: usize>(
    relative_position: &nalgebra::SVector<T, N>,
    relative_velocity: &nalgebra::SVector<T, N>,
) -> (T, T) {
    use super::CamouflageIndexError as E;
    match camouflage_index(relative_position, relative_velocity) {
        Ok(m) => (T::one() + m.alignment, m.index),
        Err(E::Coincident) => (T::zero(), T::zero()),
        Err(_) => (T::one(), T::one()),
    }
}

/// The certificate of (4.141): `1 + P ≥ 0` as the Lyapunov function (it does not
/// increase while `‖r̂‖ > ρ*`, within `ε t` for the smooth term), `I` as the
/// disagreement. At capture both are 0; without relative motion both are 1.
impl<T: Real> Certificate<T> for CamouflageChaser<T> {
    type Agent = Pursuit<T>;
    type Sums = (T, T);

    fn accumulate<'a, I>(&self, sums: &mut (T, T), own: &'a Pursuit<T>, _neighbours: I)
    where
        I: Iterator<Item = (T, &'a Pursuit<T>)> + Clone,
    {
        let (p, i) = pursuit_figures(
            &(own.chaser.0 - own.target.position),
            &(self.velocity(&own.chaser) - own.target.velocity),
        );
        sums.0 += p;
        sums.1 += i;
    }

    fn figures(&self, sums: &(T, T)) -> Figures<T> {
        Figures {
            lyapunov: sums.0,
            disagreement: sums.1,
        }
    }
}

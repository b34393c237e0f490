//! The averaged dynamics of one source-seeking unicycle in an isotropic field, its
//! orbit around the source and the orbit's stability, (4.121)–(4.129).
//!
//! One vehicle (no neighbours, `β = 0`) in `f = f* − α‖p − r*‖²` with the sensor `q`
//! ahead: in the distance `ρ = ‖r − r*‖`, the heading error `θ̃` from the bearing to
//! the source (the heading minus its dither, minus the bearing) and the filter error
//! `e = w − f*`, the period averages (4.126) of the loop
//! [`SourceSeeking`](super::SourceSeeking) give, in time `t` (the thesis's (4.127) is
//! in `τ = ωt`):
//! ```text
//! ρ̇ = −U J₀(a) cos θ̃
//! θ̃̇ = [U J₀(a)/ρ − 2αqρ J₁(a) (c + 2d (α(q² + ρ²) + e))] sin θ̃ + 2dα²q²ρ² J₁(2a) sin 2θ̃
//! ė = h (2αqρ J₀(a) cos θ̃ − α(q² + ρ²) − e)
//! ```
//! Its equilibrium (4.128): `θ̃ = ±π/2` (circling either way), `e = −α(q² + ρ²)` and
//! ```text
//! ρ = √(U J₀(a) / (2cαq J₁(a)))
//! ```
//! which needs `J₀(a) J₁(a) > 0`: `0 < a < 2.4048` (the first zero of `J₀`).
//!
//! # Stability
//! Linearized at `θ̃ = π/2 + δ`, with `G = 2dα²q²ρ²J₁(2a)`, `k_ρ = 4αqJ₁(c + 2dαρ²)`,
//! `k_e = 4dαqρJ₁`:
//! ```text
//! d/dt (Δρ, δ, Δe) = [[0, UJ₀, 0], [−k_ρ, −2G, −k_e], [−2hαρ, −2hαqρJ₀, −h]] (Δρ, δ, Δe)
//! ```
//! with the characteristic polynomial `s³ + a₂s² + a₁s + a₀`:
//! ```text
//! a₂ = 2G + h,   a₀ = 4cαqh U J₀J₁,
//! a₁ = 4cαq U J₀J₁ + 4dα²qρ² (2U J₀J₁ + hq J₁(2a) − 2hq J₀J₁)
//! ```
//! Routh–Hurwitz: stable iff `a₂ > 0`, `a₀ > 0` and `a₂a₁ > a₀`, i.e.
//! `2G a₁ + 4dα²qρ²h (2UJ₀J₁ + hqJ₁(2a) − 2hqJ₀J₁) > 0`. With `d = 0`, `a₂a₁ = a₀`
//! exactly: a pair of imaginary eigenvalues, a centre — the orbit's radius oscillates
//! and the vehicle wanders. With `d > 0` and `J₁(2a) > 0` the orbit is asymptotically
//! stable when the bracket of (4.129) is positive; the damping rate grows with `d`
//! ([`OrbitParameters::jacobian`] gives the eigenvalues).
//!
//! # Misprints
//! (4.129) `2UJ₀J₁ + hRJ₁(2a) − 2hRJ₀J₁ > 0` leaves `R` undefined: the derivation gives
//! `R = q`, the bracket of `a₁`'s damping term.

use core::fmt;

use formation_law::Real;
use nalgebra::Matrix3;

use crate::ParameterError;
use crate::bessel::{bessel_j01, bessel_j1};
use crate::error::{non_negative, positive};

/// The parameters of the averaged single-vehicle analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitParameters<T> {
    /// The forward speed `U` \[m/s\].
    pub speed: T,
    /// The heading dither's amplitude `a` \[rad\].
    pub amplitude: T,
    /// The steering gain `c`.
    pub steering: T,
    /// The damping gain `d`.
    pub damping: T,
    /// The high-pass filter's cutoff `h` \[rad/s\].
    pub high_pass: T,
    /// The field's curvature `α > 0` in `f* − α‖p − r*‖²` \[1/m²\].
    pub curvature: T,
    /// The sensor's offset `q` \[m\].
    pub offset: T,
}

/// The orbit of (4.128).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitEquilibrium<T> {
    /// The radius `ρ` \[m\].
    pub radius: T,
    /// The filter error `e = −α(q² + ρ²)`.
    pub filter: T,
}

/// The analysis refused its parameters or state.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum OrbitError {
    /// A scalar parameter.
    Parameter(ParameterError),
    /// `J₀(a) J₁(a) ≤ 0`: no orbit for this amplitude (it must lie in `(0, 2.4048)`).
    NoOrbit {
        /// The amplitude `a` \[rad\].
        amplitude: f64,
    },
    /// The vehicle is at the source (`ρ = 0`), where the bearing is undefined.
    AtSource,
}

impl fmt::Display for OrbitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter(e) => e.fmt(f),
            Self::NoOrbit { amplitude } => write!(
                f,
                "amplitude = {amplitude}, expected J0(a) J1(a) > 0 (0 < a < 2.4048)"
            ),
            Self::AtSource => write!(f, "rho = 0: the vehicle is at the source"),
        }
    }
}

impl core::error::Error for OrbitError {}

impl From<ParameterError> for OrbitError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

impl<T: Real> OrbitParameters<T> {
    fn checked(&self) -> Result<(T, T), OrbitError> {
        positive("speed", self.speed)?;
        positive("amplitude", self.amplitude)?;
        positive("steering", self.steering)?;
        non_negative("damping", self.damping)?;
        positive("high_pass", self.high_pass)?;
        positive("curvature", self.curvature)?;
        positive("offset", self.offset)?;
        let (j0, j1) = bessel_j01(self.amplitude);
        if j0 * j1 <= T::zero() {
            return Err(OrbitError::NoOrbit {
                amplitude: crate::error::to_f64(self.amplitude),
            });
        }
        Ok((j0, j1))
    }

    /// The orbit (4.128).
    ///
    /// # Errors
    /// [`OrbitError::Parameter`] for a parameter that is not finite and positive
    /// (`damping`: not negative); [`OrbitError::NoOrbit`] unless `J₀(a) J₁(a) > 0`.
    ///
    /// # Examples
    /// ```
    /// use formation_extremum::unicycle::orbit::OrbitParameters;
    /// let p = OrbitParameters { speed: 0.1, amplitude: 1.0, steering: 10.0, damping: 0.0,
    ///     high_pass: 1.0, curvature: 1.0, offset: 0.1_f64 };
    /// let orbit = p.equilibrium()?;
    /// assert!((orbit.radius - 0.294863).abs() < 1e-6);
    /// # Ok::<(), formation_extremum::unicycle::orbit::OrbitError>(())
    /// ```
    pub fn equilibrium(&self) -> Result<OrbitEquilibrium<T>, OrbitError> {
        let (j0, j1) = self.checked()?;
        let two = T::lit(2.0);
        let radius =
            (self.speed * j0 / (two * self.steering * self.curvature * self.offset * j1)).sqrt();
        Ok(OrbitEquilibrium {
            radius,
            filter: -self.curvature * (self.offset * self.offset + radius * radius),
        })
    }

    /// The averaged rates `(ρ̇, θ̃̇, ė)` at `(ρ, θ̃, e)`, in time `t`.
    ///
    /// # Errors
    /// As [`OrbitParameters::equilibrium`]; [`OrbitError::AtSource`] unless `ρ > 0`.
    pub fn averaged_rates(&self, rho: T, heading: T, filter: T) -> Result<(T, T, T), OrbitError> {
        let (j0, j1) = self.checked()?;
        if !(rho > T::zero() && rho.is_finite()) {
            return Err(OrbitError::AtSource);
        }
        let (al, q, d, u) = (self.curvature, self.offset, self.damping, self.speed);
        let two = T::lit(2.0);
        let j1_2a = bessel_j1(two * self.amplitude);
        let (s, c) = heading.sin_cos();
        let spread = al * (q * q + rho * rho);
        let rho_rate = -u * j0 * c;
        let bracket =
            u * j0 / rho - two * al * q * rho * j1 * (self.steering + two * d * (spread + filter));
        let heading_rate =
            bracket * s + two * d * al * al * q * q * rho * rho * j1_2a * (two * heading).sin();
        let filter_rate = self.high_pass * (two * al * q * rho * j0 * c - spread - filter);
        Ok((rho_rate, heading_rate, filter_rate))
    }

    /// The Jacobian of the averaged system at the orbit `θ̃ = π/2`, in `(Δρ, δ, Δe)`.
    ///
    /// # Errors
    /// As [`OrbitParameters::equilibrium`].
    pub fn jacobian(&self) -> Result<Matrix3<T>, OrbitError> {
        let (j0, j1) = self.checked()?;
        let rho = self.equilibrium()?.radius;
        let (al, q, d, h, u) = (
            self.curvature,
            self.offset,
            self.damping,
            self.high_pass,
            self.speed,
        );
        let (two, four) = (T::lit(2.0), T::lit(4.0));
        let g = two * d * al * al * q * q * rho * rho * bessel_j1(two * self.amplitude);
        let k_rho = four * al * q * j1 * (self.steering + two * d * al * rho * rho);
        let k_e = four * d * al * q * rho * j1;
        Ok(Matrix3::new(
            T::zero(),
            u * j0,
            T::zero(),
            -k_rho,
            -two * g,
            -k_e,
            -two * h * al * rho,
            -two * h * al * q * rho * j0,
            -h,
        ))
    }

    /// `(a₂, a₁, a₀)` of the characteristic polynomial `s³ + a₂s² + a₁s + a₀` of the
    /// [`jacobian`](Self::jacobian).
    ///
    /// # Errors
    /// As [`OrbitParameters::equilibrium`].
    pub fn characteristic(&self) -> Result<(T, T, T), OrbitError> {
        let a = self.jacobian()?;
        let m = |i: usize, j: usize| a.get((i, j)).copied().unwrap_or_else(T::zero);
        let a2 = -(m(0, 0) + m(1, 1) + m(2, 2));
        let a1 = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0)
            + m(1, 1) * m(2, 2)
            - m(1, 2) * m(2, 1);
        let a0 = -a.determinant();
        Ok((a2, a1, a0))
    }

    /// Whether the orbit is asymptotically stable (Routh–Hurwitz on
    /// [`characteristic`](Self::characteristic)).
    ///
    /// # Errors
    /// As [`OrbitParameters::equilibrium`].
    pub fn is_stable(&self) -> Result<bool, OrbitError> {
        let (a2, a1, a0) = self.characteristic()?;
        Ok(a2 > T::zero() && a0 > T::zero() && a2 * a1 > a0)
    }

    /// The left side of (4.129) with `R = q`: `2UJ₀J₁ + hqJ₁(2a) − 2hqJ₀J₁`.
    pub fn damping_condition(&self) -> T {
        let (j0, j1) = bessel_j01(self.amplitude);
        let two = T::lit(2.0);
        two * self.speed * j0 * j1 + self.high_pass * self.offset * bessel_j1(two * self.amplitude)
            - two * self.high_pass * self.offset * j0 * j1
    }
}

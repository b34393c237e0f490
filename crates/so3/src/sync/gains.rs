//! Validated gain blocks shared by the synchronization laws.
//!
//! Each block can only be built through its `try_new`, so a law assembled from
//! blocks (a struct literal of public block fields) is valid by construction and its
//! control loop is infallible.

use nalgebra::Vector3;

use super::GainError;
use crate::Real;

pub(crate) fn to_f64<T: Real>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

fn finite<T: Real>(gain: &'static str, value: T) -> Result<T, GainError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(GainError::NotFinite {
            gain,
            value: to_f64(value),
        })
    }
}

fn positive<T: Real>(gain: &'static str, value: T) -> Result<T, GainError> {
    finite(gain, value)?;
    if value > T::zero() {
        Ok(value)
    } else {
        Err(GainError::NotPositive {
            gain,
            value: to_f64(value),
        })
    }
}

fn non_negative<T: Real>(gain: &'static str, value: T) -> Result<T, GainError> {
    finite(gain, value)?;
    if value >= T::zero() {
        Ok(value)
    } else {
        Err(GainError::Negative {
            gain,
            value: to_f64(value),
        })
    }
}

/// The backstepping gains every synchronization law of Chapter 3 shares.
///
/// * `mu` (`μ > 0`): the damping gain on `s = Ωʳ − F` (or `Ωʳ − G`) \[N·m·s/rad\];
/// * `alpha` (`α > 0`): the coupling gain of the virtual rate `F` (3.13) or `G` (3.47) \[1/s\];
/// * `l` (`l > 0`): the weight of the kinetic term of the Lyapunov functions (3.14),
///   (3.48), (3.68). It enters the adaptation laws (`Ĵ̇ ∝ d l`) and the certificates,
///   not the torque;
/// * `omega_d` (`Ω_d`): the common desired body rate \[rad/s\].
///
/// `try_new` checks the condition `μ l ≥ 1/(2α)` of Theorems 3.1–3.3. Re-deriving
/// `V̇` gives this same condition for the trace-error laws (3.13), (3.24), (3.32):
/// the potential `−½ΣΣ a tr(RₖᵀRⱼ)` of (3.14) has the derivative `−(1/α)Σ FₖᵀΩₖ`, not
/// the `−(2/α)Σ FₖᵀΩₖ` printed in (3.15)–(3.16) (misprint), so the printed
/// condition `μ l ≥ 1/α` below (3.21) is sufficient but twice too strict.
///
/// # Examples
/// ```
/// use formation_so3::sync::{GainError, SyncGains};
/// use nalgebra::Vector3;
/// assert!(SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).is_ok());
/// let err = SyncGains::try_new(0.1, 1.0, 1.0, Vector3::z()).unwrap_err();
/// assert_eq!(err, GainError::TheoremCondition { mu_l: 0.1, required: 0.5 });
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SyncGains<T: Real> {
    mu: T,
    alpha: T,
    l: T,
    omega_d: Vector3<T>,
}

impl<T: Real> SyncGains<T> {
    /// Validates `μ, α, l > 0` (finite), a finite `Ω_d`, and `μ l ≥ 1/(2α)`.
    ///
    /// # Errors
    /// [`GainError::NotFinite`], [`GainError::NotPositive`] naming the gain
    /// (`"omega_d"` for a non-finite component of `Ω_d`), or
    /// [`GainError::TheoremCondition`].
    pub fn try_new(mu: T, alpha: T, l: T, omega_d: Vector3<T>) -> Result<Self, GainError> {
        positive("mu", mu)?;
        positive("alpha", alpha)?;
        positive("l", l)?;
        for c in omega_d.iter() {
            finite("omega_d", *c)?;
        }
        let required = T::one() / (T::lit(2.0) * alpha);
        if mu * l < required {
            return Err(GainError::TheoremCondition {
                mu_l: to_f64(mu * l),
                required: to_f64(required),
            });
        }
        Ok(Self {
            mu,
            alpha,
            l,
            omega_d,
        })
    }

    /// `μ`.
    pub fn mu(&self) -> T {
        self.mu
    }
    /// `α`.
    pub fn alpha(&self) -> T {
        self.alpha
    }
    /// `l`.
    pub fn l(&self) -> T {
        self.l
    }
    /// `Ω_d` \[rad/s\].
    pub fn omega_d(&self) -> Vector3<T> {
        self.omega_d
    }
}

/// Adaptation gains: the rate `d > 0` (the `d_k` of (3.14), (3.68)) and the
/// σ-modification `σ ≥ 0` of (3.25) (`σ = 0`: pure gradient adaptation).
///
/// # Examples
/// ```
/// use formation_so3::sync::Adaptation;
/// assert!(Adaptation::try_new(1.0, 0.0).is_ok());
/// assert!(Adaptation::try_new(0.0, 0.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adaptation<T: Real> {
    d: T,
    sigma: T,
}

impl<T: Real> Adaptation<T> {
    /// Validates `d > 0` and `σ ≥ 0`.
    ///
    /// # Errors
    /// [`GainError::NotFinite`], [`GainError::NotPositive`] (`"d"`) or
    /// [`GainError::Negative`] (`"sigma"`).
    pub fn try_new(d: T, sigma: T) -> Result<Self, GainError> {
        positive("d", d)?;
        non_negative("sigma", sigma)?;
        Ok(Self { d, sigma })
    }

    /// `d = 1`, `σ = 0`.
    pub fn unit() -> Self {
        Self {
            d: T::one(),
            sigma: T::zero(),
        }
    }

    /// `d`.
    pub fn d(&self) -> T {
        self.d
    }
    /// `σ`.
    pub fn sigma(&self) -> T {
        self.sigma
    }
}

/// The smooth robust term of (3.24) and (3.82): `−Δ² s / (Δ‖s‖ + ε)`, for a
/// disturbance with `‖δ‖ ≤ Δ` \[N·m\]; it costs at most `l ε` in `V̇`.
///
/// # Examples
/// ```
/// use formation_so3::sync::SmoothRobust;
/// assert!(SmoothRobust::try_new(300.0_f64.sqrt(), 1.0).is_ok());
/// assert!(SmoothRobust::try_new(1.0, 0.0).is_err()); // ε = 0 is the discontinuous limit
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothRobust<T: Real> {
    delta: T,
    epsilon: T,
}

impl<T: Real> SmoothRobust<T> {
    /// Validates `Δ ≥ 0` and `ε > 0`.
    ///
    /// # Errors
    /// [`GainError::NotFinite`], [`GainError::Negative`] (`"delta"`) or
    /// [`GainError::NotPositive`] (`"epsilon"`).
    pub fn try_new(delta: T, epsilon: T) -> Result<Self, GainError> {
        non_negative("delta", delta)?;
        positive("epsilon", epsilon)?;
        Ok(Self { delta, epsilon })
    }
    /// `Δ` \[N·m\].
    pub fn delta(&self) -> T {
        self.delta
    }
    /// `ε`.
    pub fn epsilon(&self) -> T {
        self.epsilon
    }

    /// `−Δ² s / (Δ‖s‖ + ε)`.
    #[inline]
    pub(crate) fn term(&self, s: &Vector3<T>) -> Vector3<T> {
        let dl = self.delta;
        -s * (dl * dl / (dl * s.norm() + self.epsilon))
    }
}

/// The element-wise sign term of (3.32)–(3.34) and (3.77)–(3.79), for a disturbance
/// with `|δᵢ| ≤ Δᵢ` \[N·m\], with an optional boundary layer `φ ≥ 0` \[rad/s\].
///
/// The term is `−Δᵢ sat(sᵢ/φ)` (`φ = 0`: `−Δᵢ sign(sᵢ)`, with `sign(0) = 0`, the
/// selection of the Filippov set used by the theorems). A boundary layer removes the
/// chattering a real actuator cannot follow at the price of a residual set: inside the
/// layer each component costs at most `l Δᵢ φ / 4` in `V̇`
/// (`max_{|x|≤φ} Δ(|x| − x²/φ) = Δφ/4`).
///
/// Misprint: (3.32) subtracts `P` with `Pᵢ = −Δᵢ sign(sᵢ)` (3.34), which adds
/// `+Δᵢ sign(sᵢ)` to `u` and makes `V̇` contain `+l Σ Δᵢ|sᵢ|`; the proof (3.80) needs
/// `u ∋ −Δᵢ sign(sᵢ)`, which is what is implemented.
///
/// # Examples
/// ```
/// use formation_so3::sync::SignRobust;
/// use nalgebra::Vector3;
/// assert!(SignRobust::try_new(Vector3::repeat(10.0), 0.0).is_ok());
/// assert!(SignRobust::try_new(Vector3::new(1.0, -1.0, 1.0), 0.0).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignRobust<T: Real> {
    delta: Vector3<T>,
    boundary_layer: T,
}

impl<T: Real> SignRobust<T> {
    /// Validates `Δᵢ ≥ 0` and `φ ≥ 0`.
    ///
    /// # Errors
    /// [`GainError::NotFinite`] or [`GainError::Negative`] naming `"delta"` or
    /// `"boundary_layer"`.
    pub fn try_new(delta: Vector3<T>, boundary_layer: T) -> Result<Self, GainError> {
        for c in delta.iter() {
            non_negative("delta", *c)?;
        }
        non_negative("boundary_layer", boundary_layer)?;
        Ok(Self {
            delta,
            boundary_layer,
        })
    }
    /// `(Δ₁, Δ₂, Δ₃)` \[N·m\].
    pub fn delta(&self) -> Vector3<T> {
        self.delta
    }
    /// `φ` \[rad/s\].
    pub fn boundary_layer(&self) -> T {
        self.boundary_layer
    }

    /// `−Δᵢ sat(sᵢ/φ)` (or `−Δᵢ sign(sᵢ)` for `φ = 0`).
    #[inline]
    pub(crate) fn term(&self, s: &Vector3<T>) -> Vector3<T> {
        let phi = self.boundary_layer;
        let one = T::one();
        let f = |x: T, dl: T| {
            let v = if phi > T::zero() {
                let r = x / phi;
                if r > one {
                    one
                } else if r < -one {
                    -one
                } else {
                    r
                }
            } else if x > T::zero() {
                one
            } else if x < T::zero() {
                -one
            } else {
                T::zero()
            };
            -dl * v
        };
        Vector3::new(
            f(s.x, self.delta.x),
            f(s.y, self.delta.y),
            f(s.z, self.delta.z),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_term_opposes_s_and_saturates_in_its_boundary_layer() {
        let pure = SignRobust::try_new(Vector3::new(1.0, 2.0, 3.0), 0.0).unwrap();
        let s = Vector3::new(0.5, -1e-9, 0.0);
        assert_eq!(pure.term(&s), Vector3::new(-1.0, 2.0, 0.0));
        let layer = SignRobust::try_new(Vector3::new(1.0, 2.0, 3.0), 0.1).unwrap();
        assert_eq!(
            layer.term(&Vector3::new(0.5, -0.05, 0.0)),
            Vector3::new(-1.0, 1.0, 0.0)
        );
        // Residual of the layer: Δ(|x| − x sat(x/φ)) ≤ Δφ/4 for every x.
        for i in -100..=100 {
            let x = f64::from(i) * 0.003;
            let t = layer.term(&Vector3::new(x, 0.0, 0.0)).x;
            assert!(x.abs() + x * t <= 0.1 / 4.0 + 1e-15);
        }
    }

    #[test]
    fn smooth_term_costs_at_most_epsilon() {
        let r = SmoothRobust::try_new(10.0, 0.5).unwrap();
        for i in 0..200 {
            let s = Vector3::new(f64::from(i) * 0.01, -0.3, 0.2);
            // sᵀδ_max + sᵀ term = Δ‖s‖ − Δ²‖s‖²/(Δ‖s‖ + ε) ≤ ε
            let cost = 10.0 * s.norm() + s.dot(&r.term(&s));
            assert!(cost <= 0.5 + 1e-12, "{cost}");
        }
        assert_eq!(r.term(&Vector3::zeros()), Vector3::zeros());
    }

    #[test]
    fn every_gain_error_names_its_gain() {
        let errs = [
            SyncGains::try_new(f64::INFINITY, 1.0, 1.0, Vector3::z()).unwrap_err(),
            SyncGains::try_new(1.0, 0.0, 1.0, Vector3::z()).unwrap_err(),
            SyncGains::try_new(1.0, 1.0, -2.0, Vector3::z()).unwrap_err(),
            SyncGains::try_new(1.0, 1.0, 1.0, Vector3::new(0.0, f64::NAN, 1.0)).unwrap_err(),
            Adaptation::try_new(0.0, 0.0).unwrap_err(),
            SmoothRobust::try_new(-1.0, 1.0).unwrap_err(),
            SmoothRobust::try_new(1.0, 0.0).unwrap_err(),
            SignRobust::try_new(Vector3::repeat(1.0), -0.1).unwrap_err(),
        ];
        let names = [
            "mu",
            "alpha",
            "l",
            "omega_d",
            "d",
            "delta",
            "epsilon",
            "boundary_layer",
        ];
        for (e, n) in errs.iter().zip(names) {
            let msg = e.to_string();
            assert!(msg.contains(&format!("`{n}`")), "{msg} should name {n}");
        }
    }
}

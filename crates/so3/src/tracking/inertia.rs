//! Time-varying inertia models of Section 3.4.1: the linear parametrisation (3.92),
//! moving masses (3.93) and fuel depletion (3.94)–(3.99).

use core::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::Real;
use crate::weighted_error::to_f64;

/// One value for the rigid part (index 0) and one per time-varying term `i = 1..=N`
/// of the model (3.92): gains `k_i`, σ-modification constants, projection radii,
/// inertia parameters `I_i` or their estimates `Î_i`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PerTerm<U, const N: usize> {
    /// The value for the rigid part, `i = 0`.
    pub rigid: U,
    /// The values for the terms `i = 1..=N` (`terms[i − 1]` belongs to `ψᵢ`).
    pub terms: [U; N],
}

impl<U: Copy, const N: usize> PerTerm<U, N> {
    /// The same value for every part.
    pub fn splat(value: U) -> Self {
        Self {
            rigid: value,
            terms: [value; N],
        }
    }

    /// Applies `f` to every part.
    pub fn map<V>(&self, mut f: impl FnMut(U) -> V) -> PerTerm<V, N> {
        PerTerm {
            rigid: f(self.rigid),
            terms: self.terms.map(f),
        }
    }
}

/// The inertia model `I(t) = I₀ + Σᵢ ψᵢ(t) Iᵢ` of (3.92), with constant matrices
/// `I₀, I₁, …, I_N` and measured scalar signals `ψᵢ(t)`.
///
/// In the tracking law the matrices are unknown and estimated; this type holds their
/// true values (for simulation and for the Lyapunov function (3.106)).
///
/// # Examples
/// ```
/// use formation_so3::tracking::InertiaModel;
/// use nalgebra::Matrix3;
/// let model = InertiaModel::<f64, 1> {
///     parameters: formation_so3::tracking::PerTerm {
///         rigid: Matrix3::from_diagonal(&[10.0, 12.0, 14.0].into()),
///         terms: [Matrix3::from_diagonal(&[-1.0, -1.0, -2.0].into())],
///     },
/// };
/// let i = model.inertia(&[0.5]);
/// assert_eq!(i[(2, 2)], 13.0);
/// assert_eq!(model.rate(&[2.0])[(0, 0)], -2.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InertiaModel<T: Real, const N: usize> {
    /// `I₀` (rigid) and `I₁ … I_N` \[kg·m²\].
    pub parameters: PerTerm<Matrix3<T>, N>,
}

impl<T: Real, const N: usize> InertiaModel<T, N> {
    /// `I = I₀ + Σ ψᵢ Iᵢ` (3.92) \[kg·m²\].
    pub fn inertia(&self, psi: &[T; N]) -> Matrix3<T> {
        let mut i = self.parameters.rigid;
        for (p, m) in psi.iter().zip(self.parameters.terms.iter()) {
            i += m * *p;
        }
        i
    }

    /// `İ = Σ ψ̇ᵢ Iᵢ` \[kg·m²/s\].
    pub fn rate(&self, psi_dot: &[T; N]) -> Matrix3<T> {
        let mut i = Matrix3::zeros();
        for (p, m) in psi_dot.iter().zip(self.parameters.terms.iter()) {
            i += m * *p;
        }
        i
    }
}

/// The parallel-axis term `m (rᵀr I − r rᵀ)` of (3.93) and (3.98) \[kg·m²\].
#[inline]
pub fn parallel_axis<T: Real>(mass: T, r: &Vector3<T>) -> Matrix3<T> {
    (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * mass
}

/// A body of mass `m` moving along a fixed line `r(t) = ρ(t) d` through the centre of
/// mass, the case of (3.93) that fits the linear model (3.92).
///
/// Its parallel-axis term is `m(rᵀr I − r rᵀ) = ρ² · m(dᵀd I − d dᵀ)`: the signal is
/// `ψ = ρ²` (`ψ̇ = 2ρρ̇`) and the constant matrix `Iᵢ = m(dᵀd I − d dᵀ)`. Its own
/// inertia `I_{m,i}` about its centre belongs to `I₀` (3.93).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MovingMass<T: Real> {
    /// The mass `mᵢ` \[kg\].
    pub mass: T,
    /// The direction `d` of motion (body axes); `r = ρ d` \[m\].
    pub direction: Vector3<T>,
}

impl<T: Real> MovingMass<T> {
    /// The constant matrix `Iᵢ = m(dᵀd I − d dᵀ)` of (3.92) for this body \[kg·m²\].
    pub fn parameter(&self) -> Matrix3<T> {
        parallel_axis(self.mass, &self.direction)
    }

    /// The signal `ψ = ρ²` and its rate `ψ̇ = 2ρρ̇` for position `ρ` \[m\] and speed `ρ̇` \[m/s\].
    pub fn signal(position: T, speed: T) -> (T, T) {
        (position * position, T::lit(2.0) * position * speed)
    }
}

/// Why a fuel tank model was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FuelTankError {
    /// A scalar field is NaN, infinite or not positive where it must be.
    NotPositive {
        /// The field: `"initial_mass"`, `"c1"`, `"shape"`.
        field: &'static str,
        /// Which component, for vector fields.
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// A field has a NaN or infinite entry.
    NonFinite {
        /// The field: `"dry_inertia"`, `"tank_position"`, `"higher_order"`.
        field: &'static str,
    },
}

impl fmt::Display for FuelTankError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive {
                field,
                index,
                value,
            } => {
                write!(
                    f,
                    "fuel tank: {field}[{index}] = {value} must be finite and positive"
                )
            }
            Self::NonFinite { field } => {
                write!(f, "fuel tank: {field} has a NaN or infinite entry")
            }
        }
    }
}

impl core::error::Error for FuelTankError {}

/// A spacecraft depleting the fuel of one tank, Eqs. (3.94)–(3.99).
///
/// Fuel flow (3.95): `ṁ_T = −c₁‖M‖ + Σ_{i≥2} cᵢ‖M‖ⁱ` (3.94 is `N = 1`), uniform density.
/// With `I_T = m_T diag(f)` and the parallel-axis term, the tank's inertia about the
/// spacecraft's centre of mass is `I_{T,C} = m_T α₁`,
/// `α₁ = diag(f) + r_Tᵀr_T I − r_T r_Tᵀ` (3.98), so with `ψᵢ(t) = ∫₀ᵗ ‖M‖ⁱ`
/// ```text
/// I(t) = I_dry + m₀α₁  +  ψ₁(−c₁α₁)  +  Σ_{i≥2} ψᵢ (cᵢα₁)        (3.92), (3.99)
/// ```
/// i.e. `I₀ = I_dry + m₀α₁`, `I₁ = −c₁α₁`, `Iᵢ = cᵢα₁`, `ψ̇ᵢ = ‖M‖ⁱ`.
///
/// Misprints:
/// - (3.99) writes `I₁ = −α₁c₁ I₃ₓ₃, ψ̇₁ = α₁‖M‖ I₃ₓ₃`, which counts `α₁` twice
///   (`I₁ψ̇₁` would be `−c₁α₁²‖M‖`) and makes `ψ` a matrix; (3.98) gives
///   `İ_{T,C} = −c₁‖M‖α₁`, hence `I₁ = −c₁α₁`, scalar `ψ̇₁ = ‖M‖`.
/// - (3.96) defines `fᵢ = (1/V)∫xᵢ² dV` but calls `fᵢ = 2R²/5` for a sphere; the
///   principal moment per unit mass is `(1/V)∫(x_j² + x_k²) dV` (`= 2R²/5` for a
///   sphere, while `(1/V)∫x² dV = R²/5`). Here `shape` is the principal moment per
///   unit mass (see [`FuelTank::spherical_shape`]).
///
/// When the tank is empty (`m_T ≤ 0`) the flow stops: [`FuelTank::psi_rate`] returns zero.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FuelTank<T: Real, const N: usize> {
    dry_inertia: Matrix3<T>,
    initial_mass: T,
    tank_position: Vector3<T>,
    shape: Vector3<T>,
    /// `c₁` (depletion, > 0) then `c₂ … c_N` (small corrections).
    coefficients: [T; N],
}

/// # Construction
impl<T: Real, const N: usize> FuelTank<T, N> {
    /// Validates and builds the tank model.
    ///
    /// * `dry_inertia` — inertia without fuel about the centre of mass \[kg·m²\],
    /// * `initial_mass` — `m₀ > 0` \[kg\],
    /// * `tank_position` — `r_T`, tank centre from the centre of mass \[m\],
    /// * `shape` — principal moments per unit fuel mass `f` \[m²\], each `> 0`,
    /// * `coefficients` — `[c₁, c₂, …, c_N]` of (3.95), `c₁ > 0` \[kg/(N·m·s)\].
    ///
    /// # Errors
    /// [`FuelTankError`] naming the field.
    pub fn try_new(
        dry_inertia: Matrix3<T>,
        initial_mass: T,
        tank_position: Vector3<T>,
        shape: Vector3<T>,
        coefficients: [T; N],
    ) -> Result<Self, FuelTankError> {
        if !dry_inertia.iter().all(nalgebra::ComplexField::is_finite) {
            return Err(FuelTankError::NonFinite {
                field: "dry_inertia",
            });
        }
        if !tank_position.iter().all(nalgebra::ComplexField::is_finite) {
            return Err(FuelTankError::NonFinite {
                field: "tank_position",
            });
        }
        positive("initial_mass", 0, initial_mass)?;
        for (i, f) in shape.iter().enumerate() {
            positive("shape", i, *f)?;
        }
        match coefficients.first() {
            Some(c1) => positive("c1", 0, *c1)?,
            None => {
                return Err(FuelTankError::NotPositive {
                    field: "c1",
                    index: 0,
                    value: f64::NAN,
                });
            }
        }
        if !coefficients.iter().all(nalgebra::ComplexField::is_finite) {
            return Err(FuelTankError::NonFinite {
                field: "higher_order",
            });
        }
        Ok(Self {
            dry_inertia,
            initial_mass,
            tank_position,
            shape,
            coefficients,
        })
    }

    /// The shape vector `f = (2/5) R² (1, 1, 1)` of a spherical tank of radius `R` \[m\].
    pub fn spherical_shape(radius: T) -> Vector3<T> {
        Vector3::repeat(T::lit(0.4) * radius * radius)
    }
}

/// # Model
impl<T: Real, const N: usize> FuelTank<T, N> {
    /// `α₁ = diag(f) + r_Tᵀr_T I − r_T r_Tᵀ` (3.98) \[m²\].
    pub fn alpha1(&self) -> Matrix3<T> {
        Matrix3::from_diagonal(&self.shape) + parallel_axis(T::one(), &self.tank_position)
    }

    /// The true parameters of the model (3.92): `I₀ = I_dry + m₀α₁`, `I₁ = −c₁α₁`,
    /// `Iᵢ = cᵢα₁` (3.99).
    pub fn model(&self) -> InertiaModel<T, N> {
        let a = self.alpha1();
        let mut terms = [Matrix3::zeros(); N];
        for (i, (t, c)) in terms.iter_mut().zip(self.coefficients.iter()).enumerate() {
            *t = if i == 0 { a * (-*c) } else { a * *c };
        }
        InertiaModel {
            parameters: PerTerm {
                rigid: self.dry_inertia + a * self.initial_mass,
                terms,
            },
        }
    }

    /// The fuel mass `m_T = m₀ − c₁ψ₁ + Σ_{i≥2} cᵢψᵢ` \[kg\].
    pub fn mass(&self, psi: &[T; N]) -> T {
        let mut m = self.initial_mass;
        for (i, (p, c)) in psi.iter().zip(self.coefficients.iter()).enumerate() {
            m += if i == 0 { -*c * *p } else { *c * *p };
        }
        m
    }

    /// `ψ̇ᵢ = ‖M‖ⁱ` (3.99) for the moment norm `‖M‖` \[N·m\], zero once the tank is empty.
    pub fn psi_rate(&self, moment_norm: T, psi: &[T; N]) -> [T; N] {
        let mut out = [T::zero(); N];
        if self.mass(psi) <= T::zero() {
            return out;
        }
        let mut p = T::one();
        for o in &mut out {
            p *= moment_norm;
            *o = p;
        }
        out
    }
}

fn positive<T: Real>(field: &'static str, index: usize, value: T) -> Result<(), FuelTankError> {
    if value.is_finite() && value > T::zero() {
        Ok(())
    } else {
        Err(FuelTankError::NotPositive {
            field,
            index,
            value: to_f64(value),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fuel_model_reproduces_parallel_axis_inertia() {
        let tank = FuelTank::<f64, 2>::try_new(
            Matrix3::from_diagonal(&Vector3::new(20.0, 25.0, 30.0)),
            10.0,
            Vector3::new(0.3, -0.1, 0.2),
            FuelTank::<f64, 2>::spherical_shape(0.25),
            [0.02, 0.001],
        )
        .unwrap();
        let psi = [30.0, 100.0];
        let m = tank.mass(&psi);
        let direct = tank.dry_inertia
            + Matrix3::from_diagonal(&tank.shape) * m
            + parallel_axis(m, &tank.tank_position);
        assert!((tank.model().inertia(&psi) - direct).norm() < 1e-12);
    }

    #[test]
    fn rejects_nonpositive_c1() {
        let r = FuelTank::<f64, 1>::try_new(
            Matrix3::identity(),
            1.0,
            Vector3::zeros(),
            Vector3::repeat(0.1),
            [0.0],
        );
        assert!(matches!(
            r,
            Err(FuelTankError::NotPositive { field: "c1", .. })
        ));
    }

    #[test]
    fn moving_mass_fits_linear_model() {
        let mm = MovingMass {
            mass: 2.0,
            direction: Vector3::new(0.0, 0.6, 0.8),
        };
        let (psi, _) = MovingMass::signal(1.5, 0.0);
        let r = mm.direction * 1.5;
        assert!((mm.parameter() * psi - parallel_axis(2.0, &r)).norm() < 1e-12);
    }
}

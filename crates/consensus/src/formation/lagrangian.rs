//! Lagrangian agents `M(r) r̈ + C(r, ṙ) ṙ = f + ω` (5.37) in ℝ³.

use formation_law::{Plant, Real};
use nalgebra::{Matrix3, Vector3};

use super::{FormationError, non_negative, positive};

/// The state of a Lagrangian agent: position `r` \[m\] and velocity `ṙ` \[m/s\].
pub type LagrangianState<T> = (Vector3<T>, Vector3<T>);

/// The inertia `M(r)` and the Coriolis-and-damping matrix `C(r, ṙ)` of (5.37).
///
/// For a model from Lagrange's equations with kinetic energy `½ṙᵀM(r)ṙ`, `C` built from
/// the Christoffel symbols makes `Ṁ − 2C` skew-symmetric; a damping term adds a positive
/// semidefinite part. The bounds (5.38) `M̲ ≤ ‖M‖ ≤ M̄`, `‖C‖ ≤ C̄‖ṙ‖` (plus the damping)
/// hold for both models of this module.
pub trait InertiaModel<T> {
    /// `M(r)`, symmetric positive definite \[kg\].
    fn mass(&self, r: &Vector3<T>) -> Matrix3<T>;
    /// `C(r, ṙ)` \[kg/s\].
    fn coriolis(&self, r: &Vector3<T>, v: &Vector3<T>) -> Matrix3<T>;
}

/// `M = m I`, `C = c I`: a point mass with linear damping.
///
/// # Examples
/// ```
/// use formation_consensus::formation::lagrangian::{ConstantInertia, InertiaModel};
/// use nalgebra::{Matrix3, Vector3};
/// let model = ConstantInertia::try_new(2.0, 0.5)?;
/// assert_eq!(model.mass(&Vector3::zeros()), Matrix3::identity() * 2.0);
/// # Ok::<(), formation_consensus::formation::FormationError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantInertia<T> {
    mass: T,
    damping: T,
}

impl<T: Real> ConstantInertia<T> {
    /// Mass `m > 0` \[kg\], damping `c ≥ 0` \[kg/s\].
    ///
    /// # Errors
    /// [`FormationError::NotPositive`] for `m`, [`FormationError::Negative`] for `c`.
    pub fn try_new(mass: T, damping: T) -> Result<Self, FormationError> {
        Ok(Self {
            mass: positive("mass", mass)?,
            damping: non_negative("damping", damping)?,
        })
    }

    /// `m` \[kg\].
    pub fn mass_value(&self) -> T {
        self.mass
    }

    /// `c` \[kg/s\].
    pub fn damping(&self) -> T {
        self.damping
    }
}

impl<T: Real> InertiaModel<T> for ConstantInertia<T> {
    #[inline]
    fn mass(&self, _r: &Vector3<T>) -> Matrix3<T> {
        Matrix3::identity() * self.mass
    }

    #[inline]
    fn coriolis(&self, _r: &Vector3<T>, _v: &Vector3<T>) -> Matrix3<T> {
        Matrix3::identity() * self.damping
    }
}

/// A documented example of a configuration-dependent inertia (a vehicle whose
/// effective mass along each axis varies with its position, as a tethered or
/// fluid-loaded body's does):
///
/// ```text
/// M(r) = diag(m + μ sin² r_y,  m + μ sin² r_z,  m + μ sin² r_x)      [kg]
/// C(r, ṙ)ₖⱼ = Σᵢ ½(∂ᵢMₖⱼ + ∂ⱼMₖᵢ − ∂ₖMᵢⱼ) ṙᵢ + c δₖⱼ                  [kg/s]
/// ```
///
/// (Christoffel symbols of the kinetic energy `½ṙᵀM(r)ṙ` plus the damping `c`), so
/// `m ≤ ‖M‖ ≤ m + μ` and `Ṁ − 2(C − cI)` is skew-symmetric: with `f = 0` the kinetic
/// energy decreases as `−c‖ṙ‖²`.
///
/// # Examples
/// ```
/// use formation_consensus::formation::lagrangian::{InertiaModel, PeriodicInertia};
/// use nalgebra::Vector3;
/// let model = PeriodicInertia::try_new(1.0, 0.5, 0.0)?;
/// let m = model.mass(&Vector3::new(0.0, core::f64::consts::FRAC_PI_2, 0.0));
/// assert_eq!(m[(0, 0)], 1.5);
/// # Ok::<(), formation_consensus::formation::FormationError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicInertia<T> {
    mass: T,
    variation: T,
    damping: T,
}

impl<T: Real> PeriodicInertia<T> {
    /// Base mass `m > 0` \[kg\], variation `μ ≥ 0` \[kg\], damping `c ≥ 0` \[kg/s\].
    ///
    /// # Errors
    /// [`FormationError::NotPositive`] for `m`, [`FormationError::Negative`] for `μ`
    /// or `c`.
    pub fn try_new(mass: T, variation: T, damping: T) -> Result<Self, FormationError> {
        Ok(Self {
            mass: positive("mass", mass)?,
            variation: non_negative("variation", variation)?,
            damping: non_negative("damping", damping)?,
        })
    }

    /// The diagonal `(m₁, m₂, m₃)` and the gradient `G[k][i] = ∂mₖ/∂rᵢ`.
    fn diagonal(&self, r: &Vector3<T>) -> (Vector3<T>, Matrix3<T>) {
        let mu = self.variation;
        let (sy, cy) = r.y.sin_cos();
        let (sz, cz) = r.z.sin_cos();
        let (sx, cx) = r.x.sin_cos();
        let two = T::lit(2.0);
        let diag = Vector3::new(
            self.mass + mu * sy * sy,
            self.mass + mu * sz * sz,
            self.mass + mu * sx * sx,
        );
        let mut grad = Matrix3::zeros();
        grad[(0, 1)] = mu * two * sy * cy;
        grad[(1, 2)] = mu * two * sz * cz;
        grad[(2, 0)] = mu * two * sx * cx;
        (diag, grad)
    }
}

impl<T: Real> InertiaModel<T> for PeriodicInertia<T> {
    #[inline]
    fn mass(&self, r: &Vector3<T>) -> Matrix3<T> {
        Matrix3::from_diagonal(&self.diagonal(r).0)
    }

    /// For a diagonal `M = diag(mₖ(r))` the Christoffel form is
    /// `Cₖⱼ = ½δₖⱼ (∇mₖ · ṙ) + ½ṙₖ ∂ⱼmₖ − ½ṙⱼ ∂ₖmⱼ`.
    fn coriolis(&self, r: &Vector3<T>, v: &Vector3<T>) -> Matrix3<T> {
        let (_, g) = self.diagonal(r);
        let half = T::lit(0.5);
        Matrix3::from_fn(|k, j| {
            let diag = if k == j {
                (g.row(k) * v).x + self.damping / half
            } else {
                T::zero()
            };
            half * (diag + v[k] * g[(k, j)] - v[j] * g[(j, k)])
        })
    }
}

/// The plant (5.37): `ṙ = v`, `v̇ = M(r)⁻¹ (f − C(r, v) v)` with the force `f` \[N\]
/// (disturbance included) as its input.
///
/// # NaN policy
/// A NaN state or force propagates; an inertia without a Cholesky factor (not positive
/// definite) gives a NaN acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LagrangianAgent<I> {
    /// The inertia model.
    pub model: I,
}

impl<T: Real, I: InertiaModel<T>> Plant<T> for LagrangianAgent<I> {
    type State = LagrangianState<T>;
    type Input = Vector3<T>;

    #[inline]
    fn derivative(
        &self,
        _t: T,
        (r, v): &LagrangianState<T>,
        force: &Vector3<T>,
    ) -> LagrangianState<T> {
        let rhs = force - self.model.coriolis(r, v) * v;
        let a = nalgebra::linalg::Cholesky::new(self.model.mass(r))
            .map_or_else(|| Vector3::repeat(T::lit(f64::NAN)), |c| c.solve(&rhs));
        (*v, a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_law::integrator::rk4;

    macro_rules! energy_test {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                // f = 0: d/dt ½ṙᵀMṙ = −c‖ṙ‖² (Ṁ − 2C skew): the energy balance closes.
                let model = PeriodicInertia::<$t>::try_new(1.0, 0.6, 0.2).unwrap();
                let plant = LagrangianAgent { model };
                let mut x: LagrangianState<$t> =
                    (Vector3::new(0.3, -0.7, 1.1), Vector3::new(1.0, -0.5, 0.8));
                let energy =
                    |x: &LagrangianState<$t>| 0.5 * (x.1.transpose() * model.mass(&x.0) * x.1).x;
                let e0 = energy(&x);
                let mut dissipated = 0.0;
                let h: $t = 1e-3;
                for k in 0..3000_u16 {
                    let p0 = 0.2 * x.1.norm_squared();
                    x = rk4(&x, <$t>::from(k) * h, h, |t, x| {
                        plant.derivative(t, x, &Vector3::zeros())
                    });
                    let p1 = 0.2 * x.1.norm_squared();
                    dissipated += 0.5 * (p0 + p1) * h;
                }
                let balance = energy(&x) + dissipated - e0;
                assert!(balance.abs() < $tol * e0, "energy balance off by {balance}");
            }
        };
    }
    energy_test!(
        christoffel_coriolis_conserves_energy_up_to_damping_f64,
        f64,
        1e-6
    );
    energy_test!(
        christoffel_coriolis_conserves_energy_up_to_damping_f32,
        f32,
        1e-3
    );

    #[test]
    fn m_minus_two_c_is_skew_without_damping() {
        let model = PeriodicInertia::<f64>::try_new(1.0, 0.6, 0.0).unwrap();
        let (r, v) = (Vector3::new(0.4, 1.2, -0.3), Vector3::new(0.5, -1.0, 2.0));
        // Ṁ = Σᵢ ∂ᵢM ṙᵢ by central differences along ṙ.
        let h = 1e-6;
        let m_dot = (model.mass(&(r + v * h)) - model.mass(&(r - v * h))) / (2.0 * h);
        let n = m_dot - model.coriolis(&r, &v) * 2.0;
        assert!((n + n.transpose()).norm() < 1e-8, "{n}");
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(ConstantInertia::try_new(0.0, 1.0_f64).is_err());
        assert!(ConstantInertia::try_new(1.0, -1.0_f64).is_err());
        assert!(PeriodicInertia::try_new(1.0, f64::NAN, 0.0).is_err());
    }
}

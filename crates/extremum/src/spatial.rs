//! The constant-speed vehicle in space and its cooperative source seeking (the 3-D
//! runs of Fig. 4.14–4.15), the vehicle of the spatial motion camouflage (Fig. 4.22).
//!
//! The thesis points the 3-D vehicle at "(4.46)–(4.48)", which are estimator bounds,
//! not vehicle equations. The model chosen here is the kinematics of a curve in its
//! natural (Bishop, rotation-minimizing) frame — the model of Justh and Krishnaprasad's
//! spatial motion camouflage — at the constant speed `U`:
//! ```text
//! ṙ = U x,   ẋ = u y + v z,   ẏ = −u x,   ż = −v x
//! ```
//! `(x, y, z)` the columns of the attitude `R` (`x` the heading), steered by the two
//! turning rates `u` (towards `y`) and `v` (towards `z`) \[rad/s\], with no rate about
//! the heading. In body axes `Ṙ = R hat(Ω)` with `Ω = (0, −v, u)`; the state is the
//! position and the attitude as a unit quaternion, integrated by RKMK4. In the plane
//! `z = const` with `v = 0` it is the [`Unicycle`](crate::unicycle::Unicycle), `u = θ̇`.

use formation_law::{Plant, Real};
use nalgebra::{UnitQuaternion, Vector2, Vector3};

use crate::ParameterError;
use crate::error::positive;

pub use seeking::{SpatialSourceSeeking, SpatialSourceSeekingBuilder};

mod seeking;

/// The state of a [`SpatialVehicle`]: position \[m\] and attitude (body `x` the heading).
pub type SpatialState<T> = (Vector3<T>, UnitQuaternion<T>);

/// A vehicle moving at the constant speed `U` \[m/s\] along its heading, steered by the
/// turning rates `(u, v)` \[rad/s\] of its natural frame (see the
/// [module documentation](self)).
///
/// # Examples
/// A constant `u` turns the vehicle on a circle of radius `U/u` in the `x`–`y` plane:
/// ```
/// use formation_extremum::spatial::{SpatialState, SpatialVehicle};
/// use formation_law::{Plant, integrator::rk4};
/// use nalgebra::{UnitQuaternion, Vector2, Vector3};
/// let v = SpatialVehicle::try_new(0.5_f64)?;
/// let mut x: SpatialState<f64> = (Vector3::zeros(), UnitQuaternion::identity());
/// for k in 0..1000 {
///     x = rk4(&x, f64::from(k) * 0.01, 0.01, |t, x| v.derivative(t, x, &Vector2::new(0.25, 0.0)));
/// }
/// assert!(((x.0 - Vector3::new(0.0, 2.0, 0.0)).norm() - 2.0).abs() < 1e-9);
/// # Ok::<(), formation_extremum::ParameterError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialVehicle<T> {
    speed: T,
}

impl<T: Real> SpatialVehicle<T> {
    /// A vehicle at speed `U > 0` \[m/s\].
    ///
    /// # Errors
    /// [`ParameterError::NotPositive`] (`speed`) unless `U` is finite and positive.
    pub fn try_new(speed: T) -> Result<Self, ParameterError> {
        Ok(Self {
            speed: positive("speed", speed)?,
        })
    }

    /// The speed `U` \[m/s\].
    pub fn speed(&self) -> T {
        self.speed
    }
}

/// The heading `R e₁` of an attitude.
#[inline]
pub fn heading<T: Real>(attitude: &UnitQuaternion<T>) -> Vector3<T> {
    attitude * Vector3::x()
}

impl<T: Real> Plant<T> for SpatialVehicle<T> {
    type State = SpatialState<T>;
    type Input = Vector2<T>;

    #[inline]
    fn derivative(
        &self,
        _t: T,
        (_, q): &SpatialState<T>,
        turn: &Vector2<T>,
    ) -> (Vector3<T>, Vector3<T>) {
        (
            heading(q) * self.speed,
            Vector3::new(T::zero(), -turn.y, turn.x),
        )
    }
}

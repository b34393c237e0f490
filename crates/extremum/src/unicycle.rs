//! Unicycles at constant forward speed (the kinematic "Dubins" vehicle of Section 4.5):
//! `ẋ = U cos θ`, `ẏ = U sin θ`, `θ̇ = ω`, steered by the turning rate `ω` \[rad/s\].
//!
//! With a constant turning rate the vehicle runs round a circle of radius `U/|ω|`.
//!
//! The laws: [`HeadingConsensus`] (a common turning rate, synchronized headings) and
//! [`SourceSeeking`], the cooperative source seeking of Section 4.4 (4.118)–(4.120),
//! whose averaged orbit (4.128) and its stability are in [`orbit`].

use formation_law::{AgentLaw, Certificate, Circle, Figures, Neighbor, Output, Plant, Real};
use nalgebra::Vector2;

/// The state of a unicycle: position `r = (x, y)` \[m\] and heading `θ` \[rad\].
pub type UnicycleState<T> = (Vector2<T>, Circle<T>);

/// A unicycle moving at the constant forward speed `U` \[m/s\], its turning rate `ω`
/// \[rad/s\] the input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unicycle<T> {
    speed: T,
}

pub use crate::ParameterError;
pub use crate::cooperative::{
    CostPoint, FormationCost, SeekingFilters, SeekingMessage, SeekingSums, SeekingView,
    SignalFilter, SourceSeekingError,
};
pub use seeking::{SourceSeeking, SourceSeekingBuilder};

use crate::error::{finite, positive, to_f64};

pub mod orbit;
mod seeking;

impl<T: Real> Unicycle<T> {
    /// A unicycle at forward speed `U > 0` \[m/s\].
    ///
    /// # Errors
    /// [`ParameterError::NotPositive`] unless `U` is finite and positive.
    pub fn try_new(speed: T) -> Result<Self, ParameterError> {
        Ok(Self {
            speed: positive("speed", speed)?,
        })
    }

    /// The forward speed `U` \[m/s\].
    pub fn speed(&self) -> T {
        self.speed
    }
}

impl<T: Real + formation_law::VectorSpace<T>> Plant<T> for Unicycle<T> {
    type State = UnicycleState<T>;
    type Input = T;

    #[inline]
    fn derivative(&self, _t: T, (_, theta): &UnicycleState<T>, omega: &T) -> (Vector2<T>, T) {
        let (s, c) = theta.0.sin_cos();
        (Vector2::new(c, s) * self.speed, *omega)
    }
}

/// Heading consensus at a common turning rate: `ωᵢ = ω₀ + k Σⱼ aᵢⱼ sin(θⱼ − θᵢ)`.
///
/// Each agent broadcasts its position and heading; the law reads the headings. With
/// `k = 0` every vehicle turns at `ω₀` (a circle of radius `U/|ω₀|`); with `k > 0` the
/// headings synchronize (the Kuramoto coupling), so the vehicles circle in parallel.
/// The certificate is the potential `V = ½ Σᵢ Σⱼ aᵢⱼ (1 − cos(θᵢ − θⱼ))`, which does
/// not increase: `V̇ = −k Σᵢ (Σⱼ aᵢⱼ sin(θᵢ − θⱼ))²` (the common `ω₀` drops out).
///
/// # Examples
/// ```
/// use formation_extremum::unicycle::HeadingConsensus;
/// use formation_law::{AgentLaw, Circle, Neighbor};
/// use nalgebra::Vector2;
/// let law = HeadingConsensus::try_new(0.5, 1.0).unwrap();
/// let own = (Vector2::zeros(), Circle(0.0));
/// let heard = [Neighbor { weight: 1.0, message: (Vector2::zeros(), Circle(0.3)) }];
/// let omega = law.output(0.0, &own, &(), &(), &heard).command;
/// assert!((omega - (0.5 + 0.3_f64.sin())).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingConsensus<T> {
    omega0: T,
    gain: T,
}

impl<T: Real> HeadingConsensus<T> {
    /// The law with the common turning rate `ω₀` \[rad/s\] and the coupling gain `k ≥ 0`
    /// \[1/s\].
    ///
    /// # Errors
    /// [`ParameterError::NotFinite`] for a non-finite `ω₀`;
    /// [`ParameterError::NotPositive`] for a non-finite or negative `k`.
    pub fn try_new(omega0: T, gain: T) -> Result<Self, ParameterError> {
        let omega0 = finite("omega0", omega0)?;
        if !(gain.is_finite() && gain >= T::zero()) {
            return Err(ParameterError::NotPositive {
                name: "gain",
                value: to_f64(gain),
            });
        }
        Ok(Self { omega0, gain })
    }

    /// `ω₀` \[rad/s\].
    pub fn omega0(&self) -> T {
        self.omega0
    }

    /// `k` \[1/s\].
    pub fn gain(&self) -> T {
        self.gain
    }
}

impl<T: Real> AgentLaw<T> for HeadingConsensus<T> {
    type State = UnicycleState<T>;
    type Input = ();
    type Estimate = ();
    type Message = UnicycleState<T>;
    type Command = T;

    #[inline]
    fn output(
        &self,
        _t: T,
        (_, theta): &UnicycleState<T>,
        _input: &(),
        _estimate: &(),
        neighbours: &[Neighbor<T, UnicycleState<T>>],
    ) -> Output<T, ()> {
        let mut coupling = T::zero();
        for n in neighbours {
            coupling += n.weight * (n.message.1.0 - theta.0).sin();
        }
        Output {
            command: self.omega0 + self.gain * coupling,
            estimate_rate: (),
        }
    }

    #[inline]
    fn broadcast(&self, own: &UnicycleState<T>, _estimate: &()) -> UnicycleState<T> {
        *own
    }
}

impl<T: Real> Certificate<T> for HeadingConsensus<T> {
    type Agent = UnicycleState<T>;
    /// `Σᵢ Σⱼ aᵢⱼ (1 − cos(θᵢ − θⱼ))`.
    type Sums = T;

    fn accumulate<'a, I>(&self, sums: &mut T, own: &'a UnicycleState<T>, neighbours: I)
    where
        I: Iterator<Item = (T, &'a UnicycleState<T>)> + Clone,
    {
        for (a, other) in neighbours {
            *sums += a * (T::one() - (own.1.0 - other.1.0).cos());
        }
    }

    fn figures(&self, sums: &T) -> Figures<T> {
        Figures {
            lyapunov: *sums * T::lit(0.5),
            disagreement: *sums,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_law::integrator::closed_loop_step;

    macro_rules! circle_radius {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                // U = 0.5, ω = 0.25: radius 2, centre at (0, 2) from the origin heading +x.
                let plant = Unicycle::<$t>::try_new(0.5).unwrap();
                let law = HeadingConsensus::<$t>::try_new(0.25, 0.0).unwrap();
                let mut x: UnicycleState<$t> = (Vector2::zeros(), Circle(0.0));
                let h: $t = 0.01;
                for k in 0..4000_u16 {
                    x = closed_loop_step(
                        &plant,
                        &law,
                        <$t>::from(k) * h,
                        h,
                        &x,
                        &(),
                        &[],
                        |x| *x,
                        |_| (),
                        |_, u| *u,
                    )
                    .state;
                    let r = (x.0 - Vector2::new(0.0, 2.0)).norm();
                    assert!((r - 2.0).abs() < $tol, "radius {r}");
                }
            }
        };
    }
    circle_radius!(
        a_constant_turning_rate_gives_the_circle_of_radius_u_over_omega_f64,
        f64,
        1e-9
    );
    circle_radius!(
        a_constant_turning_rate_gives_the_circle_of_radius_u_over_omega_f32,
        f32,
        1e-3
    );

    macro_rules! heading_potential {
        ($name:ident, $t:ty) => {
            /// Heading consensus on a line of three unicycles: the potential
            /// V = ½ Σᵢ Σⱼ aᵢⱼ (1 − cos(θᵢ − θⱼ)) never increases, and the headings meet.
            #[test]
            fn $name() {
                let plant = Unicycle::<$t>::try_new(0.5).unwrap();
                let law = HeadingConsensus::<$t>::try_new(0.25, 1.0).unwrap();
                let mut x: [UnicycleState<$t>; 3] = [
                    (Vector2::zeros(), Circle(0.0)),
                    (Vector2::new(1.0, 0.0), Circle(2.0)),
                    (Vector2::new(2.0, 0.0), Circle(-1.0)),
                ];
                let h: $t = 0.01;
                let mut last = <$t>::INFINITY;
                for k in 0..2000_u16 {
                    let msgs = x;
                    let mut v = 0.0;
                    for i in 0..3_usize {
                        let heard: Vec<_> = [i.wrapping_sub(1), i + 1]
                            .into_iter()
                            .filter(|j| *j < 3)
                            .map(|j| Neighbor {
                                weight: 1.0,
                                message: msgs[j],
                            })
                            .collect();
                        law.accumulate(
                            &mut v,
                            &msgs[i],
                            heard.iter().map(|n| (n.weight, &n.message)),
                        );
                        x[i] = closed_loop_step(
                            &plant,
                            &law,
                            <$t>::from(k) * h,
                            h,
                            &msgs[i],
                            &(),
                            &heard,
                            |x| *x,
                            |_| (),
                            |_, u| *u,
                        )
                        .state;
                    }
                    let v = law.figures(&v).lyapunov;
                    assert!(v <= last + 1e-6, "V rose: {last} → {v}");
                    last = v;
                }
                assert!(last < 1e-6, "V = {last}");
            }
        };
    }
    heading_potential!(heading_consensus_potential_never_increases_f64, f64);
    heading_potential!(heading_consensus_potential_never_increases_f32, f32);

    #[test]
    fn bad_parameters_are_refused() {
        assert!(Unicycle::try_new(0.0_f64).is_err());
        assert!(Unicycle::try_new(f64::NAN).is_err());
        assert!(HeadingConsensus::try_new(f64::INFINITY, 1.0).is_err());
        assert!(HeadingConsensus::try_new(0.0, -1.0_f64).is_err());
        assert!(HeadingConsensus::try_new(0.0, 0.0_f64).is_ok());
    }
}

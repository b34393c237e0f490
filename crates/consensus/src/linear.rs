//! Linear consensus of single integrators: `ẋᵢ = uᵢ`, `uᵢ = −k Σⱼ aᵢⱼ (xᵢ − xⱼ)` in ℝᴺ.
//!
//! The network is `ẋ = −k (L ⊗ I_N) x`: on a connected graph every component converges
//! to the average of the initial states (the Laplacian is symmetric, so the average is
//! invariant), and the disagreement `x − x̄` decays as `e^{−k λ₂ t}` with `λ₂` the
//! algebraic connectivity of the graph.

use core::fmt;

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Plant, Real};
use nalgebra::SVector;

/// A single integrator `ẋ = u` in ℝᴺ: a holonomic point whose velocity is commanded
/// \[m/s\].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SingleIntegrator<const N: usize>;

impl<T: Real, const N: usize> Plant<T> for SingleIntegrator<N> {
    type State = SVector<T, N>;
    type Input = SVector<T, N>;

    #[inline]
    fn derivative(&self, _t: T, _x: &SVector<T, N>, u: &SVector<T, N>) -> SVector<T, N> {
        *u
    }
}

/// A gain the constructor refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum GainError {
    /// The gain is NaN, infinite, zero or negative.
    NotPositive {
        /// The gain's name.
        gain: &'static str,
        /// Its value.
        value: f64,
    },
}

impl fmt::Display for GainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive { gain, value } => {
                write!(f, "{gain} = {value}, expected a finite value > 0")
            }
        }
    }
}

impl core::error::Error for GainError {}

/// The linear consensus law `uᵢ = −k Σⱼ aᵢⱼ (xᵢ − xⱼ)` on ℝᴺ, with the gain `k > 0`.
///
/// Each agent broadcasts its position `xᵢ`. Its certificate is the Laplacian potential
/// `V = ½ xᵀ(L ⊗ I)x = ¼ Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²`, which decreases as
/// `V̇ = −k ‖(L ⊗ I)x‖²` along the continuous closed loop.
///
/// # Examples
/// ```
/// use formation_consensus::linear::LinearConsensus;
/// use formation_law::{AgentLaw, Neighbor};
/// use nalgebra::Vector3;
/// let law = LinearConsensus::<f64, 3>::try_new(2.0).unwrap();
/// let heard = [Neighbor { weight: 1.0, message: Vector3::new(1.0, 0.0, 0.0) }];
/// let u = law.output(0.0, &Vector3::zeros(), &(), &(), &heard).command;
/// assert_eq!(u, Vector3::new(2.0, 0.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearConsensus<T, const N: usize> {
    gain: T,
}

impl<T: Real, const N: usize> LinearConsensus<T, N> {
    /// The law with gain `k` \[1/s\].
    ///
    /// # Errors
    /// [`GainError::NotPositive`] unless `k` is finite and positive.
    pub fn try_new(gain: T) -> Result<Self, GainError> {
        if gain.is_finite() && gain > T::zero() {
            Ok(Self { gain })
        } else {
            Err(GainError::NotPositive {
                gain: "gain",
                value: nalgebra::try_convert(gain).unwrap_or(f64::NAN),
            })
        }
    }

    /// The gain `k`.
    pub fn gain(&self) -> T {
        self.gain
    }
}

/// `Σⱼ aᵢⱼ (xᵢ − xⱼ)` over the neighbours' broadcast states: the Laplacian row of
/// agent `i` applied to the network's states, which every linear consensus law feeds
/// through its gain.
#[inline]
pub fn weighted_disagreement<T: Real, const N: usize>(
    own: &SVector<T, N>,
    neighbours: &[Neighbor<T, SVector<T, N>>],
) -> SVector<T, N> {
    let mut sum = SVector::<T, N>::zeros();
    for n in neighbours {
        sum += (own - n.message) * n.weight;
    }
    sum
}

impl<T: Real, const N: usize> AgentLaw<T> for LinearConsensus<T, N> {
    type State = SVector<T, N>;
    type Input = ();
    type Estimate = ();
    type Message = SVector<T, N>;
    type Command = SVector<T, N>;

    #[inline]
    fn output(
        &self,
        _t: T,
        own: &SVector<T, N>,
        _input: &(),
        _estimate: &(),
        neighbours: &[Neighbor<T, SVector<T, N>>],
    ) -> Output<SVector<T, N>, ()> {
        let sum = weighted_disagreement(own, neighbours);
        Output {
            command: sum * -self.gain,
            estimate_rate: (),
        }
    }

    #[inline]
    fn broadcast(&self, own: &SVector<T, N>, _estimate: &()) -> SVector<T, N> {
        *own
    }
}

impl<T: Real, const N: usize> Certificate<T> for LinearConsensus<T, N> {
    type Agent = SVector<T, N>;
    /// `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²`.
    type Sums = T;

    fn accumulate<'a, I>(&self, sums: &mut T, own: &'a SVector<T, N>, neighbours: I)
    where
        I: Iterator<Item = (T, &'a SVector<T, N>)> + Clone,
    {
        for (a, x) in neighbours {
            *sums += a * (own - x).norm_squared();
        }
    }

    fn figures(&self, sums: &T) -> Figures<T> {
        Figures {
            lyapunov: *sums * T::lit(0.25),
            disagreement: *sums,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use formation_law::integrator::closed_loop_step;
    use nalgebra::Vector2;

    #[test]
    fn bad_gains_are_refused_with_their_value() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = LinearConsensus::<f64, 2>::try_new(bad).unwrap_err();
            assert!(e.to_string().starts_with("gain = "), "{e}");
        }
        assert!(LinearConsensus::<f32, 2>::try_new(0.5).is_ok());
    }

    macro_rules! two_agents_meet {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                // Two agents exchanging every step: they meet at the average, and V
                // never increases.
                let law = LinearConsensus::<$t, 2>::try_new(1.0).unwrap();
                let mut x = [Vector2::new(1.0, 0.0), Vector2::new(-1.0, 2.0)];
                let h: $t = 0.01;
                let mut last = <$t>::INFINITY;
                for k in 0..2000_u16 {
                    let msgs = x.map(|x| law.broadcast(&x, &()));
                    let mut v = 0.0;
                    for i in 0..2 {
                        let j = 1 - i;
                        law.accumulate(&mut v, &x[i], [(1.0, &x[j])].into_iter());
                    }
                    let v = law.figures(&v).lyapunov;
                    assert!(v <= last * (1.0 + 1e-6) + 1e-12, "V rose: {last} → {v}");
                    last = v;
                    for i in 0..2 {
                        let heard = [Neighbor {
                            weight: 1.0,
                            message: msgs[1 - i],
                        }];
                        x[i] = closed_loop_step(
                            &SingleIntegrator::<2>,
                            &law,
                            <$t>::from(k) * h,
                            h,
                            &x[i],
                            &(),
                            &heard,
                            |x| *x,
                            |_| (),
                            |_, u| *u,
                        )
                        .state;
                    }
                }
                for xi in x {
                    assert!((xi - Vector2::new(0.0, 1.0)).norm() < $tol);
                }
            }
        };
    }
    two_agents_meet!(two_agents_meet_at_the_average_f64, f64, 1e-12);
    two_agents_meet!(two_agents_meet_at_the_average_f32, f32, 1e-5);
}

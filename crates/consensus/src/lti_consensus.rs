//! The consensus law (5.7) for linear agents: `uᵢ = k₂ K Σⱼ aᵢⱼ (xᵢ − xⱼ)`.

use core::fmt;

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output, Real};
use nalgebra::{SMatrix, SVector};

use crate::linear::weighted_disagreement;

/// Gains the constructor of [`LtiConsensus`] refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum LtiGainError {
    /// The gain `k₂K` has a NaN or infinite entry.
    GainNotFinite,
    /// The Lyapunov matrix `P⁻¹` is not finite, not symmetric or not positive definite.
    LyapunovNotPositive,
}

impl fmt::Display for LtiGainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::GainNotFinite => write!(f, "gain k2·K has a NaN or infinite entry"),
            Self::LyapunovNotPositive => write!(
                f,
                "lyapunov matrix P⁻¹ is not a finite symmetric positive-definite matrix"
            ),
        }
    }
}

impl core::error::Error for LtiGainError {}

/// The distributed consensus law (5.7) for agents `ẋ = A x + B u + …`:
///
/// ```text
/// uᵢ = k₂ K Σⱼ aᵢⱼ (xᵢ − xⱼ)                                               (5.7)
/// ```
///
/// with the `M × N` matrix `G = k₂K` (from the synthesis: `K = −½BᵀP⁻¹`,
/// `k₂ ≥ k₃/λ₂`, (5.20)). Each agent broadcasts its state `xᵢ`. The law keeps the
/// synthesis' `P⁻¹` for its certificate, the Lyapunov function (5.11)
///
/// ```text
/// V = (1/n) Σᵢ eᵢᵀ P⁻¹ eᵢ,   eᵢ = xᵢ − x̄
/// ```
///
/// which the LMIs (5.20) make strictly decreasing away from consensus, and the
/// disagreement `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²`.
///
/// # NaN policy
/// Gains are checked by [`LtiConsensus::try_new`]; a NaN state or weight propagates to
/// the command.
///
/// # Examples
/// ```
/// use formation_consensus::lti_consensus::LtiConsensus;
/// use formation_law::{AgentLaw, Neighbor};
/// use nalgebra::{Matrix1x2, Matrix2, Vector1, Vector2};
/// let law = LtiConsensus::try_new(Matrix1x2::new(-1.0, -2.0), Matrix2::identity())?;
/// let heard = [Neighbor { weight: 1.0, message: Vector2::new(1.0, 0.0) }];
/// let u = law.output(0.0, &Vector2::zeros(), &(), &(), &heard).command;
/// assert_eq!(u, Vector1::new(1.0));
/// # Ok::<(), formation_consensus::lti_consensus::LtiGainError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LtiConsensus<T, const N: usize, const M: usize> {
    gain: SMatrix<T, M, N>,
    lyapunov: SMatrix<T, N, N>,
}

impl<T: Real, const N: usize, const M: usize> LtiConsensus<T, N, M> {
    /// The law with the gain `G = k₂K` and the Lyapunov matrix `P⁻¹` of its certificate.
    ///
    /// # Errors
    /// [`LtiGainError::GainNotFinite`]; [`LtiGainError::LyapunovNotPositive`] unless
    /// `P⁻¹` is finite, symmetric (to `10³ ε` relative) and has a Cholesky factor.
    pub fn try_new(
        gain: SMatrix<T, M, N>,
        lyapunov: SMatrix<T, N, N>,
    ) -> Result<Self, LtiGainError> {
        if !gain.iter().all(nalgebra::ComplexField::is_finite) {
            return Err(LtiGainError::GainNotFinite);
        }
        let scale = lyapunov.amax();
        let tol = T::eps() * T::lit(1e3) * scale;
        let symmetric = (lyapunov - lyapunov.transpose()).amax() <= tol;
        if !(lyapunov.iter().all(nalgebra::ComplexField::is_finite)
            && symmetric
            && nalgebra::linalg::Cholesky::new(lyapunov).is_some())
        {
            return Err(LtiGainError::LyapunovNotPositive);
        }
        Ok(Self { gain, lyapunov })
    }

    /// `G = k₂K`.
    pub fn gain(&self) -> &SMatrix<T, M, N> {
        &self.gain
    }

    /// `P⁻¹`.
    pub fn lyapunov(&self) -> &SMatrix<T, N, N> {
        &self.lyapunov
    }
}

impl<T: Real, const N: usize, const M: usize> AgentLaw<T> for LtiConsensus<T, N, M> {
    type State = SVector<T, N>;
    type Input = ();
    type Estimate = ();
    type Message = SVector<T, N>;
    type Command = SVector<T, M>;

    #[inline]
    fn output(
        &self,
        _t: T,
        own: &SVector<T, N>,
        _input: &(),
        _estimate: &(),
        neighbours: &[Neighbor<T, SVector<T, N>>],
    ) -> Output<SVector<T, M>, ()> {
        let sum = weighted_disagreement(own, neighbours);
        Output {
            command: self.gain * sum,
            estimate_rate: (),
        }
    }

    #[inline]
    fn broadcast(&self, own: &SVector<T, N>, _estimate: &()) -> SVector<T, N> {
        *own
    }
}

/// The running sums of [`LtiConsensus`]'s certificate: the mean and the spread about it
/// by Welford's update (no cancellation when the mean is far larger than the
/// disagreement, as for unstable agents in consensus).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LtiSums<T, const N: usize> {
    /// The running mean `x̄ₖ` of the agents seen.
    mean: SVector<T, N>,
    /// `Σᵢ (xᵢ − x̄ₖ)ᵀ P⁻¹ (xᵢ − x̄ₖ)` over the agents seen.
    spread: T,
    /// The number of agents seen.
    count: T,
    /// `Σᵢ Σⱼ aᵢⱼ ‖xᵢ − xⱼ‖²`.
    disagreement: T,
}

impl<T: Real, const N: usize> Default for LtiSums<T, N> {
    fn default() -> Self {
        Self {
            mean: SVector::zeros(),
            spread: T::zero(),
            count: T::zero(),
            disagreement: T::zero(),
        }
    }
}

impl<T: Real, const N: usize, const M: usize> Certificate<T> for LtiConsensus<T, N, M> {
    type Agent = SVector<T, N>;
    type Sums = LtiSums<T, N>;

    fn accumulate<'a, I>(&self, sums: &mut LtiSums<T, N>, own: &'a SVector<T, N>, neighbours: I)
    where
        I: Iterator<Item = (T, &'a SVector<T, N>)> + Clone,
    {
        sums.count += T::one();
        let before = own - sums.mean;
        sums.mean += before / sums.count;
        let after = own - sums.mean;
        sums.spread += (before.transpose() * self.lyapunov * after).x;
        for (a, x) in neighbours {
            sums.disagreement += a * (own - x).norm_squared();
        }
    }

    /// `V = (1/n) Σᵢ (xᵢ − x̄)ᵀ P⁻¹ (xᵢ − x̄)` (5.11).
    fn figures(&self, sums: &LtiSums<T, N>) -> Figures<T> {
        let lyapunov = if sums.count > T::zero() {
            sums.spread / sums.count
        } else {
            T::zero()
        };
        Figures {
            lyapunov,
            disagreement: sums.disagreement,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lti::LtiAgent;
    use formation_law::integrator::closed_loop_step;
    use nalgebra::{Matrix1, Vector1};

    #[test]
    fn bad_gains_are_refused() {
        let p = Matrix1::new(1.0);
        assert_eq!(
            LtiConsensus::<f64, 1, 1>::try_new(Matrix1::new(f64::NAN), p).unwrap_err(),
            LtiGainError::GainNotFinite
        );
        assert_eq!(
            LtiConsensus::<f64, 1, 1>::try_new(Matrix1::new(1.0), Matrix1::new(-1.0)).unwrap_err(),
            LtiGainError::LyapunovNotPositive
        );
        let asymmetric = nalgebra::Matrix2::new(1.0, 0.5, 0.0, 1.0);
        assert!(
            LtiConsensus::<f64, 2, 1>::try_new(nalgebra::Matrix1x2::zeros(), asymmetric).is_err()
        );
    }

    /// Three unstable scalar agents `ẋ = x + u` on a path (`λ₂ = 1`): `P = 1` solves
    /// (5.20) with `k₃ = 4` (`2P + P² − k₃ = −1 < 0`), so `k₂ = 4`, `K = −½`, `G = −2`.
    /// The disagreement decays as `e^{(1 − 2λₖ)t}`; with the sign of `G` flipped it
    /// grows, and so does `V`.
    macro_rules! lyapunov_decreases {
        ($name:ident, $flipped:ident, $t:ty) => {
            fn run(gain: $t) -> ($t, $t, bool) {
                let plant = LtiAgent::<$t, _, 1, 1, 1, 1>::try_new(
                    Matrix1::new(1.0),
                    Matrix1::new(1.0),
                    Matrix1::new(0.0),
                    Matrix1::new(0.0),
                    |_: &Vector1<$t>| Vector1::new(0.0),
                )
                .unwrap();
                let law = LtiConsensus::<$t, 1, 1>::try_new(Matrix1::new(gain), Matrix1::new(1.0))
                    .unwrap();
                let edges: [&[usize]; 3] = [&[1], &[0, 2], &[1]];
                let mut x = [Vector1::new(1.0), Vector1::new(-0.5), Vector1::new(0.2)];
                let v = |x: &[Vector1<$t>; 3]| {
                    let mut sums = LtiSums::default();
                    for (i, xi) in x.iter().enumerate() {
                        law.accumulate(&mut sums, xi, edges[i].iter().map(|&j| (1.0, &x[j])));
                    }
                    law.figures(&sums).lyapunov
                };
                let (v0, mut monotone) = (v(&x), true);
                let mut last = v0;
                let h: $t = 0.005;
                for k in 0..600_u16 {
                    let msgs = x;
                    for i in 0..3 {
                        let heard: [Neighbor<$t, Vector1<$t>>; 2] =
                            core::array::from_fn(|n| Neighbor {
                                weight: if n < edges[i].len() { 1.0 } else { 0.0 },
                                message: msgs[edges[i][n.min(edges[i].len() - 1)]],
                            });
                        x[i] = closed_loop_step(
                            &plant,
                            &law,
                            <$t>::from(k) * h,
                            h,
                            &x[i],
                            &(),
                            &heard,
                            |x| *x,
                            |_| (),
                            |_, u| (*u, Vector1::new(0.0)),
                        )
                        .state;
                    }
                    let now = v(&x);
                    monotone &= now <= last * (1.0 + 1e-4);
                    last = now;
                }
                (v0, last, monotone)
            }

            #[test]
            fn $name() {
                let (v0, v1, monotone) = run(-2.0);
                assert!(monotone, "V rose along the closed loop");
                assert!(v1 < v0 * 0.1, "V went {v0} → {v1}");
            }

            #[test]
            fn $flipped() {
                let (v0, v1, _) = run(2.0);
                assert!(v1 > v0, "with the sign flipped V should grow: {v0} → {v1}");
            }
        };
    }

    mod f64_width {
        use super::*;
        lyapunov_decreases!(
            lyapunov_function_decreases_under_the_5_20_gain,
            the_opposite_sign_makes_the_lyapunov_function_grow,
            f64
        );
    }
    mod f32_width {
        use super::*;
        lyapunov_decreases!(
            lyapunov_function_decreases_under_the_5_20_gain,
            the_opposite_sign_makes_the_lyapunov_function_grow,
            f32
        );
    }
}

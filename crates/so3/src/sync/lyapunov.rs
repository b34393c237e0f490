//! Network-level certificates: disagreement measures, the Lyapunov functions (3.14),
//! (3.48), (3.68), the ultimate set (3.178)–(3.180) and the bound (3.87).
//!
//! These take the whole network (an observer's view, not an agent's): slices of
//! states, inertias and estimates indexed by agent, and the adjacency as a closure
//! `weight(k, j) = aₖⱼ` (assumed symmetric, `a_kk` ignored). Nothing allocates; slices
//! of different lengths are truncated to the shortest. Cost `O(m²)` closure calls.

use nalgebra::{Matrix3, Vector3};

use super::gains::to_f64;
use super::{
    Adaptation, Coupling, GainError, SmoothRobust, SyncGains, half_angle_coupling, trace_coupling,
};
use crate::Real;
use crate::attitude_error::{AntipodalPolicy, half_angle_error, trace_error};
use crate::law::{Neighbor, RigidBodyState};

/// The neighbours of agent `k` as agent `k` would receive them.
fn neighbours_of<'a, T: Real, W: Fn(usize, usize) -> T>(
    states: &'a [RigidBodyState<T>],
    k: usize,
    weight: &'a W,
) -> impl Iterator<Item = Neighbor<T>> + 'a {
    states
        .iter()
        .enumerate()
        .filter(move |(j, _)| *j != k)
        .map(move |(j, s)| Neighbor {
            weight: weight(k, j),
            attitude: s.attitude,
            omega: s.omega,
        })
        .filter(|n| n.weight != T::zero())
}

/// `Σᵢ Σⱼ aᵢⱼ φ(Rᵢ, Rⱼ)` over ordered pairs.
fn pair_sum<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    weight: &W,
    phi: impl Fn(&RigidBodyState<T>, &RigidBodyState<T>) -> T,
) -> T {
    let mut sum = T::zero();
    for (k, sk) in states.iter().enumerate() {
        for (j, sj) in states.iter().enumerate() {
            if j != k {
                let a = weight(k, j);
                if a != T::zero() {
                    sum += a * phi(sk, sj);
                }
            }
        }
    }
    sum
}

/// The trace disagreement (3.36) / (3.177): `Ψ = Σᵢ Σⱼ aᵢⱼ tr(I − RᵢᵀRⱼ)` (each edge
/// counted twice).
///
/// # Examples
/// ```
/// use formation_so3::{SO3, law::RigidBodyState, sync::trace_disagreement};
/// use nalgebra::Vector3;
/// let s = [RigidBodyState::<f64>::default(), RigidBodyState { attitude: SO3::exp(&Vector3::new(0.0, 0.0, 1.0)), omega: Vector3::zeros() }];
/// let psi = trace_disagreement(&s, |_, _| 1.0);
/// assert!((psi - 4.0 * (1.0 - 1.0_f64.cos())).abs() < 1e-12);
/// ```
pub fn trace_disagreement<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    weight: W,
) -> T {
    let z = Vector3::zeros();
    pair_sum(states, &weight, |a, b| {
        T::lit(2.0) * trace_error(&a.attitude, &b.attitude, &z, &z).value
    })
}

/// The half-angle disagreement (3.46), the `Ψ₂` of Section 3.5:
/// `Σᵢ Σⱼ aᵢⱼ (2 − √(1 + tr RᵢᵀRⱼ))` (each edge counted twice).
///
/// # Examples
/// ```
/// use formation_so3::{SO3, law::RigidBodyState, sync::half_angle_disagreement};
/// use nalgebra::Vector3;
/// let s = [RigidBodyState::<f64>::default(), RigidBodyState { attitude: SO3::exp(&Vector3::new(0.0, 0.0, 1.0)), omega: Vector3::zeros() }];
/// let psi = half_angle_disagreement(&s, |_, _| 1.0);
/// assert!((psi - 2.0 * (2.0 - 2.0 * 0.5_f64.cos())).abs() < 1e-12);
/// ```
pub fn half_angle_disagreement<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    weight: W,
) -> T {
    let z = Vector3::zeros();
    pair_sum(states, &weight, |a, b| {
        half_angle_error(&a.attitude, &b.attitude, &z, &z, AntipodalPolicy::Printed).value
    })
}

/// `(l/2) Σₖ sₖᵀ Jₖ sₖ` and `Σₖ ‖J̃ₖ‖²_F / (2d)` with `sₖ = Ωₖ − Ω_d − coupling(k)`.
fn kinetic<T: Real>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    sync: &SyncGains<T>,
    coupling: impl Fn(usize, &RigidBodyState<T>) -> Coupling<T>,
) -> T {
    let mut sum = T::zero();
    for (k, (st, j)) in states.iter().zip(inertias).enumerate() {
        let c = coupling(k, st);
        let s = st.omega - sync.omega_d() - c.value;
        sum += s.dot(&(j * s));
    }
    sum * sync.l() * T::lit(0.5)
}

fn estimation<T: Real>(inertias: &[Matrix3<T>], estimates: &[Matrix3<T>], a: &Adaptation<T>) -> T {
    let mut sum = T::zero();
    for (j, jh) in inertias.iter().zip(estimates) {
        sum += (j - jh).norm_squared();
    }
    sum / (T::lit(2.0) * a.d())
}

/// The Lyapunov function (3.14) of the trace-error laws (3.13), (3.24), (3.32):
/// ```text
/// V = ½ΣₖΣⱼ aₖⱼ tr(I − RₖᵀRⱼ) + Σₖ ‖Jₖ − Ĵₖ‖²_F/(2d) + (l/2) Σₖ sₖᵀ Jₖ sₖ,   s = Ωʳ − F
/// ```
/// The potential is (3.14)'s `−½ΣΣ a tr(RₖᵀRⱼ)` shifted by the constant `3/2 ΣΣ a`, so
/// `V ≥ 0` with equality at synchronization with exact estimates.
pub fn lyapunov_3_14<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    estimates: &[Matrix3<T>],
    weight: W,
    sync: &SyncGains<T>,
    adaptation: &Adaptation<T>,
) -> T {
    let z = Vector3::zeros();
    let vp = pair_sum(states, &weight, |a, b| {
        trace_error(&a.attitude, &b.attitude, &z, &z).value
    });
    let vk = kinetic(states, inertias, sync, |k, st| {
        trace_coupling(st, neighbours_of(states, k, &weight), sync.alpha())
    });
    vp + vk + estimation(inertias, estimates, adaptation)
}

/// The Lyapunov function (3.48) of the known-inertia laws (3.47), (3.82):
/// ```text
/// V = ½ΣₖΣⱼ aₖⱼ (2 − √(1 + tr RₖᵀRⱼ)) + (l/2) Σₖ sₖᵀ Jₖ sₖ,   s = Ωʳ − G
/// ```
/// (with the `½` of (3.68), which the derivation (3.49)–(3.56) needs).
pub fn lyapunov_3_48<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    weight: W,
    sync: &SyncGains<T>,
    policy: AntipodalPolicy,
) -> T {
    let vp = half_angle_disagreement(states, &weight) * T::lit(0.5);
    let vk = kinetic(states, inertias, sync, |k, st| {
        half_angle_coupling(st, neighbours_of(states, k, &weight), sync.alpha(), policy)
    });
    vp + vk
}

/// The Lyapunov function (3.68) of the adaptive laws (3.67), (3.77): (3.48) plus
/// `Σₖ ‖Jₖ − Ĵₖ‖²_F/(2d)`.
pub fn lyapunov_3_68<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    estimates: &[Matrix3<T>],
    weight: W,
    sync: &SyncGains<T>,
    adaptation: &Adaptation<T>,
    policy: AntipodalPolicy,
) -> T {
    lyapunov_3_48(states, inertias, weight, sync, policy)
        + estimation(inertias, estimates, adaptation)
}

/// The left side of the ultimate set (3.178)–(3.180) of the robust law (3.24)+(3.25):
/// ```text
/// W = Σₖ (μl − 1/(2α)) ‖sₖ‖² + (1/(2α)) (‖Ωₖʳ‖² + ‖Fₖ‖²) + (σ/2) ‖J̃ₖ‖²_F
/// ```
/// with the coefficients re-derived (the print has `μl − 1/α` and `1/α`, from the
/// factor-2 misprint of (3.15)). Along the closed loop `V̇ ≤ −W + ` [`trace_robust_bound`].
pub fn trace_robust_measure<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    estimates: &[Matrix3<T>],
    weight: W,
    sync: &SyncGains<T>,
    adaptation: &Adaptation<T>,
) -> T {
    let half_inv_alpha = T::one() / (T::lit(2.0) * sync.alpha());
    let cs = sync.mu() * sync.l() - half_inv_alpha;
    let mut sum = T::zero();
    for (k, ((st, j), jh)) in states.iter().zip(inertias).zip(estimates).enumerate() {
        let c = trace_coupling(st, neighbours_of(states, k, &weight), sync.alpha());
        let or = st.omega - sync.omega_d();
        let s = or - c.value;
        sum += cs * s.norm_squared()
            + half_inv_alpha * (or.norm_squared() + c.value.norm_squared())
            + adaptation.sigma() * T::lit(0.5) * (j - jh).norm_squared();
    }
    sum
}

/// The right side of (3.179)–(3.180): `β = m (3σ λ_max²/2 + l ε)` for `m` agents with
/// common gains and `λ_max(Jₖ) ≤ lambda_max` (`‖J‖²_F ≤ 3 λ_max²`).
///
/// With `σ = ε = 1`, `λ_max = 1`, `l = 1`, `m = 3` this is the `15/2` of (3.179).
pub fn trace_robust_bound<T: Real>(
    sync: &SyncGains<T>,
    adaptation: &Adaptation<T>,
    robust: &SmoothRobust<T>,
    lambda_max: T,
    agents: usize,
) -> T {
    let per =
        T::lit(1.5) * adaptation.sigma() * lambda_max * lambda_max + sync.l() * robust.epsilon();
    let m: T = nalgebra::convert(f64::from(u32::try_from(agents).unwrap_or(u32::MAX)));
    per * m
}

/// The ultimate bound (3.87) of the robust law (3.82) on a tree graph.
///
/// Re-derived: with `c = μl − 1/(2α) > 0`, `V̇ ≤ −cΣ‖s‖² − (1/(2α))Σ‖G‖² + lΣε`.
/// On a tree with Laplacian `L`, `G = α B W v` (incidence `B`, edge weights `W`,
/// edge half-angle vectors `v`) gives `Σ‖Gₖ‖² ≥ α²λ₂(L) Σ aₑ‖vₑ‖²`, and
/// `2 − 2w ≤ 2‖v‖²` gives `V_p ≤ 2Σ aₑ‖vₑ‖²`; with `sᵀJs ≤ λ_max(J)‖s‖²`:
/// ```text
/// V̇ ≤ −βV + lΣε,   β = min(α λ₂ / 4,  2c / (l λ_max(J)))
/// V(t) ≤ e^{−βt} V(0) + (lΣε/β)(1 − e^{−βt})  ≤  e^{−βt} V(0) + lΣε/β   (3.87)
/// ```
/// For two agents (`λ₂ = 2`) `αλ₂/4 = α/2`; the printed `β = 1/(2α)` (misprint) agrees
/// only for `α = 1` and ignores the kinetic term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UltimateBound<T: Real> {
    beta: T,
    residual: T,
}

impl<T: Real> UltimateBound<T> {
    /// `β` and the residual `lΣε` for a tree with algebraic connectivity `lambda2`,
    /// inertias with `λ_max(Jₖ) ≤ inertia_max` and `epsilon_sum = Σₖ εₖ`.
    ///
    /// # Errors
    /// [`GainError::NotPositive`] for `lambda2`, `inertia_max`, or
    /// [`GainError::Negative`] for `epsilon_sum`; [`GainError::NoDecay`] when
    /// `μl = 1/(2α)` exactly.
    ///
    /// # Examples
    /// ```
    /// use formation_so3::sync::{SyncGains, UltimateBound};
    /// use nalgebra::Vector3;
    /// let sync = SyncGains::<f64>::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap();
    /// let b = UltimateBound::try_new(&sync, 2.0, 1.0, 2.0).unwrap();
    /// assert_eq!(b.beta(), 0.5);
    /// assert!((b.at(0.0, 3.0) - 3.0).abs() < 1e-15);
    /// assert!((b.limit() - 4.0).abs() < 1e-15);
    /// ```
    pub fn try_new(
        sync: &SyncGains<T>,
        lambda2: T,
        inertia_max: T,
        epsilon_sum: T,
    ) -> Result<Self, GainError> {
        for (gain, v) in [("lambda2", lambda2), ("inertia_max", inertia_max)] {
            if !v.is_finite() {
                return Err(GainError::NotFinite {
                    gain,
                    value: to_f64(v),
                });
            }
            if v <= T::zero() {
                return Err(GainError::NotPositive {
                    gain,
                    value: to_f64(v),
                });
            }
        }
        if !epsilon_sum.is_finite() {
            return Err(GainError::NotFinite {
                gain: "epsilon_sum",
                value: to_f64(epsilon_sum),
            });
        }
        if epsilon_sum < T::zero() {
            return Err(GainError::Negative {
                gain: "epsilon_sum",
                value: to_f64(epsilon_sum),
            });
        }
        let c = sync.mu() * sync.l() - T::one() / (T::lit(2.0) * sync.alpha());
        let b1 = sync.alpha() * lambda2 * T::lit(0.25);
        let b2 = T::lit(2.0) * c / (sync.l() * inertia_max);
        let beta = if b1 < b2 { b1 } else { b2 };
        if !beta.is_finite() || beta <= T::zero() {
            return Err(GainError::NoDecay { beta: to_f64(beta) });
        }
        Ok(Self {
            beta,
            residual: sync.l() * epsilon_sum,
        })
    }

    /// The decay rate `β` \[1/s\].
    pub fn beta(&self) -> T {
        self.beta
    }

    /// The bound on `V(t)` given `V(0) = v0`, `t ≥ 0` \[s\].
    pub fn at(&self, t: T, v0: T) -> T {
        let e = (-self.beta * t).exp();
        e * v0 + self.limit() * (T::one() - e)
    }

    /// `lim sup V ≤ lΣε/β`.
    pub fn limit(&self) -> T {
        self.residual / self.beta
    }
}

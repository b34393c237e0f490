//! Network-level certificates: disagreement measures, the Lyapunov functions (3.14),
//! (3.48), (3.68), the ultimate set (3.178)–(3.180) and the bound (3.87).
//!
//! These take the whole network (an observer's view, not an agent's). The Lyapunov
//! functions are written once, as running sums over the agents and their edges
//! ([`SyncSums`], [`accumulate`]), which the [`Certificate`](formation_law::Certificate)
//! of [`SyncLaw`](super::SyncLaw) evaluates in `O(agents + edges)` over a graph. The
//! free functions below evaluate the same sums over slices of states, inertias and
//! estimates indexed by agent and an adjacency closure `weight(k, j) = aₖⱼ` (assumed
//! symmetric, `a_kk` ignored), visiting every pair: `O(m²)` closure calls. Nothing
//! allocates; slices of different lengths are truncated to the shortest.

use nalgebra::{Matrix3, Vector3};

use super::gains::to_f64;
use super::{Adaptation, GainError, SmoothRobust, SyncGains, half_angle_coupling, trace_coupling};
use crate::Real;
use crate::attitude_error::{AntipodalPolicy, half_angle_error, trace_error};
use crate::rigid_body::{ObservedBody, RigidBodyState, neighbor};

/// Which potential a synchronization law's Lyapunov function uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Potential {
    /// The trace error `½ tr(I − RₖᵀRⱼ)` per ordered pair (3.14), with the coupling `F`.
    Trace,
    /// The half-angle error `2 − √(1 + tr RₖᵀRⱼ)` per ordered pair, halved (3.48), with
    /// the coupling `G` under the antipodal policy.
    HalfAngle(AntipodalPolicy),
}

/// The running sums of a synchronization law's Lyapunov function over agents `k` and
/// their neighbours `j`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SyncSums<T> {
    /// `Σₖ Σⱼ aₖⱼ φ(Rₖ, Rⱼ)` with the law's pair potential `φ`.
    pub potential: T,
    /// `Σₖ sₖᵀ Jₖ sₖ`, `sₖ = Ωₖ − Ω_d − coupling(k)`.
    pub kinetic: T,
    /// `Σₖ ‖Jₖ − Ĵₖ‖²_F`.
    pub estimation: T,
}

/// `Σⱼ aₖⱼ φ(Rₖ, Rⱼ)` of agent `own` added to `sum`, over its neighbours
/// `(a_kj, state j)` in index order (weight 0 skipped).
fn add_potential<T, I>(sum: &mut T, own: &RigidBodyState<T>, neighbours: I, potential: Potential)
where
    T: Real,
    I: Iterator<Item = (T, RigidBodyState<T>)>,
{
    let z = Vector3::zeros();
    for (a, other) in neighbours.filter(|(a, _)| *a != T::zero()) {
        let phi = match potential {
            Potential::Trace => trace_error(&own.attitude, &other.attitude, &z, &z).value,
            Potential::HalfAngle(_) => {
                half_angle_error(
                    &own.attitude,
                    &other.attitude,
                    &z,
                    &z,
                    AntipodalPolicy::Printed,
                )
                .value
            }
        };
        *sum += a * phi;
    }
}

/// Adds agent `own`'s potential terms to `sums` and, where `inertia` is given, its
/// kinetic term and, where `estimate` is also given, its estimation term.
fn add_agent<T, I>(
    sums: &mut SyncSums<T>,
    own: &RigidBodyState<T>,
    inertia: Option<&Matrix3<T>>,
    estimate: Option<&Matrix3<T>>,
    neighbours: I,
    potential: Potential,
    sync: &SyncGains<T>,
) where
    T: Real,
    I: Iterator<Item = (T, RigidBodyState<T>)> + Clone,
{
    add_potential(&mut sums.potential, own, neighbours.clone(), potential);
    let Some(j) = inertia else {
        return;
    };
    let heard = neighbours
        .filter(|(a, _)| *a != T::zero())
        .map(|(a, other)| neighbor(a, other.attitude, other.omega));
    let c = match potential {
        Potential::Trace => trace_coupling(own, heard, sync.alpha()),
        Potential::HalfAngle(policy) => half_angle_coupling(own, heard, sync.alpha(), policy),
    };
    let s = own.omega - sync.omega_d() - c.value;
    sums.kinetic += s.dot(&(j * s));
    if let Some(jh) = estimate {
        sums.estimation += (j - jh).norm_squared();
    }
}

/// Adds agent `own`'s terms of the Lyapunov function to `sums`, given its neighbours
/// `(a_kj, state j)` in index order (weight 0 skipped): `O(neighbours)`.
pub fn accumulate<T, I>(
    sums: &mut SyncSums<T>,
    own: &ObservedBody<T>,
    neighbours: I,
    potential: Potential,
    sync: &SyncGains<T>,
) where
    T: Real,
    I: Iterator<Item = (T, RigidBodyState<T>)> + Clone,
{
    add_agent(
        sums,
        &own.state,
        Some(&own.inertia),
        Some(&own.estimate),
        neighbours,
        potential,
        sync,
    );
}

/// The Lyapunov value of the sums: `V = Vₚ + (l/2) Σ sᵀJs (+ Σ‖J̃‖²_F/(2d))`, with
/// `Vₚ` the potential sum (trace) or half of it (half-angle); the estimation term only
/// with an `adaptation`.
pub fn lyapunov_of<T: Real>(
    sums: &SyncSums<T>,
    potential: Potential,
    sync: &SyncGains<T>,
    adaptation: Option<&Adaptation<T>>,
) -> T {
    let vp = match potential {
        Potential::Trace => sums.potential,
        Potential::HalfAngle(_) => sums.potential * T::lit(0.5),
    };
    let vk = sums.kinetic * sync.l() * T::lit(0.5);
    match adaptation {
        Some(a) => vp + vk + sums.estimation / (T::lit(2.0) * a.d()),
        None => vp + vk,
    }
}

/// The sums over every pair of the slices (the dense form of [`accumulate`]).
fn dense_sums<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    estimates: &[Matrix3<T>],
    weight: &W,
    potential: Potential,
    sync: &SyncGains<T>,
) -> SyncSums<T> {
    let mut sums = SyncSums::default();
    for (k, own) in states.iter().enumerate() {
        let others = states
            .iter()
            .enumerate()
            .filter(move |(j, _)| *j != k)
            .map(move |(j, s)| (weight(k, j), *s));
        add_agent(
            &mut sums,
            own,
            inertias.get(k),
            estimates.get(k),
            others,
            potential,
            sync,
        );
    }
    sums
}

/// `Σᵢ Σⱼ aᵢⱼ φ(Rᵢ, Rⱼ)` over ordered pairs.
fn pair_sum<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    weight: &W,
    potential: Potential,
) -> T {
    let mut sum = T::zero();
    for (k, own) in states.iter().enumerate() {
        let others = states
            .iter()
            .enumerate()
            .filter(move |(j, _)| *j != k)
            .map(move |(j, s)| (weight(k, j), *s));
        add_potential(&mut sum, own, others, potential);
    }
    sum
}

/// The trace disagreement (3.36) / (3.177): `Ψ = Σᵢ Σⱼ aᵢⱼ tr(I − RᵢᵀRⱼ)` (each edge
/// counted twice).
///
/// # Examples
/// ```
/// use formation_so3::{SO3, rigid_body::RigidBodyState, sync::trace_disagreement};
/// use nalgebra::Vector3;
/// let s = [RigidBodyState::<f64>::default(), RigidBodyState { attitude: SO3::exp(&Vector3::new(0.0, 0.0, 1.0)), omega: Vector3::zeros() }];
/// let psi = trace_disagreement(&s, |_, _| 1.0);
/// assert!((psi - 4.0 * (1.0 - 1.0_f64.cos())).abs() < 1e-12);
/// ```
pub fn trace_disagreement<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    weight: W,
) -> T {
    T::lit(2.0) * pair_sum(states, &weight, Potential::Trace)
}

/// The half-angle disagreement (3.46), the `Ψ₂` of Section 3.5:
/// `Σᵢ Σⱼ aᵢⱼ (2 − √(1 + tr RᵢᵀRⱼ))` (each edge counted twice).
///
/// # Examples
/// ```
/// use formation_so3::{SO3, rigid_body::RigidBodyState, sync::half_angle_disagreement};
/// use nalgebra::Vector3;
/// let s = [RigidBodyState::<f64>::default(), RigidBodyState { attitude: SO3::exp(&Vector3::new(0.0, 0.0, 1.0)), omega: Vector3::zeros() }];
/// let psi = half_angle_disagreement(&s, |_, _| 1.0);
/// assert!((psi - 2.0 * (2.0 - 2.0 * 0.5_f64.cos())).abs() < 1e-12);
/// ```
pub fn half_angle_disagreement<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    weight: W,
) -> T {
    pair_sum(
        states,
        &weight,
        Potential::HalfAngle(AntipodalPolicy::Printed),
    )
}

/// The Lyapunov function (3.14) of the trace-error laws (3.13), (3.24), (3.32):
/// ```text
/// V = ½ΣₖΣⱼ aₖⱼ tr(I − RₖᵀRⱼ) + Σₖ ‖Jₖ − Ĵₖ‖²_F/(2d) + (l/2) Σₖ sₖᵀ Jₖ sₖ,   s = Ωʳ − F
/// ```
/// The potential is (3.14)'s `−½ΣΣ a tr(RₖᵀRⱼ)` shifted by the constant `3/2 ΣΣ a`, so
/// `V ≥ 0` with equality at synchronization with exact estimates.
pub fn trace_lyapunov<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    estimates: &[Matrix3<T>],
    weight: W,
    sync: &SyncGains<T>,
    adaptation: &Adaptation<T>,
) -> T {
    let p = Potential::Trace;
    let sums = dense_sums(states, inertias, estimates, &weight, p, sync);
    lyapunov_of(&sums, p, sync, Some(adaptation))
}

/// The Lyapunov function (3.48) of the known-inertia laws (3.47), (3.82):
/// ```text
/// V = ½ΣₖΣⱼ aₖⱼ (2 − √(1 + tr RₖᵀRⱼ)) + (l/2) Σₖ sₖᵀ Jₖ sₖ,   s = Ωʳ − G
/// ```
/// (with the `½` of (3.68), which the derivation (3.49)–(3.56) needs).
pub fn half_angle_lyapunov<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    weight: W,
    sync: &SyncGains<T>,
    policy: AntipodalPolicy,
) -> T {
    let p = Potential::HalfAngle(policy);
    let sums = dense_sums(states, inertias, &[], &weight, p, sync);
    lyapunov_of(&sums, p, sync, None)
}

/// The Lyapunov function (3.68) of the adaptive laws (3.67), (3.77): (3.48) plus
/// `Σₖ ‖Jₖ − Ĵₖ‖²_F/(2d)`.
pub fn half_angle_adaptive_lyapunov<T: Real, W: Fn(usize, usize) -> T>(
    states: &[RigidBodyState<T>],
    inertias: &[Matrix3<T>],
    estimates: &[Matrix3<T>],
    weight: W,
    sync: &SyncGains<T>,
    adaptation: &Adaptation<T>,
    policy: AntipodalPolicy,
) -> T {
    let p = Potential::HalfAngle(policy);
    let sums = dense_sums(states, inertias, estimates, &weight, p, sync);
    lyapunov_of(&sums, p, sync, Some(adaptation))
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
        let heard = states
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .map(|(i, s)| neighbor(weight(k, i), s.attitude, s.omega))
            .filter(|n| n.weight != T::zero());
        let c = trace_coupling(st, heard, sync.alpha());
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

//! The tracking law as an [`AgentLaw`]: the reference is its input, the inertia
//! estimates its estimates, and its [`Certificate`] is (3.106).

use formation_law::{AgentLaw, Certificate, Figures, Neighbor, Output};
use nalgebra::{Matrix3, Vector3};

use super::{
    Estimates, InertiaSignals, PerTerm, Reference, TrackingAdaptation, TrackingGains,
    clamp_to_ball, estimate_rate, lyapunov, torque, torque_input_dependent, tracking_terms,
};
use crate::Real;
use crate::rigid_body::RigidBodyState;
use crate::weighted_error::weighted_error;

/// What the tracking law measures of its spacecraft: attitude and body rate, and the
/// inertia signals `ψ`, `ψ̇` of (3.92) (`ψ̇` is unused by the input-dependent law,
/// which solves for it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackedBody<T: Real, const N: usize> {
    /// Attitude `R` and body rate `ω` \[rad/s\].
    pub body: RigidBodyState<T>,
    /// `ψ`, `ψ̇`.
    pub signals: InertiaSignals<T, N>,
}

/// How the law knows the signal rates `ψ̇`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignalRates {
    /// Measured (a moving mass (3.93)): (3.108) with `ν` of (3.161).
    Measured,
    /// Input-dependent, `ψ̇ᵢ = ‖M‖ⁱ` (fuel depletion (3.99)): solved with the moment,
    /// (3.161)–(3.162) ([`torque_input_dependent`]).
    FromMoment,
}

/// The geometric adaptive tracking law (3.108) for a spacecraft with an unknown
/// time-varying inertia, with the adaptation (3.116), (3.137) or (3.154) of its gains.
///
/// Its input is the reference `(R_r, ω_r, ω̇_r)` at the time of the call; its estimate
/// `(Î₀, Î₁ … Î_N)`. With [`SignalRates::FromMoment`], where (3.162) has no solution
/// (`‖α₃‖ ≥ 1`, outside the region (3.164)) the law applies the moment without `ν`,
/// `M = −b₁e_R − d₁e_ω + Îa + ω×Îω`, and adapts with `ψ̇ᵢ = ‖M‖ⁱ` of that moment: a
/// finite command where the printed law has none. After every integration step a
/// projection law puts its estimates back on `‖Îᵢ‖²_F ≤ εᵢ` ([`AgentLaw::constrain`]).
///
/// # Examples
/// ```
/// use formation_so3::{SO3, rigid_body::RigidBodyState};
/// use formation_so3::tracking::*;
/// use formation_so3::weighted_error::ErrorWeight;
/// use formation_law::AgentLaw;
/// use nalgebra::{Matrix3, Vector3};
/// let k = ErrorWeight::try_new(Matrix3::from_diagonal(&[1.0, 1.5, 2.0].into())).unwrap();
/// let gains = TrackingGains::<f64, 1>::with_thesis_b2(
///     k, 2.0, 8.0, InertiaBounds { sigma_min: 5.0, sigma_max: 12.0 },
///     PerTerm::splat(1.0), TrackingAdaptation::Gradient,
/// ).unwrap();
/// let law = TrackingLaw { gains, rates: SignalRates::Measured };
/// let own = TrackedBody {
///     body: RigidBodyState { attitude: SO3::exp(&Vector3::new(0.3, 0.0, 0.0)), omega: Vector3::zeros() },
///     signals: InertiaSignals { psi: [0.0], psi_dot: [0.0] },
/// };
/// let est = PerTerm::splat(Matrix3::identity() * 8.0);
/// let out = law.output(0.0, &own, &Reference::default(), &est, &[]);
/// assert!(out.command.x < 0.0); // turns back towards the reference
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingLaw<T: Real, const N: usize> {
    /// The gains and the adaptation.
    pub gains: TrackingGains<T, N>,
    /// How `ψ̇` is known.
    pub rates: SignalRates,
}

impl<T: Real, const N: usize> TrackingLaw<T, N> {
    /// The moment, the estimate rates and the `ψ̇` the law used.
    #[inline]
    pub fn evaluate(
        &self,
        own: &TrackedBody<T, N>,
        reference: &Reference<T>,
        estimate: &Estimates<T, N>,
    ) -> (Output<Vector3<T>, Estimates<T, N>>, [T; N]) {
        let psi = &own.signals.psi;
        match self.rates {
            SignalRates::Measured => (
                torque(&self.gains, &own.body, reference, &own.signals, estimate),
                own.signals.psi_dot,
            ),
            SignalRates::FromMoment => {
                if let Ok(out) =
                    torque_input_dependent(&self.gains, &own.body, reference, psi, estimate)
                {
                    return (out.output, out.psi_dot);
                }
                let terms = tracking_terms(&self.gains, &own.body, reference, psi, estimate);
                let m = terms.base_moment;
                let norm = m.norm();
                let mut psi_dot = [T::zero(); N];
                let mut p = T::one();
                for x in &mut psi_dot {
                    p *= norm;
                    *x = p;
                }
                let signals = InertiaSignals { psi: *psi, psi_dot };
                let rate = estimate_rate(&self.gains, &terms, &signals, estimate);
                (
                    Output {
                        command: m,
                        estimate_rate: rate,
                    },
                    psi_dot,
                )
            }
        }
    }
}

impl<T: Real, const N: usize> AgentLaw<T> for TrackingLaw<T, N> {
    type State = TrackedBody<T, N>;
    type Input = Reference<T>;
    type Estimate = Estimates<T, N>;
    type Message = RigidBodyState<T>;
    type Command = Vector3<T>;

    #[inline]
    fn output(
        &self,
        _t: T,
        own: &TrackedBody<T, N>,
        reference: &Reference<T>,
        estimate: &Estimates<T, N>,
        _neighbours: &[Neighbor<T, RigidBodyState<T>>],
    ) -> Output<Vector3<T>, Estimates<T, N>> {
        self.evaluate(own, reference, estimate).0
    }

    #[inline]
    fn broadcast(&self, own: &TrackedBody<T, N>, _estimate: &Estimates<T, N>) -> RigidBodyState<T> {
        own.body
    }

    fn constrain(&self, estimate: &mut Estimates<T, N>) {
        if let TrackingAdaptation::Projection { epsilon } = self.gains.adaptation {
            estimate.rigid = clamp_to_ball(&estimate.rigid, epsilon.rigid);
            for (e, eps) in estimate.terms.iter_mut().zip(epsilon.terms.iter()) {
                *e = clamp_to_ball(e, *eps);
            }
        }
    }
}

/// What the observer knows of a tracking spacecraft: its state, signals and estimates,
/// the reference at that instant, and the true parameters `I₀, I₁ … I_N` of its inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObservedTracking<T: Real, const N: usize> {
    /// Attitude and body rate.
    pub body: RigidBodyState<T>,
    /// `ψ`.
    pub psi: [T; N],
    /// `Î₀ … Î_N`.
    pub estimate: Estimates<T, N>,
    /// `R_r, ω_r, ω̇_r` at the same instant.
    pub reference: Reference<T>,
    /// The true `I₀ … I_N`.
    pub truth: PerTerm<Matrix3<T>, N>,
}

/// The running sums `(Σ Ψ, Σ V)` of the tracking certificate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackingSums<T> {
    /// `Σₖ Ψₖ` (3.101).
    pub psi: T,
    /// `Σₖ Vₖ` (3.106).
    pub lyapunov: T,
}

/// The Lyapunov function (3.106) with the true inertia `I(ψ)` and parameters, and the
/// attitude error `Ψ` (3.101) as the disagreement, summed over the spacecraft (which
/// do not interact).
impl<T: Real, const N: usize> Certificate<T> for TrackingLaw<T, N> {
    type Agent = ObservedTracking<T, N>;
    type Sums = TrackingSums<T>;

    fn accumulate<'a, I>(&self, sums: &mut TrackingSums<T>, own: &'a ObservedTracking<T, N>, _n: I)
    where
        I: Iterator<Item = (T, &'a ObservedTracking<T, N>)> + Clone,
    {
        let r = &own.reference;
        let e = weighted_error(
            self.gains.weight(),
            &own.body.attitude,
            &own.body.omega,
            &r.attitude,
            &r.omega,
        );
        let model = super::InertiaModel {
            parameters: own.truth,
        };
        let i = model.inertia(&own.psi);
        sums.psi += e.psi;
        sums.lyapunov += lyapunov(&self.gains, &e, &i, &own.estimate, &own.truth);
    }

    fn figures(&self, sums: &TrackingSums<T>) -> Figures<T> {
        Figures {
            lyapunov: sums.lyapunov,
            disagreement: sums.psi,
        }
    }
}

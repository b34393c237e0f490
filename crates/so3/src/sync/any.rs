//! Every synchronization law of Sections 3.2–3.3 behind one type, [`SyncLaw`]: the one
//! place where a law is chosen by name, for the simulator, the Python bindings and the
//! no-panic proof alike, and where its certificate is chosen with it.

use core::fmt;

use formation_law::{Certificate, Figures, Output};
use nalgebra::{Matrix3, Vector3};

use super::lyapunov::{Potential, SyncSums, accumulate, lyapunov_of};
use super::{
    Adaptation, GainError, HalfAngleAdaptive, HalfAngleKnownInertia, HalfAngleRobustSign,
    HalfAngleRobustSmooth, Inertia, SignRobust, SmoothRobust, SyncGains, TraceAdaptive,
    TraceKnownInertia, TraceRobustSign, TraceRobustSmooth,
};
use crate::Real;
use crate::attitude_error::AntipodalPolicy;
use crate::rigid_body::{Attitude, AttitudeLaw, AttitudeNeighbor, ObservedBody, RigidBodyState};

/// Which synchronization law.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SyncLawKind {
    /// [`TraceKnownInertia`], (3.13) with `Ĵ = J`.
    TraceKnownInertia,
    /// [`TraceAdaptive`], (3.13) + (3.20).
    TraceAdaptive,
    /// [`TraceRobustSmooth`], (3.24) + (3.25).
    TraceRobustSmooth,
    /// [`TraceRobustSign`], (3.32)–(3.34).
    TraceRobustSign,
    /// [`HalfAngleKnownInertia`], (3.47).
    HalfAngleKnownInertia,
    /// [`HalfAngleAdaptive`], (3.67) + (3.73).
    HalfAngleAdaptive,
    /// [`HalfAngleRobustSign`], (3.77)–(3.79).
    HalfAngleRobustSign,
    /// [`HalfAngleRobustSmooth`], (3.82).
    HalfAngleRobustSmooth,
}

impl SyncLawKind {
    /// Every synchronization law, in the order of the thesis.
    pub const ALL: [Self; 8] = [
        Self::TraceKnownInertia,
        Self::TraceAdaptive,
        Self::TraceRobustSmooth,
        Self::TraceRobustSign,
        Self::HalfAngleKnownInertia,
        Self::HalfAngleAdaptive,
        Self::HalfAngleRobustSign,
        Self::HalfAngleRobustSmooth,
    ];

    /// The law's name in scenarios and in Python (`"optimal_norm_adaptive"`, …).
    pub const fn name(self) -> &'static str {
        match self {
            Self::TraceKnownInertia => "trace",
            Self::TraceAdaptive => "trace_adaptive",
            Self::TraceRobustSmooth => "trace_robust_adaptive",
            Self::TraceRobustSign => "trace_robust_sign",
            Self::HalfAngleKnownInertia => "optimal_norm",
            Self::HalfAngleAdaptive => "optimal_norm_adaptive",
            Self::HalfAngleRobustSign => "optimal_norm_robust_adaptive",
            Self::HalfAngleRobustSmooth => "optimal_norm_robust",
        }
    }

    /// The name of the law's type in this crate (`"HalfAngleAdaptive"`, …).
    pub const fn type_name(self) -> &'static str {
        match self {
            Self::TraceKnownInertia => "TraceKnownInertia",
            Self::TraceAdaptive => "TraceAdaptive",
            Self::TraceRobustSmooth => "TraceRobustSmooth",
            Self::TraceRobustSign => "TraceRobustSign",
            Self::HalfAngleKnownInertia => "HalfAngleKnownInertia",
            Self::HalfAngleAdaptive => "HalfAngleAdaptive",
            Self::HalfAngleRobustSign => "HalfAngleRobustSign",
            Self::HalfAngleRobustSmooth => "HalfAngleRobustSmooth",
        }
    }

    /// The law for a scenario name or a type name, `None` if there is none.
    ///
    /// # Examples
    /// ```
    /// use formation_so3::sync::SyncLawKind;
    /// assert_eq!(SyncLawKind::from_name("optimal_norm"), Some(SyncLawKind::HalfAngleKnownInertia));
    /// assert_eq!(SyncLawKind::from_name("TraceAdaptive"), Some(SyncLawKind::TraceAdaptive));
    /// assert_eq!(SyncLawKind::from_name("nope"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|k| k.name() == name || k.type_name() == name)
    }

    /// The thesis's equations of the law, e.g. `"(3.67)+(3.73)"`.
    pub const fn equation(self) -> &'static str {
        match self {
            Self::TraceKnownInertia => "(3.13)",
            Self::TraceAdaptive => "(3.13)+(3.20)",
            Self::TraceRobustSmooth => "(3.24)+(3.25)",
            Self::TraceRobustSign => "(3.32)-(3.34)",
            Self::HalfAngleKnownInertia => "(3.47)",
            Self::HalfAngleAdaptive => "(3.67)+(3.73)",
            Self::HalfAngleRobustSign => "(3.77)-(3.79)",
            Self::HalfAngleRobustSmooth => "(3.82)",
        }
    }

    /// Whether the law adapts an inertia estimate `Ĵ`.
    pub const fn adaptive(self) -> bool {
        !matches!(
            self,
            Self::TraceKnownInertia | Self::HalfAngleKnownInertia | Self::HalfAngleRobustSmooth
        )
    }

    /// Whether the law knows its agent's inertia (so each agent has its own law).
    pub const fn knows_inertia(self) -> bool {
        !self.adaptive()
    }

    /// Whether the law uses the half-angle error of Section 3.3 (else the trace error).
    pub const fn half_angle(self) -> bool {
        matches!(
            self,
            Self::HalfAngleKnownInertia
                | Self::HalfAngleAdaptive
                | Self::HalfAngleRobustSign
                | Self::HalfAngleRobustSmooth
        )
    }

    /// Which robust term the law needs: `Some(true)` the smooth term
    /// ([`SmoothRobust`]), `Some(false)` the sign term ([`SignRobust`]), `None` neither.
    pub const fn robust(self) -> Option<bool> {
        match self {
            Self::TraceRobustSmooth | Self::HalfAngleRobustSmooth => Some(true),
            Self::TraceRobustSign | Self::HalfAngleRobustSign => Some(false),
            _ => None,
        }
    }
}

impl fmt::Display for SyncLawKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The gain blocks a [`SyncLaw`] is assembled from; the law takes the ones it needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SyncParameters<T: Real> {
    /// `μ, α, l, Ω_d` (every law).
    pub sync: SyncGains<T>,
    /// `d, σ` (the adaptive laws; also the `d` of the certificates).
    pub adaptation: Adaptation<T>,
    /// The agent's inertia `J` (the known-inertia laws).
    pub inertia: Option<Inertia<T>>,
    /// `Δ, ε` of the smooth robust term.
    pub smooth: Option<SmoothRobust<T>>,
    /// `Δᵢ, φ` of the sign term.
    pub sign: Option<SignRobust<T>>,
    /// What an exactly antipodal neighbour contributes (half-angle laws).
    pub policy: AntipodalPolicy,
}

/// One of the eight synchronization laws, chosen at run time: the estimate is `Ĵ` for
/// all of them (the known-inertia laws ignore it and return a zero rate).
///
/// # Examples
/// ```
/// use formation_so3::sync::{Adaptation, SyncGains, SyncLaw, SyncLawKind, SyncParameters};
/// use formation_so3::{SO3, attitude_error::AntipodalPolicy, rigid_body::{RigidBodyState, neighbor}};
/// use formation_law::AgentLaw;
/// use nalgebra::{Matrix3, Vector3};
/// let params = SyncParameters {
///     sync: SyncGains::try_new(5.0, 1.0, 1.0, Vector3::z()).unwrap(),
///     adaptation: Adaptation::try_new(1.0, 0.0).unwrap(),
///     inertia: None,
///     smooth: None,
///     sign: None,
///     policy: AntipodalPolicy::Printed,
/// };
/// let law = SyncLaw::try_new(SyncLawKind::HalfAngleAdaptive, &params).unwrap();
/// let own = RigidBodyState { attitude: SO3::identity(), omega: Vector3::z() };
/// let heard = [neighbor(1.0, SO3::exp(&Vector3::new(0.3, 0.0, 0.0)), Vector3::z())];
/// assert!(law.output(0.0, &own, &(), &Matrix3::identity(), &heard).command.x > 0.0);
/// // a known-inertia law without an inertia is refused, naming what is missing
/// assert!(SyncLaw::try_new(SyncLawKind::HalfAngleKnownInertia, &params).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SyncLaw<T: Real> {
    /// (3.13) with `Ĵ = J`.
    TraceKnownInertia(TraceKnownInertia<T>),
    /// (3.13) + (3.20).
    TraceAdaptive(TraceAdaptive<T>),
    /// (3.24) + (3.25).
    TraceRobustSmooth(TraceRobustSmooth<T>),
    /// (3.32)–(3.34).
    TraceRobustSign(TraceRobustSign<T>),
    /// (3.47).
    HalfAngleKnownInertia(HalfAngleKnownInertia<T>),
    /// (3.67) + (3.73).
    HalfAngleAdaptive(HalfAngleAdaptive<T>),
    /// (3.77)–(3.79).
    HalfAngleRobustSign(HalfAngleRobustSign<T>),
    /// (3.82).
    HalfAngleRobustSmooth(HalfAngleRobustSmooth<T>),
}

impl<T: Real> SyncLaw<T> {
    /// The law `kind` from the blocks of `params`.
    ///
    /// # Errors
    /// [`GainError::Missing`] when the law needs a block `params` does not have.
    pub fn try_new(kind: SyncLawKind, params: &SyncParameters<T>) -> Result<Self, GainError> {
        let missing = |gain| GainError::Missing {
            gain,
            law: kind.name(),
        };
        let SyncParameters {
            sync,
            adaptation,
            policy,
            ..
        } = *params;
        let inertia = || params.inertia.ok_or(missing("inertia"));
        let robust = || params.smooth.ok_or(missing("epsilon"));
        let sign = || params.sign.ok_or(missing("delta"));
        Ok(match kind {
            SyncLawKind::TraceKnownInertia => Self::TraceKnownInertia(TraceKnownInertia {
                sync,
                inertia: inertia()?,
            }),
            SyncLawKind::TraceAdaptive => Self::TraceAdaptive(TraceAdaptive { sync, adaptation }),
            SyncLawKind::TraceRobustSmooth => Self::TraceRobustSmooth(TraceRobustSmooth {
                sync,
                adaptation,
                robust: robust()?,
            }),
            SyncLawKind::TraceRobustSign => Self::TraceRobustSign(TraceRobustSign {
                sync,
                adaptation,
                sign: sign()?,
            }),
            SyncLawKind::HalfAngleKnownInertia => {
                Self::HalfAngleKnownInertia(HalfAngleKnownInertia {
                    sync,
                    inertia: inertia()?,
                    policy,
                })
            }
            SyncLawKind::HalfAngleAdaptive => Self::HalfAngleAdaptive(HalfAngleAdaptive {
                sync,
                adaptation,
                policy,
            }),
            SyncLawKind::HalfAngleRobustSign => Self::HalfAngleRobustSign(HalfAngleRobustSign {
                sync,
                adaptation,
                sign: sign()?,
                policy,
            }),
            SyncLawKind::HalfAngleRobustSmooth => {
                Self::HalfAngleRobustSmooth(HalfAngleRobustSmooth {
                    sync,
                    inertia: inertia()?,
                    robust: robust()?,
                    policy,
                })
            }
        })
    }

    /// Which law this is.
    pub const fn kind(&self) -> SyncLawKind {
        match self {
            Self::TraceKnownInertia(_) => SyncLawKind::TraceKnownInertia,
            Self::TraceAdaptive(_) => SyncLawKind::TraceAdaptive,
            Self::TraceRobustSmooth(_) => SyncLawKind::TraceRobustSmooth,
            Self::TraceRobustSign(_) => SyncLawKind::TraceRobustSign,
            Self::HalfAngleKnownInertia(_) => SyncLawKind::HalfAngleKnownInertia,
            Self::HalfAngleAdaptive(_) => SyncLawKind::HalfAngleAdaptive,
            Self::HalfAngleRobustSign(_) => SyncLawKind::HalfAngleRobustSign,
            Self::HalfAngleRobustSmooth(_) => SyncLawKind::HalfAngleRobustSmooth,
        }
    }

    /// The backstepping gains.
    pub const fn sync(&self) -> &SyncGains<T> {
        match self {
            Self::TraceKnownInertia(l) => &l.sync,
            Self::TraceAdaptive(l) => &l.sync,
            Self::TraceRobustSmooth(l) => &l.sync,
            Self::TraceRobustSign(l) => &l.sync,
            Self::HalfAngleKnownInertia(l) => &l.sync,
            Self::HalfAngleAdaptive(l) => &l.sync,
            Self::HalfAngleRobustSign(l) => &l.sync,
            Self::HalfAngleRobustSmooth(l) => &l.sync,
        }
    }

    /// The adaptation gains, `None` for the known-inertia laws.
    pub const fn adaptation(&self) -> Option<&Adaptation<T>> {
        match self {
            Self::TraceAdaptive(l) => Some(&l.adaptation),
            Self::TraceRobustSmooth(l) => Some(&l.adaptation),
            Self::TraceRobustSign(l) => Some(&l.adaptation),
            Self::HalfAngleAdaptive(l) => Some(&l.adaptation),
            Self::HalfAngleRobustSign(l) => Some(&l.adaptation),
            _ => None,
        }
    }

    /// The law's own inertia, `None` for the adaptive laws.
    pub const fn inertia(&self) -> Option<&Inertia<T>> {
        match self {
            Self::TraceKnownInertia(l) => Some(&l.inertia),
            Self::HalfAngleKnownInertia(l) => Some(&l.inertia),
            Self::HalfAngleRobustSmooth(l) => Some(&l.inertia),
            _ => None,
        }
    }

    /// The potential of the law's Lyapunov function.
    pub const fn potential(&self) -> Potential {
        match self {
            Self::HalfAngleKnownInertia(l) => Potential::HalfAngle(l.policy),
            Self::HalfAngleAdaptive(l) => Potential::HalfAngle(l.policy),
            Self::HalfAngleRobustSign(l) => Potential::HalfAngle(l.policy),
            Self::HalfAngleRobustSmooth(l) => Potential::HalfAngle(l.policy),
            _ => Potential::Trace,
        }
    }
}

impl<T: Real> AttitudeLaw<T> for SyncLaw<T> {
    type Estimate = Matrix3<T>;

    #[inline]
    fn output_with<A: Attitude<T>>(
        &self,
        _t: T,
        own: &RigidBodyState<T, A>,
        j_hat: &Matrix3<T>,
        n: &[AttitudeNeighbor<T, A>],
    ) -> Output<Vector3<T>, Matrix3<T>> {
        let known = |out: Output<Vector3<T>, ()>| Output {
            command: out.command,
            estimate_rate: Matrix3::zeros(),
        };
        match self {
            Self::TraceKnownInertia(l) => known(l.torque(own, n)),
            Self::TraceAdaptive(l) => l.torque(own, j_hat, n),
            Self::TraceRobustSmooth(l) => l.torque(own, j_hat, n),
            Self::TraceRobustSign(l) => l.torque(own, j_hat, n),
            Self::HalfAngleKnownInertia(l) => known(l.torque(own, n)),
            Self::HalfAngleAdaptive(l) => l.torque(own, j_hat, n),
            Self::HalfAngleRobustSign(l) => l.torque(own, j_hat, n),
            Self::HalfAngleRobustSmooth(l) => known(l.torque(own, n)),
        }
    }
}

crate::rigid_body::impl_agent_law!(SyncLaw);

/// The law's Lyapunov function, (3.14), (3.48) or (3.68), and its disagreement (its
/// potential, each edge counted twice: `Σ aₖⱼ tr(I − RₖᵀRⱼ)` for the trace laws,
/// `Σ aₖⱼ (2 − √(1 + tr RₖᵀRⱼ))` for the half-angle laws). For the known-inertia laws
/// the estimation term is absent ((3.48)) or zero (the trace law's `J̃ = 0`).
impl<T: Real> Certificate<T> for SyncLaw<T> {
    type Agent = ObservedBody<T>;
    type Sums = SyncSums<T>;

    fn accumulate<'a, I>(&self, sums: &mut SyncSums<T>, own: &'a ObservedBody<T>, neighbours: I)
    where
        I: Iterator<Item = (T, &'a ObservedBody<T>)> + Clone,
    {
        // The trace law with known inertia is (3.14) with Ĵ = J.
        let own = match self {
            Self::TraceKnownInertia(_) => &ObservedBody {
                estimate: own.inertia,
                ..*own
            },
            _ => own,
        };
        accumulate(
            sums,
            own,
            neighbours.map(|(a, o)| (a, o.state)),
            self.potential(),
            self.sync(),
        );
    }

    fn figures(&self, sums: &SyncSums<T>) -> Figures<T> {
        let potential = self.potential();
        let adaptation = match self {
            Self::TraceKnownInertia(_) => Some(Adaptation::unit()),
            other => other.adaptation().copied(),
        };
        Figures {
            lyapunov: lyapunov_of(sums, potential, self.sync(), adaptation.as_ref()),
            disagreement: match potential {
                Potential::Trace => sums.potential * T::lit(2.0),
                Potential::HalfAngle(_) => sums.potential,
            },
        }
    }
}

//! Geometric attitude tracking with unknown time-varying inertia, Section 3.4.
//!
//! * [`InertiaModel`], [`MovingMass`], [`FuelTank`] — the inertia models (3.92)–(3.99);
//! * [`TrackingGains`], [`thesis_b2`], [`check_b2`] — gains, (3.124)–(3.126);
//! * [`torque`] — the law (3.108) with adaptation (3.116), (3.137) or (3.154);
//! * [`torque_input_dependent`], [`solve_linear`], [`solve_second_order`] — the
//!   input-dependent inertia of Section 3.4.5, (3.161)–(3.176);
//! * [`lyapunov`] — the Lyapunov function (3.106);
//! * [`TrackingLaw`] — all of it as an [`AgentLaw`](formation_law::AgentLaw), the
//!   reference its input, with (3.106) as its [`Certificate`](formation_law::Certificate).
//!
//! The error functions (3.100)–(3.105), (3.120) live in
//! [`weighted_error`](crate::weighted_error).
//!
//! # NaN policy
//! Gains, weights and models are validated once (`try_new`, typed errors). The
//! per-step functions never panic and allocate nothing; a NaN in the measured state
//! propagates to the returned moment (the caller's measurement is at fault), except in
//! the input-dependent solve, which returns [`MomentError::NonFinite`] or
//! [`MomentError::Infeasible`] instead of a NaN moment.
//!
//! The robust bounds (3.178)–(3.181) of Section 3.5 belong to the synchronization laws
//! of Sections 3.2–3.3, not to this tracking law; its ultimate set under
//! σ-modification is (3.147).

mod agent;
mod gains;
mod inertia;
mod input_dependent;
mod law;

pub use agent::{ObservedTracking, SignalRates, TrackedBody, TrackingLaw, TrackingSums};
pub use gains::{
    InertiaBounds, TrackingAdaptation, TrackingGainError, TrackingGains, b3, check_b2, s_constant,
    thesis_b2,
};
pub use inertia::{FuelTank, FuelTankError, InertiaModel, MovingMass, PerTerm, parallel_axis};
pub use input_dependent::{
    InputDependentOutput, MomentError, SecondOrderSolution, solve_linear, solve_second_order,
    torque_input_dependent,
};
pub use law::{
    Estimates, InertiaSignals, Reference, TrackingTerms, clamp_to_ball, estimate_rate, lyapunov,
    project, switching_sigma, torque, tracking_terms,
};

//! Why an analysis refused its data.

use core::fmt;

/// Why [`excitation`](super::excitation) or
/// [`collective_excitation`](super::collective_excitation) refused a record.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ExcitationError {
    /// No agents, or no samples.
    Empty,
    /// The sampling step or the window is NaN, infinite, zero or negative.
    NotPositive {
        /// `"step"` or `"window"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The window is not a whole number of steps.
    WindowNotMultipleOfStep {
        /// The window \[s\].
        window: f64,
        /// The step \[s\].
        step: f64,
    },
    /// The window is longer than the record.
    WindowLongerThanRecord {
        /// The window \[s\].
        window: f64,
        /// The record's duration \[s\].
        record: f64,
    },
    /// Agent `agent` has a different number of samples than agent 0.
    LengthMismatch {
        /// The agent.
        agent: usize,
        /// Its number of samples.
        samples: usize,
        /// Agent 0's number of samples.
        expected: usize,
    },
    /// A regressor entry is NaN or infinite.
    NotFinite {
        /// The agent.
        agent: usize,
        /// The sample.
        sample: usize,
        /// The entry.
        index: usize,
        /// The rejected value.
        value: f64,
    },
}

impl fmt::Display for ExcitationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Empty => write!(f, "the record has no agents or no samples"),
            Self::NotPositive { name, value } => {
                write!(f, "{name} = {value}, expected a finite value > 0")
            }
            Self::WindowNotMultipleOfStep { window, step } => {
                write!(
                    f,
                    "window = {window} s is not a whole number of steps of {step} s"
                )
            }
            Self::WindowLongerThanRecord { window, record } => {
                write!(
                    f,
                    "window = {window} s is longer than the record ({record} s)"
                )
            }
            Self::LengthMismatch {
                agent,
                samples,
                expected,
            } => write!(
                f,
                "agent {agent} has {samples} samples, agent 0 has {expected}"
            ),
            Self::NotFinite {
                agent,
                sample,
                index,
                value,
            } => write!(
                f,
                "agent {agent}, sample {sample}: regressor φ[{index}] = {value}, expected a finite value"
            ),
        }
    }
}

impl core::error::Error for ExcitationError {}

/// Why a decay rate or rank ([`block_laplacian_rate`](super::block_laplacian_rate) and
/// the functions beside it) refused its data.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SpectrumError {
    /// One block, regressor or memory per agent is needed.
    LengthMismatch {
        /// What was given (`"blocks"`, `"regressors"`, `"memories"`).
        what: &'static str,
        /// The number of agents of the graph.
        expected: usize,
        /// The number given.
        found: usize,
    },
    /// An entry is NaN or infinite.
    NotFinite {
        /// The agent.
        agent: usize,
        /// The entry's index (row-major for a matrix).
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// A gain is NaN, infinite, zero or negative.
    NotPositive {
        /// The gain's name.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// Agent `agent`'s block is not symmetric.
    NotSymmetric {
        /// The agent.
        agent: usize,
        /// The largest difference `|B[r][c] − B[c][r]|`.
        asymmetry: f64,
    },
    /// The graph has no agents.
    Empty,
}

impl fmt::Display for SpectrumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::LengthMismatch {
                what,
                expected,
                found,
            } => write!(f, "{found} {what} for a graph of {expected} agents"),
            Self::NotFinite {
                agent,
                index,
                value,
            } => write!(
                f,
                "agent {agent}: entry {index} = {value}, expected a finite value"
            ),
            Self::NotPositive { name, value } => {
                write!(f, "{name} = {value}, expected a finite value > 0")
            }
            Self::NotSymmetric { agent, asymmetry } => {
                write!(f, "agent {agent}: block not symmetric (by {asymmetry})")
            }
            Self::Empty => write!(f, "the graph has no agents"),
        }
    }
}

impl core::error::Error for SpectrumError {}

/// Why [`RateBound`](super::RateBound) refused its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum BoundError {
    /// A parameter that must be positive is NaN, infinite, zero or negative.
    NotPositive {
        /// The parameter's name.
        name: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A parameter is below the bound the theorem needs (`α₀ ≥ 0`, `β₀ ≥ α₀`,
    /// `m' ≥ 1`, `λₙ ≥ λ₂`, `λ_max(Γ) ≥ λ_min(Γ)`), or NaN.
    BelowBound {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The bound.
        bound: f64,
    },
    /// The graph is disconnected: its algebraic connectivity `λ₂` is not positive,
    /// and Theorem 4.1 needs a connected graph.
    Disconnected {
        /// The algebraic connectivity `λ₂`.
        lambda2: f64,
    },
}

impl fmt::Display for BoundError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotPositive { name, value } => {
                write!(f, "{name} = {value}, expected a finite value > 0")
            }
            Self::BelowBound { name, value, bound } => {
                write!(f, "{name} = {value}, expected a finite value ≥ {bound}")
            }
            Self::Disconnected { lambda2 } => write!(
                f,
                "the graph is disconnected (λ₂ = {lambda2}); the rate bound needs a connected graph"
            ),
        }
    }
}

impl core::error::Error for BoundError {}

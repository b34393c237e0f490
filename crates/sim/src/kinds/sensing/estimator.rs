//! What the kind needs of each Section 4.2 estimator beyond its [`AgentLaw`] and
//! [`Certificate`]: its wire layout, its start, and its estimate as named words; and the
//! names of each parametrization's parameters.

use std::fmt::Debug;

use formation_consensus::estimation::{
    AverageMessage, AverageTracking, ConsensusEstimator, Diagonal, Full, Isotropic,
    NormalizedConsensus, Observed, RecordedData, Regression, Selfish, TwoTimeScale,
};
use formation_law::{AgentLaw, Certificate, Manifold, VectorSpace};
use formation_so3::nalgebra::SVector;

/// The bounds an estimate must meet to be integrated and sampled.
pub(super) trait EstimateBounds:
    VectorSpace<f64> + Manifold<f64, Tangent = Self> + Copy + Send + Sync + Debug + 'static
{
}

impl<E> EstimateBounds for E where
    E: VectorSpace<f64> + Manifold<f64, Tangent = E> + Copy + Send + Sync + Debug + 'static
{
}

/// One of the estimators (4.11), (4.14), (4.19), (4.70)–(4.71), (4.74) with `P`
/// parameters, as the kind runs it.
pub(super) trait Estimator<const P: usize>:
    AgentLaw<
        f64,
        State = (),
        Input = Regression<f64, P>,
        Command = (),
        Estimate: EstimateBounds,
        Message: Copy + Send + Sync + Debug + 'static,
    > + Certificate<f64, Agent = Observed<f64, P, <Self as AgentLaw<f64>>::Estimate>>
    + Copy
    + Send
    + Sync
    + Debug
    + 'static
{
    /// The wire tag of its messages.
    const TAG: u32;
    /// The number of words of its messages.
    const WORDS: usize;
    /// Extra estimate words beyond `η̂` (`"local"` for the two-time-scale `θ̂ᵢ`).
    const EXTRA: Option<&'static str> = None;

    /// The estimate of an agent starting from `η̂(0)`.
    fn start(&self, initial: SVector<f64, P>) -> Self::Estimate;

    /// The agent's estimate of `η`.
    fn eta(estimate: &Self::Estimate) -> SVector<f64, P>;

    /// Appends the estimate words: `η̂`, then the extra words.
    fn words(estimate: &Self::Estimate, out: &mut Vec<f64>) {
        out.extend_from_slice(Self::eta(estimate).as_slice());
    }

    /// The estimate as far as the certificate reads it, from its words.
    fn from_words(words: &[f64]) -> Self::Estimate;

    /// Writes the message of an agent with the estimate `estimate`.
    fn encode(&self, estimate: &Self::Estimate, words: &mut [f64]);

    /// A neighbour's message from its words.
    fn decode(words: &[f64]) -> Self::Message;
}

/// The first `P` words as a vector (0 past the end).
fn vector<const P: usize>(words: &[f64]) -> SVector<f64, P> {
    SVector::from_fn(|i, _| words.get(i).copied().unwrap_or(0.0))
}

fn put<const P: usize>(v: &SVector<f64, P>, words: &mut [f64]) {
    for (w, x) in words.iter_mut().zip(v.iter()) {
        *w = *x;
    }
}

/// The wire tag of the estimators that broadcast their estimate `η̂ᵢ`.
pub(super) const ESTIMATE_TAG: u32 = 5;
/// The wire tag of the two-time-scale estimator, which broadcasts `(zᵢ, νᵢ)`.
pub(super) const AVERAGE_TAG: u32 = 6;

macro_rules! broadcasts_estimate {
    ($law:ident) => {
        impl<const P: usize> Estimator<P> for $law<f64, P> {
            const TAG: u32 = ESTIMATE_TAG;
            const WORDS: usize = P;

            fn start(&self, initial: SVector<f64, P>) -> SVector<f64, P> {
                initial
            }

            fn eta(estimate: &SVector<f64, P>) -> SVector<f64, P> {
                *estimate
            }

            fn from_words(words: &[f64]) -> SVector<f64, P> {
                vector(words)
            }

            fn encode(&self, estimate: &SVector<f64, P>, words: &mut [f64]) {
                put(&self.broadcast(&(), estimate), words);
            }

            fn decode(words: &[f64]) -> SVector<f64, P> {
                vector(words)
            }
        }
    };
}

broadcasts_estimate!(ConsensusEstimator);
broadcasts_estimate!(NormalizedConsensus);
broadcasts_estimate!(RecordedData);

/// The selfish estimator needs nothing from its neighbours; it still broadcasts its
/// estimate (for anyone listening), and what it hears is ignored.
impl<const P: usize> Estimator<P> for Selfish<f64, P> {
    const TAG: u32 = ESTIMATE_TAG;
    const WORDS: usize = P;

    fn start(&self, initial: SVector<f64, P>) -> SVector<f64, P> {
        initial
    }

    fn eta(estimate: &SVector<f64, P>) -> SVector<f64, P> {
        *estimate
    }

    fn from_words(words: &[f64]) -> SVector<f64, P> {
        vector(words)
    }

    fn encode(&self, estimate: &SVector<f64, P>, words: &mut [f64]) {
        put(estimate, words);
    }

    fn decode(_words: &[f64]) {}
}

impl<const P: usize> Estimator<P> for TwoTimeScale<f64, P> {
    const TAG: u32 = AVERAGE_TAG;
    const WORDS: usize = 2 * P;
    const EXTRA: Option<&'static str> = Some("local");

    fn start(&self, initial: SVector<f64, P>) -> AverageTracking<f64, P> {
        TwoTimeScale::start(self, initial)
    }

    /// The tracked average `xᵢ`: the agent's estimate of `η`.
    fn eta(estimate: &AverageTracking<f64, P>) -> SVector<f64, P> {
        estimate.average
    }

    fn words(estimate: &AverageTracking<f64, P>, out: &mut Vec<f64>) {
        out.extend_from_slice(estimate.average.as_slice());
        out.extend_from_slice(estimate.estimate.as_slice());
    }

    fn from_words(words: &[f64]) -> AverageTracking<f64, P> {
        AverageTracking {
            average: vector(words),
            estimate: vector(words.get(P..).unwrap_or_default()),
            ..AverageTracking::default()
        }
    }

    fn encode(&self, estimate: &AverageTracking<f64, P>, words: &mut [f64]) {
        let m = self.broadcast(&(), estimate);
        put(&m.proportional, words);
        if let Some(rest) = words.get_mut(P..) {
            put(&m.integral, rest);
        }
    }

    fn decode(words: &[f64]) -> AverageMessage<f64, P> {
        AverageMessage {
            proportional: vector(words),
            integral: vector(words.get(P..).unwrap_or_default()),
        }
    }
}

/// The names of a parametrization's parameters, and its name in scenarios.
pub(super) trait Named {
    /// `"full"`, `"diagonal"`, `"isotropic"`.
    const NAME: &'static str;
    /// The parameters, in order (`h11`, `xi1`, …; `x`, `y`, `z` for the source itself).
    fn parameter_names() -> Vec<String>;
}

fn strings(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

impl Named for Full<2> {
    const NAME: &'static str = "full";
    fn parameter_names() -> Vec<String> {
        strings(&["h11", "h12", "h22", "xi1", "xi2"])
    }
}

impl Named for Full<3> {
    const NAME: &'static str = "full";
    fn parameter_names() -> Vec<String> {
        strings(&[
            "h11", "h12", "h13", "h22", "h23", "h33", "xi1", "xi2", "xi3",
        ])
    }
}

impl Named for Diagonal<2> {
    const NAME: &'static str = "diagonal";
    fn parameter_names() -> Vec<String> {
        strings(&["h11", "h22", "xi1", "xi2"])
    }
}

impl Named for Diagonal<3> {
    const NAME: &'static str = "diagonal";
    fn parameter_names() -> Vec<String> {
        strings(&["h11", "h22", "h33", "xi1", "xi2", "xi3"])
    }
}

impl Named for Isotropic<2> {
    const NAME: &'static str = "isotropic";
    fn parameter_names() -> Vec<String> {
        strings(&["x", "y"])
    }
}

impl Named for Isotropic<3> {
    const NAME: &'static str = "isotropic";
    fn parameter_names() -> Vec<String> {
        strings(&["x", "y", "z"])
    }
}

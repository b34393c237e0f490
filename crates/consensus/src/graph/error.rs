//! The errors of the graph operations, one enum per operation.

use core::fmt;

/// A set of agents [`Graph::grounded_laplacian`](super::Graph::grounded_laplacian)
/// refused to remove.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum GroundingError {
    /// An agent index is not in the graph.
    OutOfRange {
        /// The index given.
        agent: usize,
        /// The number of agents of the graph.
        agents: usize,
    },
    /// An agent is listed twice.
    Repeated {
        /// The index listed twice.
        agent: usize,
    },
}

impl fmt::Display for GroundingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::OutOfRange { agent, agents } => write!(
                f,
                "removed agent = {agent}, expected an index below the {agents} agents"
            ),
            Self::Repeated { agent } => write!(f, "removed agent = {agent} is listed twice"),
        }
    }
}

impl core::error::Error for GroundingError {}

/// Why [`Graph::spanning_trees`](super::Graph::spanning_trees) or
/// [`SpanningTrees::count`](super::SpanningTrees::count) gave no count.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SpanningTreeError {
    /// The graph has no agents.
    NoAgents,
    /// An edge weight is NaN, infinite, zero or negative.
    BadWeight {
        /// One end of the edge.
        i: u32,
        /// The other end.
        j: u32,
        /// Its weight.
        weight: f64,
    },
    /// The Cholesky factorization of the grounded Laplacian failed in rounding.
    NotPositiveDefinite,
    /// The count exceeds `f64::MAX`; its natural logarithm is still known.
    TooLarge {
        /// `ln(count)`.
        ln_count: f64,
    },
}

impl fmt::Display for SpanningTreeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoAgents => write!(f, "agents = 0, expected at least one"),
            Self::BadWeight { i, j, weight } => write!(
                f,
                "edge ({i}, {j}) has weight = {weight}, expected a finite weight > 0"
            ),
            Self::NotPositiveDefinite => write!(
                f,
                "the grounded Laplacian is not positive definite in floating point"
            ),
            Self::TooLarge { ln_count } => write!(
                f,
                "ln(count) = {ln_count}, the count exceeds the largest f64 (ln ≈ 709.78)"
            ),
        }
    }
}

impl core::error::Error for SpanningTreeError {}

/// An arc list [`Digraph::check_arcs`](super::Digraph::check_arcs) refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ArcError {
    /// An arc names an agent that is not in the graph.
    OutOfRange {
        /// The position of the arc in the list.
        arc: usize,
        /// Its tail (sender).
        from: u32,
        /// Its head (receiver).
        to: u32,
        /// The number of agents.
        agents: usize,
    },
    /// An arc from an agent to itself.
    SelfLoop {
        /// The position of the arc in the list.
        arc: usize,
        /// The agent.
        agent: u32,
    },
    /// An arc listed twice.
    Repeated {
        /// The position of the second listing.
        arc: usize,
        /// Its tail.
        from: u32,
        /// Its head.
        to: u32,
    },
    /// A weight that is NaN, infinite, zero or negative.
    BadWeight {
        /// The position of the arc in the list.
        arc: usize,
        /// Its weight.
        weight: f64,
    },
}

impl fmt::Display for ArcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::OutOfRange {
                arc,
                from,
                to,
                agents,
            } => write!(
                f,
                "arc {arc} ({from} → {to}) names an agent ≥ agents = {agents}"
            ),
            Self::SelfLoop { arc, agent } => {
                write!(f, "arc {arc} ({agent} → {agent}) is a self-loop")
            }
            Self::Repeated { arc, from, to } => {
                write!(f, "arc {arc} ({from} → {to}) is listed twice")
            }
            Self::BadWeight { arc, weight } => write!(
                f,
                "arc {arc} has weight = {weight}, expected a finite weight > 0"
            ),
        }
    }
}

impl core::error::Error for ArcError {}

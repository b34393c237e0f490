//! Communication graphs: undirected and directed, weighted, stored as adjacency lists.
//!
//! A law only ever sees its own neighbour slice; the graph is the simulator's, the
//! observer's and the analysis' view of who hears whom. Storage is compressed (one
//! offset array and one neighbour array), so memory and per-step work grow with
//! agents + edges, and every neighbour list is in index order, so every sum over a
//! neighbourhood runs in a fixed order.
//!
//! | item | contents |
//! |---|---|
//! | [`Graph`], [`Link`] | undirected weighted graph, `L = D − A` |
//! | generators | line, ring, star, complete, k-ary tree, diamond, cube, grid, hypercube, random geometric, Erdős–Rényi |
//! | [`Digraph`] | directed weighted graph, `L = D_in − A`, balance and strong connectivity |
//! | Laplacians | dense, sparse, grounded ([`Graph::grounded_laplacian`]) |
//! | [`SpanningTrees`] | the matrix-tree theorem: (weighted) spanning-tree count |
//!
//! The spectra (`λ₂`, the Fiedler vector, `λₙ`) are in [`crate::spectrum`].

mod directed;
mod error;
mod generators;
mod laplacian;
mod spanning;
mod undirected;

pub use directed::Digraph;
pub use error::{ArcError, GroundingError, SpanningTreeError};
pub use spanning::SpanningTrees;
pub use undirected::{Graph, Link};

/// Agent index as `u32` (scenarios cap the count far below `u32::MAX`).
#[allow(clippy::cast_possible_truncation)]
pub(crate) fn idx(k: usize) -> u32 {
    k as u32
}

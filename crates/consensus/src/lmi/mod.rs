//! LMI synthesis and its verification (Chapter 5.1), with Clarabel's semidefinite cone
//! and faer's eigenvalues (feature `synthesis`).
//!
//! | item | what |
//! |---|---|
//! | [`Polytope`] | the agent model (5.1)–(5.6): vertices `Aₖ`, `B`, `B₁`, `k₁`, `D`, `C` |
//! | [`LaplacianSpectrum`] | `λ₂ … λₙ` of the network |
//! | [`design_robust_consensus`] | the vertex LMIs (5.20) → `P`, `k₃`, `K`, `k₂` |
//! | [`design_hinf_consensus`] | H∞ consensus, a derived vertex LMI, `γ` minimized |
//! | [`common_lyapunov`] | a common quadratic Lyapunov function of a set of matrices |
//! | [`verify`] | closed-loop eigenvalues at every vertex and `λₖ`, the exact H∞ norm |
//! | [`l2_gain`] | the L2 gain measured in simulation under worst-case-seeking disturbances |
//! | [`weights`] | edge weights by SDP: maximal `λ₂`, fastest mixing |
//! | [`sdp`] | the small SDP builder over Clarabel (its PSD-triangle layout) |

mod error;
mod hinf;
pub mod l2_gain;
pub mod linalg;
mod lyapunov;
mod polytope;
mod robust;
pub mod sdp;
mod spectrum;
pub mod verify;
pub mod weights;

// Links the system OpenBLAS that Clarabel's SDP cone calls.
use openblas_src as _;

pub use error::{DesignError, PolytopeError, SolverFailure, SpectrumError};
pub use hinf::{HinfDesign, HinfOptions, design_hinf_consensus, hinf_vertex_matrix};
pub use lyapunov::{CommonLyapunov, common_lyapunov};
pub use polytope::{Polytope, PolytopeBuilder};
pub use robust::{RobustDesign, RobustOptions, design_robust_consensus, robust_vertex_matrix};
pub use spectrum::LaplacianSpectrum;

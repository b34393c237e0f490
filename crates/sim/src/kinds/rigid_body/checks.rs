//! The settings a synchronization law cannot apply, and the fastest rate of its
//! linearised closed loop.
//!
//! Linearised at synchronization (`s = 0`, equal attitudes, `Ω = Ω_d`), every law of
//! the kind is a cascade: the backstepping error `s = Ωʳ − F` (or `− G`) decays as
//! `J ṡ = −μ s` (the law cancels the gyroscopic term with `J` or `Ĵ`), and the
//! attitudes follow `ẋ = −c α L x + s` with `c = 2` for the trace coupling `F`
//! (`(Q − Qᵀ)^∨ ≈ 2x`) and `c = ½` for the half-angle coupling `G` (`v ≈ x/2`). The
//! rates are therefore `μ/λ_min(J)`, `c α λ_max(L)`, the turning rate `‖Ω_d‖` and,
//! for the adaptive laws, the σ-modification's `d σ`. The robust terms are bounded by
//! `Δ` whatever their slope inside their layer, so they cannot make a run diverge and
//! are left out.

use formation_so3::nalgebra::Matrix3;
use formation_so3::sync::SyncLawKind;

use super::spec::InertiaSpec;
use super::{RigidBodyKind, SyncSpec};
use crate::graph::Graph;
use crate::kinds::Rate;
use crate::number::rounded;
use crate::scenario::{Problems, is_path, laplacian_lambda_max};

/// Whether a law has a key.
type Has = fn(SyncLawKind) -> bool;

/// The keys of `[law]` only some laws have: which laws, and what the key is.
const OPTIONAL: &[(&str, Has, &str)] = &[
    ("delta", |k| k.robust().is_some(), "disturbance bound Δ"),
    (
        "epsilon",
        |k| k.robust() == Some(true),
        "smooth robust term (its ε)",
    ),
    (
        "boundary_layer",
        |k| k.robust() == Some(false),
        "sign term (its boundary layer)",
    ),
    (
        "sigma",
        SyncLawKind::adaptive,
        "adaptation (its σ-modification)",
    ),
    ("adaptation", SyncLawKind::adaptive, "adaptation gain d"),
    ("estimate", SyncLawKind::adaptive, "inertia estimate Ĵ"),
    (
        "antipodal",
        SyncLawKind::half_angle,
        "half-angle error (its antipodal policy)",
    ),
];

/// Every key of `[law]` written in `text` that the law `kind` does not have.
pub(super) fn inapplicable_gains(text: &str, kind: SyncLawKind, v: &mut Problems) {
    let Ok(table) = toml::from_str::<toml::Table>(text) else {
        return;
    };
    let Some(toml::Value::Table(law)) = table.get("law") else {
        return;
    };
    for (key, has, what) in OPTIONAL {
        let Some(value) = law.get(*key) else {
            continue;
        };
        if has(kind) {
            continue;
        }
        let with: Vec<&str> = SyncLawKind::ALL
            .iter()
            .filter(|k| has(**k))
            .map(|k| k.name())
            .collect();
        v.push(
            &format!("law.{key}"),
            value,
            format!(
                "no `{key}`: law \"{}\" {} has no {what} (remove the key, or choose one of {})",
                kind.name(),
                kind.equation(),
                with.join(", ")
            ),
        );
    }
}

impl RigidBodyKind {
    /// (3.82): its theorem (the ultimate bound (3.87)) is for two agents or a line.
    pub(super) fn check_line_graph(&self, graph: &Graph, path: &str, v: &mut Problems) {
        if self.kind == SyncLawKind::HalfAngleRobustSmooth && !is_path(graph) {
            v.push(
                path,
                format!("a graph of {} edges that is not a line", graph.edge_count()),
                format!(
                    "a line graph (kind = \"line\", or edges forming a path) for law \"{}\" {} \
                     (its bound (3.87) is for a line)",
                    self.kind.name(),
                    self.kind.equation()
                ),
            );
        }
    }

    /// The fastest rate of the linearised closed loop on `graph` (see the module).
    pub(super) fn rate_on(&self, graph: &Graph) -> Rate {
        let g: &SyncSpec = &self.spec.law;
        let j_min = smallest_moment(&self.agents().inertia);
        let (c, coupling) = if self.kind.half_angle() {
            (0.5, "α λ_max(L)/2")
        } else {
            (2.0, "2 α λ_max(L)")
        };
        let lambda = laplacian_lambda_max(graph);
        let omega_d = g.omega_d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut rates = vec![
            Rate {
                rate: g.mu / j_min,
                formula: format!("μ/λ_min(J) = {}/{}", rounded(g.mu, 4), rounded(j_min, 4)),
                key: "law.mu",
            },
            Rate {
                rate: c * g.alpha * lambda,
                formula: format!(
                    "{coupling} with α = {}, λ_max(L) = {}",
                    rounded(g.alpha, 4),
                    rounded(lambda, 4)
                ),
                key: "law.alpha",
            },
            Rate {
                rate: omega_d,
                formula: "‖Ω_d‖".to_owned(),
                key: "law.omega_d",
            },
        ];
        if self.kind.adaptive() {
            let sigma = g.sigma.unwrap_or(0.0);
            rates.push(Rate {
                rate: g.adaptation * sigma,
                formula: format!("d σ = {} × {}", rounded(g.adaptation, 4), rounded(sigma, 4)),
                key: "law.sigma",
            });
        }
        Rate::fastest(rates).unwrap_or(Rate {
            rate: 0.0,
            formula: String::new(),
            key: "law.mu",
        })
    }
}

/// The smallest principal moment of inertia any agent can have \[kg·m²\].
fn smallest_moment(spec: &InertiaSpec) -> f64 {
    match spec {
        InertiaSpec::Principal { values } => values.iter().copied().fold(f64::INFINITY, f64::min),
        InertiaSpec::Matrix { values } => Matrix3::from_fn(|i, j| values[i][j])
            .symmetric_eigenvalues()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min),
        InertiaSpec::PerAgent { values } => values
            .iter()
            .flatten()
            .copied()
            .fold(f64::INFINITY, f64::min),
        InertiaSpec::Uniform { min, .. } => *min,
    }
}

//! The network metrics of the sensing kind: the estimator's certificate (its Lyapunov
//! function and the disagreement of the estimates), the worst estimation error, the
//! worst recovered source position and Hessian, and where the source is.

use std::fmt::Debug;
use std::marker::PhantomData;
use std::sync::Arc;

use formation_consensus::estimation::{Observed, Parametrization};

use super::super::{Metric, NetworkObserver, Present};
use super::estimator::Estimator;
use super::field::SourceField;
use crate::graph::Graph;
use crate::sample::AgentSample;

/// The metrics, in the order [`SensingObserver`] writes them (the source coordinates
/// last, `N` of them).
pub(super) fn metrics<const N: usize>() -> Vec<Metric> {
    let mut m = vec![
        Metric::new(
            "lyapunov",
            "Lyapunov function V = ½Σᵢ‖η̂ᵢ − η‖² (Γ⁻¹-weighted for (4.19))",
            "V",
        ),
        Metric::new("disagreement", "Disagreement ΣᵢΣⱼ aᵢⱼ‖η̂ᵢ − η̂ⱼ‖²", ""),
        Metric::new("error", "Estimation error maxᵢ‖η̂ᵢ − η‖", ""),
        Metric::new(
            "source_error",
            "Recovered source error maxᵢ‖θ̂ᵢ* − θ*‖ (NaN: a singular estimated H)",
            "[m]",
        ),
        Metric::new(
            "hessian_error",
            "Recovered Hessian error maxᵢ‖Ĥᵢ − H‖_F (NaN: a singular estimated H)",
            "[u/m²]",
        ),
    ];
    for c in ["x", "y", "z"].iter().take(N) {
        m.push(Metric::new(
            &format!("source_{c}"),
            &format!("Source position θ*_{c}"),
            "[m]",
        ));
    }
    m
}

/// The larger of `a` and `b`, NaN if either is (an agent whose `H` is singular keeps
/// the worst case undefined).
fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The observer of a sensing network.
pub(super) struct SensingObserver<Q, L: Estimator<P>, const N: usize, const P: usize> {
    pub(super) law: L,
    pub(super) parametrization: Q,
    pub(super) field: Arc<SourceField<N>>,
    pub(super) observed: Vec<Observed<f64, P, <L as formation_law::AgentLaw<f64>>::Estimate>>,
    pub(super) marker: PhantomData<fn() -> L>,
}

impl<Q: Debug, L: Estimator<P>, const N: usize, const P: usize> Debug
    for SensingObserver<Q, L, N, P>
{
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SensingObserver")
            .field("law", &self.law)
            .field("parametrization", &self.parametrization)
            .finish_non_exhaustive()
    }
}

impl<Q, L, const N: usize, const P: usize> NetworkObserver for SensingObserver<Q, L, N, P>
where
    Q: Parametrization<f64, N, P> + Send + Debug,
    L: Estimator<P>,
{
    fn observe(&mut self, graph: &Graph, samples: &[AgentSample], out: &mut Vec<f64>) {
        let t = samples.first().map_or(0.0, |s| s.time);
        let truth = self.field.parameters(&self.parametrization, t);
        let source = self.field.source(t);
        self.observed.clear();
        self.observed.extend(samples.iter().map(|s| Observed {
            estimate: L::from_words(&s.estimates),
            truth,
        }));
        let present = Present::new(graph, samples);
        let mut sums = L::Sums::default();
        let (mut error, mut source_error, mut hessian_error) = (0.0_f64, 0.0_f64, 0.0_f64);
        for (s, o) in samples.iter().zip(&self.observed) {
            let heard = present
                .neighbours(s.agent)
                .filter_map(|(w, j)| self.observed.get(j).map(|p| (w, p)));
            self.law.accumulate(&mut sums, o, heard);
            let eta = L::eta(&o.estimate);
            error = error.max((eta - truth).norm());
            if let Ok(r) = self.parametrization.recover(&eta) {
                source_error = worst(source_error, (r.position - source).norm());
                hessian_error = worst(hessian_error, (r.hessian - self.field.hessian()).norm());
            } else {
                (source_error, hessian_error) = (f64::NAN, f64::NAN);
            }
        }
        let f = self.law.figures(&sums);
        out.clear();
        out.extend_from_slice(&[
            f.lyapunov,
            f.disagreement,
            error,
            source_error,
            hessian_error,
        ]);
        out.extend_from_slice(source.as_slice());
    }
}

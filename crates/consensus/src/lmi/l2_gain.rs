//! Closed-loop simulation of a network of linear agents under the consensus law (5.7),
//! and the L2 gain from the disturbances to the disagreement outputs measured in it.

use formation_law::{AgentLaw, Neighbor, Plant};
use nalgebra::{DMatrix, SMatrix, SVector};

use super::linalg::{symmetric_eigenvectors, worst_input_direction};
use super::verify::{disagreement_matrix, hinf_norm};
use crate::graph::Graph;
use crate::lti::LtiAgent;
use crate::lti_consensus::LtiConsensus;

/// Runs `steps` steps of `h` \[s\] of the network on `graph` from `x0`, every agent
/// `plant` under `law`, agent `i` disturbed by `disturbance(t, i)`, by the classical
/// RK4 method on the whole network with one exchange of messages per stage (so the
/// network, not each agent against held neighbours, is integrated to `O(h⁴)`). Calls
/// `observe(t, x)` before every step and once at the end; returns the final states.
#[allow(clippy::too_many_arguments)]
pub fn simulate<const N: usize, const M: usize, const Q: usize, const W: usize, F, D, O>(
    plant: &LtiAgent<f64, F, N, M, Q, W>,
    law: &LtiConsensus<f64, N, M>,
    graph: &Graph,
    x0: &[SVector<f64, N>],
    h: f64,
    steps: usize,
    disturbance: D,
    mut observe: O,
) -> Vec<SVector<f64, N>>
where
    F: Fn(&SVector<f64, N>) -> SVector<f64, Q>,
    D: Fn(f64, usize) -> SVector<f64, W>,
    O: FnMut(f64, &[SVector<f64, N>]),
{
    let mut heard = Vec::new();
    let mut rate = |t: f64, x: &[SVector<f64, N>]| -> Vec<SVector<f64, N>> {
        let messages: Vec<_> = x.iter().map(|xi| law.broadcast(xi, &())).collect();
        x.iter()
            .enumerate()
            .map(|(i, xi)| {
                heard.clear();
                heard.extend(graph.neighbors(i).iter().filter_map(|l| {
                    messages.get(l.agent as usize).map(|m| Neighbor {
                        weight: l.weight,
                        message: *m,
                    })
                }));
                let u = law.output(t, xi, &(), &(), &heard).command;
                plant.derivative(t, xi, &(u, disturbance(t, i)))
            })
            .collect()
    };
    let axpy = |x: &[SVector<f64, N>], k: &[SVector<f64, N>], a: f64| -> Vec<SVector<f64, N>> {
        x.iter().zip(k).map(|(x, k)| x + k * a).collect()
    };
    let mut x = x0.to_vec();
    #[allow(clippy::cast_precision_loss)]
    for step in 0..steps {
        let t = step as f64 * h;
        observe(t, &x);
        let k1 = rate(t, &x);
        let k2 = rate(t + 0.5 * h, &axpy(&x, &k1, 0.5 * h));
        let k3 = rate(t + 0.5 * h, &axpy(&x, &k2, 0.5 * h));
        let k4 = rate(t + h, &axpy(&x, &k3, h));
        for (i, xi) in x.iter_mut().enumerate() {
            *xi += (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0);
        }
    }
    #[allow(clippy::cast_precision_loss)]
    observe(steps as f64 * h, &x);
    x
}

/// The measured gain and the disturbance that produced it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasuredGain {
    /// `(∫ZᵀZ / ∫ΩᵀΩ)^{1/2}` over the run, from rest: a lower bound of the L2 gain.
    pub gain: f64,
    /// The disturbance's frequency \[rad/s\].
    pub frequency: f64,
    /// The Laplacian eigenvalue whose eigenvector shaped the disturbance over the agents.
    pub lambda: f64,
}

/// Measures the L2 gain from `Ω` to `Z` (5.5)–(5.6) in closed-loop simulation, from rest,
/// under worst-case-seeking disturbances.
///
/// The disturbance is sought on the linear part: for each Laplacian eigenvalue `λₖ`, the
/// H∞ norm of the mode `C (sI − A − λₖBG)⁻¹D` and its peak frequency `ω*`; on the
/// worst mode, agent `i` gets `Ωᵢ(t) = uᵢ Re(v e^{jωt})` with `u` the unit eigenvector
/// of `λₖ` and `v` the top right singular vector of the mode at `ω`, for `ω` = `ω*` and
/// `ω*(1 ± 5 %)`, over `periods` periods (at least 20 time units). The run keeps the
/// plant's nonlinearity, so the ratio measures the whole system; the largest ratio is
/// returned. `c` is the performance matrix (5.6).
///
/// # Examples
/// See the synthesis tests: the measured gain never exceeds the certified `γ`.
#[allow(clippy::too_many_arguments)]
pub fn measured_l2_gain<
    const N: usize,
    const M: usize,
    const Q: usize,
    const W: usize,
    const P: usize,
    F,
>(
    plant: &LtiAgent<f64, F, N, M, Q, W>,
    law: &LtiConsensus<f64, N, M>,
    d: &SMatrix<f64, N, W>,
    c: &SMatrix<f64, P, N>,
    graph: &Graph,
    h: f64,
    periods: f64,
) -> Option<MeasuredGain>
where
    F: Fn(&SVector<f64, N>) -> SVector<f64, Q>,
{
    let n_agents = graph.len();
    let laplacian = graph.laplacian();
    let vectors = symmetric_eigenvectors(&laplacian)?;
    let values = super::linalg::symmetric_eigenvalues(&laplacian);
    let a = DMatrix::from_fn(N, N, |i, j| plant.a()[(i, j)]);
    let b = DMatrix::from_fn(N, M, |i, j| plant.b()[(i, j)]);
    let g = DMatrix::from_fn(M, N, |i, j| law.gain()[(i, j)]);
    let dd = DMatrix::from_fn(N, W, |i, j| d[(i, j)]);
    let cd = DMatrix::from_fn(P, N, |i, j| c[(i, j)]);
    let mut worst = (0.0, 0.0, 1_usize);
    for k in 1..n_agents {
        let lambda = values.get(k).copied()?;
        let norm = hinf_norm(&disagreement_matrix(&a, &b, &g, lambda), &dd, &cd, 1e-8).ok()?;
        if norm.value > worst.0 {
            worst = (norm.value, norm.frequency, k);
        }
    }
    let (_, peak, mode) = worst;
    let lambda = values.get(mode).copied()?;
    let u: Vec<f64> = (0..n_agents).map(|i| vectors[(i, mode)]).collect();
    let m = disagreement_matrix(&a, &b, &g, lambda);
    let mut best: Option<MeasuredGain> = None;
    for factor in [1.0, 0.95, 1.05] {
        let omega = peak * factor;
        let (vr, vi) = worst_input_direction(&m, &dd, &cd, omega);
        let duration = if omega > 0.0 {
            (periods * core::f64::consts::TAU / omega).max(20.0)
        } else {
            20.0_f64.max(periods)
        };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let steps = (duration / h).ceil() as usize;
        let direction = |t: f64| -> SVector<f64, W> {
            let (s, co) = (omega * t).sin_cos();
            SVector::from_fn(|r, _| {
                vr.get(r).copied().unwrap_or(0.0) * co - vi.get(r).copied().unwrap_or(0.0) * s
            })
        };
        let disturbance = |t: f64, i: usize| direction(t) * u.get(i).copied().unwrap_or(0.0);
        let (mut z2, mut w2) = (0.0, 0.0);
        let x0 = vec![SVector::<f64, N>::zeros(); n_agents];
        let mut last_t = 0.0;
        simulate(plant, law, graph, &x0, h, steps, disturbance, |t, x| {
            #[allow(clippy::cast_precision_loss)]
            let mean = x.iter().fold(SVector::<f64, N>::zeros(), |s, xi| s + xi) / n_agents as f64;
            let dt = if t > last_t { h } else { 0.0 };
            last_t = t;
            for (i, xi) in x.iter().enumerate() {
                z2 += (c * (xi - mean)).norm_squared() * dt;
                w2 += disturbance(t - h, i).norm_squared() * dt;
            }
        });
        if w2 > 0.0 {
            let gain = (z2 / w2).sqrt();
            if best.is_none_or(|b| gain > b.gain) {
                best = Some(MeasuredGain {
                    gain,
                    frequency: omega,
                    lambda,
                });
            }
        }
    }
    best
}

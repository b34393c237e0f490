//! The checks that need the built kind and its graphs: settings the kind cannot apply
//! on a graph, and the integration step against the fastest rate of the linearised
//! closed loop.
//!
//! RK4 applied to `ẋ = −λx` is stable for `hλ ≤ 2.785` (the real end of its
//! stability region, where `|1 − z + z²/2 − z³/6 + z⁴/24| = 1`); a step past it makes
//! the run blow up, which would otherwise be found only at run time (or not at all, as
//! a wrong result). The check uses [`RK4_BOUND`] = 2.78, just inside it.

use super::{Problems, Scenario};
use crate::error::ScenarioError;
use crate::graph::Graph;
use crate::kinds::Rate;
use crate::number::rounded;

/// The largest `step × rate` RK4 resolves (the real end of its stability region is
/// 2.785…).
pub const RK4_BOUND: f64 = 2.78;

impl Scenario {
    /// The checks of the kind on each graph of the run (`[graph]` and every
    /// `[[topology]]` entry), then the step against the fastest rate over them.
    pub(super) fn validate_dynamics(&self) -> Result<(), ScenarioError> {
        let mut graphs = vec![("graph".to_owned(), self.graph()?)];
        for (k, (_, g)) in self.topology_switches()?.into_iter().enumerate() {
            graphs.push((format!("topology[{k}].graph"), g));
        }
        let mut v = Problems::default();
        for (path, g) in &graphs {
            self.kind.check_graph(g, path, &mut v);
        }
        v.finish()?;
        let fastest = Rate::fastest(graphs.iter().filter_map(|(_, g)| self.kind.fastest_rate(g)));
        if let Some(r) = fastest
            && r.rate.is_finite()
            && r.rate > 0.0
            // A relative slack of 10⁻⁹, so that the largest step named is accepted.
            && self.step * r.rate > RK4_BOUND * (1.0 + 1e-9)
        {
            let largest = RK4_BOUND / r.rate;
            return Err(ScenarioError::invalid(
                "step",
                self.step,
                format!(
                    "a step ≤ {} s: the fastest rate of the linearised closed loop is {} = {} 1/s, \
                     and RK4 is stable for step × rate ≤ {RK4_BOUND} (lower `step`, or `{}`)",
                    rounded(floor_to(largest, 3), 3),
                    r.formula,
                    rounded(r.rate, 4),
                    r.key
                ),
            ));
        }
        Ok(())
    }
}

/// `x` rounded down to `digits` significant digits (a largest step that does).
fn floor_to(x: f64, digits: i32) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    #[allow(clippy::cast_possible_truncation)] // |log10| of a finite positive f64 < 400
    let scale = 10f64.powi(digits - 1 - x.log10().floor() as i32);
    // A hair above `x` first, so that a value of `digits` digits held just below it in
    // binary (`2.78e-4` as `2.7799…e-4`) keeps its last digit; the check of the step
    // allows that hair.
    (x * scale * (1.0 + 1e-12)).floor() / scale
}

/// The largest eigenvalue of the graph's Laplacian `L = D − A`: exact (to rounding)
/// for small graphs, by power iteration (a Rayleigh quotient, never above the true
/// value) for large ones, and never above the bound `2 max dᵢ`.
pub fn laplacian_lambda_max(graph: &Graph) -> f64 {
    let n = graph.len();
    let bound = 2.0 * (0..n).map(|i| graph.degree(i)).fold(0.0, f64::max);
    if n < 2 || bound == 0.0 {
        return 0.0;
    }
    if n <= 64 {
        let l = graph.laplacian();
        let ev = l.symmetric_eigenvalues();
        return ev.iter().copied().fold(0.0, f64::max).min(bound);
    }
    // Power iteration on L (positive semidefinite: its largest eigenvalue dominates),
    // from a vector with every component nonzero; work bounded for large graphs.
    let work = n + 2 * graph.edge_count();
    let iterations = (50_000_000 / work.max(1)).clamp(30, 500);
    #[allow(clippy::cast_precision_loss)]
    let mut x: Vec<f64> = (0..n)
        .map(|i| {
            let t = (i as f64 + 1.0) * 0.618_033_988_749_894_9;
            (t - t.floor()) - 0.5 + 1e-3
        })
        .collect();
    let mut lambda = 0.0;
    for _ in 0..iterations {
        let y = graph.laplacian_times(&x);
        let xx: f64 = x.iter().map(|a| a * a).sum();
        let xy: f64 = x.iter().zip(&y).map(|(a, b)| a * b).sum();
        if xx <= 0.0 {
            break;
        }
        lambda = xy / xx;
        let norm = y.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm <= 0.0 {
            break;
        }
        x = y.into_iter().map(|a| a / norm).collect();
    }
    lambda.min(bound)
}

/// Whether `graph` is a path `0 – 1 – … – n−1` up to the agents' order: connected,
/// `n − 1` edges, no agent with more than two neighbours (one agent alone counts).
pub fn is_path(graph: &Graph) -> bool {
    let n = graph.len();
    n <= 1
        || (graph.edge_count() == n - 1
            && graph.is_connected()
            && (0..n).all(|i| graph.neighbors(i).len() <= 2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambda_max_of_known_graphs() {
        // Complete graph of n: n. Ring of n (even): 4. Line of n: 2 − 2cos(π(n−1)/n).
        assert!((laplacian_lambda_max(&Graph::complete(5)) - 5.0).abs() < 1e-9);
        assert!((laplacian_lambda_max(&Graph::ring(6)) - 4.0).abs() < 1e-9);
        let line = 2.0 - 2.0 * (std::f64::consts::PI * 5.0 / 6.0).cos();
        assert!((laplacian_lambda_max(&Graph::line(6)) - line).abs() < 1e-9);
        // Large: the star of 200 has λ_max = 200, found by power iteration.
        assert!((laplacian_lambda_max(&Graph::star(200)) - 200.0).abs() < 1e-6);
        // The ring of 1000: 4 from below, close.
        let ring = laplacian_lambda_max(&Graph::ring(1000));
        assert!(ring <= 4.0 + 1e-12 && ring > 3.9, "{ring}");
    }

    #[test]
    fn paths_are_recognised() {
        assert!(is_path(&Graph::line(6)));
        assert!(is_path(&Graph::line(1)));
        assert!(is_path(&Graph::from_edges(3, &[(2, 0, 1.0), (0, 1, 1.0)])));
        assert!(!is_path(&Graph::ring(6)));
        assert!(!is_path(&Graph::star(4)));
        assert!(!is_path(&Graph::tree(13, 3)));
    }

    #[test]
    fn the_largest_step_is_rounded_down() {
        assert!((floor_to(0.000_555_9, 3) - 0.000_555).abs() < 1e-12);
        assert!((floor_to(2.78, 2) - 2.7).abs() < 1e-12);
    }
}

//! The matrix-tree theorem: the number of spanning trees of a graph.

use super::{Graph, SpanningTreeError};

/// Largest number of agents for which [`Graph::spanning_trees`] also tries the exact
/// integer count (its cost is `O(n³)` 128-bit operations).
const EXACT_MAX_AGENTS: usize = 512;

/// The number of spanning trees of a graph, or for weights other than one the
/// weighted count `Σ_T Π_{(i,j)∈T} a_ij` (Kirchhoff's matrix-tree theorem).
///
/// Holds the natural logarithm (always representable) and, where it could be
/// computed without rounding, the exact integer count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpanningTrees {
    ln: f64,
    exact: Option<u128>,
}

impl SpanningTrees {
    /// The natural logarithm of the count (`−∞` for a disconnected graph, which has
    /// none). Relative accuracy about `n ε κ(L_g)` when it comes from the Cholesky
    /// factor, exact to rounding when [`SpanningTrees::exact`] is known.
    pub fn ln(&self) -> f64 {
        self.ln
    }

    /// The exact count, for unit or integer weights on at most 512 agents while every
    /// intermediate minor of the fraction-free elimination fits in 128 bits (counts up
    /// to about 10¹⁹ always do); `None` otherwise.
    pub fn exact(&self) -> Option<u128> {
        self.exact
    }

    /// The count as an `f64` (rounded from the exact integer where it is known).
    ///
    /// # Errors
    /// [`SpanningTreeError::TooLarge`] if the count exceeds `f64::MAX` (≈ 1.8·10³⁰⁸).
    pub fn count(&self) -> Result<f64, SpanningTreeError> {
        #[allow(clippy::cast_precision_loss)]
        if let Some(e) = self.exact {
            return Ok(e as f64);
        }
        let c = self.ln.exp();
        if c.is_finite() {
            Ok(c)
        } else {
            Err(SpanningTreeError::TooLarge { ln_count: self.ln })
        }
    }
}

/// # Spanning trees
impl Graph {
    /// The (weighted) number of spanning trees, `det L_g` for the Laplacian with the
    /// last agent's row and column deleted (Theorem 5.1: every cofactor of `L` gives
    /// the same value, `(−1)^{i+j} det L_{(i,j)}`).
    ///
    /// The logarithm comes from a dense Cholesky factor of `L_g` (`O(n³)`, about a
    /// second for two thousand agents); for integer weights on at most 512 agents the
    /// exact count comes from fraction-free (Bareiss) elimination in 128-bit integers.
    /// A disconnected graph has none (`ln = −∞`, exact 0); a single agent has one.
    ///
    /// Theorem 5.1 uses the name `L_g` both for the block of (5.72) (last row and
    /// column deleted) and for the minor with any row `i` and column `j` deleted; the
    /// count is the cofactor `(−1)^{i+j} det`, equal for every `(i, j)`, and this
    /// function takes `i = j = n`. With weights it is the weighted count, not the
    /// number of trees.
    ///
    /// # Errors
    /// [`SpanningTreeError::NoAgents`] for the empty graph,
    /// [`SpanningTreeError::BadWeight`] for a weight that is not finite and positive,
    /// [`SpanningTreeError::NotPositiveDefinite`] if rounding defeats the Cholesky
    /// factorization (weights spread over many orders of magnitude).
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// // Cayley: the complete graph on n agents has n^(n−2) spanning trees.
    /// let t = Graph::complete(6).spanning_trees().unwrap();
    /// assert_eq!(t.exact(), Some(6_u128.pow(4)));
    /// assert_eq!(t.count().unwrap(), 1296.0);
    /// ```
    pub fn spanning_trees(&self) -> Result<SpanningTrees, SpanningTreeError> {
        let n = self.len();
        if n == 0 {
            return Err(SpanningTreeError::NoAgents);
        }
        for (i, j, w) in self.edges() {
            if !(w.is_finite() && w > 0.0) {
                return Err(SpanningTreeError::BadWeight { i, j, weight: w });
            }
        }
        if !self.is_connected() {
            return Ok(SpanningTrees {
                ln: f64::NEG_INFINITY,
                exact: Some(0),
            });
        }
        let lg = self
            .grounded_laplacian(&[n - 1])
            .map_err(|_| SpanningTreeError::NoAgents)?;
        let exact = if n <= EXACT_MAX_AGENTS {
            bareiss_determinant(&lg)
        } else {
            None
        };
        #[allow(clippy::cast_precision_loss)]
        let ln = if let Some(e) = exact {
            (e as f64).ln()
        } else {
            let chol = nalgebra::Cholesky::new(lg).ok_or(SpanningTreeError::NotPositiveDefinite)?;
            2.0 * chol
                .l_dirty()
                .diagonal()
                .iter()
                .map(|d| d.ln())
                .sum::<f64>()
        };
        Ok(SpanningTrees { ln, exact })
    }
}

/// The determinant of an integer-valued matrix by fraction-free elimination, or
/// `None` if an entry is not an integer of at most 2⁵³, a pivot vanishes, the result
/// is negative, or an intermediate product leaves `i128`.
fn bareiss_determinant(m: &nalgebra::DMatrix<f64>) -> Option<u128> {
    const LIMIT: f64 = 9_007_199_254_740_992.0;
    let size = m.nrows();
    let mut a = Vec::with_capacity(size * size);
    for i in 0..size {
        for j in 0..size {
            let x = m[(i, j)];
            if x.fract() != 0.0 || x.abs() > LIMIT {
                return None;
            }
            #[allow(clippy::cast_possible_truncation)]
            a.push(x as i128);
        }
    }
    if size == 0 {
        return Some(1);
    }
    let mut previous: i128 = 1;
    for k in 0..size - 1 {
        let pivot = a[k * size + k];
        if pivot == 0 {
            return None;
        }
        for i in k + 1..size {
            let aik = a[i * size + k];
            for j in k + 1..size {
                let v = a[i * size + j]
                    .checked_mul(pivot)?
                    .checked_sub(aik.checked_mul(a[k * size + j])?)?;
                // Exact: Sylvester's identity makes every entry a minor of `m`.
                a[i * size + j] = v / previous;
            }
        }
        previous = pivot;
    }
    u128::try_from(a[size * size - 1]).ok()
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values: integers and sums of a few binary fractions
mod tests {
    use super::*;

    #[test]
    fn complete_graphs_have_n_to_the_n_minus_2_trees() {
        for n in 2..=16_u32 {
            let t = Graph::complete(n as usize).spanning_trees().unwrap();
            assert_eq!(t.exact(), Some(u128::from(n).pow(n - 2)), "K_{n}");
        }
    }

    #[test]
    fn a_ring_has_n_spanning_trees_and_a_tree_one() {
        for n in 3..40 {
            assert_eq!(
                Graph::ring(n).spanning_trees().unwrap().exact(),
                Some(n as u128)
            );
            assert_eq!(Graph::tree(n, 3).spanning_trees().unwrap().exact(), Some(1));
            assert_eq!(
                Graph::line(n).spanning_trees().unwrap().count().unwrap(),
                1.0
            );
        }
    }

    #[test]
    fn hand_counted_graphs_match() {
        // K4 less one edge: 8; the 2×3 ladder: 15; octahedron and cube: 384 each;
        // K_{2,3}: 2²·3¹ = 12.
        let k4_minus = Graph::from_edges(
            4,
            &[
                (0, 1, 1.0),
                (0, 2, 1.0),
                (0, 3, 1.0),
                (1, 2, 1.0),
                (2, 3, 1.0),
            ],
        );
        assert_eq!(k4_minus.spanning_trees().unwrap().exact(), Some(8));
        assert_eq!(
            Graph::grid(2, 3).spanning_trees().unwrap().exact(),
            Some(15)
        );
        assert_eq!(
            Graph::diamond().spanning_trees().unwrap().exact(),
            Some(384)
        );
        assert_eq!(Graph::cube().spanning_trees().unwrap().exact(), Some(384));
        assert_eq!(
            Graph::hypercube(3).spanning_trees().unwrap().exact(),
            Some(384)
        );
        let k23: Vec<_> = (0..2)
            .flat_map(|a| (2..5).map(move |b| (a, b, 1.0)))
            .collect();
        assert_eq!(
            Graph::from_edges(5, &k23).spanning_trees().unwrap().exact(),
            Some(12)
        );
        assert_eq!(Graph::ring(1).spanning_trees().unwrap().exact(), Some(1));
    }

    #[test]
    fn weighted_count_is_the_sum_of_tree_weight_products() {
        // Triangle a, b, c: trees {a,b}, {b,c}, {c,a}.
        let (a, b, c) = (2.0, 3.0, 0.5);
        let g = Graph::from_edges(3, &[(0, 1, a), (1, 2, b), (2, 0, c)]);
        let t = g.spanning_trees().unwrap();
        assert_eq!(t.exact(), None);
        assert!((t.count().unwrap() - (a * b + b * c + c * a)).abs() < 1e-12);
        // Integer weights stay exact.
        let g = Graph::from_edges(3, &[(0, 1, 2.0), (1, 2, 3.0), (2, 0, 5.0)]);
        assert_eq!(g.spanning_trees().unwrap().exact(), Some(6 + 15 + 10));
    }

    #[test]
    fn log_count_agrees_with_the_exact_count_past_the_exact_range() {
        // K_600: ln(600^598) through the Cholesky factor only.
        let t = Graph::complete(600).spanning_trees().unwrap();
        assert_eq!(t.exact(), None);
        let expected = 598.0 * 600_f64.ln();
        assert!(
            (t.ln() - expected).abs() < 1e-9 * expected,
            "{} vs {expected}",
            t.ln()
        );
        assert!(matches!(t.count(), Err(SpanningTreeError::TooLarge { .. })));
        // The hypercube Q_10: Π_k (2k)^C(10,k) / 2^10.
        let t = Graph::hypercube(10).spanning_trees().unwrap();
        let mut ln = -(1024_f64.ln());
        let mut binom = 1.0;
        for k in 1..=10 {
            binom = binom * f64::from(11 - k) / f64::from(k);
            ln += binom * f64::from(2 * k).ln();
        }
        assert!((t.ln() - ln).abs() < 1e-10 * ln);
    }

    #[test]
    fn disconnected_graphs_have_none_and_bad_input_is_named() {
        let t = Graph::from_edges(4, &[(0, 1, 1.0), (2, 3, 1.0)])
            .spanning_trees()
            .unwrap();
        assert_eq!((t.exact(), t.count().unwrap()), (Some(0), 0.0));
        assert_eq!(t.ln(), f64::NEG_INFINITY);
        assert_eq!(
            Graph::line(0).spanning_trees(),
            Err(SpanningTreeError::NoAgents)
        );
        let e = Graph::from_edges(2, &[(0, 1, -1.0)])
            .spanning_trees()
            .unwrap_err();
        assert_eq!(
            e,
            SpanningTreeError::BadWeight {
                i: 0,
                j: 1,
                weight: -1.0
            }
        );
        assert!(e.to_string().contains("weight = -1"), "{e}");
        let big = SpanningTrees {
            ln: 1000.0,
            exact: None,
        };
        assert!(
            big.count()
                .unwrap_err()
                .to_string()
                .contains("ln(count) = 1000")
        );
    }
}

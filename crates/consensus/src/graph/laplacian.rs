//! Laplacians beyond the dense one: connected components, the grounded Laplacian and
//! the sparse (compressed-column) forms the spectral solvers factor.

use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use nalgebra::DMatrix;

use super::{Graph, GroundingError};

/// # Laplacians
impl Graph {
    /// The number of connected components (0 for the empty graph), by one
    /// breadth-first sweep, `O(agents + edges)`.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// let g = Graph::from_edges(5, &[(0, 1, 1.0), (2, 3, 1.0)]);
    /// assert_eq!(g.component_count(), 3);
    /// ```
    pub fn component_count(&self) -> usize {
        let n = self.len();
        let mut seen = vec![false; n];
        let mut stack = Vec::new();
        let mut count = 0;
        for root in 0..n {
            if seen[root] {
                continue;
            }
            count += 1;
            seen[root] = true;
            stack.push(root);
            while let Some(k) = stack.pop() {
                for l in self.neighbors(k) {
                    if let Some(s) = seen.get_mut(l.agent as usize)
                        && !*s
                    {
                        *s = true;
                        stack.push(l.agent as usize);
                    }
                }
            }
        }
        count
    }

    /// The grounded Laplacian: `L = D − A` with the rows and columns of the agents in
    /// `removed` deleted, the remaining agents in index order (dense, small graphs).
    ///
    /// With one agent removed this is the `L_g` of (5.72); on a connected graph it is
    /// positive definite, and its determinant counts the spanning trees (Theorem 5.1,
    /// see [`Graph::spanning_trees`]). Removing a set `S` gives the leader-follower
    /// matrix of the agents outside `S` with the agents of `S` held at zero. Cost
    /// `O(n² + edges)`.
    ///
    /// # Errors
    /// [`GroundingError::OutOfRange`] for an agent `≥ n`, [`GroundingError::Repeated`]
    /// for an agent listed twice.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// let lg = Graph::ring(4).grounded_laplacian(&[0]).unwrap();
    /// assert_eq!(lg.shape(), (3, 3));
    /// assert_eq!(lg[(0, 0)], 2.0);
    /// assert!((lg.determinant() - 4.0).abs() < 1e-12); // the 4-ring has 4 spanning trees
    /// ```
    pub fn grounded_laplacian(&self, removed: &[usize]) -> Result<DMatrix<f64>, GroundingError> {
        let map = self.kept_indices(removed)?;
        let m = map.iter().flatten().count();
        let mut lg = DMatrix::zeros(m, m);
        for (i, row) in map.iter().enumerate() {
            let Some(r) = *row else { continue };
            for link in self.neighbors(i) {
                let j = link.agent as usize;
                if j == i {
                    continue;
                }
                lg[(r, r)] += link.weight;
                if let Some(Some(c)) = map.get(j) {
                    lg[(r, *c)] -= link.weight;
                }
            }
        }
        Ok(lg)
    }

    /// The Laplacian `L = D − A` as a sparse compressed-column matrix (both triangles),
    /// `O(agents + edges)`: the form for products and factorizations on large graphs.
    ///
    /// Self-loops contribute nothing (as in [`Graph::laplacian_times`]); an edge listed
    /// twice adds its weights.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// let l = Graph::star(4).sparse_laplacian();
    /// assert_eq!(l.compute_nnz(), 4 + 2 * 3);
    /// assert_eq!(l.get(0, 0), Some(&3.0));
    /// ```
    pub fn sparse_laplacian(&self) -> SparseColMat<usize, f64> {
        let map: Vec<Option<usize>> = (0..self.len()).map(Some).collect();
        self.shifted_laplacian(&map, 1.0, 0.0, false)
    }

    /// `None` for the removed agents, the new index otherwise.
    pub(crate) fn kept_indices(
        &self,
        removed: &[usize],
    ) -> Result<Vec<Option<usize>>, GroundingError> {
        let n = self.len();
        let mut keep = vec![true; n];
        for &k in removed {
            match keep.get_mut(k) {
                None => {
                    return Err(GroundingError::OutOfRange {
                        agent: k,
                        agents: n,
                    });
                }
                Some(false) => return Err(GroundingError::Repeated { agent: k }),
                Some(slot) => *slot = false,
            }
        }
        let mut next = 0;
        Ok(keep
            .iter()
            .map(|&kept| {
                kept.then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect())
    }

    /// `scale · L + shift · I` restricted to the kept agents (`map`), as a
    /// compressed-column matrix: the lower triangle only when `lower`, both otherwise.
    /// Rows come out sorted and unique (repeated edges are summed, self-loops dropped).
    pub(crate) fn shifted_laplacian(
        &self,
        map: &[Option<usize>],
        scale: f64,
        shift: f64,
        lower: bool,
    ) -> SparseColMat<usize, f64> {
        let m = map.iter().flatten().count();
        let mut col_ptr = Vec::with_capacity(m + 1);
        let mut row_idx = Vec::with_capacity(m + 2 * self.edge_count());
        let mut values = Vec::with_capacity(row_idx.capacity());
        col_ptr.push(0);
        for (i, col) in map.iter().enumerate() {
            let Some(c) = *col else { continue };
            // Off-diagonal entries in increasing row order; the diagonal goes in at its
            // place among them.
            let mut degree = 0.0;
            let mut diagonal_at = None;
            for link in self.neighbors(i) {
                let j = link.agent as usize;
                if j == i {
                    continue;
                }
                degree += link.weight;
                let Some(Some(r)) = map.get(j) else { continue };
                let r = *r;
                if lower && r < c {
                    continue;
                }
                if r > c && diagonal_at.is_none() {
                    diagonal_at = Some(row_idx.len());
                    row_idx.push(c);
                    values.push(0.0);
                }
                if row_idx.last() == Some(&r) && row_idx.len() > *col_ptr.last().unwrap_or(&0) {
                    if let Some(v) = values.last_mut() {
                        *v -= scale * link.weight;
                    }
                } else {
                    row_idx.push(r);
                    values.push(-scale * link.weight);
                }
            }
            let d = diagonal_at.unwrap_or_else(|| {
                row_idx.push(c);
                values.push(0.0);
                row_idx.len() - 1
            });
            if let Some(v) = values.get_mut(d) {
                *v = scale * degree + shift;
            }
            col_ptr.push(row_idx.len());
        }
        SparseColMat::new(
            SymbolicSparseColMat::new_checked(m, m, col_ptr, None, row_idx),
            values,
        )
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values: integers and sums of a few binary fractions
mod tests {
    use super::*;

    fn dense(m: &SparseColMat<usize, f64>) -> DMatrix<f64> {
        let mut d = DMatrix::zeros(m.nrows(), m.ncols());
        for t in m.triplet_iter() {
            d[(t.row, t.col)] += *t.val;
        }
        d
    }

    fn weighted() -> Graph {
        let base = Graph::erdos_renyi(60, 0.1, 10);
        let edges: Vec<_> = base
            .edges()
            .map(|(i, j, _)| (i, j, 0.5 + f64::from((i * 7 + j * 13) % 10) / 4.0))
            .collect();
        Graph::from_edges(60, &edges)
    }

    #[test]
    fn sparse_laplacian_equals_the_dense_one() {
        let g = weighted();
        assert_eq!(dense(&g.sparse_laplacian()), g.laplacian());
    }

    #[test]
    fn sparse_grounded_lower_triangle_matches_the_dense_grounded_laplacian() {
        let g = weighted();
        let removed = [0, 17, 59];
        let lg = g.grounded_laplacian(&removed).unwrap();
        let map = g.kept_indices(&removed).unwrap();
        let lower = dense(&g.shifted_laplacian(&map, 1.0, 0.0, true));
        assert_eq!(lower, lg.lower_triangle());
        let shifted = dense(&g.shifted_laplacian(&map, -1.0, 2.5, false));
        assert_eq!(shifted, DMatrix::identity(57, 57) * 2.5 - &lg);
    }

    #[test]
    fn repeated_edges_add_and_self_loops_vanish() {
        let g = Graph::from_edges(3, &[(0, 1, 1.0), (1, 0, 2.0), (2, 2, 5.0), (1, 2, 1.0)]);
        let l = dense(&g.sparse_laplacian());
        let expected =
            DMatrix::from_row_slice(3, 3, &[3.0, -3.0, 0.0, -3.0, 4.0, -1.0, 0.0, -1.0, 1.0]);
        assert_eq!(l, expected);
    }

    #[test]
    fn grounding_errors_name_the_agent() {
        let g = Graph::ring(5);
        let e = g.grounded_laplacian(&[5]).unwrap_err();
        assert_eq!(
            e,
            GroundingError::OutOfRange {
                agent: 5,
                agents: 5
            }
        );
        assert!(e.to_string().contains("removed agent = 5"), "{e}");
        assert_eq!(
            g.grounded_laplacian(&[1, 1]),
            Err(GroundingError::Repeated { agent: 1 })
        );
        // Removing two adjacent agents of the ring leaves a path held at both ends.
        let lg = g.grounded_laplacian(&[0, 4]).unwrap();
        assert_eq!(lg.diagonal().as_slice(), &[2.0, 2.0, 2.0]);
        assert_eq!(
            g.grounded_laplacian(&[0, 1, 2, 3, 4]).unwrap().shape(),
            (0, 0)
        );
    }

    #[test]
    fn components_are_counted() {
        assert_eq!(Graph::line(0).component_count(), 0);
        assert_eq!(Graph::ring(9).component_count(), 1);
        assert_eq!(Graph::from_edges(4, &[]).component_count(), 4);
    }
}

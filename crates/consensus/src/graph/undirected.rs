//! The undirected weighted graph, stored as adjacency lists.
//!
//! A law only ever sees its own neighbour slice; the graph is the simulator's, the
//! observer's and the analysis' view of who hears whom. Storage is compressed (one
//! offset array and one neighbour array), so memory and per-step work grow with
//! agents + edges, and every neighbour list is in index order, so every sum over a
//! neighbourhood runs in a fixed order.

use super::idx;

/// One neighbour of an agent: its index and the adjacency weight `a_kj > 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// The neighbour's index.
    pub agent: u32,
    /// The adjacency weight `a_kj`.
    pub weight: f64,
}

/// An undirected weighted graph on agents `0..n`.
///
/// # Examples
/// ```
/// use formation_consensus::graph::Graph;
/// let g = Graph::ring(4);
/// assert_eq!(g.edge_count(), 4);
/// assert!(g.is_connected());
/// assert_eq!(g.neighbors(0).len(), 2);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Graph {
    offsets: Vec<usize>,
    links: Vec<Link>,
}

impl Graph {
    /// Builds a graph from undirected edges `(i, j, a_ij)`; duplicate edges and
    /// self-loops are the caller's to reject (see [`Graph::check_edges`]).
    pub fn from_edges(n: usize, edges: &[(u32, u32, f64)]) -> Self {
        let mut degree = vec![0_usize; n];
        for &(i, j, _) in edges {
            if let Some(d) = degree.get_mut(i as usize) {
                *d += 1;
            }
            if let Some(d) = degree.get_mut(j as usize) {
                *d += 1;
            }
        }
        let mut offsets = Vec::with_capacity(n + 1);
        let mut acc = 0;
        offsets.push(0);
        for d in &degree {
            acc += d;
            offsets.push(acc);
        }
        let mut fill: Vec<usize> = offsets.iter().take(n).copied().collect();
        let mut links = vec![
            Link {
                agent: 0,
                weight: 0.0
            };
            acc
        ];
        let mut put = |from: u32, to: u32, weight: f64| {
            if let Some(slot) = fill.get_mut(from as usize) {
                if let Some(l) = links.get_mut(*slot) {
                    *l = Link { agent: to, weight };
                }
                *slot += 1;
            }
        };
        for &(i, j, w) in edges {
            put(i, j, w);
            put(j, i, w);
        }
        // Neighbours in index order: the iteration order of every sum is fixed.
        let mut g = Self { offsets, links };
        for k in 0..n {
            let (a, b) = (g.offsets[k], g.offsets[k + 1]);
            g.links[a..b].sort_by_key(|l| l.agent);
        }
        g
    }

    /// Checks an explicit edge list: indices in range, no self-loops, no duplicates,
    /// finite positive weights. Returns a description of the first problem.
    ///
    /// # Errors
    /// A sentence naming the offending edge.
    pub fn check_edges(n: usize, edges: &[(u32, u32, f64)]) -> Result<(), String> {
        let mut seen = std::collections::BTreeSet::new();
        for (idx, &(i, j, w)) in edges.iter().enumerate() {
            if i as usize >= n || j as usize >= n {
                return Err(format!("edge {idx} ({i}, {j}) names an agent ≥ {n}"));
            }
            if i == j {
                return Err(format!("edge {idx} ({i}, {j}) is a self-loop"));
            }
            if !(w.is_finite() && w > 0.0) {
                return Err(format!(
                    "edge {idx} ({i}, {j}) has weight {w}, expected a finite weight > 0"
                ));
            }
            if !seen.insert((i.min(j), i.max(j))) {
                return Err(format!("edge {idx} ({i}, {j}) is listed twice"));
            }
        }
        Ok(())
    }

    /// Number of agents.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether the graph has no agents.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.links.len() / 2
    }

    /// The neighbours of agent `k`, in index order (empty for an unknown `k`).
    pub fn neighbors(&self, k: usize) -> &[Link] {
        match (self.offsets.get(k), self.offsets.get(k + 1)) {
            (Some(&a), Some(&b)) => self.links.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// Every undirected edge `(i, j, a_ij)` once, with `i < j`, in index order.
    pub fn edges(&self) -> impl Iterator<Item = (u32, u32, f64)> + '_ {
        (0..self.len()).flat_map(move |i| {
            self.neighbors(i)
                .iter()
                .filter(move |l| l.agent as usize > i)
                .map(move |l| (idx(i), l.agent, l.weight))
        })
    }

    /// The weight `a_ij` of the edge between `i` and `j` (0 if there is none).
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        let row = self.neighbors(i);
        row.binary_search_by_key(&j, |l| l.agent as usize)
            .ok()
            .and_then(|k| row.get(k))
            .map_or(0.0, |l| l.weight)
    }

    /// The degree `dᵢ = Σⱼ aᵢⱼ` of agent `i` (weighted).
    pub fn degree(&self, i: usize) -> f64 {
        self.neighbors(i).iter().map(|l| l.weight).sum()
    }

    /// `y = L x` for the Laplacian `L = D − A`, `(L x)ᵢ = Σⱼ aᵢⱼ (xᵢ − xⱼ)`, in
    /// `O(agents + edges)` (`x` and the result indexed by agent; a shorter `x` is read
    /// as zero past its end).
    pub fn laplacian_times(&self, x: &[f64]) -> Vec<f64> {
        (0..self.len())
            .map(|i| {
                let xi = x.get(i).copied().unwrap_or(0.0);
                self.neighbors(i)
                    .iter()
                    .map(|l| l.weight * (xi - x.get(l.agent as usize).copied().unwrap_or(0.0)))
                    .sum()
            })
            .collect()
    }

    /// The Laplacian `L = D − A` as a dense `n × n` matrix (small graphs; see
    /// [`Graph::laplacian_times`] for large ones).
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// let l = Graph::line(3).laplacian();
    /// assert_eq!(l[(1, 1)], 2.0);
    /// assert_eq!(l[(0, 1)], -1.0);
    /// assert_eq!(l.row_sum().norm(), 0.0);
    /// ```
    pub fn laplacian(&self) -> nalgebra::DMatrix<f64> {
        let n = self.len();
        let mut l = nalgebra::DMatrix::zeros(n, n);
        for i in 0..n {
            for link in self.neighbors(i) {
                l[(i, link.agent as usize)] = -link.weight;
                l[(i, i)] += link.weight;
            }
        }
        l
    }

    /// Whether every agent can reach every other (true for zero or one agent).
    pub fn is_connected(&self) -> bool {
        let n = self.len();
        if n <= 1 {
            return true;
        }
        let mut seen = vec![false; n];
        let mut stack = vec![0_usize];
        seen[0] = true;
        let mut count = 1;
        while let Some(k) = stack.pop() {
            for l in self.neighbors(k) {
                let j = l.agent as usize;
                if let Some(s) = seen.get_mut(j)
                    && !*s
                {
                    *s = true;
                    count += 1;
                    stack.push(j);
                }
            }
        }
        count == n
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values: integers and sums of a few binary fractions
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn shapes_have_the_right_edge_counts() {
        assert_eq!(Graph::line(5).edge_count(), 4);
        assert_eq!(Graph::ring(5).edge_count(), 5);
        assert_eq!(Graph::star(5).edge_count(), 4);
        assert_eq!(Graph::complete(5).edge_count(), 10);
        assert_eq!(Graph::tree(13, 3).edge_count(), 12);
        assert_eq!(Graph::diamond().edge_count(), 12);
        assert_eq!(Graph::cube().edge_count(), 12);
        assert!(
            Graph::cube()
                .neighbors(0)
                .iter()
                .map(|l| l.agent)
                .eq([1, 3, 4])
        );
    }

    #[test]
    fn tree_is_one_plus_three_plus_nine() {
        let g = Graph::tree(13, 3);
        assert_eq!(g.neighbors(0).len(), 3);
        for k in 1..4 {
            assert_eq!(g.neighbors(k).len(), 4);
        }
        for k in 4..13 {
            assert_eq!(g.neighbors(k).len(), 1);
        }
        assert!(g.is_connected());
    }

    #[test]
    fn laplacian_product_matches_the_dense_laplacian() {
        let g = Graph::from_edges(4, &[(0, 1, 2.0), (1, 2, 1.0), (2, 3, 0.5), (0, 3, 1.5)]);
        let x = [1.0, -2.0, 0.5, 3.0];
        let dense = g.laplacian() * nalgebra::DVector::from_column_slice(&x);
        let sparse = g.laplacian_times(&x);
        for (a, b) in dense.iter().zip(&sparse) {
            assert!((a - b).abs() < 1e-12);
        }
        assert_eq!(g.weight(0, 3), 1.5);
        assert_eq!(g.weight(1, 3), 0.0);
        assert_eq!(g.degree(0), 3.5);
    }

    #[test]
    fn disconnected_graph_is_detected() {
        let g = Graph::from_edges(4, &[(0, 1, 1.0), (2, 3, 1.0)]);
        assert!(!g.is_connected());
        assert_eq!(g.edges().count(), 2);
    }

    #[test]
    fn bad_edges_are_named() {
        assert!(Graph::check_edges(3, &[(0, 3, 1.0)]).is_err());
        assert!(Graph::check_edges(3, &[(1, 1, 1.0)]).is_err());
        assert!(Graph::check_edges(3, &[(0, 1, 1.0), (1, 0, 1.0)]).is_err());
        assert!(Graph::check_edges(3, &[(0, 1, -1.0)]).is_err());
        assert!(Graph::check_edges(3, &[(0, 1, 1.0), (1, 2, 2.0)]).is_ok());
    }

    #[test]
    fn random_graph_is_reproducible() {
        let a = Graph::random(20, 0.3, &mut ChaCha8Rng::seed_from_u64(3));
        let b = Graph::random(20, 0.3, &mut ChaCha8Rng::seed_from_u64(3));
        assert_eq!(a, b);
        assert!(a.edge_count() > 0);
    }
}

//! The directed weighted graph: who hears whom when hearing is one-way.

use super::{ArcError, Graph, Link, idx};

/// A directed weighted graph on agents `0..n`.
///
/// An arc `j → i` of weight `a_ij > 0` means agent `i` hears agent `j` (information
/// flows from tail to head), so `i` runs the law over its **in**-neighbours, as in
/// (4.14). The Laplacian is `L = D_in − A`, with `A = [a_ij]` and
/// `D_in = diag(Σⱼ aᵢⱼ)` the weighted in-degrees:
/// ```text
/// (L x)ᵢ = Σⱼ aᵢⱼ (xᵢ − xⱼ),   L 1 = 0
/// ```
/// `1ᵀ L = 0` as well exactly when the graph is balanced (every agent's in-degree
/// equals its out-degree); then the average of a consensus is invariant and
/// `½ xᵀ(L + Lᵀ)x ≥ 0`, which is the case the thesis admits after (4.18): strongly
/// connected and balanced.
///
/// Both adjacency lists are stored (in and out), each in index order.
///
/// # Misprints
/// The graph definitions before (3.1) call `A` a weighted adjacency matrix of a
/// directed graph but set `a_ij = a_ji = 1` for every edge, which describes an
/// unweighted undirected graph. Here `a_ij > 0` is the weight of the arc `j → i` and
/// `a_ij ≠ a_ji` is allowed; [`Graph`] is the undirected case `a_ij = a_ji`.
///
/// # Examples
/// ```
/// use formation_consensus::graph::Digraph;
/// let g = Digraph::cycle(4);
/// assert!(g.is_strongly_connected() && g.is_balanced());
/// assert_eq!(g.in_neighbors(0)[0].agent, 3); // 3 → 0
/// assert_eq!(g.laplacian_times(&[1.0, 0.0, 0.0, 0.0]), [1.0, -1.0, 0.0, 0.0]);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Digraph {
    in_offsets: Vec<usize>,
    in_links: Vec<Link>,
    out_offsets: Vec<usize>,
    out_links: Vec<Link>,
}

/// Compressed adjacency of `n` agents: `rows[k]` lists the `(other end, weight)` of
/// agent k's arcs, sorted by the other end.
fn compress(
    n: usize,
    arcs: impl Iterator<Item = (u32, u32, f64)> + Clone,
) -> (Vec<usize>, Vec<Link>) {
    let mut count = vec![0_usize; n];
    for (row, _, _) in arcs.clone() {
        if let Some(c) = count.get_mut(row as usize) {
            *c += 1;
        }
    }
    let mut offsets = Vec::with_capacity(n + 1);
    offsets.push(0);
    let mut acc = 0;
    for c in &count {
        acc += c;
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
    for (row, other, weight) in arcs {
        if let Some(slot) = fill.get_mut(row as usize) {
            if let Some(l) = links.get_mut(*slot) {
                *l = Link {
                    agent: other,
                    weight,
                };
            }
            *slot += 1;
        }
    }
    for k in 0..n {
        if let Some(row) = links.get_mut(offsets[k]..offsets[k + 1]) {
            row.sort_by_key(|l| l.agent);
        }
    }
    (offsets, links)
}

fn row<'a>(offsets: &[usize], links: &'a [Link], k: usize) -> &'a [Link] {
    match (offsets.get(k), offsets.get(k + 1)) {
        (Some(&a), Some(&b)) => links.get(a..b).unwrap_or(&[]),
        _ => &[],
    }
}

/// # Construction
impl Digraph {
    /// Builds a digraph from arcs `(from, to, weight)`: `to` hears `from` with
    /// `a_{to,from} = weight`. Arcs naming an agent `≥ n` are dropped; repeated arcs
    /// and self-loops are the caller's to reject (see [`Digraph::check_arcs`]).
    pub fn from_arcs(n: usize, arcs: &[(u32, u32, f64)]) -> Self {
        let valid = arcs
            .iter()
            .copied()
            .filter(|&(f, t, _)| (f as usize) < n && (t as usize) < n);
        let (in_offsets, in_links) = compress(n, valid.clone().map(|(f, t, w)| (t, f, w)));
        let (out_offsets, out_links) = compress(n, valid);
        Self {
            in_offsets,
            in_links,
            out_offsets,
            out_links,
        }
    }

    /// Checks an arc list: agents in range, no self-loops, no arc twice, finite
    /// positive weights. `(i, j)` and `(j, i)` are two different arcs.
    ///
    /// # Errors
    /// The first problem found, as an [`ArcError`].
    pub fn check_arcs(n: usize, arcs: &[(u32, u32, f64)]) -> Result<(), ArcError> {
        let mut seen = std::collections::BTreeSet::new();
        for (arc, &(from, to, weight)) in arcs.iter().enumerate() {
            if from as usize >= n || to as usize >= n {
                return Err(ArcError::OutOfRange {
                    arc,
                    from,
                    to,
                    agents: n,
                });
            }
            if from == to {
                return Err(ArcError::SelfLoop { arc, agent: from });
            }
            if !(weight.is_finite() && weight > 0.0) {
                return Err(ArcError::BadWeight { arc, weight });
            }
            if !seen.insert((from, to)) {
                return Err(ArcError::Repeated { arc, from, to });
            }
        }
        Ok(())
    }

    /// The undirected graph read as a digraph: each edge becomes two arcs of its
    /// weight (balanced, and strongly connected iff `g` is connected).
    pub fn from_graph(g: &Graph) -> Self {
        let arcs: Vec<_> = g
            .edges()
            .flat_map(|(i, j, w)| [(i, j, w), (j, i, w)])
            .collect();
        Self::from_arcs(g.len(), &arcs)
    }

    /// The directed cycle `0 → 1 → … → n−1 → 0` (balanced, strongly connected; for
    /// `n ≤ 1` no arcs). Its Laplacian is circulant, with eigenvalues
    /// `1 − e^{−2πik/n}`.
    pub fn cycle(n: usize) -> Self {
        let arcs: Vec<_> = if n > 1 {
            (0..n).map(|k| (idx(k), idx((k + 1) % n), 1.0)).collect()
        } else {
            Vec::new()
        };
        Self::from_arcs(n, &arcs)
    }

    /// The directed path `0 → 1 → … → n−1`: agent 0 is heard by all (through the
    /// chain) and hears nobody; a spanning tree rooted at 0, neither balanced nor
    /// strongly connected.
    pub fn path(n: usize) -> Self {
        let arcs: Vec<_> = (1..n).map(|k| (idx(k - 1), idx(k), 1.0)).collect();
        Self::from_arcs(n, &arcs)
    }
}

/// # Queries
impl Digraph {
    /// Number of agents.
    pub fn len(&self) -> usize {
        self.in_offsets.len().saturating_sub(1)
    }

    /// Whether the graph has no agents.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of arcs.
    pub fn arc_count(&self) -> usize {
        self.in_links.len()
    }

    /// The agents `i` hears (tails of the arcs into `i`), with `a_ij`, in index order.
    pub fn in_neighbors(&self, i: usize) -> &[Link] {
        row(&self.in_offsets, &self.in_links, i)
    }

    /// The agents that hear `j` (heads of the arcs out of `j`), with `a_ij`, in index
    /// order.
    pub fn out_neighbors(&self, j: usize) -> &[Link] {
        row(&self.out_offsets, &self.out_links, j)
    }

    /// Every arc `(from, to, weight)`, ordered by head then tail.
    pub fn arcs(&self) -> impl Iterator<Item = (u32, u32, f64)> + '_ {
        (0..self.len()).flat_map(move |i| {
            self.in_neighbors(i)
                .iter()
                .map(move |l| (l.agent, idx(i), l.weight))
        })
    }

    /// `a_ij`: the weight with which `i` hears `j` (0 if it does not).
    pub fn weight(&self, i: usize, j: usize) -> f64 {
        let r = self.in_neighbors(i);
        r.binary_search_by_key(&j, |l| l.agent as usize)
            .ok()
            .and_then(|k| r.get(k))
            .map_or(0.0, |l| l.weight)
    }

    /// The weighted in-degree `Σⱼ aᵢⱼ` (what `i` hears).
    pub fn in_degree(&self, i: usize) -> f64 {
        self.in_neighbors(i).iter().map(|l| l.weight).sum()
    }

    /// The weighted out-degree `Σₖ aₖⱼ` (how much `j` is heard).
    pub fn out_degree(&self, j: usize) -> f64 {
        self.out_neighbors(j).iter().map(|l| l.weight).sum()
    }

    /// `y = L x` for `L = D_in − A`: `(L x)ᵢ = Σⱼ aᵢⱼ (xᵢ − xⱼ)`, `O(agents + arcs)`
    /// (a shorter `x` is read as zero past its end).
    pub fn laplacian_times(&self, x: &[f64]) -> Vec<f64> {
        (0..self.len())
            .map(|i| {
                let xi = x.get(i).copied().unwrap_or(0.0);
                self.in_neighbors(i)
                    .iter()
                    .map(|l| l.weight * (xi - x.get(l.agent as usize).copied().unwrap_or(0.0)))
                    .sum()
            })
            .collect()
    }

    /// The Laplacian `L = D_in − A` as a dense `n × n` matrix (rows sum to zero;
    /// columns too iff the graph is balanced).
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Digraph;
    /// let l = Digraph::path(3).laplacian();
    /// assert_eq!(l.row(0).sum(), 0.0);
    /// assert_eq!((l[(1, 0)], l[(1, 1)], l[(0, 1)]), (-1.0, 1.0, 0.0));
    /// ```
    pub fn laplacian(&self) -> nalgebra::DMatrix<f64> {
        let n = self.len();
        let mut l = nalgebra::DMatrix::zeros(n, n);
        for i in 0..n {
            for link in self.in_neighbors(i) {
                let j = link.agent as usize;
                if j != i {
                    l[(i, j)] -= link.weight;
                    l[(i, i)] += link.weight;
                }
            }
        }
        l
    }

    /// Whether every agent's in-degree equals its out-degree, up to the rounding of
    /// the two sums (`|d_in − d_out| ≤ k ε (d_in + d_out)` with `k` the number of
    /// arcs at the agent). Then `1ᵀ L = 0`. `O(agents + arcs)`.
    pub fn is_balanced(&self) -> bool {
        (0..self.len()).all(|k| {
            let (din, dout) = (self.in_degree(k), self.out_degree(k));
            #[allow(clippy::cast_precision_loss)]
            let terms = (self.in_neighbors(k).len() + self.out_neighbors(k).len()) as f64;
            (din - dout).abs() <= terms * f64::EPSILON * (din + dout)
        })
    }

    /// Whether every agent can reach every other along arcs (true for zero or one
    /// agent): one forward and one backward sweep from agent 0, `O(agents + arcs)`.
    pub fn is_strongly_connected(&self) -> bool {
        self.len() <= 1
            || (self.reached_from(0, true).iter().all(|&s| s)
                && self.reached_from(0, false).iter().all(|&s| s))
    }

    /// Whether the graph has a spanning tree, i.e. an agent heard (through chains of
    /// arcs) by every other: the condition for the linear consensus `ẋ = −L x` to
    /// reach agreement, and for 0 to be a simple eigenvalue of `L`. `O(agents + arcs)`.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Digraph;
    /// assert!(Digraph::path(5).has_spanning_tree());
    /// // Two leaves that hear nobody and a centre that hears both: no root.
    /// assert!(!Digraph::from_arcs(3, &[(1, 0, 1.0), (2, 0, 1.0)]).has_spanning_tree());
    /// ```
    pub fn has_spanning_tree(&self) -> bool {
        let n = self.len();
        if n <= 1 {
            return true;
        }
        // The agent that finishes last in a depth-first search over out-arcs lies in a
        // source component of the condensation; a root exists iff it reaches all.
        let mut finished = vec![false; n];
        let mut started = vec![false; n];
        let mut last = 0;
        let mut stack: Vec<(usize, usize)> = Vec::new();
        for root in 0..n {
            if started[root] {
                continue;
            }
            started[root] = true;
            stack.push((root, 0));
            while let Some(&mut (k, ref mut next)) = stack.last_mut() {
                let out = self.out_neighbors(k);
                if let Some(l) = out.get(*next) {
                    *next += 1;
                    let j = l.agent as usize;
                    if !started[j] {
                        started[j] = true;
                        stack.push((j, 0));
                    }
                } else {
                    finished[k] = true;
                    last = k;
                    stack.pop();
                }
            }
        }
        debug_assert!(finished.iter().all(|&f| f));
        self.reached_from(last, true).iter().all(|&s| s)
    }

    /// Agents reachable from `root` along out-arcs (`forward`) or in-arcs.
    fn reached_from(&self, root: usize, forward: bool) -> Vec<bool> {
        let n = self.len();
        let mut seen = vec![false; n];
        let mut stack = vec![root];
        if let Some(s) = seen.get_mut(root) {
            *s = true;
        }
        while let Some(k) = stack.pop() {
            let next = if forward {
                self.out_neighbors(k)
            } else {
                self.in_neighbors(k)
            };
            for l in next {
                if let Some(s) = seen.get_mut(l.agent as usize)
                    && !*s
                {
                    *s = true;
                    stack.push(l.agent as usize);
                }
            }
        }
        seen
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values: integers and sums of a few binary fractions
mod tests {
    use super::*;

    fn column_sums(g: &Digraph) -> Vec<f64> {
        let l = g.laplacian();
        l.column_iter().map(|c| c.sum()).collect()
    }

    #[test]
    fn directed_cycle_is_balanced_and_strongly_connected() {
        let g = Digraph::cycle(5);
        assert_eq!(g.arc_count(), 5);
        assert!(g.is_balanced() && g.is_strongly_connected() && g.has_spanning_tree());
        assert!(column_sums(&g).iter().all(|&s| s == 0.0));
        assert!(g.laplacian().row_sum().iter().all(|&s| s == 0.0));
        assert_eq!((g.in_degree(0), g.out_degree(0)), (1.0, 1.0));
        assert_eq!((g.weight(1, 0), g.weight(0, 1)), (1.0, 0.0));
    }

    #[test]
    fn directed_path_has_a_root_but_is_neither_balanced_nor_strong() {
        let g = Digraph::path(4);
        assert!(g.has_spanning_tree());
        assert!(!g.is_strongly_connected());
        assert!(!g.is_balanced());
        assert_ne!(column_sums(&g), vec![0.0; 4]);
        // Reversed: 3 is the root.
        let rev: Vec<_> = g.arcs().map(|(f, t, w)| (t, f, w)).collect();
        let r = Digraph::from_arcs(4, &rev);
        assert!(r.has_spanning_tree() && !r.is_strongly_connected());
        assert_eq!(r.in_neighbors(3).len(), 0);
    }

    #[test]
    fn rootless_and_disconnected_digraphs_have_no_spanning_tree() {
        // Two sources feeding one sink.
        assert!(!Digraph::from_arcs(3, &[(1, 0, 1.0), (2, 0, 1.0)]).has_spanning_tree());
        // Two separate cycles.
        let g = Digraph::from_arcs(4, &[(0, 1, 1.0), (1, 0, 1.0), (2, 3, 1.0), (3, 2, 1.0)]);
        assert!(!g.has_spanning_tree() && !g.is_strongly_connected() && g.is_balanced());
        // A source feeding a cycle: rooted, not strong.
        let g = Digraph::from_arcs(4, &[(3, 0, 1.0), (0, 1, 1.0), (1, 2, 1.0), (2, 0, 1.0)]);
        assert!(g.has_spanning_tree() && !g.is_strongly_connected());
    }

    #[test]
    fn weighted_balance_needs_equal_in_and_out_weight() {
        // Two cycles through agent 0 with weights 2 and 0.5: balanced.
        let arcs = [
            (0, 1, 2.0),
            (1, 2, 2.0),
            (2, 0, 2.0),
            (0, 3, 0.5),
            (3, 0, 0.5),
        ];
        let g = Digraph::from_arcs(4, &arcs);
        assert!(g.is_balanced() && g.is_strongly_connected());
        assert!(column_sums(&g).iter().all(|s| s.abs() < 1e-15));
        let mut skew = arcs;
        skew[4].2 = 0.6;
        assert!(!Digraph::from_arcs(4, &skew).is_balanced());
    }

    #[test]
    fn undirected_graph_as_digraph_keeps_its_laplacian() {
        let g = Graph::from_edges(4, &[(0, 1, 2.0), (1, 2, 1.0), (2, 3, 0.5), (0, 3, 1.5)]);
        let d = Digraph::from_graph(&g);
        assert_eq!(d.laplacian(), g.laplacian());
        assert!(d.is_balanced() && d.is_strongly_connected());
        let x = [1.0, -2.0, 0.5, 3.0];
        assert_eq!(d.laplacian_times(&x), g.laplacian_times(&x));
        assert!(
            !Digraph::from_graph(&Graph::from_edges(3, &[(0, 1, 1.0)])).is_strongly_connected()
        );
    }

    #[test]
    fn bad_arcs_are_named() {
        let e = Digraph::check_arcs(3, &[(0, 3, 1.0)]).unwrap_err();
        assert_eq!(
            e,
            ArcError::OutOfRange {
                arc: 0,
                from: 0,
                to: 3,
                agents: 3
            }
        );
        assert!(e.to_string().contains("agents = 3"), "{e}");
        assert!(matches!(
            Digraph::check_arcs(3, &[(1, 1, 1.0)]),
            Err(ArcError::SelfLoop { agent: 1, .. })
        ));
        assert!(matches!(
            Digraph::check_arcs(3, &[(0, 1, 1.0), (0, 1, 2.0)]),
            Err(ArcError::Repeated { arc: 1, .. })
        ));
        let e = Digraph::check_arcs(3, &[(0, 1, f64::NAN)]).unwrap_err();
        assert!(e.to_string().contains("weight = NaN"), "{e}");
        assert!(Digraph::check_arcs(3, &[(0, 1, 1.0), (1, 0, 1.0)]).is_ok());
    }
}

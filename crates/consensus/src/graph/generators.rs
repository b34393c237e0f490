//! Graph generators: the thesis's networks, the lattices and hypercubes whose spectra
//! have closed forms, and two seeded random families.
//!
//! Every generator builds its edge list and hands it to [`Graph::from_edges`], so
//! neighbour lists come out in index order whatever order the edges were produced in.
//! The random ones draw from the caller's generator in a documented order: the same
//! seed gives the same graph on every platform.

use rand::RngExt;

use super::{Graph, idx};

/// # Generators
impl Graph {
    /// The path `0 – 1 – … – n−1`.
    pub fn line(n: usize) -> Self {
        let edges: Vec<_> = (1..n).map(|k| (idx(k - 1), idx(k), 1.0)).collect();
        Self::from_edges(n, &edges)
    }

    /// The cycle `0 – 1 – … – n−1 – 0` (a line for `n ≤ 2`).
    pub fn ring(n: usize) -> Self {
        let mut edges: Vec<_> = (1..n).map(|k| (idx(k - 1), idx(k), 1.0)).collect();
        if n > 2 {
            edges.push((idx(n - 1), 0, 1.0));
        }
        Self::from_edges(n, &edges)
    }

    /// The star with centre `0`.
    pub fn star(n: usize) -> Self {
        let edges: Vec<_> = (1..n).map(|k| (0, idx(k), 1.0)).collect();
        Self::from_edges(n, &edges)
    }

    /// The complete graph.
    pub fn complete(n: usize) -> Self {
        let mut edges = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                edges.push((idx(i), idx(j), 1.0));
            }
        }
        Self::from_edges(n, &edges)
    }

    /// The rooted tree filled breadth-first: node `k ≥ 1` hangs from `(k − 1) / b`.
    /// With `n = 13, b = 3` this is 1 + 3 + 9 (Fig. 3.10a).
    pub fn tree(n: usize, branching: usize) -> Self {
        let b = branching.max(1);
        let edges: Vec<_> = (1..n).map(|k| (idx((k - 1) / b), idx(k), 1.0)).collect();
        Self::from_edges(n, &edges)
    }

    /// The diamond (octahedron) graph on 6 agents: the square `0–1–2–3` and two apexes
    /// `4`, `5` each joined to the four corners of the square (12 edges).
    pub fn diamond() -> Self {
        let mut edges = vec![(0, 1, 1.0), (1, 2, 1.0), (2, 3, 1.0), (3, 0, 1.0)];
        for apex in [4, 5] {
            for c in 0..4 {
                edges.push((c, apex, 1.0));
            }
        }
        Self::from_edges(6, &edges)
    }

    /// The cube graph on 8 agents: the bottom square `0–1–2–3`, the top square
    /// `4–5–6–7`, and the verticals `k – k+4` (12 edges).
    pub fn cube() -> Self {
        let mut edges = Vec::new();
        for k in 0..4_u32 {
            edges.push((k, (k + 1) % 4, 1.0));
            edges.push((4 + k, 4 + (k + 1) % 4, 1.0));
            edges.push((k, k + 4, 1.0));
        }
        Self::from_edges(8, &edges)
    }

    /// An Erdős–Rényi graph `G(n, p)`: each pair joined with probability `p`, drawn
    /// from `rng` in the fixed order `(0,1), (0,2), …, (n−2, n−1)`.
    pub fn random<R: rand::Rng + ?Sized>(n: usize, p: f64, rng: &mut R) -> Self {
        let mut edges = Vec::new();
        for i in 0..n {
            for j in i + 1..n {
                if rng.random::<f64>() < p {
                    edges.push((idx(i), idx(j), 1.0));
                }
            }
        }
        Self::from_edges(n, &edges)
    }

    /// The `rows × cols` grid (2-D lattice): agent `r·cols + c` is joined to its right
    /// `(r, c+1)` and lower `(r+1, c)` neighbours, unit weights.
    ///
    /// Its Laplacian is the Kronecker sum of two path Laplacians, so its eigenvalues
    /// are `(2 − 2cos(πi/rows)) + (2 − 2cos(πj/cols))`, `0 ≤ i < rows`, `0 ≤ j < cols`.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// let g = Graph::grid(3, 4);
    /// assert_eq!(g.len(), 12);
    /// assert_eq!(g.edge_count(), 3 * 3 + 2 * 4);
    /// ```
    pub fn grid(rows: usize, cols: usize) -> Self {
        let mut edges = Vec::with_capacity(2 * rows * cols);
        for r in 0..rows {
            for c in 0..cols {
                let k = r * cols + c;
                if c + 1 < cols {
                    edges.push((idx(k), idx(k + 1), 1.0));
                }
                if r + 1 < rows {
                    edges.push((idx(k), idx(k + cols), 1.0));
                }
            }
        }
        Self::from_edges(rows * cols, &edges)
    }

    /// The `d`-dimensional hypercube `Q_d` on `2^d` agents: `i` and `j` are joined when
    /// their binary labels differ in exactly one bit, unit weights.
    ///
    /// Its Laplacian eigenvalues are `2k` with multiplicity `C(d, k)`, `k = 0..=d`.
    /// `Q_3` is [`Graph::cube`] with another labelling.
    ///
    /// # Panics
    /// If `2^d` agents do not fit in `u32` indices (`d ≥ 32`).
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// let q = Graph::hypercube(4);
    /// assert_eq!((q.len(), q.edge_count()), (16, 32));
    /// ```
    pub fn hypercube(d: u32) -> Self {
        assert!(d < 32, "the hypercube Q_{d} has more than u32::MAX agents");
        let n = 1_usize << d;
        let mut edges = Vec::with_capacity(n * d as usize / 2);
        for i in 0..n {
            for b in 0..d {
                let j = i ^ (1 << b);
                if j > i {
                    edges.push((idx(i), idx(j), 1.0));
                }
            }
        }
        Self::from_edges(n, &edges)
    }

    /// An Erdős–Rényi graph `G(n, p)` from a seed: [`Graph::random`] on a ChaCha8
    /// stream seeded with `seed`.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// assert_eq!(Graph::erdos_renyi(30, 0.2, 7), Graph::erdos_renyi(30, 0.2, 7));
    /// ```
    pub fn erdos_renyi(n: usize, p: f64, seed: u64) -> Self {
        use rand::SeedableRng;
        Self::random(n, p, &mut rand_chacha::ChaCha8Rng::seed_from_u64(seed))
    }

    /// A random geometric graph in the unit square: `n` points uniform in `[0, 1)²`,
    /// joined (unit weight) when their Euclidean distance is at most `radius`.
    ///
    /// The points are drawn from `rng` in agent order, `x` then `y` for each (the
    /// same stream as [`Graph::random_geometric_points`]). A cell list makes the cost
    /// `O(n + edges)` in expectation rather than `O(n²)`. The mean degree is close to
    /// `(n − 1) π r²` (less near the border). A NaN or negative radius gives no edges.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// use rand::SeedableRng;
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    /// let g = Graph::random_geometric_square(500, 0.1, &mut rng);
    /// let mean_degree = 2.0 * g.edge_count() as f64 / 500.0;
    /// assert!((10.0..17.0).contains(&mean_degree));
    /// ```
    pub fn random_geometric_square<R: rand::Rng + ?Sized>(
        n: usize,
        radius: f64,
        rng: &mut R,
    ) -> Self {
        let points = Self::random_geometric_points::<2, R>(n, rng);
        Self::geometric(&points, radius)
    }

    /// A random geometric graph in the unit cube: `n` points uniform in `[0, 1)³`,
    /// joined when their distance is at most `radius`; as
    /// [`Graph::random_geometric_square`], with mean degree close to
    /// `(n − 1) 4π r³ / 3`.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// use rand::SeedableRng;
    /// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    /// let g = Graph::random_geometric_cube(400, 0.2, &mut rng);
    /// assert!(g.edge_count() > 0);
    /// ```
    pub fn random_geometric_cube<R: rand::Rng + ?Sized>(
        n: usize,
        radius: f64,
        rng: &mut R,
    ) -> Self {
        let points = Self::random_geometric_points::<3, R>(n, rng);
        Self::geometric(&points, radius)
    }

    /// The `n` points of a random geometric graph in `[0, 1)^D`, drawn from `rng` in
    /// agent order, coordinate by coordinate: the points behind
    /// [`Graph::random_geometric_square`] (`D = 2`) and
    /// [`Graph::random_geometric_cube`] (`D = 3`) for the same stream.
    pub fn random_geometric_points<const D: usize, R: rand::Rng + ?Sized>(
        n: usize,
        rng: &mut R,
    ) -> Vec<[f64; D]> {
        (0..n)
            .map(|_| core::array::from_fn(|_| rng.random::<f64>()))
            .collect()
    }

    /// The geometric graph of given points: `i` and `j` joined (unit weight) when
    /// `‖pᵢ − pⱼ‖ ≤ radius`. Points are expected in `[0, 1]^D` (the cell list is laid
    /// over the unit box; points outside it are clamped into the border cells, which
    /// stays correct but slower). Cost `O(n + edges)` for points spread over the box.
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::graph::Graph;
    /// let g = Graph::geometric(&[[0.0, 0.0], [0.3, 0.0], [0.3, 0.5]], 0.4);
    /// assert_eq!(g.edges().collect::<Vec<_>>(), [(0, 1, 1.0)]);
    /// ```
    pub fn geometric<const D: usize>(points: &[[f64; D]], radius: f64) -> Self {
        let n = points.len();
        if n == 0 || D == 0 || radius.is_nan() || radius < 0.0 {
            return Self::from_edges(n, &[]);
        }
        // Cells of side ≥ radius, so every neighbour lies in the 3^D block around a
        // point's cell; at most about n cells in all.
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let per_side = {
            let by_radius = if radius > 0.0 {
                (1.0 / radius).floor()
            } else {
                f64::INFINITY
            };
            let by_count = (n as f64).powf(1.0 / D as f64).ceil();
            by_radius.min(by_count).max(1.0) as usize
        };
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::cast_precision_loss
        )]
        let cell_of = |p: &[f64; D]| -> [usize; D] {
            core::array::from_fn(|a| {
                let c = (p[a] * per_side as f64).floor();
                if c.is_nan() || c < 0.0 {
                    0
                } else {
                    (c as usize).min(per_side - 1)
                }
            })
        };
        let flat = |c: &[usize; D]| c.iter().fold(0, |acc, &x| acc * per_side + x);
        let cells = per_side.pow(u32::try_from(D).unwrap_or(u32::MAX));
        // Counting sort of the points by cell: `order[start[c]..start[c + 1]]` are the
        // points of cell c, in index order.
        let mut start = vec![0_usize; cells + 1];
        let home: Vec<[usize; D]> = points.iter().map(cell_of).collect();
        for c in &home {
            start[flat(c) + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0_usize; n];
        for (k, c) in home.iter().enumerate() {
            let f = &mut fill[flat(c)];
            order[*f] = k;
            *f += 1;
        }
        let r2 = radius * radius;
        let mut edges = Vec::new();
        let blocks = 3_usize.pow(u32::try_from(D).unwrap_or(u32::MAX));
        for (i, (p, c)) in points.iter().zip(&home).enumerate() {
            for b in 0..blocks {
                // The b-th cell of the 3^D block around c (offsets −1, 0, +1).
                let mut cell = [0_usize; D];
                let mut rest = b;
                let mut inside = true;
                for a in 0..D {
                    let off = rest % 3;
                    rest /= 3;
                    match (c[a] + off).checked_sub(1) {
                        Some(x) if x < per_side => cell[a] = x,
                        _ => inside = false,
                    }
                }
                if !inside {
                    continue;
                }
                let f = flat(&cell);
                for &j in &order[start[f]..start[f + 1]] {
                    if j > i {
                        let q = &points[j];
                        let d2: f64 = p.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum();
                        if d2 <= r2 {
                            edges.push((idx(i), idx(j), 1.0));
                        }
                    }
                }
            }
        }
        Self::from_edges(n, &edges)
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // unit weights and exact distances
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn grid_and_hypercube_have_their_degrees() {
        let g = Graph::grid(3, 5);
        assert_eq!((g.len(), g.edge_count()), (15, 2 * 5 + 3 * 4));
        assert!(g.neighbors(7).iter().map(|l| l.agent).eq([2, 6, 8, 12]));
        assert_eq!(g.neighbors(0).len(), 2);
        let q = Graph::hypercube(5);
        assert_eq!((q.len(), q.edge_count()), (32, 80));
        assert!((0..32).all(|k| q.neighbors(k).len() == 5));
        assert!(
            q.neighbors(0b10110)
                .iter()
                .all(|l| (l.agent ^ 0b10110).is_power_of_two())
        );
        assert_eq!(Graph::hypercube(0).len(), 1);
    }

    #[test]
    fn random_draws_pairs_in_the_documented_order() {
        // Pinned output of a fixed seed: a change of draw order changes the graph.
        let g = Graph::random(6, 0.5, &mut ChaCha8Rng::seed_from_u64(42));
        let edges: Vec<_> = g.edges().map(|(i, j, _)| (i, j)).collect();
        assert_eq!(edges, PINNED_RANDOM);
        assert_eq!(Graph::erdos_renyi(6, 0.5, 42), g);
    }

    const PINNED_RANDOM: [(u32, u32); 5] = [(0, 3), (0, 5), (1, 2), (1, 3), (2, 3)];

    /// Every pair within the radius, by brute force.
    fn brute_force<const D: usize>(points: &[[f64; D]], radius: f64) -> Vec<(u32, u32, f64)> {
        let mut edges = Vec::new();
        for i in 0..points.len() {
            for j in i + 1..points.len() {
                let d2: f64 = (0..D).map(|a| (points[i][a] - points[j][a]).powi(2)).sum();
                if d2 <= radius * radius {
                    edges.push((idx(i), idx(j), 1.0));
                }
            }
        }
        edges
    }

    #[test]
    fn random_geometric_graphs_join_exactly_the_pairs_within_the_radius() {
        for (n, r) in [(300, 0.08), (50, 0.5), (200, 0.0), (40, 2.0)] {
            let p2 = Graph::random_geometric_points::<2, _>(n, &mut ChaCha8Rng::seed_from_u64(5));
            let g = Graph::random_geometric_square(n, r, &mut ChaCha8Rng::seed_from_u64(5));
            assert_eq!(
                g.edges().collect::<Vec<_>>(),
                brute_force(&p2, r),
                "square n={n} r={r}"
            );
            let p3 = Graph::random_geometric_points::<3, _>(n, &mut ChaCha8Rng::seed_from_u64(6));
            let g = Graph::random_geometric_cube(n, r, &mut ChaCha8Rng::seed_from_u64(6));
            assert_eq!(
                g.edges().collect::<Vec<_>>(),
                brute_force(&p3, r),
                "cube n={n} r={r}"
            );
        }
        assert_eq!(Graph::geometric(&[[0.5, 0.5]; 3], f64::NAN).edge_count(), 0);
        assert_eq!(Graph::geometric(&[[0.5, 0.5]; 3], -1.0).edge_count(), 0);
        assert_eq!(Graph::geometric(&[[0.5, 0.5]; 3], 0.0).edge_count(), 3);
        assert_eq!(Graph::geometric::<2>(&[], 0.1).len(), 0);
        // Points outside the unit box are clamped into border cells, still exact.
        let outside = [[-0.5, 0.2], [-0.45, 0.2], [1.7, 0.9], [1.75, 0.95]];
        assert_eq!(
            Graph::geometric(&outside, 0.1).edges().collect::<Vec<_>>(),
            brute_force(&outside, 0.1)
        );
    }

    #[test]
    #[allow(clippy::cast_precision_loss)]
    fn random_geometric_mean_degree_is_close_to_n_pi_r_squared() {
        let (n, r) = (4000, 0.03);
        let g = Graph::random_geometric_square(n, r, &mut ChaCha8Rng::seed_from_u64(9));
        let mean = 2.0 * g.edge_count() as f64 / n as f64;
        let bulk = (n - 1) as f64 * core::f64::consts::PI * r * r;
        // The border loses about 8r/(3π)·… of the bulk: a few per cent here.
        assert!(mean < bulk && mean > 0.9 * bulk, "{mean} vs {bulk}");
    }
}

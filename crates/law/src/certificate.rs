//! Network certificates: a law's Lyapunov function and disagreement, evaluated by an
//! observer with the global view (never by a law).
//!
//! A certificate is written once per law as running sums over the agents and their
//! edges, so one evaluation costs `O(agents + edges)`: the observer calls
//! [`Certificate::accumulate`] for every agent in index order with its neighbours in
//! index order, then [`Certificate::figures`] once. The sums run in that fixed order, so
//! the value is deterministic to the bit.

/// The network figures a certificate reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Figures<T> {
    /// The value of the law's Lyapunov function.
    pub lyapunov: T,
    /// The law's disagreement measure (its potential, each edge counted twice).
    pub disagreement: T,
}

/// A law's Lyapunov function and disagreement over a network, as running sums.
///
/// # Examples
/// The Laplacian potential `V = ½ Σᵢ Σⱼ aᵢⱼ (xᵢ − xⱼ)²` of scalar consensus:
/// ```
/// use formation_law::{Certificate, Figures};
///
/// struct Potential;
/// impl Certificate<f64> for Potential {
///     type Agent = f64;
///     type Sums = f64;
///     fn accumulate<'a, I>(&self, sums: &mut f64, x: &'a f64, neighbours: I)
///     where
///         I: Iterator<Item = (f64, &'a f64)> + Clone,
///     {
///         for (a, xj) in neighbours {
///             *sums += a * (x - xj) * (x - xj);
///         }
///     }
///     fn figures(&self, sums: &f64) -> Figures<f64> {
///         Figures { lyapunov: 0.5 * sums, disagreement: *sums }
///     }
/// }
///
/// // two agents, one edge
/// let (x, mut sums) = ([0.0, 2.0], 0.0);
/// Potential.accumulate(&mut sums, &x[0], [(1.0, &x[1])].into_iter());
/// Potential.accumulate(&mut sums, &x[1], [(1.0, &x[0])].into_iter());
/// assert_eq!(Potential.figures(&sums).lyapunov, 4.0);
/// ```
pub trait Certificate<T> {
    /// What the observer knows of one agent: its state, its estimates and its true
    /// parameters (an inertia the law only estimates, for example).
    type Agent;
    /// The running sums, starting from `Default`.
    type Sums: Copy + Default;

    /// Adds agent `own`'s terms, given its neighbours `(a_kj, agent j)` in index order.
    fn accumulate<'a, I>(&self, sums: &mut Self::Sums, own: &'a Self::Agent, neighbours: I)
    where
        I: Iterator<Item = (T, &'a Self::Agent)> + Clone,
        Self::Agent: 'a;

    /// The figures of the whole network from the sums over every agent.
    fn figures(&self, sums: &Self::Sums) -> Figures<T>;
}

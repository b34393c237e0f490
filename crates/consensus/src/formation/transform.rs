//! The transformation `U` (5.71) to the centre of mass and the grounded-Laplacian
//! coordinates, its inverse (5.75), and the reduced fast system (5.89).

use nalgebra::DMatrix;

use crate::graph::Graph;

/// `U = [𝟙ᵀM/ΣMᵢ ; L_g1]` (5.71) for scalar masses `M = diag(Mᵢ)`, with
/// `L_g1 = [L_g  a₁]` the first `n − 1` rows of the Laplacian (5.72), and its inverse
/// (5.75) `U⁻¹ = [𝟙  L_g1⁺]`, `L_g1⁺ = M⁻¹L_g1ᵀ(L_g1M⁻¹L_g1ᵀ)⁻¹` (each block acts on
/// every coordinate alike, the `⊗ I₃` of the thesis).
///
/// `L_g1` has rank `n − 1` on a connected graph (Theorem 5.1: `det L_g` counts the
/// spanning trees), and `𝟙ᵀM` is not in its row space, so `U` is invertible.
#[derive(Clone, Debug, PartialEq)]
pub struct BalancedTransform {
    /// `U` (`n × n`).
    pub u: DMatrix<f64>,
    /// `U⁻¹` by (5.75).
    pub u_inv: DMatrix<f64>,
    /// `L_g1⁺` (`n × (n − 1)`).
    pub pseudo_inverse: DMatrix<f64>,
    masses: Vec<f64>,
    laplacian: DMatrix<f64>,
}

impl BalancedTransform {
    /// The transformation of a connected graph with masses `Mᵢ > 0`; `None` if the sizes
    /// differ, a mass is not positive, or `L_g1 M⁻¹ L_g1ᵀ` is singular (a disconnected
    /// graph).
    ///
    /// # Examples
    /// ```
    /// use formation_consensus::formation::transform::BalancedTransform;
    /// use formation_consensus::graph::Graph;
    /// let t = BalancedTransform::new(&Graph::diamond(), &[1.0, 2.0, 1.0, 3.0, 1.0, 2.0]).unwrap();
    /// let identity = &t.u * &t.u_inv;
    /// assert!((identity - nalgebra::DMatrix::<f64>::identity(6, 6)).norm() < 1e-12);
    /// ```
    pub fn new(graph: &Graph, masses: &[f64]) -> Option<Self> {
        let n = graph.len();
        if n < 2 || masses.len() != n || masses.iter().any(|m| !(m.is_finite() && *m > 0.0)) {
            return None;
        }
        let l = graph.laplacian();
        let total: f64 = masses.iter().sum();
        let lg1 = l.rows(0, n - 1).into_owned();
        let m_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n,
            masses.iter().map(|m| 1.0 / m),
        ));
        let gram = &lg1 * &m_inv * lg1.transpose();
        let pseudo_inverse = &m_inv * lg1.transpose() * gram.try_inverse()?;
        let mut u = DMatrix::zeros(n, n);
        for (j, m) in masses.iter().enumerate() {
            u[(0, j)] = m / total;
        }
        u.rows_mut(1, n - 1).copy_from(&lg1);
        let mut u_inv = DMatrix::zeros(n, n);
        u_inv.column_mut(0).fill(1.0);
        u_inv.columns_mut(1, n - 1).copy_from(&pseudo_inverse);
        Some(Self {
            u,
            u_inv,
            pseudo_inverse,
            masses: masses.to_vec(),
            laplacian: l,
        })
    }

    /// `M⁺ = (L_g1⁺)ᵀ M L_g1⁺` (5.85).
    pub fn reduced_mass(&self) -> DMatrix<f64> {
        let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(self.masses.clone()));
        self.pseudo_inverse.transpose() * m * &self.pseudo_inverse
    }

    /// `L⁺ = (L_g1⁺)ᵀ L L_g1⁺` (5.85).
    pub fn reduced_laplacian(&self) -> DMatrix<f64> {
        self.pseudo_inverse.transpose() * &self.laplacian * &self.pseudo_inverse
    }

    /// The boundary-layer matrix (5.89) on the fast time `τ = t/ε`, per coordinate:
    ///
    /// ```text
    /// ζ' = ⎡ 0                 I               ⎤ ζ
    ///      ⎣ −(M⁺)⁻¹ k₂ L⁺     −(M⁺)⁻¹ k₁ L⁺   ⎦
    /// ```
    pub fn boundary_layer(&self, k1: f64, k2: f64) -> Option<DMatrix<f64>> {
        let n = self.masses.len() - 1;
        let m_inv = self.reduced_mass().try_inverse()?;
        let l = self.reduced_laplacian();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv * &l * k2));
        a.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * &l * k1));
        Some(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn masses(n: u32) -> Vec<f64> {
        (0..n).map(|k| 1.0 + 0.37 * f64::from(k)).collect()
    }

    #[test]
    fn the_inverse_5_75_inverts_u_on_the_diamond_and_the_cube() {
        for g in [Graph::diamond(), Graph::cube(), Graph::line(5)] {
            let n = g.len();
            let t = BalancedTransform::new(&g, &masses(u32::try_from(n).unwrap())).unwrap();
            let eye = DMatrix::<f64>::identity(n, n);
            assert!((&t.u * &t.u_inv - &eye).norm() < 1e-10);
            assert!((&t.u_inv * &t.u - &eye).norm() < 1e-10);
        }
    }

    #[test]
    fn the_centre_of_mass_decouples_from_the_shape_5_80_5_81() {
        let g = Graph::cube();
        let m = masses(8);
        let t = BalancedTransform::new(&g, &m).unwrap();
        let mm = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(m.clone()));
        let inertia = t.u_inv.transpose() * &mm * &t.u_inv;
        let total: f64 = m.iter().sum();
        assert!((inertia[(0, 0)] - total).abs() < 1e-10);
        for j in 1..8 {
            assert!(inertia[(0, j)].abs() < 1e-10 && inertia[(j, 0)].abs() < 1e-10);
        }
        let stiffness = t.u_inv.transpose() * g.laplacian() * &t.u_inv;
        for j in 0..8 {
            assert!(stiffness[(0, j)].abs() < 1e-10 && stiffness[(j, 0)].abs() < 1e-10);
        }
    }

    #[test]
    fn the_boundary_layer_5_89_is_hurwitz() {
        for g in [Graph::diamond(), Graph::cube()] {
            let t = BalancedTransform::new(&g, &masses(u32::try_from(g.len()).unwrap())).unwrap();
            let a = t.boundary_layer(1.0, 1.0).unwrap();
            let worst = a
                .complex_eigenvalues()
                .iter()
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(worst < 0.0, "{worst}");
        }
    }

    #[test]
    fn a_disconnected_graph_or_a_bad_mass_has_no_transformation() {
        let g = Graph::from_edges(4, &[(0, 1, 1.0), (2, 3, 1.0)]);
        assert!(BalancedTransform::new(&g, &[1.0; 4]).is_none());
        assert!(BalancedTransform::new(&Graph::line(3), &[1.0, 0.0, 1.0]).is_none());
    }
}

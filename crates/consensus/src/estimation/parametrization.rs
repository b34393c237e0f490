//! The linear parametrization of the field: `y = ψ(θ)ᵀΞ + const`, so that
//! `ẏ = ΦᵀΞ` with `Φ = ψ̇` (4.4)–(4.6), and the way back from an estimate of `Ξ` to the
//! source position and the Hessian.
//!
//! Expanding (4.1),
//! ```text
//! F(θ) = Σₗ Hₗₗ θₗ² + Σ_{l<k} 2Hₗₖ θₗθₖ − 2 Σₗ (Hθ*)ₗ θₗ + (θ*ᵀHθ* + c₁)
//!      = ψ(θ)ᵀ Ξ + const
//! Ξ    = [H₁₁, …, H₁ₘ, H₂₂, …, Hₘₘ, −2(Hθ*)₁, …, −2(Hθ*)ₘ]ᵀ ∈ ℝ^{m(m+3)/2}      (4.5)
//! ψ(θ) = [θ₁², …, 2θ₁θₘ, θ₂², …, θₘ², θ₁, …, θₘ]ᵀ                             (4.6)
//! ```
//! (the upper triangle of `H` row by row, off-diagonal monomials doubled), so that
//! `ẏ = ψ̇ᵀΞ = ΦᵀΞ` with the regressor `Φ = ψ̇` of (4.6). The agents never
//! differentiate: the filters ([`FilterState`](super::FilterState), [`DiscreteFilter`](super::DiscreteFilter)) give `z = s/(s+a) y` and
//! `φ = s/(s+a) ψ` with `z = φᵀΞ` (4.7), (4.10).
//!
//! | parametrization | `m = N` | parameters `P` | equations |
//! |---|---|---|---|
//! | [`Full<2>`], [`Full<3>`] | 2, 3 | 5, 9 | (4.5)–(4.6), the example (4.10) for `N = 2` |
//! | [`Diagonal<2>`], [`Diagonal<3>`] | 2, 3 | 4, 6 | (4.8): `H` diagonal |
//! | [`Isotropic<N>`] | any | `N` | (4.78)–(4.79): `H = I`, parameters `θ*` |
//!
//! For `N = 2` the full parametrization is the example (4.10): with
//! `f = a(x − x*)² + b(y − y*)² + 2c(x − x*)(y − y*)`,
//! `η = [a, c, b, −2ax* − 2cy*, −2by* − 2cx*]` and `ψ = [x², 2xy, y², x, y]`.

use core::fmt;

use formation_law::Real;
use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};

use super::error::to_f64;
use super::field::{FieldError, QuadraticField};

/// The source a parameter vector describes: its position `θ*` \[m\] and the field's
/// matrix `H` \[u/m²\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Source<T: Real, const N: usize> {
    /// `θ*` \[m\].
    pub position: SVector<T, N>,
    /// `H` \[u/m²\] (symmetric).
    pub hessian: SMatrix<T, N, N>,
}

/// Why a parameter vector could not be turned back into a source
/// ([`Parametrization::recover`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum RecoverError {
    /// A parameter is NaN or infinite.
    NotFinite {
        /// The parameter's index in `η`.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The estimated `H` is singular: its eigenvalue of smallest magnitude is at most
    /// `√ε` times the largest (or `H = 0`), so `θ* = −½H⁻¹ξ` is not determined.
    SingularHessian {
        /// The smallest eigenvalue magnitude of the estimated `H`.
        smallest: f64,
        /// The largest eigenvalue magnitude of the estimated `H`.
        largest: f64,
    },
    /// The symmetric eigendecomposition of the estimated `H` did not converge.
    NotConverged,
}

impl fmt::Display for RecoverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { index, value } => {
                write!(f, "parameter η[{index}] = {value}, expected a finite value")
            }
            Self::SingularHessian { smallest, largest } => write!(
                f,
                "the estimated Hessian is singular: eigenvalue magnitudes from {smallest} to {largest}"
            ),
            Self::NotConverged => {
                write!(
                    f,
                    "the eigendecomposition of the estimated Hessian did not converge"
                )
            }
        }
    }
}

impl core::error::Error for RecoverError {}

/// A linear parametrization of what an agent at `θ ∈ ℝᴺ` measures: the static
/// regressor `ψ(θ) ∈ ℝᴾ` and the measured signal `g(θ, y)` with
/// `g(θ, y) = ψ(θ)ᵀη + const` for the true parameters `η`.
///
/// The filters ([`FilterState`](super::FilterState)) turn `ψ` and `g` into the regression
/// `z = φᵀη` (4.10) that every estimator reads.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::{Full, Parametrization, QuadraticField};
/// use nalgebra::{Matrix2, Vector2};
/// let field = QuadraticField::try_new(Matrix2::new(2.0, 0.5, 0.5, 1.0), Vector2::new(1.0, -1.0), 3.0)?;
/// let eta = Full::<2>.parameters(&field)?;
/// // y − ψ(θ)ᵀη is the same constant everywhere
/// let c = |p: Vector2<f64>| field.value(&p) - Full::<2>.regressor(&p).dot(&eta);
/// assert!((c(Vector2::new(0.3, 0.2)) - c(Vector2::new(-4.0, 7.0))).abs() < 1e-12);
/// // and the parameters give back the source
/// let source = Full::<2>.recover(&eta)?;
/// assert!((source.position - Vector2::new(1.0, -1.0)).norm() < 1e-14);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Misprints
/// * (4.7) filters `Dᵢ²`; with the adopted model `yᵢ = F(θᵢ)` (see
///   [`QuadraticField`]) it filters `yᵢ`.
pub trait Parametrization<T: Real, const N: usize, const P: usize>: Copy {
    /// `ψ(θ)`: the static regressor at the position `θ` \[m\].
    fn regressor(&self, position: &SVector<T, N>) -> SVector<T, P>;

    /// `g(θ, y)`: the signal the agent filters, from its position and the field value
    /// `y` it measures (`y` itself, or `y − ‖θ‖²` for [`Isotropic`]).
    fn measurement(&self, position: &SVector<T, N>, value: T) -> T;

    /// The true parameters `η` of a field.
    ///
    /// # Errors
    /// [`FieldError::NotDiagonal`] or [`FieldError::NotIdentity`] if the field's `H`
    /// does not have the structure the parametrization assumes.
    fn parameters(&self, field: &QuadraticField<T, N>) -> Result<SVector<T, P>, FieldError>;

    /// The source position and `H` that the parameters `η` describe:
    /// `θ* = −½ H⁻¹ ξ` with `ξ` the last `N` parameters.
    ///
    /// # Errors
    /// [`RecoverError::NotFinite`] for a non-finite parameter,
    /// [`RecoverError::SingularHessian`] if the estimated `H` is singular.
    fn recover(&self, parameters: &SVector<T, P>) -> Result<Source<T, N>, RecoverError>;
}

/// Any symmetric `H`: the parametrization (4.5)–(4.6) with `P = N(N + 3)/2`
/// parameters (`N = 2`: `P = 5`, the example (4.10); `N = 3`: `P = 9`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Full<const N: usize>;

/// A diagonal `H`: the parametrization (4.8) with `P = 2N` parameters
/// `[H₁₁, …, Hₘₘ, −2H₁₁θ₁*, …, −2Hₘₘθₘ*]`.
///
/// Remark 4.1 suggests diagonalizing `H` "by choosing appropriate coordinates": that
/// needs the eigenvectors of the unknown `H`, so the diagonal form is only for fields
/// known to be axis-aligned. [`Full`] covers any symmetric `H`.
///
/// # Misprints
/// * (4.8) lists the diagonal regressor as `d/dt(θᵢ,₁θᵢ,₁), …, d/dt(θᵢ,ₙθᵢ,ₘ)`: it is
///   `d/dt θᵢ,ₖ²` for `k = 1 … m`, matching its `Ξ`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Diagonal<const N: usize>;

/// The isotropic field `f = ‖θ − θ*‖² + c₁` of (4.78), `H = I` known: the parameters are
/// the source position itself, `η = θ*`, the regressor is `ψ(θ) = −2θ` and the measured
/// signal `y − ‖θ‖²` (4.79).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Isotropic<const N: usize>;

fn check_finite<T: Real, const P: usize>(eta: &SVector<T, P>) -> Result<(), RecoverError> {
    match eta.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &v)) => Err(RecoverError::NotFinite {
            index,
            value: to_f64(v),
        }),
        None => Ok(()),
    }
}

/// The eigenvalues and eigenvectors of a symmetric matrix of the concrete sizes used
/// here (`None` if the iteration did not converge).
macro_rules! eigen {
    ($h:expr) => {
        nalgebra::SymmetricEigen::try_new($h, T::eps(), 256)
            .map(|e| (e.eigenvalues, e.eigenvectors))
    };
}

/// `θ* = −½ H⁻¹ ξ` through the symmetric eigendecomposition `(λ, V)` of `H`, refused
/// when `H` is singular to `√ε` relative.
fn source_from<T: Real, const N: usize>(
    hessian: SMatrix<T, N, N>,
    xi: SVector<T, N>,
    eigen: Option<(SVector<T, N>, SMatrix<T, N, N>)>,
) -> Result<Source<T, N>, RecoverError> {
    let (values, vectors) = eigen.ok_or(RecoverError::NotConverged)?;
    let magnitudes = values.map(nalgebra::ComplexField::abs);
    let (smallest, largest) = (magnitudes.min(), magnitudes.max());
    if largest <= T::zero() || smallest <= T::eps().sqrt() * largest {
        return Err(RecoverError::SingularHessian {
            smallest: to_f64(smallest),
            largest: to_f64(largest),
        });
    }
    let mut position = SVector::<T, N>::from_element(T::zero());
    for (v, &l) in vectors.column_iter().zip(values.iter()) {
        position += v * (v.dot(&xi) / l);
    }
    Ok(Source {
        position: position * T::lit(-0.5),
        hessian,
    })
}

/// `H[row][col]` must vanish for the diagonal parametrization.
fn check_diagonal<T: Real, const N: usize>(h: &SMatrix<T, N, N>) -> Result<(), FieldError> {
    for (col, column) in h.column_iter().enumerate() {
        for (row, &v) in column.iter().enumerate() {
            if row != col && v != T::zero() {
                return Err(FieldError::NotDiagonal {
                    row,
                    col,
                    value: to_f64(v),
                });
            }
        }
    }
    Ok(())
}

impl<T: Real> Parametrization<T, 2, 5> for Full<2> {
    /// `[x², 2xy, y², x, y]`.
    #[inline]
    fn regressor(&self, p: &Vector2<T>) -> SVector<T, 5> {
        let (x, y) = (p.x, p.y);
        SVector::<T, 5>::new(x * x, (x + x) * y, y * y, x, y)
    }

    #[inline]
    fn measurement(&self, _position: &Vector2<T>, value: T) -> T {
        value
    }

    fn parameters(&self, field: &QuadraticField<T, 2>) -> Result<SVector<T, 5>, FieldError> {
        let h = field.hessian();
        let xi = h * field.source() * T::lit(-2.0);
        Ok(SVector::<T, 5>::new(h.m11, h.m12, h.m22, xi.x, xi.y))
    }

    fn recover(&self, eta: &SVector<T, 5>) -> Result<Source<T, 2>, RecoverError> {
        check_finite(eta)?;
        let [[h11, h12, h22, x1, x2]] = eta.data.0;
        let h = Matrix2::new(h11, h12, h12, h22);
        source_from(h, Vector2::new(x1, x2), eigen!(h))
    }
}

impl<T: Real> Parametrization<T, 3, 9> for Full<3> {
    /// `[x², 2xy, 2xz, y², 2yz, z², x, y, z]`.
    #[inline]
    fn regressor(&self, p: &Vector3<T>) -> SVector<T, 9> {
        let (x, y, z) = (p.x, p.y, p.z);
        let (x2, y2) = (x + x, y + y);
        SVector::<T, 9>::from([x * x, x2 * y, x2 * z, y * y, y2 * z, z * z, x, y, z])
    }

    #[inline]
    fn measurement(&self, _position: &Vector3<T>, value: T) -> T {
        value
    }

    fn parameters(&self, field: &QuadraticField<T, 3>) -> Result<SVector<T, 9>, FieldError> {
        let h = field.hessian();
        let xi = h * field.source() * T::lit(-2.0);
        Ok(SVector::<T, 9>::from([
            h.m11, h.m12, h.m13, h.m22, h.m23, h.m33, xi.x, xi.y, xi.z,
        ]))
    }

    fn recover(&self, eta: &SVector<T, 9>) -> Result<Source<T, 3>, RecoverError> {
        check_finite(eta)?;
        let [[h11, h12, h13, h22, h23, h33, x1, x2, x3]] = eta.data.0;
        let h = Matrix3::new(h11, h12, h13, h12, h22, h23, h13, h23, h33);
        source_from(h, Vector3::new(x1, x2, x3), eigen!(h))
    }
}

impl<T: Real> Parametrization<T, 2, 4> for Diagonal<2> {
    /// `[x², y², x, y]`.
    #[inline]
    fn regressor(&self, p: &Vector2<T>) -> SVector<T, 4> {
        SVector::<T, 4>::new(p.x * p.x, p.y * p.y, p.x, p.y)
    }

    #[inline]
    fn measurement(&self, _position: &Vector2<T>, value: T) -> T {
        value
    }

    fn parameters(&self, field: &QuadraticField<T, 2>) -> Result<SVector<T, 4>, FieldError> {
        let h = field.hessian();
        check_diagonal(h)?;
        let xi = h * field.source() * T::lit(-2.0);
        Ok(SVector::<T, 4>::new(h.m11, h.m22, xi.x, xi.y))
    }

    fn recover(&self, eta: &SVector<T, 4>) -> Result<Source<T, 2>, RecoverError> {
        check_finite(eta)?;
        let [[h11, h22, x1, x2]] = eta.data.0;
        let h = Matrix2::from_diagonal(&Vector2::new(h11, h22));
        source_from(h, Vector2::new(x1, x2), eigen!(h))
    }
}

impl<T: Real> Parametrization<T, 3, 6> for Diagonal<3> {
    /// `[x², y², z², x, y, z]`.
    #[inline]
    fn regressor(&self, p: &Vector3<T>) -> SVector<T, 6> {
        SVector::<T, 6>::new(p.x * p.x, p.y * p.y, p.z * p.z, p.x, p.y, p.z)
    }

    #[inline]
    fn measurement(&self, _position: &Vector3<T>, value: T) -> T {
        value
    }

    fn parameters(&self, field: &QuadraticField<T, 3>) -> Result<SVector<T, 6>, FieldError> {
        let h = field.hessian();
        check_diagonal(h)?;
        let xi = h * field.source() * T::lit(-2.0);
        Ok(SVector::<T, 6>::new(h.m11, h.m22, h.m33, xi.x, xi.y, xi.z))
    }

    fn recover(&self, eta: &SVector<T, 6>) -> Result<Source<T, 3>, RecoverError> {
        check_finite(eta)?;
        let [[h11, h22, h33, x1, x2, x3]] = eta.data.0;
        let h = Matrix3::from_diagonal(&Vector3::new(h11, h22, h33));
        source_from(h, Vector3::new(x1, x2, x3), eigen!(h))
    }
}

impl<T: Real, const N: usize> Parametrization<T, N, N> for Isotropic<N> {
    /// `−2θ`.
    #[inline]
    fn regressor(&self, position: &SVector<T, N>) -> SVector<T, N> {
        position * T::lit(-2.0)
    }

    /// `y − ‖θ‖²`.
    #[inline]
    fn measurement(&self, position: &SVector<T, N>, value: T) -> T {
        value - position.norm_squared()
    }

    fn parameters(&self, field: &QuadraticField<T, N>) -> Result<SVector<T, N>, FieldError> {
        for (col, column) in field.hessian().column_iter().enumerate() {
            for (row, &v) in column.iter().enumerate() {
                let want = if row == col { T::one() } else { T::zero() };
                if v != want {
                    return Err(FieldError::NotIdentity {
                        row,
                        col,
                        value: to_f64(v),
                    });
                }
            }
        }
        Ok(*field.source())
    }

    fn recover(&self, eta: &SVector<T, N>) -> Result<Source<T, N>, RecoverError> {
        check_finite(eta)?;
        Ok(Source {
            position: *eta,
            hessian: SMatrix::identity(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `y − ψ(θ)ᵀη` is the same at every position (the constant the filter removes).
    fn residual_is_constant<Q, const N: usize, const P: usize>(
        q: Q,
        field: &QuadraticField<f64, N>,
        points: &[SVector<f64, N>],
    ) where
        Q: Parametrization<f64, N, P>,
    {
        let eta = q.parameters(field).unwrap();
        let r: Vec<f64> = points
            .iter()
            .map(|p| q.measurement(p, field.value(p)) - q.regressor(p).dot(&eta))
            .collect();
        for w in r.windows(2) {
            assert!((w[0] - w[1]).abs() < 1e-11, "{r:?}");
        }
    }

    #[test]
    fn every_parametrization_is_linear_in_its_parameters() {
        let f2 = QuadraticField::try_new(
            Matrix2::new(2.0, 0.5, 0.5, 1.0),
            Vector2::new(1.0, -1.0),
            3.0,
        )
        .unwrap();
        let pts2 = [
            Vector2::new(0.0, 0.0),
            Vector2::new(3.0, -2.0),
            Vector2::new(-1.5, 4.0),
        ];
        residual_is_constant(Full::<2>, &f2, &pts2);
        let h3 = Matrix3::new(2.0, 0.3, -0.1, 0.3, 1.0, 0.2, -0.1, 0.2, 0.5);
        let f3 = QuadraticField::try_new(h3, Vector3::new(1.0, 2.0, -1.0), 0.7).unwrap();
        let pts3 = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(3.0, -2.0, 1.0),
            Vector3::new(-1.5, 4.0, 2.5),
        ];
        residual_is_constant(Full::<3>, &f3, &pts3);
        let d2 = QuadraticField::try_new(
            Matrix2::new(2.0, 0.0, 0.0, -1.0),
            Vector2::new(1.0, -1.0),
            0.0,
        )
        .unwrap();
        residual_is_constant(Diagonal::<2>, &d2, &pts2);
        let d3 = QuadraticField::try_new(
            Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)),
            Vector3::new(1.0, -1.0, 0.5),
            -2.0,
        )
        .unwrap();
        residual_is_constant(Diagonal::<3>, &d3, &pts3);
        let i3 = QuadraticField::try_new(Matrix3::identity(), Vector3::new(1.0, -1.0, 0.5), 4.0)
            .unwrap();
        residual_is_constant(Isotropic::<3>, &i3, &pts3);
    }

    #[test]
    fn planar_parameters_are_those_of_the_example() {
        // (4.10): η = [a, c, b, −2ax* − 2cy*, −2by* − 2cx*].
        let (a, b, c, xs, ys) = (2.0, 1.0, 0.5, 1.0, -1.0);
        let f =
            QuadraticField::try_new(Matrix2::new(a, c, c, b), Vector2::new(xs, ys), 0.0).unwrap();
        let eta = Full::<2>.parameters(&f).unwrap();
        let want = SVector::<f64, 5>::new(
            a,
            c,
            b,
            -2.0 * a * xs - 2.0 * c * ys,
            -2.0 * b * ys - 2.0 * c * xs,
        );
        assert!((eta - want).norm() < 1e-15);
    }

    macro_rules! recovery {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                let h = Matrix3::<$t>::new(2.0, 0.3, -0.1, 0.3, -1.0, 0.2, -0.1, 0.2, 0.5);
                let s = Vector3::<$t>::new(1.0, 2.0, -1.0);
                let f = QuadraticField::try_new(h, s, 0.7).unwrap();
                let src = Full::<3>
                    .recover(&Full::<3>.parameters(&f).unwrap())
                    .unwrap();
                assert!((src.position - s).norm() < $tol);
                assert!((src.hessian - h).norm() < $tol);
                let src = Diagonal::<2>
                    .recover(&SVector::<$t, 4>::new(2.0, 4.0, -4.0, 8.0))
                    .unwrap();
                assert!((src.position - Vector2::new(1.0, -1.0)).norm() < $tol);
            }
        };
    }
    recovery!(parameters_recover_a_saddle_source_f64, f64, 1e-13);
    recovery!(parameters_recover_a_saddle_source_f32, f32, 1e-5);

    #[test]
    fn a_singular_estimated_hessian_is_refused_with_its_eigenvalues() {
        // H = [[1, 1], [1, 1]]: eigenvalues 0 and 2.
        let e = Full::<2>
            .recover(&SVector::<f64, 5>::new(1.0, 1.0, 1.0, 0.0, 0.0))
            .unwrap_err();
        match e {
            RecoverError::SingularHessian { smallest, largest } => {
                assert!(smallest < 1e-15 && (largest - 2.0).abs() < 1e-14, "{e}");
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("singular"), "{e}");
        let e = Full::<2>.recover(&SVector::<f64, 5>::zeros()).unwrap_err();
        assert!(matches!(e, RecoverError::SingularHessian { .. }));
        let e = Full::<2>
            .recover(&SVector::<f64, 5>::new(1.0, 0.0, f64::NAN, 0.0, 0.0))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameter η[2] = NaN, expected a finite value"
        );
    }

    #[test]
    fn structured_parametrizations_refuse_fields_they_cannot_describe() {
        let f = QuadraticField::try_new(Matrix2::new(1.0, 0.5, 0.5, 1.0), Vector2::zeros(), 0.0)
            .unwrap();
        assert_eq!(
            Diagonal::<2>.parameters(&f).unwrap_err(),
            FieldError::NotDiagonal {
                row: 1,
                col: 0,
                value: 0.5
            }
        );
        assert!(matches!(
            Isotropic::<2>.parameters(&f).unwrap_err(),
            FieldError::NotIdentity { row: 1, col: 0, .. }
        ));
    }
}

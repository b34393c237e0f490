//! Scalar fields the agents measure: quadratics with any Hessian, Gaussian plumes,
//! sums of them, and fields a user supplies.
//!
//! [`Field`] is the one trait every field implements: the value at a point. It is
//! object safe (`&dyn Field<f64, 2>` works), asks nothing but `&self`, and takes the
//! point by reference, so a Python callable, a sampled grid with interpolation or a
//! recorded map can implement it as well as a closure ([`FromFn`]).
//!
//! # NaN policy
//! Constructors validate their parameters ([`FieldError`]). A field a user supplies
//! may return a non-finite value (outside its grid, a failed callback): the seeking
//! laws treat such a reading as a dropout (documented on each law), and [`sample`]
//! turns it into [`FieldError::NonFiniteValue`] for code that wants an error.

use core::fmt;

use formation_law::Real;
use nalgebra::{SMatrix, SVector};

use crate::ParameterError;
use crate::error::{all_finite, finite, positive, to_f64};

/// A scalar field on `ℝᴺ`.
///
/// # Examples
/// A field from a closure, and a sum with a quadratic:
/// ```
/// use formation_extremum::field::{Field, FromFn, Quadratic, Sum};
/// use nalgebra::Vector2;
/// let ridge = FromFn(|p: &Vector2<f64>| -p.y.abs());
/// let bowl = Quadratic::isotropic(0.0, Vector2::zeros(), -2.0).unwrap();
/// let f = Sum(ridge, bowl);
/// assert_eq!(f.value(&Vector2::new(1.0, -2.0)), -2.0 - 5.0);
/// ```
pub trait Field<T, const N: usize> {
    /// The value at `point`.
    fn value(&self, point: &SVector<T, N>) -> T;
}

impl<T, const N: usize, F: Field<T, N> + ?Sized> Field<T, N> for &F {
    #[inline]
    fn value(&self, point: &SVector<T, N>) -> T {
        (**self).value(point)
    }
}

/// A field or its parameters refused.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FieldError {
    /// A scalar parameter.
    Parameter(ParameterError),
    /// The Hessian is not symmetric: entry `(row, column)` differs from its transpose.
    NotSymmetric {
        /// The row.
        row: usize,
        /// The column.
        column: usize,
    },
    /// The covariance of a plume is not symmetric positive definite.
    NotPositiveDefinite,
    /// The field returned a non-finite value at the point asked ([`sample`]).
    NonFiniteValue {
        /// The value.
        value: f64,
    },
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Parameter(e) => e.fmt(f),
            Self::NotSymmetric { row, column } => write!(
                f,
                "hessian[{row}][{column}] differs from hessian[{column}][{row}], expected a symmetric matrix"
            ),
            Self::NotPositiveDefinite => {
                write!(f, "covariance is not symmetric positive definite")
            }
            Self::NonFiniteValue { value } => {
                write!(f, "field value = {value}, expected a finite value")
            }
        }
    }
}

impl core::error::Error for FieldError {}

impl From<ParameterError> for FieldError {
    fn from(e: ParameterError) -> Self {
        Self::Parameter(e)
    }
}

/// The value of `field` at `point`, or [`FieldError::NonFiniteValue`].
///
/// # Errors
/// [`FieldError::NonFiniteValue`] if the field returned NaN or `±∞`.
pub fn sample<T: Real, const N: usize, F: Field<T, N> + ?Sized>(
    field: &F,
    point: &SVector<T, N>,
) -> Result<T, FieldError> {
    let v = field.value(point);
    if v.is_finite() {
        Ok(v)
    } else {
        Err(FieldError::NonFiniteValue { value: to_f64(v) })
    }
}

/// The quadratic `f(p) = f* + ½ (p − p*)ᵀ H (p − p*)` with any symmetric Hessian `H`.
///
/// Negative definite `H`: a maximum at `p*` (a source to climb to); positive definite:
/// a minimum; indefinite: a saddle. The thesis writes the quadratic of (4.113) as
/// `f* + (θ − θ*)ᵀH(θ − θ*)` and then expands it with the factor ½ (4.114): the
/// Hessian here is the true Hessian, so `H` of that print is half of it.
///
/// # Examples
/// The field of the simulations of Section 4.5, `z = 1 − (x − 1)² − 1.2 (y − 1)²`:
/// ```
/// use formation_extremum::field::{Field, Quadratic};
/// use nalgebra::Vector2;
/// let z = Quadratic::<f64, 2>::thesis_example();
/// assert_eq!(z.value(&Vector2::new(1.0, 1.0)), 1.0);
/// assert!((z.value(&Vector2::new(0.0, 0.0)) - (1.0 - 1.0 - 1.2)).abs() < 1e-15);
/// assert_eq!(z.gradient(&Vector2::new(1.0, 1.0)), Vector2::zeros());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadratic<T, const N: usize> {
    peak: T,
    centre: SVector<T, N>,
    hessian: SMatrix<T, N, N>,
}

impl<T: Real, const N: usize> Quadratic<T, N> {
    /// `f* + ½ (p − p*)ᵀ H (p − p*)` with `f* = value` at `p* = centre`.
    ///
    /// # Errors
    /// [`FieldError::Parameter`] for a non-finite value, centre or Hessian entry;
    /// [`FieldError::NotSymmetric`] if `H` differs from `Hᵀ` by more than rounding
    /// (`8 ε ‖H‖max`).
    pub fn try_new(
        value: T,
        centre: SVector<T, N>,
        hessian: SMatrix<T, N, N>,
    ) -> Result<Self, FieldError> {
        let peak = finite("value", value)?;
        all_finite("centre", &centre)?;
        all_finite("hessian", &hessian)?;
        let tol = hessian.amax() * T::eps() * T::lit(8.0);
        for (row, r) in hessian.row_iter().enumerate() {
            for (column, h) in r.iter().enumerate() {
                let t = hessian.get((column, row)).copied().unwrap_or(*h);
                if (*h - t).abs() > tol {
                    return Err(FieldError::NotSymmetric { row, column });
                }
            }
        }
        Ok(Self {
            peak,
            centre,
            hessian: (hessian + hessian.transpose()) * T::lit(0.5),
        })
    }

    /// `f* + (κ/2) ‖p − p*‖²`: the isotropic quadratic with curvature `κ` (negative for
    /// a maximum). The thesis's measured cost (4.119) `f^ext − α‖p − r^ext‖²` is
    /// `κ = −2α`.
    ///
    /// # Errors
    /// As [`Quadratic::try_new`].
    pub fn isotropic(value: T, centre: SVector<T, N>, curvature: T) -> Result<Self, FieldError> {
        let k = finite("curvature", curvature)?;
        Self::try_new(value, centre, SMatrix::identity() * k)
    }

    /// The field of the simulations of Section 4.5: `z = 1 − (x − 1)² − 1.2 (y − 1)²`,
    /// maximum `1` at `(1, 1)`, Hessian `diag(−2, −2.4)`. For `N ≠ 2` the pattern
    /// continues with curvature `−2` on the further coordinates (the 3-D runs of
    /// Fig. 4.14–4.15 use `z = 1 − (x−1)² − 1.2 (y−1)² − (z−1)²`).
    pub fn thesis_example() -> Self {
        let mut hessian = SMatrix::<T, N, N>::identity() * T::lit(-2.0);
        if let Some(h) = hessian.get_mut((1, 1)) {
            *h = T::lit(-2.4);
        }
        Self {
            peak: T::one(),
            centre: SVector::repeat(T::one()),
            hessian,
        }
    }

    /// `f*`, the value at the centre.
    pub fn peak(&self) -> T {
        self.peak
    }

    /// `p*`, the critical point.
    pub fn centre(&self) -> &SVector<T, N> {
        &self.centre
    }

    /// `H`, the Hessian.
    pub fn hessian(&self) -> &SMatrix<T, N, N> {
        &self.hessian
    }

    /// `∇f(p) = H (p − p*)`.
    #[inline]
    pub fn gradient(&self, point: &SVector<T, N>) -> SVector<T, N> {
        self.hessian * (point - self.centre)
    }
}

impl<T: Real, const N: usize> Field<T, N> for Quadratic<T, N> {
    #[inline]
    fn value(&self, point: &SVector<T, N>) -> T {
        let d = point - self.centre;
        self.peak + d.dot(&(self.hessian * d)) * T::lit(0.5)
    }
}

/// The Gaussian plume `f(p) = A exp(−½ (p − c)ᵀ Σ⁻¹ (p − c))`: amplitude `A`, centre
/// `c`, covariance `Σ` \[m²\].
///
/// # Examples
/// ```
/// use formation_extremum::field::{Field, Gaussian};
/// use nalgebra::Vector2;
/// let g = Gaussian::isotropic(2.0_f64, Vector2::zeros(), 0.5).unwrap();
/// assert_eq!(g.value(&Vector2::zeros()), 2.0);
/// assert!((g.value(&Vector2::new(0.5, 0.0)) - 2.0 * (-0.5_f64).exp()).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaussian<T, const N: usize> {
    amplitude: T,
    centre: SVector<T, N>,
    precision: SMatrix<T, N, N>,
}

impl<T: Real, const N: usize> Gaussian<T, N> {
    /// The plume with amplitude `A` (negative for a sink), centre `c` and covariance
    /// `Σ` (symmetric positive definite).
    ///
    /// # Errors
    /// [`FieldError::Parameter`] for a non-finite amplitude, centre or covariance entry;
    /// [`FieldError::NotPositiveDefinite`] unless `Σ` is symmetric positive definite.
    pub fn try_new(
        amplitude: T,
        centre: SVector<T, N>,
        covariance: SMatrix<T, N, N>,
    ) -> Result<Self, FieldError> {
        let amplitude = finite("amplitude", amplitude)?;
        all_finite("centre", &centre)?;
        all_finite("covariance", &covariance)?;
        let tol = covariance.amax() * T::eps() * T::lit(8.0);
        if (covariance - covariance.transpose()).amax() > tol {
            return Err(FieldError::NotPositiveDefinite);
        }
        let precision = nalgebra::Cholesky::new(covariance)
            .map(|c| c.inverse())
            .ok_or(FieldError::NotPositiveDefinite)?;
        if !precision.iter().all(nalgebra::ComplexField::is_finite) {
            return Err(FieldError::NotPositiveDefinite);
        }
        Ok(Self {
            amplitude,
            centre,
            precision,
        })
    }

    /// The plume with covariance `σ² I`, width `σ > 0` \[m\].
    ///
    /// # Errors
    /// As [`Gaussian::try_new`]; [`ParameterError::NotPositive`] (`width`) for `σ`.
    pub fn isotropic(amplitude: T, centre: SVector<T, N>, width: T) -> Result<Self, FieldError> {
        let s = positive("width", width)?;
        Self::try_new(amplitude, centre, SMatrix::identity() * (s * s))
    }

    /// The amplitude `A`.
    pub fn amplitude(&self) -> T {
        self.amplitude
    }

    /// The centre `c`.
    pub fn centre(&self) -> &SVector<T, N> {
        &self.centre
    }

    /// `Σ⁻¹`, the precision matrix.
    pub fn precision(&self) -> &SMatrix<T, N, N> {
        &self.precision
    }

    /// `∇f(p) = −f(p) Σ⁻¹ (p − c)`.
    #[inline]
    pub fn gradient(&self, point: &SVector<T, N>) -> SVector<T, N> {
        self.precision * (point - self.centre) * -self.value(point)
    }
}

impl<T: Real, const N: usize> Field<T, N> for Gaussian<T, N> {
    #[inline]
    fn value(&self, point: &SVector<T, N>) -> T {
        let d = point - self.centre;
        self.amplitude * (-d.dot(&(self.precision * d)) * T::lit(0.5)).exp()
    }
}

/// The sum of two fields (nest it, or use an array `[F; K]`, for more).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sum<A, B>(pub A, pub B);

impl<T: Real, const N: usize, A: Field<T, N>, B: Field<T, N>> Field<T, N> for Sum<A, B> {
    #[inline]
    fn value(&self, point: &SVector<T, N>) -> T {
        self.0.value(point) + self.1.value(point)
    }
}

/// The sum of `K` fields of one type (several plumes).
impl<T: Real, const N: usize, F: Field<T, N>, const K: usize> Field<T, N> for [F; K] {
    #[inline]
    fn value(&self, point: &SVector<T, N>) -> T {
        self.iter().fold(T::zero(), |s, f| s + f.value(point))
    }
}

/// A field from a closure `Fn(&point) -> value`.
#[derive(Clone, Copy, Debug)]
pub struct FromFn<F>(pub F);

impl<T, const N: usize, F: Fn(&SVector<T, N>) -> T> Field<T, N> for FromFn<F> {
    #[inline]
    fn value(&self, point: &SVector<T, N>) -> T {
        (self.0)(point)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    macro_rules! fields {
        ($name:ident, $t:ty, $e:expr, $tol:expr) => {
            #[test]
            fn $name() {
                // Quadratic and plume: value and gradient agree with central differences.
                let q = Quadratic::<$t, 2>::try_new(
                    1.0,
                    Vector2::new(1.0, -1.0),
                    Matrix2::new(-2.0, 0.5, 0.5, -1.0),
                )
                .unwrap();
                let g = Gaussian::<$t, 2>::try_new(
                    3.0,
                    Vector2::new(0.5, 0.0),
                    Matrix2::new(1.0, 0.3, 0.3, 0.5),
                )
                .unwrap();
                let p = Vector2::new(0.2, 0.4);
                let e: $t = $e;
                for k in 0..2 {
                    let mut dp = Vector2::zeros();
                    dp[k] = e;
                    let dq = (q.value(&(p + dp)) - q.value(&(p - dp))) / (2.0 * e);
                    let dg = (g.value(&(p + dp)) - g.value(&(p - dp))) / (2.0 * e);
                    assert!((dq - q.gradient(&p)[k]).abs() < $tol, "{dq}");
                    assert!((dg - g.gradient(&p)[k]).abs() < $tol, "{dg}");
                }
                let s = Sum(q, [g, g]);
                assert!((s.value(&p) - q.value(&p) - 2.0 * g.value(&p)).abs() < $tol);
            }
        };
    }
    fields!(
        quadratic_and_plume_gradients_match_differences_f64,
        f64,
        1e-5,
        1e-8
    );
    fields!(
        quadratic_and_plume_gradients_match_differences_f32,
        f32,
        1e-2,
        5e-3
    );

    #[test]
    fn asymmetric_hessians_and_bad_covariances_are_refused() {
        let e = Quadratic::try_new(0.0, Vector2::zeros(), Matrix2::new(1.0, 2.0, 0.0, 1.0_f64));
        assert!(matches!(e, Err(FieldError::NotSymmetric { .. })));
        let e = Gaussian::try_new(1.0, Vector2::zeros(), Matrix2::new(1.0, 2.0, 2.0, 1.0_f64));
        assert_eq!(e, Err(FieldError::NotPositiveDefinite));
        let e = Gaussian::isotropic(1.0, Vector2::zeros(), 0.0_f64).unwrap_err();
        assert_eq!(e.to_string(), "width = 0, expected a finite value > 0");
        let e = Quadratic::try_new(f64::NAN, Vector2::zeros(), Matrix2::identity()).unwrap_err();
        assert!(e.to_string().starts_with("value = NaN"), "{e}");
    }

    #[test]
    fn sampling_a_non_finite_value_is_an_error_not_a_nan() {
        let hole = FromFn(|p: &Vector2<f64>| if p.x > 0.0 { f64::NAN } else { 1.0 });
        assert_eq!(sample(&hole, &Vector2::new(-1.0, 0.0)), Ok(1.0));
        assert!(matches!(
            sample(&hole, &Vector2::new(1.0, 0.0)),
            Err(FieldError::NonFiniteValue { .. })
        ));
        // through a trait object, as a Python callable or a grid would be held
        let dynamic: &dyn Field<f64, 2> = &hole;
        assert!(dynamic.value(&Vector2::new(1.0, 0.0)).is_nan());
    }
}

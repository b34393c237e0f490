//! A field sampled on a regular grid, interpolated multilinearly: a map a user measured
//! or computed, from a Rust slice, a `Vec`, or a numpy array.

use formation_law::Real;
use nalgebra::SVector;

use super::{Field, FieldError};
use crate::error::to_f64;

/// `i` as a scalar (grid indices are far below 2⁵³).
#[allow(clippy::cast_precision_loss)]
fn scalar<T: Real>(i: usize) -> T {
    T::lit(i as f64)
}

/// `⌊s⌋` as an index in `[0, last]` (0 for a non-finite or negative `s`).
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn cell<T: Real>(s: T, last: usize) -> usize {
    let f = to_f64(s.floor());
    if f > 0.0 { (f as usize).min(last) } else { 0 }
}

/// A field given by its values on the regular grid of `shape[k]` points from `lower[k]`
/// to `upper[k]` along each axis `k`, interpolated multilinearly (bilinearly in the
/// plane) between the nodes.
///
/// The values are stored with the first axis slowest ("ij" indexing, numpy's
/// `meshgrid(..., indexing="ij")` and C order): node `(i₀, …, i_{N−1})` is
/// `values[((i₀ shape₁ + i₁) shape₂ + i₂) …]`. The storage `S` is anything that views
/// as a slice, so a vehicle can keep its map in a `static` array or borrow it, and a
/// simulator can own it (`Vec<T>`, `Arc<[T]>`).
///
/// # NaN policy
/// Every value is checked finite at construction. Outside the box `[lower, upper]` the
/// field is NaN: the seeking laws treat such a reading as a dropout.
///
/// # Examples
/// The plane `f = x + 2y` on a 3 × 2 grid over `[0, 2] × [0, 1]`, exact between nodes:
/// ```
/// use formation_extremum::field::{Field, Grid};
/// use nalgebra::Vector2;
/// let values = [0.0_f64, 2.0, 1.0, 3.0, 2.0, 4.0]; // (x, y) = (0,0) (0,1) (1,0) (1,1) (2,0) (2,1)
/// let g = Grid::try_new(Vector2::new(0.0, 0.0), Vector2::new(2.0, 1.0), [3, 2], &values[..])?;
/// assert!((g.value(&Vector2::new(1.5, 0.25)) - 2.0).abs() < 1e-15);
/// assert!(g.value(&Vector2::new(2.5, 0.0)).is_nan());
/// # Ok::<(), formation_extremum::field::FieldError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid<T, const N: usize, S> {
    lower: SVector<T, N>,
    upper: SVector<T, N>,
    shape: [usize; N],
    values: S,
}

impl<T: Real, const N: usize, S: AsRef<[T]>> Grid<T, N, S> {
    /// The grid of `shape[k] ≥ 2` points per axis over the box `[lower, upper]`, with its
    /// values in "ij" order (see the type's documentation).
    ///
    /// # Errors
    /// [`FieldError::Parameter`] for a non-finite corner or value;
    /// [`FieldError::GridBounds`] unless `lower[k] < upper[k]` on every axis;
    /// [`FieldError::GridShape`] for an axis with fewer than two points;
    /// [`FieldError::GridLength`] unless there is one value per node.
    pub fn try_new(
        lower: SVector<T, N>,
        upper: SVector<T, N>,
        shape: [usize; N],
        values: S,
    ) -> Result<Self, FieldError> {
        crate::error::all_finite("lower", &lower)?;
        crate::error::all_finite("upper", &upper)?;
        for (axis, (l, u)) in lower.iter().zip(upper.iter()).enumerate() {
            if l >= u {
                return Err(FieldError::GridBounds { axis });
            }
        }
        let mut nodes: usize = 1;
        for (axis, points) in shape.iter().enumerate() {
            if *points < 2 {
                return Err(FieldError::GridShape {
                    axis,
                    points: *points,
                });
            }
            nodes = nodes.saturating_mul(*points);
        }
        let data = values.as_ref();
        if data.len() != nodes {
            return Err(FieldError::GridLength {
                expected: nodes,
                got: data.len(),
            });
        }
        if let Some(v) = data.iter().find(|v| !v.is_finite()) {
            return Err(FieldError::Parameter(crate::ParameterError::NotFinite {
                name: "values",
                value: to_f64(*v),
            }));
        }
        Ok(Self {
            lower,
            upper,
            shape,
            values,
        })
    }

    /// The box's lower corner.
    pub fn lower(&self) -> &SVector<T, N> {
        &self.lower
    }

    /// The box's upper corner.
    pub fn upper(&self) -> &SVector<T, N> {
        &self.upper
    }

    /// The number of points per axis.
    pub fn shape(&self) -> &[usize; N] {
        &self.shape
    }

    /// The values, "ij" order.
    pub fn values(&self) -> &[T] {
        self.values.as_ref()
    }

    /// The node with the largest value (`Some` always: a grid has at least 2ᴺ nodes)
    /// and that value; the smallest for `largest = false`.
    pub fn extreme_node(&self, largest: bool) -> Option<(SVector<T, N>, T)> {
        let data = self.values.as_ref();
        let mut best: Option<(usize, T)> = None;
        for (i, v) in data.iter().enumerate() {
            let better = match best {
                None => true,
                Some((_, b)) => (largest && *v > b) || (!largest && *v < b),
            };
            if better {
                best = Some((i, *v));
            }
        }
        let (mut index, value) = best?;
        let mut point = self.lower;
        for axis in (0..N).rev() {
            let n = self.shape.get(axis).copied().unwrap_or(2);
            let i = index % n;
            index /= n;
            if let (Some(p), Some(l), Some(u)) = (
                point.get_mut(axis),
                self.lower.get(axis),
                self.upper.get(axis),
            ) {
                *p = *l + (*u - *l) * scalar::<T>(i) / scalar::<T>(n - 1);
            }
        }
        Some((point, value))
    }
}

impl<T: Real, const N: usize, S: AsRef<[T]>> Field<T, N> for Grid<T, N, S> {
    fn value(&self, point: &SVector<T, N>) -> T {
        let data = self.values.as_ref();
        // Per axis: the cell's first node and the fraction across the cell.
        let mut base = [0usize; N];
        let mut frac = [T::zero(); N];
        for axis in 0..N {
            let (Some(p), Some(l), Some(u), Some(n)) = (
                point.get(axis),
                self.lower.get(axis),
                self.upper.get(axis),
                self.shape.get(axis),
            ) else {
                return T::lit(f64::NAN);
            };
            if !(*p >= *l && *p <= *u) {
                return T::lit(f64::NAN);
            }
            let cells = n - 1;
            let s = (*p - *l) / (*u - *l) * scalar::<T>(cells);
            let i = cell(s, cells - 1);
            if let (Some(b), Some(f)) = (base.get_mut(axis), frac.get_mut(axis)) {
                *b = i;
                *f = s - scalar::<T>(i);
            }
        }
        // Σ over the 2ᴺ corners of the cell of Π (1 − f or f) · value.
        let mut sum = T::zero();
        for corner in 0..(1usize << N) {
            let mut weight = T::one();
            let mut index = 0usize;
            for axis in 0..N {
                let up = (corner >> (N - 1 - axis)) & 1 == 1;
                let (b, f, n) = (
                    base.get(axis).copied().unwrap_or(0),
                    frac.get(axis).copied().unwrap_or_else(T::zero),
                    self.shape.get(axis).copied().unwrap_or(2),
                );
                index = index * n + b + usize::from(up);
                weight *= if up { f } else { T::one() - f };
            }
            if weight != T::zero() {
                sum += weight * data.get(index).copied().unwrap_or_else(|| T::lit(f64::NAN));
            }
        }
        sum
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp, clippy::cast_precision_loss)] // exact sums of small integers
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    macro_rules! grid_reproduces_multilinear_fields {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                // f = 1 + x − 2y + 0.5xy is bilinear: the interpolation is exact.
                let f = |x: $t, y: $t| 1.0 + x - 2.0 * y + 0.5 * x * y;
                let (nx, ny) = (5_usize, 4_usize);
                let mut values = Vec::new();
                for i in 0..nx {
                    for j in 0..ny {
                        let x = -1.0 + 3.0 * i as $t / (nx - 1) as $t;
                        let y = 2.0 * j as $t / (ny - 1) as $t;
                        values.push(f(x, y));
                    }
                }
                let g = Grid::try_new(
                    Vector2::new(-1.0, 0.0),
                    Vector2::new(2.0, 2.0),
                    [nx, ny],
                    values,
                )
                .unwrap();
                for (x, y) in [(-1.0, 0.0), (2.0, 2.0), (0.3, 1.7), (1.99, 0.01)] {
                    let v = g.value(&Vector2::new(x, y));
                    assert!((v - f(x, y)).abs() < $tol, "({x}, {y}): {v}");
                }
                assert!(g.value(&Vector2::new(-1.1, 0.0)).is_nan());
                assert!(g.value(&Vector2::new(0.0, <$t>::NAN)).is_nan());
                let (p, v) = g.extreme_node(true).unwrap();
                assert_eq!(v, f(2.0, 0.0));
                assert!((p - Vector2::new(2.0, 0.0)).norm() < $tol);
            }
        };
    }
    grid_reproduces_multilinear_fields!(
        grid_interpolation_is_exact_on_bilinear_fields_f64,
        f64,
        1e-12
    );
    grid_reproduces_multilinear_fields!(
        grid_interpolation_is_exact_on_bilinear_fields_f32,
        f32,
        1e-4
    );

    #[test]
    fn a_three_dimensional_grid_interpolates_trilinearly() {
        let f = |p: &Vector3<f64>| p.x + 10.0 * p.y + 100.0 * p.z;
        let mut values = Vec::new();
        for i in 0..2 {
            for j in 0..3 {
                for k in 0..2 {
                    values.push(f(&Vector3::new(
                        f64::from(i),
                        f64::from(j) * 0.5,
                        f64::from(k),
                    )));
                }
            }
        }
        let g = Grid::try_new(
            Vector3::zeros(),
            Vector3::new(1.0, 1.0, 1.0),
            [2, 3, 2],
            values,
        )
        .unwrap();
        let p = Vector3::new(0.25, 0.6, 0.9);
        assert!((g.value(&p) - f(&p)).abs() < 1e-12);
    }

    #[test]
    fn bad_grids_are_refused_naming_the_axis_or_the_count() {
        let z = Vector2::<f64>::zeros();
        let one = Vector2::new(1.0, 1.0);
        assert_eq!(
            Grid::try_new(z, one, [2, 1], [0.0; 2]),
            Err(FieldError::GridShape { axis: 1, points: 1 })
        );
        assert_eq!(
            Grid::try_new(z, one, [2, 2], [0.0; 3]),
            Err(FieldError::GridLength {
                expected: 4,
                got: 3
            })
        );
        assert_eq!(
            Grid::try_new(one, z, [2, 2], [0.0; 4]),
            Err(FieldError::GridBounds { axis: 0 })
        );
        let e = Grid::try_new(z, one, [2, 2], [0.0, 1.0, f64::NAN, 0.0]).unwrap_err();
        assert_eq!(e.to_string(), "values = NaN, expected a finite value");
    }
}

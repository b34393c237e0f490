//! numpy ⇄ Rust: stacks of fixed-size items, broadcasting, and building the results.
//!
//! Every vectorized function accepts either one item (a `(3,)` vector, a `(3, 3)`
//! matrix) or a stack of them (`(N, 3)`, `(N, 3, 3)`). The data is read as one
//! contiguous row-major buffer (borrowed from numpy when the array is C-contiguous,
//! copied otherwise), the kernel loops over it with the GIL released, and the result
//! has the input's stacking: a single item in, a single item out.

use std::borrow::Cow;

use formation_so3::nalgebra::{Matrix3, Vector3};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayDyn, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A numpy argument accepted by every vectorized function: any array-like that numpy
/// can cast to `float64`.
pub type ArrayIn<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// A stack of `len` items of `item` shape, row-major and contiguous.
#[derive(Debug)]
pub struct Stack<'a> {
    /// The Python name of the argument, for error messages.
    pub name: &'static str,
    /// `len · Π item` numbers, item after item.
    pub data: Cow<'a, [f64]>,
    /// The number of items.
    pub len: usize,
    /// `true` if the argument was one item rather than a stack.
    pub single: bool,
}

fn shape_str(shape: &[usize]) -> String {
    if let [n] = shape {
        format!("({n},)")
    } else {
        let parts: Vec<String> = shape.iter().map(ToString::to_string).collect();
        format!("({})", parts.join(", "))
    }
}

/// Reads `array` as one item of shape `item` or a stack `(N, *item)`.
///
/// # Errors
/// `ValueError` naming the argument, the expected shapes and the shape received.
pub fn stack<'a>(
    array: &'a ArrayIn<'_>,
    name: &'static str,
    item: &[usize],
) -> PyResult<Stack<'a>> {
    let shape = array.shape();
    let (len, single) = if shape == item {
        (1, true)
    } else if shape.len() == item.len() + 1 && shape.get(1..) == Some(item) {
        (shape.first().copied().unwrap_or(0), false)
    } else {
        let mut stacked = vec![0];
        stacked.extend_from_slice(item);
        let stacked = shape_str(&stacked).replacen('0', "N", 1);
        return Err(PyValueError::new_err(format!(
            "{name} must have shape {} or {stacked}, got {}",
            shape_str(item),
            shape_str(shape)
        )));
    };
    // `as_slice` also accepts Fortran order, whose memory order is not the logical one.
    let data = match array.as_slice() {
        Ok(s) if array.is_c_contiguous() => Cow::Borrowed(s),
        _ => Cow::Owned(array.as_array().iter().copied().collect()),
    };
    Ok(Stack {
        name,
        data,
        len,
        single,
    })
}

/// The common length of stacks that broadcast against each other (each has `n` items
/// or one), and whether all of them were single items.
///
/// # Errors
/// `ValueError` if two stacks have different lengths, neither of them one.
pub fn broadcast(stacks: &[&Stack<'_>]) -> PyResult<(usize, bool)> {
    let mut n = 1;
    let mut who = None;
    for s in stacks {
        if s.len != 1 {
            if n != 1 && s.len != n {
                let other = who.unwrap_or("another argument");
                return Err(PyValueError::new_err(format!(
                    "{other} is a stack of {n} and {} a stack of {}: stacks must have the same length, or one of them a single item",
                    s.name, s.len
                )));
            }
            n = s.len;
            who = Some(s.name);
        }
    }
    let single = stacks.iter().all(|s| s.single);
    Ok((
        if stacks.iter().any(|s| s.len == 0) {
            0
        } else {
            n
        },
        single,
    ))
}

/// Builds the numpy result: `(len, *item)`, or `item` alone for a single input.
///
/// # Errors
/// Only if `data` does not hold `len · Π item` numbers (an internal inconsistency,
/// reported as `ValueError` rather than a panic).
pub fn output<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    len: usize,
    single: bool,
    item: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mut shape = Vec::with_capacity(item.len() + 1);
    if !single {
        shape.push(len);
    }
    shape.extend_from_slice(item);
    ArrayD::from_shape_vec(IxDyn(&shape), data)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| PyValueError::new_err(format!("internal shape error: {e}")))
}

/// A row-major `[f64; 9]` as a matrix.
#[inline]
pub fn mat(a: &[f64; 9]) -> Matrix3<f64> {
    let [a0, a1, a2, a3, a4, a5, a6, a7, a8] = *a;
    Matrix3::new(a0, a1, a2, a3, a4, a5, a6, a7, a8)
}

/// A matrix written row-major into `out`.
#[inline]
pub fn put_mat(m: &Matrix3<f64>, out: &mut [f64; 9]) {
    *out = [
        m.m11, m.m12, m.m13, m.m21, m.m22, m.m23, m.m31, m.m32, m.m33,
    ];
}

/// A `[f64; 3]` as a vector.
#[inline]
pub fn vec3(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// A vector written into `out`.
#[inline]
pub fn put_vec3(v: &Vector3<f64>, out: &mut [f64; 3]) {
    *out = [v.x, v.y, v.z];
}

/// The `i`-th item of a broadcast stack of `N`-arrays (item 0 if the stack has one).
#[inline]
pub fn item<const N: usize>(chunks: &[[f64; N]], i: usize) -> Option<&[f64; N]> {
    if chunks.len() == 1 {
        chunks.first()
    } else {
        chunks.get(i)
    }
}

/// `true` if every entry is finite.
#[inline]
pub fn finite(a: &[f64]) -> bool {
    a.iter().all(|x| x.is_finite())
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;

    #[test]
    fn matrices_round_trip_row_major() {
        let a = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
        let m = mat(&a);
        assert_eq!(m.m12, 2.0);
        assert_eq!(m.m21, 4.0);
        let mut b = [0.0; 9];
        put_mat(&m, &mut b);
        assert_eq!(a, b);
    }

    #[test]
    fn shapes_print_like_numpy() {
        assert_eq!(shape_str(&[3]), "(3,)");
        assert_eq!(shape_str(&[4, 3, 3]), "(4, 3, 3)");
    }

    #[test]
    fn broadcast_items_repeat_a_single_one() {
        let one = [[1.0, 2.0, 3.0]];
        let many = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
        assert_eq!(item(&one, 5), one.first());
        assert_eq!(item(&many, 1), many.get(1));
        assert_eq!(item(&many, 2), None);
    }
}

//! `formation.so3`: hat, vee, exp, log, quaternions and the attitude error functions,
//! vectorized over stacks.
//!
//! Each function is a pure Rust kernel on one item (`*_item`, testable without Python)
//! plus a `#[pyfunction]` that reads the stack, loops with the GIL released and builds
//! the numpy result.
//!
//! The doc comments of the `#[pyfunction]`s are the Python docstrings (numpydoc, with
//! their "Raises" sections), hence no rustdoc `# Errors` headings there; pyo3 hands
//! arguments over by value.
//! Units in brackets (`\[rad\]`) are text in Python, not rustdoc links.
#![allow(clippy::missing_errors_doc, clippy::needless_pass_by_value)]
#![allow(rustdoc::broken_intra_doc_links)]

use formation_so3::nalgebra::{Quaternion, Vector3};
use formation_so3::{SO3, hat, vee};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::convert::{ArrayIn, Stack, finite, mat, output, put_mat, put_vec3, stack, vec3};
use crate::error::{ElementError, ElementErrorKind};

type Kind = ElementErrorKind;

/// Applies `f` to every item of `input` (items of `I` numbers, results of `O`).
///
/// # Errors
/// The first item `f` rejects, with its index.
///
/// Stacks of at least [`PARALLEL_MIN`] items are split into contiguous blocks, one per
/// available core (at most [`MAX_THREADS`]); the result does not depend on the split,
/// and the error reported is still the one with the lowest index.
pub fn map_items<const I: usize, const O: usize>(
    input: &Stack<'_>,
    f: impl Fn(&[f64; I], &mut [f64; O]) -> Result<(), Kind> + Sync,
) -> Result<Vec<f64>, ElementError> {
    let (items, _) = input.data.as_chunks::<I>();
    let mut out = vec![0.0; items.len() * O];
    let (outs, _) = out.as_chunks_mut::<O>();
    let run = |first: usize, xs: &[[f64; I]], ys: &mut [[f64; O]]| -> Result<(), ElementError> {
        for (i, (x, y)) in xs.iter().zip(ys.iter_mut()).enumerate() {
            f(x, y).map_err(|kind| ElementError::new(input.name, first + i, input.single, kind))?;
        }
        Ok(())
    };
    let threads = threads_for(items.len());
    if threads <= 1 {
        run(0, items, outs)?;
        return Ok(out);
    }
    let block = items.len().div_ceil(threads);
    let errors: Vec<Result<(), ElementError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = items
            .chunks(block)
            .zip(outs.chunks_mut(block))
            .enumerate()
            .map(|(b, (xs, ys))| scope.spawn(move || run(b * block, xs, ys)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(ElementError::new(
                        input.name,
                        0,
                        input.single,
                        Kind::NonFinite,
                    ))
                })
            })
            .collect()
    });
    // Blocks are in index order: the first error is the lowest index.
    errors.into_iter().collect::<Result<Vec<()>, _>>()?;
    Ok(out)
}

/// Stacks shorter than this run on the calling thread.
pub const PARALLEL_MIN: usize = 1 << 16;

/// The most threads one call uses.
pub const MAX_THREADS: usize = 8;

/// The thread count for a stack of `len` items: the available cores, or the
/// environment variable `FORMATION_THREADS` if set (`1` turns threading off).
fn threads_for(len: usize) -> usize {
    if len < PARALLEL_MIN {
        return 1;
    }
    if let Some(n) = std::env::var("FORMATION_THREADS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
    {
        return n.clamp(1, MAX_THREADS);
    }
    std::thread::available_parallelism().map_or(1, |n| {
        n.get().min(MAX_THREADS).min(len / (PARALLEL_MIN / 4))
    })
}

/// A checked rotation from a row-major matrix: finite always, a rotation if `check`.
///
/// # Errors
/// [`Kind::NonFinite`] or [`Kind::NotRotation`].
pub fn rotation(a: &[f64; 9], check: bool) -> Result<SO3<f64>, Kind> {
    if !finite(a) {
        return Err(Kind::NonFinite);
    }
    let m = mat(a);
    if check {
        SO3::try_from_matrix(m).map_err(Kind::NotRotation)
    } else {
        Ok(SO3::from_matrix_unchecked(m))
    }
}

fn finite_vec(a: &[f64; 3]) -> Result<Vector3<f64>, Kind> {
    if finite(a) {
        Ok(vec3(a))
    } else {
        Err(Kind::NonFinite)
    }
}

/// `hat(x)` of (3.1) on one item.
///
/// # Errors
/// [`Kind::NonFinite`].
pub fn hat_item(x: &[f64; 3], out: &mut [f64; 9]) -> Result<(), Kind> {
    put_mat(&hat(&finite_vec(x)?), out);
    Ok(())
}

/// `vee(M)` of (3.1) on one item (the vee of the skew part of `M`).
///
/// # Errors
/// [`Kind::NonFinite`].
pub fn vee_item(m: &[f64; 9], out: &mut [f64; 3]) -> Result<(), Kind> {
    if !finite(m) {
        return Err(Kind::NonFinite);
    }
    put_vec3(&vee(&mat(m)), out);
    Ok(())
}

/// `exp(hat(ω))` on one item.
///
/// # Errors
/// [`Kind::NonFinite`].
pub fn exp_item(x: &[f64; 3], out: &mut [f64; 9]) -> Result<(), Kind> {
    put_mat(SO3::exp(&finite_vec(x)?).matrix(), out);
    Ok(())
}

/// `log(R)` on one item.
///
/// # Errors
/// [`Kind::NonFinite`], [`Kind::NotRotation`] (if `check`).
pub fn log_item(r: &[f64; 9], out: &mut [f64; 3], check: bool) -> Result<(), Kind> {
    put_vec3(&rotation(r, check)?.log(), out);
    Ok(())
}

/// The unit quaternion of one rotation, `w ≥ 0`, in the requested order.
///
/// # Errors
/// [`Kind::NonFinite`], [`Kind::NotRotation`] (if `check`).
pub fn as_quat_item(
    r: &[f64; 9],
    out: &mut [f64; 4],
    check: bool,
    scalar_first: bool,
) -> Result<(), Kind> {
    let q = rotation(r, check)?.quaternion();
    *out = if scalar_first {
        [q.w, q.i, q.j, q.k]
    } else {
        [q.i, q.j, q.k, q.w]
    };
    Ok(())
}

/// The rotation matrix of one quaternion (normalized first).
///
/// # Errors
/// [`Kind::NonFinite`], [`Kind::NotRotation`] for a zero quaternion.
pub fn from_quat_item(q: &[f64; 4], out: &mut [f64; 9], scalar_first: bool) -> Result<(), Kind> {
    if !finite(q) {
        return Err(Kind::NonFinite);
    }
    let [a, b, c, d] = *q;
    let q = if scalar_first {
        Quaternion::new(a, b, c, d)
    } else {
        Quaternion::new(d, a, b, c)
    };
    let r = SO3::from_quaternion(&q).map_err(Kind::NotRotation)?;
    put_mat(r.matrix(), out);
    Ok(())
}

/// The rotation nearest to one nearly orthogonal matrix.
///
/// # Errors
/// [`Kind::NonFinite`], [`Kind::NotRotation`] for a matrix too far from a rotation.
pub fn nearest_rotation_item(m: &[f64; 9], out: &mut [f64; 9]) -> Result<(), Kind> {
    if !finite(m) {
        return Err(Kind::NonFinite);
    }
    let r = SO3::from_matrix(&mat(m)).map_err(Kind::NotRotation)?;
    put_mat(r.matrix(), out);
    Ok(())
}

/// The rotation angle `θ ∈ [0, π]` of one rotation.
///
/// # Errors
/// [`Kind::NonFinite`], [`Kind::NotRotation`] (if `check`).
pub fn angle_item(r: &[f64; 9], out: &mut [f64; 1], check: bool) -> Result<(), Kind> {
    *out = [rotation(r, check)?.angle()];
    Ok(())
}

pub(crate) type Array<'py> = Bound<'py, PyArrayDyn<f64>>;

fn run_map<'py, const I: usize, const O: usize>(
    py: Python<'py>,
    input: &Stack<'_>,
    out_item: &[usize],
    f: impl Fn(&[f64; I], &mut [f64; O]) -> Result<(), Kind> + Send + Sync,
) -> PyResult<Array<'py>> {
    let data = py.detach(|| map_items(input, f))?;
    output(py, data, input.len, input.single, out_item)
}

/// The skew-symmetric matrix of x, Eq. (3.1): ``hat(a) @ b == np.cross(a, b)`` (3.2).
///
/// Parameters
/// ----------
/// x : array_like, shape (3,) or (N, 3)
///
/// Returns
/// -------
/// ndarray, shape (3, 3) or (N, 3, 3)
///
/// Raises
/// ------
/// ValueError
///     Wrong shape, or a NaN/infinite entry (the message gives its index).
#[pyfunction(name = "hat")]
#[pyo3(signature = (x, /))]
#[pyo3(text_signature = "(x, /)")]
pub fn hat_py<'py>(py: Python<'py>, x: ArrayIn<'py>) -> PyResult<Array<'py>> {
    let s = stack(&x, "x", &[3])?;
    run_map(py, &s, &[3, 3], hat_item)
}

/// The inverse of :func:`hat`, Eq. (3.1). For a matrix that is not skew-symmetric it
/// returns the vee of its skew part, ``vee(m) == vee((m - m.T) / 2)``.
///
/// Parameters
/// ----------
/// m : array_like, shape (3, 3) or (N, 3, 3)
///
/// Returns
/// -------
/// ndarray, shape (3,) or (N, 3)
#[pyfunction(name = "vee")]
#[pyo3(signature = (m, /))]
#[pyo3(text_signature = "(m, /)")]
pub fn vee_py<'py>(py: Python<'py>, m: ArrayIn<'py>) -> PyResult<Array<'py>> {
    let s = stack(&m, "m", &[3, 3])?;
    run_map(py, &s, &[3], vee_item)
}

/// The exponential map ``exp(hat(ω))`` (Rodrigues' formula): the rotation by the angle
/// ``‖ω‖`` \[rad\] about the axis ``ω/‖ω‖``. Same as
/// ``scipy.spatial.transform.Rotation.from_rotvec(ω).as_matrix()``; exact to rounding
/// at every angle, including 0 and tiny angles (Taylor series below ε^¼).
///
/// Parameters
/// ----------
/// rotvec : array_like, shape (3,) or (N, 3)
///
/// Returns
/// -------
/// ndarray, shape (3, 3) or (N, 3, 3)
#[pyfunction(name = "exp")]
#[pyo3(signature = (rotvec, /))]
#[pyo3(text_signature = "(rotvec, /)")]
pub fn exp_py<'py>(py: Python<'py>, rotvec: ArrayIn<'py>) -> PyResult<Array<'py>> {
    let s = stack(&rotvec, "rotvec", &[3])?;
    run_map(py, &s, &[3, 3], exp_item)
}

/// The rotation vector ``ω`` with ``exp(ω) == R`` and ``‖ω‖ = θ ∈ [0, π]``; same as
/// ``Rotation.from_matrix(R).as_rotvec()``.
///
/// Computed through the unit quaternion (Shepperd's largest-pivot extraction), so it
/// keeps full precision near θ = 0 and θ = π. At exactly θ = π both ω and −ω are
/// logarithms; the one returned has its largest component positive.
///
/// Parameters
/// ----------
/// R : array_like, shape (3, 3) or (N, 3, 3)
///     Rotation matrices (body to inertial).
/// check : bool, default True
///     Reject matrices with ``‖RᵀR − I‖_F > √ε ≈ 1.5e-8`` or ``det R < 0``
///     (``RotationError``). With ``check=False`` only NaN/inf are rejected; a
///     matrix off orthogonal by δ gives a result off by O(δ) (its quaternion is
///     normalized), so repair drifted matrices with :func:`nearest_rotation` first.
///
/// Returns
/// -------
/// ndarray, shape (3,) or (N, 3)
///
/// Raises
/// ------
/// ValueError
///     Wrong shape, or a NaN/infinite entry.
/// RotationError
///     (a ValueError) an element is not a rotation; the message gives its index.
#[pyfunction(name = "log")]
#[pyo3(signature = (r, /, *, check = true))]
#[pyo3(text_signature = "(R, /, *, check=True)")]
pub fn log_py<'py>(py: Python<'py>, r: ArrayIn<'py>, check: bool) -> PyResult<Array<'py>> {
    let s = stack(&r, "R", &[3, 3])?;
    run_map(py, &s, &[3], move |a, o| log_item(a, o, check))
}

/// The unit quaternion of each rotation, with the sign fixed by ``w ≥ 0`` (at w = 0,
/// the largest vector component positive).
///
/// Order: this package's convention is scalar-first ``(w, x, y, z)``. scipy's
/// ``Rotation.as_quat()`` is scalar-last ``(x, y, z, w)`` by default; pass
/// ``scalar_first=False`` to get scipy's order (scipy's keyword has the same name and
/// meaning). Note that scipy does not fix the sign: ``q`` and ``−q`` are the same rotation.
///
/// Parameters
/// ----------
/// R : array_like, shape (3, 3) or (N, 3, 3)
/// scalar_first : bool, default True
/// check : bool, default True
///     As in :func:`log`.
///
/// Returns
/// -------
/// ndarray, shape (4,) or (N, 4)
#[pyfunction(name = "as_quat")]
#[pyo3(signature = (r, /, *, scalar_first = true, check = true))]
#[pyo3(text_signature = "(R, /, *, scalar_first=True, check=True)")]
pub fn as_quat_py<'py>(
    py: Python<'py>,
    r: ArrayIn<'py>,
    scalar_first: bool,
    check: bool,
) -> PyResult<Array<'py>> {
    let s = stack(&r, "R", &[3, 3])?;
    run_map(py, &s, &[4], move |a, o| {
        as_quat_item(a, o, check, scalar_first)
    })
}

/// The rotation matrix of each quaternion, normalized first (``q`` and ``−q`` give the
/// same rotation).
///
/// Order: scalar-first ``(w, x, y, z)`` by default; ``scalar_first=False`` reads
/// scipy's default scalar-last ``(x, y, z, w)``, so
/// ``from_quat(Rotation.as_quat(), scalar_first=False) == Rotation.as_matrix()``.
///
/// Parameters
/// ----------
/// q : array_like, shape (4,) or (N, 4)
/// scalar_first : bool, default True
///
/// Returns
/// -------
/// ndarray, shape (3, 3) or (N, 3, 3)
///
/// Raises
/// ------
/// RotationError
///     (a ValueError) a quaternion of zero norm.
#[pyfunction(name = "from_quat")]
#[pyo3(signature = (q, /, *, scalar_first = true))]
#[pyo3(text_signature = "(q, /, *, scalar_first=True)")]
pub fn from_quat_py<'py>(
    py: Python<'py>,
    q: ArrayIn<'py>,
    scalar_first: bool,
) -> PyResult<Array<'py>> {
    let s = stack(&q, "q", &[4])?;
    run_map(py, &s, &[3, 3], move |a, o| {
        from_quat_item(a, o, scalar_first)
    })
}

/// Re-orthonormalizes nearly orthogonal matrices (for example integrated or rounded
/// attitudes): the nearest rotation in the Frobenius norm, the orthogonal polar factor.
///
/// Raises
/// ------
/// RotationError
///     (a ValueError) a matrix with ``‖mᵀm − I‖_F > 0.1`` or ``det ≤ 0``.
#[pyfunction(name = "nearest_rotation")]
#[pyo3(signature = (m, /))]
#[pyo3(text_signature = "(m, /)")]
pub fn nearest_rotation_py<'py>(py: Python<'py>, m: ArrayIn<'py>) -> PyResult<Array<'py>> {
    let s = stack(&m, "m", &[3, 3])?;
    run_map(py, &s, &[3, 3], nearest_rotation_item)
}

/// The rotation angle ``θ = ‖log R‖ ∈ [0, π]`` \[rad\], the geodesic distance to the
/// identity; ``Rotation.magnitude()`` in scipy.
///
/// Returns
/// -------
/// float or ndarray, shape (N,)
#[pyfunction(name = "angle")]
#[pyo3(signature = (r, /, *, check = true))]
#[pyo3(text_signature = "(R, /, *, check=True)")]
pub fn angle_py<'py>(py: Python<'py>, r: ArrayIn<'py>, check: bool) -> PyResult<Array<'py>> {
    let s = stack(&r, "R", &[3, 3])?;
    run_map(py, &s, &[], move |a, o: &mut [f64; 1]| {
        angle_item(a, o, check)
    })
}

mod errors;

pub use errors::{
    ErrorBuffers, ErrorFn, WeightedBuffers, error_items, half_angle_error_py, trace_error_py,
    weighted_error_py, weighted_items,
};

/// Registers the functions of this module.
///
/// # Errors
/// If registration fails (out of memory).
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(hat_py, m)?)?;
    m.add_function(wrap_pyfunction!(vee_py, m)?)?;
    m.add_function(wrap_pyfunction!(exp_py, m)?)?;
    m.add_function(wrap_pyfunction!(log_py, m)?)?;
    m.add_function(wrap_pyfunction!(as_quat_py, m)?)?;
    m.add_function(wrap_pyfunction!(from_quat_py, m)?)?;
    m.add_function(wrap_pyfunction!(nearest_rotation_py, m)?)?;
    m.add_function(wrap_pyfunction!(angle_py, m)?)?;
    m.add_function(wrap_pyfunction!(trace_error_py, m)?)?;
    m.add_function(wrap_pyfunction!(half_angle_error_py, m)?)?;
    m.add_function(wrap_pyfunction!(weighted_error_py, m)?)?;
    Ok(())
}

#[cfg(test)]
#[allow(clippy::float_cmp)]
mod tests {
    use super::*;
    use formation_so3::attitude_error::AntipodalPolicy;

    fn rz(t: f64) -> [f64; 9] {
        let (s, c) = t.sin_cos();
        [c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0]
    }

    #[test]
    fn log_of_exp_is_identity_on_one_item() {
        let mut r = [0.0; 9];
        exp_item(&[0.1, -0.2, 0.3], &mut r).unwrap();
        let mut w = [0.0; 3];
        log_item(&r, &mut w, true).unwrap();
        assert!(
            (w[0] - 0.1).abs() < 1e-15 && (w[1] + 0.2).abs() < 1e-15 && (w[2] - 0.3).abs() < 1e-15
        );
    }

    #[test]
    fn log_rejects_non_rotations_and_nan() {
        let mut w = [0.0; 3];
        let scaled = [2.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0];
        assert!(matches!(
            log_item(&scaled, &mut w, true),
            Err(Kind::NotRotation(_))
        ));
        assert!(log_item(&scaled, &mut w, false).is_ok());
        let mut nan = rz(0.3);
        nan[4] = f64::NAN;
        assert_eq!(log_item(&nan, &mut w, false), Err(Kind::NonFinite));
    }

    #[test]
    fn quaternion_orders_round_trip() {
        let r = rz(0.5);
        let mut q = [0.0; 4];
        as_quat_item(&r, &mut q, true, true).unwrap();
        assert!((q[0] - 0.25_f64.cos()).abs() < 1e-15 && (q[3] - 0.25_f64.sin()).abs() < 1e-15);
        let mut last = [0.0; 4];
        as_quat_item(&r, &mut last, true, false).unwrap();
        assert_eq!(last, [q[1], q[2], q[3], q[0]]);
        let mut back = [0.0; 9];
        from_quat_item(&last, &mut back, false).unwrap();
        assert!(
            back.iter()
                .zip(r.iter())
                .all(|(a, b)| (a - b).abs() < 1e-15)
        );
        assert_eq!(
            from_quat_item(&[0.0; 4], &mut back, true),
            Err(Kind::NotRotation(formation_so3::SO3Error::ZeroQuaternion))
        );
    }

    #[test]
    fn map_items_reports_the_failing_index() {
        let data = [rz(0.1), rz(0.2), [f64::NAN; 9]].concat();
        let s = Stack {
            name: "R",
            data: data.into(),
            len: 3,
            single: false,
        };
        let e = map_items(&s, |a: &[f64; 9], o: &mut [f64; 3]| log_item(a, o, true)).unwrap_err();
        assert_eq!(e.to_string(), "R[2] has a NaN or infinite entry");
    }

    #[test]
    fn parallel_blocks_give_the_serial_result_and_the_first_error() {
        let n = PARALLEL_MIN * 2 + 7;
        let data: Vec<f64> = (0..n)
            .flat_map(|i| rz(f64::from(u32::try_from(i % 1000).unwrap()) * 1e-3))
            .collect();
        let s = Stack {
            name: "R",
            data: data.clone().into(),
            len: n,
            single: false,
        };
        let par = map_items(&s, |a: &[f64; 9], o: &mut [f64; 3]| log_item(a, o, true)).unwrap();
        let mut serial = vec![0.0; 3 * n];
        for (a, o) in data
            .as_chunks::<9>()
            .0
            .iter()
            .zip(serial.as_chunks_mut::<3>().0)
        {
            log_item(a, o, true).unwrap();
        }
        assert_eq!(par, serial);
        let mut bad = data;
        for i in [n - 3, PARALLEL_MIN + 5] {
            bad[9 * i] = f64::NAN;
        }
        let s = Stack {
            name: "R",
            data: bad.into(),
            len: n,
            single: false,
        };
        let e = map_items(&s, |a: &[f64; 9], o: &mut [f64; 3]| log_item(a, o, true)).unwrap_err();
        assert_eq!(e.index, Some(PARALLEL_MIN + 5));
    }

    #[test]
    fn error_items_broadcast_a_single_reference() {
        let ri = Stack {
            name: "R_i",
            data: rz(0.0).to_vec().into(),
            len: 1,
            single: true,
        };
        let rj = Stack {
            name: "R_j",
            data: [rz(0.2), rz(-0.4)].concat().into(),
            len: 2,
            single: false,
        };
        let ErrorBuffers {
            values: v,
            vectors: e,
            ..
        } = error_items(
            ErrorFn::HalfAngle(AntipodalPolicy::Printed),
            2,
            &ri,
            &rj,
            None,
            None,
            false,
            true,
        )
        .unwrap();
        assert!((v[0] - (2.0 - 2.0 * 0.1_f64.cos())).abs() < 1e-15);
        assert!((e[5] + 0.2_f64.sin()).abs() < 1e-15);
    }
}

//! Motion camouflage (Section 4.6): a chaser that closes on an evader while the line of
//! sight between them keeps its direction, so the evader sees no motion of the chaser
//! across its field of view.
//!
//! With `r̂ = r_c − r_e` the relative position and `ṙ̂` the relative velocity, the
//! alignment and the index (4.131)–(4.134)
//! ```text
//! P = r̂ᵀṙ̂ / (‖r̂‖ ‖ṙ̂‖) = (d/dt ‖r̂‖) / ‖ṙ̂‖,      I = 1 − P²
//! ```
//! measure the deviation from camouflage: `I = 0` when `ṙ̂` is parallel to `r̂`,
//! approaching (`P = −1`, the chaser closes in) or receding (`P = +1`).
//!
//! | item | what |
//! |---|---|
//! | [`camouflage_index`] | `P` and `I` (4.131), with typed errors at capture and without relative motion |
//! | [`CamouflageChaser`] | the analytic laws (4.139) (sign robust term) and (4.142)–(4.143) (smooth) |
//! | [`bound`] | the gain (4.146), the comparison bound (4.149), the times (4.150)–(4.151) |
//! | [`CamouflageSeeker`], [`SpatialCamouflageSeeker`] | camouflage by extremum seeking on the index, planar (Fig. 4.18) and spatial (Fig. 4.22) |
//!
//! The chaser measures the evader (its position and velocity: a camera and a range
//! finder, or the evader's broadcast) as its exogenous input [`Target`]; the evader's
//! plan `u_e` is unknown to it (Problem 4.3).

use core::fmt;

use formation_law::Real;
use nalgebra::SVector;

pub use chaser::{CamouflageChaser, CamouflageError, Pursuit, Robustness};
pub use seeking::{
    CamouflageCost, CamouflageFilter, CamouflageSeeker, CamouflageSeekerBuilder,
    SpatialCamouflageSeeker, SpatialCamouflageSeekerBuilder, SpatialPursuit,
};

pub mod bound;
mod chaser;
mod seeking;

/// What the chaser measures of the evader.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Target<T, const N: usize> {
    /// The evader's position `r_e` \[m\].
    pub position: SVector<T, N>,
    /// The evader's velocity `ṙ_e` \[m/s\].
    pub velocity: SVector<T, N>,
}

/// The alignment `P` and the index `I = 1 − P²` of (4.131), (4.134).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CamouflageMeasure<T> {
    /// `P ∈ [−1, 1]`: `−1` approaching along the line of sight, `+1` receding.
    pub alignment: T,
    /// `I = 1 − P² ∈ [0, 1]`, computed as `‖r̂ × ṙ̂‖² / (‖r̂‖² ‖ṙ̂‖²)` (no cancellation
    /// near camouflage, where `P² → 1`).
    pub index: T,
}

/// The index is undefined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum CamouflageIndexError {
    /// `r̂ = 0`: the chaser is at the evader (captured); there is no line of sight.
    Coincident,
    /// `ṙ̂ = 0`: no relative motion, (4.131) divides by zero.
    NoRelativeMotion,
    /// A component of `r̂` or `ṙ̂` is not finite.
    NotFinite,
}

impl fmt::Display for CamouflageIndexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Coincident => write!(f, "relative position = 0: no line of sight"),
            Self::NoRelativeMotion => {
                write!(
                    f,
                    "relative velocity = 0: the camouflage index is undefined"
                )
            }
            Self::NotFinite => write!(f, "relative position or velocity not finite"),
        }
    }
}

impl core::error::Error for CamouflageIndexError {}

/// `P` and `I` (4.131) from the relative position `r̂ = r_c − r_e` and velocity `ṙ̂`.
///
/// Vectors of extreme magnitude are scaled by their largest component first, so
/// neither the norms nor the cross terms overflow or underflow.
///
/// # Errors
/// [`CamouflageIndexError::Coincident`] for `r̂ = 0`,
/// [`CamouflageIndexError::NoRelativeMotion`] for `ṙ̂ = 0`,
/// [`CamouflageIndexError::NotFinite`].
///
/// # Examples
/// ```
/// use formation_extremum::camouflage::{camouflage_index, CamouflageIndexError};
/// use nalgebra::Vector2;
/// // closing straight in: P = −1, I = 0
/// let m = camouflage_index(&Vector2::new(2.0, 0.0_f64), &Vector2::new(-1.0, 0.0))?;
/// assert_eq!((m.alignment, m.index), (-1.0, 0.0));
/// // crossing the line of sight: I = 1
/// let m = camouflage_index(&Vector2::new(2.0, 0.0_f64), &Vector2::new(0.0, 3.0))?;
/// assert_eq!((m.alignment, m.index), (0.0, 1.0));
/// assert_eq!(camouflage_index(&Vector2::new(1.0, 0.0_f64), &Vector2::zeros()),
///     Err(CamouflageIndexError::NoRelativeMotion));
/// # Ok::<(), CamouflageIndexError>(())
/// ```
#[inline]
pub fn camouflage_index<T: Real, const N: usize>(
    relative_position: &SVector<T, N>,
    relative_velocity: &SVector<T, N>,
) -> Result<CamouflageMeasure<T>, CamouflageIndexError> {
    let (r0, v0) = (
        relative_position.norm_squared(),
        relative_velocity.norm_squared(),
    );
    let (low, high) = (T::lit(1e-15), T::lit(1e15));
    // Moderate magnitudes (squared norms in [1e-15, 1e15], so their product is normal in
    // f32 too) go straight; others are scaled by their largest component first.
    let (r, v, rr, vv) = if r0 >= low && r0 <= high && v0 >= low && v0 <= high {
        (*relative_position, *relative_velocity, r0, v0)
    } else {
        let (sr, sv) = (relative_position.amax(), relative_velocity.amax());
        if !(sr.is_finite() && sv.is_finite())
            || relative_position
                .iter()
                .chain(relative_velocity.iter())
                .any(|x| !x.is_finite())
        {
            return Err(CamouflageIndexError::NotFinite);
        }
        if sr == T::zero() {
            return Err(CamouflageIndexError::Coincident);
        }
        if sv == T::zero() {
            return Err(CamouflageIndexError::NoRelativeMotion);
        }
        let r = relative_position / sr;
        let v = relative_velocity / sv;
        let (rr, vv) = (r.norm_squared(), v.norm_squared());
        (r, v, rr, vv)
    };
    // Lagrange's identity: ‖r‖²‖v‖² − (r·v)² = Σ_{i<j} (rᵢvⱼ − rⱼvᵢ)², over the
    // components as arrays (whose loops unroll for the small N of a vehicle).
    let (ra, va): ([T; N], [T; N]) = (r.into(), v.into());
    let mut cross = T::zero();
    for i in 0..N {
        for j in i + 1..N {
            if let (Some(ri), Some(vi), Some(rj), Some(vj)) =
                (ra.get(i), va.get(i), ra.get(j), va.get(j))
            {
                let c = *ri * *vj - *rj * *vi;
                cross += c * c;
            }
        }
    }
    let denominator = rr * vv;
    let p = r.dot(&v) / denominator.sqrt();
    Ok(CamouflageMeasure {
        alignment: p.max(-T::one()).min(T::one()),
        index: (cross / denominator).min(T::one()),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    /// The index by its definition: Lagrange's cross terms summed over `i < j` in
    /// order, as the matrix iterators of nalgebra give the components.
    fn reference<const N: usize>(r: &SVector<f64, N>, v: &SVector<f64, N>) -> (f64, f64) {
        let mut cross = 0.0;
        for (i, (ri, vi)) in r.iter().zip(v.iter()).enumerate() {
            for (rj, vj) in r.iter().zip(v.iter()).skip(i + 1) {
                let c = ri * vj - rj * vi;
                cross += c * c;
            }
        }
        let d = r.norm_squared() * v.norm_squared();
        ((r.dot(v) / d.sqrt()).clamp(-1.0, 1.0), (cross / d).min(1.0))
    }

    #[test]
    fn the_index_over_arrays_is_its_definition_bit_for_bit() {
        for k in 0..2000_u16 {
            let x = f64::from(k) * 0.731;
            let (r2, v2) = (
                Vector2::new(x.sin() * 40.0, (1.3 * x).cos() * 30.0),
                Vector2::new((0.7 * x).cos() * 0.3, (2.1 * x).sin() * 0.2),
            );
            let (r3, v3) = (
                Vector3::new(x.sin() * 40.0, (1.3 * x).cos() * 30.0, (0.3 * x).sin()),
                Vector3::new((0.7 * x).cos() * 0.3, (2.1 * x).sin() * 0.2, 0.05 * x.cos()),
            );
            let m2 = camouflage_index(&r2, &v2).unwrap();
            let m3 = camouflage_index(&r3, &v3).unwrap();
            let (e2, e3) = (reference(&r2, &v2), reference(&r3, &v3));
            assert_eq!(m2.alignment.to_bits(), e2.0.to_bits());
            assert_eq!(m2.index.to_bits(), e2.1.to_bits());
            assert_eq!(m3.alignment.to_bits(), e3.0.to_bits());
            assert_eq!(m3.index.to_bits(), e3.1.to_bits());
        }
    }
}

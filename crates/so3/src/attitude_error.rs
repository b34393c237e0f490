//! Attitude error functions of Chapter 3: value, error vector and its time derivative.
//!
//! Every function takes the view of agent `i` on agent `j` (or of the body on its
//! reference): the relative attitude `Q = RᵢᵀRⱼ`, whose kinematics under (3.5) are
//! `Q̇ = −hat(Ωᵢ) Q + Q hat(Ωⱼ) = Q hat(Ωⱼ − QᵀΩᵢ)`. Error vectors are expressed in
//! the body frame of `i` and point from `i` towards `j`: a torque along them turns
//! `i` towards `j`.

use nalgebra::{Matrix3, Vector3};

use crate::{Real, SO3, vee};

/// An error function evaluated along the flow: value, error vector and the vector's
/// time derivative. They share most of their arithmetic, so they come together.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorEval<T: Real> {
    /// The value of the error function (a potential, ≥ 0).
    pub value: T,
    /// The error vector (body frame of the observing agent).
    pub vector: Vector3<T>,
    /// The time derivative of [`ErrorEval::vector`] along the kinematics (3.5).
    pub rate: Vector3<T>,
}

/// What the half-angle error returns where it is not differentiable: at exactly
/// `θ = π`, where `1 + tr Q = 0`.
///
/// The printed law (3.47) takes its "otherwise" branch there, `a (Q − Qᵀ)^∨`, which is
/// zero at a half-turn; the generalized gradient (Remark 3.2, Filippov) is the set
/// `co{v, −v}` for the unit rotation axis `v`, which contains both choices below.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum AntipodalPolicy {
    /// The thesis's "otherwise" branch of (3.47) as printed: the vector is
    /// `(Q − Qᵀ)^∨` (zero at a half-turn, up to the rounding of `Q`) and the rate its
    /// full time derivative `(tr(Q) I − Qᵀ) ω` along `Q̇ = Q hat(ω)` — not half of it:
    /// `½(tr(Q) I − Qᵀ) ω` is the derivative of the trace-error vector
    /// `½ (Q − Qᵀ)^∨` of (3.38). The law scales both by `α aₖⱼ`. An exactly antipodal
    /// pair then exerts no coupling torque on each other.
    #[default]
    Printed,
    /// The unit axis `v` of the half-turn, with the sign of [`SO3::quaternion`] (largest
    /// component positive), and the rate `½ v × ω` (the main-branch formula at `w = 0`):
    /// an element of the generalized gradient, so a term of unit size instead of zero.
    ///
    /// It does not separate an antipodal pair: at a half-turn `Qᵢⱼ = Qⱼᵢ` (`Q` is
    /// symmetric), so both agents get the same axis, which is the same inertial
    /// direction for both (`Rᵢv = Rⱼv`, `v` being the axis of `RᵢᵀRⱼ`). The pair then
    /// turns together and its relative attitude is unchanged by this term; only the
    /// other neighbours' terms, or the rates, move it off the half-turn.
    Axis,
}

/// Relative rate `Ωⱼ − QᵀΩᵢ` in the body frame of `j`, with which `Q̇ = Q hat(·)`.
#[inline]
fn relative_rate<T: Real>(
    q: &Matrix3<T>,
    omega_i: &Vector3<T>,
    omega_j: &Vector3<T>,
) -> Vector3<T> {
    omega_j - q.tr_mul(omega_i)
}

/// The trace error between `Rᵢ` and `Rⱼ`, Eqs. (3.37)–(3.38).
///
/// ```text
/// Ψ = ½ tr(I − RᵢᵀRⱼ),   e = ½ (RᵢᵀRⱼ − RⱼᵀRᵢ)^∨,   ‖e‖ = sin θ
/// ė = ½ (tr(Q) I − Qᵀ) (Ωⱼ − QᵀΩᵢ)
/// ```
///
/// (3.36) sums `tr(I − RᵢᵀRⱼ)` without the ½; network potentials in this crate state
/// which one they use. The value is computed as `2‖v‖²` from the Shepperd quaternion
/// `(w, v)` of `Q` (equal to `½ tr(I − Q)` for a rotation), which keeps full relative
/// precision at small angles where `(3 − tr Q)/2` cancels to zero.
///
/// NaN in any argument propagates to the result; nothing panics.
///
/// # Examples
/// ```
/// use formation_so3::{SO3, attitude_error::trace_error};
/// use nalgebra::Vector3;
/// let ri = SO3::<f64>::identity();
/// let rj = SO3::exp(&Vector3::new(0.0, 0.0, 0.5));
/// let e = trace_error(&ri, &rj, &Vector3::zeros(), &Vector3::zeros());
/// assert!((e.vector.norm() - 0.5_f64.sin()).abs() < 1e-15);
/// ```
pub fn trace_error<T: Real>(
    r_i: &SO3<T>,
    r_j: &SO3<T>,
    omega_i: &Vector3<T>,
    omega_j: &Vector3<T>,
) -> ErrorEval<T> {
    let q = r_i.matrix().tr_mul(r_j.matrix());
    let w = relative_rate(&q, omega_i, omega_j);
    // Ψ = 1 − cos θ = 2 sin²(θ/2) = 2‖v‖²: no cancellation at small θ, unlike (3 − tr)/2.
    let v = crate::so3::shepperd(&q).vector().norm_squared();
    ErrorEval {
        value: v * T::lit(2.0),
        vector: vee(&q),
        rate: trace_vector_rate(&q, &w),
    }
}

/// `½ (tr(Q) I − Qᵀ) ω`, the time derivative of `vee(Q)` along `Q̇ = Q hat(ω)`.
#[inline]
fn trace_vector_rate<T: Real>(q: &Matrix3<T>, w: &Vector3<T>) -> Vector3<T> {
    (Matrix3::identity() * q.trace() - q.transpose()) * w * T::lit(0.5)
}

/// The half-angle ("optimal norm") error between `Rᵢ` and `Rⱼ`, Eqs. (3.41)–(3.43).
///
/// ```text
/// Ψ = 2 − √(1 + tr(RᵢᵀRⱼ)),   e = (Q − Qᵀ)^∨ / (2√(1 + tr Q)) = v,   ‖e‖ = sin(θ/2)
/// ```
/// with `Q = RᵢᵀRⱼ` and `(w, v)` its unit quaternion, `w ≥ 0`.
///
/// Misprint: (3.42) prints the numerator as `(RⱼᵀRᵢ − RᵢᵀRⱼ)^∨`, which is `−v`, the
/// opposite orientation of (3.38) and of the term `M_jk` that the law (3.47) actually
/// uses, `[RₖᵀRⱼ − RⱼᵀRₖ]^∨ / (2√(1 + tr))`. This function follows (3.47) and (3.38):
/// the vector points from `i` towards `j`.
///
/// The printed quotient cancels catastrophically as `θ → π`; here `v` comes from Shepperd's extraction, so
/// the vector keeps full relative precision up to the half-turn. The rate follows
/// from the quaternion kinematics of `Q`:
/// ```text
/// v̇ = ½ (w ω + v × ω),   ω = Ωⱼ − QᵀΩᵢ
/// ```
/// The value `2 − 2w` is computed as `2‖v‖²/(1 + w)`, which keeps full relative
/// precision at small angles.
///
/// At exactly `θ = π` (the computed `w` is exactly zero) the result follows `policy`,
/// see [`AntipodalPolicy`]. Within rounding of `θ = π` (`|w|` of the order of `ε`) the
/// computed sign of `w` is decided by rounding, and with it the sign of the returned
/// `v` (and its rate): both `v` and `−v` are then correct to rounding, as `q` and `−q`
/// are the same attitude; the value and `‖e‖` are unaffected. Farther from `π` the
/// vector has full relative precision (tested to `1e-12` in `f64` for
/// `θ ∈ [π − 10⁻⁶, π)` wherever `cos(θ/2)` exceeds the rounding of `Q`).
///
/// NaN in any argument propagates to the result; nothing panics.
///
/// # Examples
/// ```
/// use formation_so3::{SO3, attitude_error::{half_angle_error, AntipodalPolicy}};
/// use nalgebra::Vector3;
/// let ri = SO3::<f64>::identity();
/// let rj = SO3::exp(&Vector3::new(0.0, 0.0, 3.0));
/// let e = half_angle_error(&ri, &rj, &Vector3::zeros(), &Vector3::zeros(), AntipodalPolicy::Printed);
/// assert!((e.vector.norm() - 1.5_f64.sin()).abs() < 1e-15);
/// ```
pub fn half_angle_error<T: Real>(
    r_i: &SO3<T>,
    r_j: &SO3<T>,
    omega_i: &Vector3<T>,
    omega_j: &Vector3<T>,
    policy: AntipodalPolicy,
) -> ErrorEval<T> {
    let qm = r_i.matrix().tr_mul(r_j.matrix());
    let q = crate::so3::shepperd(&qm);
    let w = q.w;
    let v = q.vector().into_owned();
    let two = T::lit(2.0);
    // 2 − 2w = 2(1 − w²)/(1 + w) = 2‖v‖²/(1 + w): no cancellation at small θ.
    let value = two * v.norm_squared() / (T::one() + w);
    let om = relative_rate(&qm, omega_i, omega_j);
    if w == T::zero() && policy == AntipodalPolicy::Printed {
        // "otherwise" branch of (3.47): (Q − Qᵀ)^∨ = 2 vee(Q) and its derivative.
        return ErrorEval {
            value,
            vector: vee(&qm) * two,
            rate: trace_vector_rate(&qm, &om) * two,
        };
    }
    let rate = (om * w + v.cross(&om)) * T::lit(0.5);
    ErrorEval {
        value,
        vector: v,
        rate,
    }
}

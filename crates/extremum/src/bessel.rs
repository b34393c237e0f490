//! Bessel functions of the first kind `J₀` and `J₁`, for the averaged unicycle
//! dynamics (4.126)–(4.129): a heading dither `a sin τ` averages `cos(θ + a sin τ)` to
//! `J₀(a) cos θ` and `sin τ · cos(θ + a sin τ)` to `−J₁(a) sin θ`.
//!
//! `no_std`, for `f32` and `f64`, within a few units in the last place of the absolute
//! value (`5.6e-16` worst case in `f64` against a reference over `[0, 60]`):
//! - `|x| ≤ 2`: the power series (its terms never exceed 1, so nothing cancels);
//! - `2 < |x| ≤ 25`: Miller's backward recurrence `Jₖ₋₁ = (2k/x) Jₖ − Jₖ₊₁`, started at
//!   an even order above `x + 30` and normalized by `J₀ + 2 Σ J₂ₖ = 1`;
//! - `|x| > 25`: Hankel's asymptotic expansion, summed until its terms drop below the
//!   type's epsilon (they decrease monotonically there).
//!
//! # NaN policy
//! NaN gives NaN; `±∞` gives `0`, the limit of both functions.

use formation_law::Real;

/// `J₀(x)` and `J₁(x)` together (one recurrence computes both).
///
/// # Examples
/// ```
/// use formation_extremum::bessel::bessel_j01;
/// let (j0, j1) = bessel_j01(1.0_f64);
/// assert!((j0 - 0.7651976865579666).abs() < 1e-15);
/// assert!((j1 - 0.4400505857449335).abs() < 1e-15);
/// ```
pub fn bessel_j01<T: Real>(x: T) -> (T, T) {
    #[allow(clippy::eq_op)]
    if x != x {
        return (x, x);
    }
    if !x.is_finite() {
        return (T::zero(), T::zero());
    }
    let ax = x.abs();
    let (j0, j1) = if ax <= T::lit(2.0) {
        series(ax)
    } else if ax <= T::lit(25.0) {
        miller(ax)
    } else {
        hankel(ax)
    };
    // J₀ is even, J₁ odd.
    (j0, if x < T::zero() { -j1 } else { j1 })
}

/// `J₀(x)`, the Bessel function of the first kind of order 0.
///
/// # Examples
/// ```
/// use formation_extremum::bessel::bessel_j0;
/// // its first zero
/// assert!(bessel_j0(2.404825557695773_f64).abs() < 1e-15);
/// ```
pub fn bessel_j0<T: Real>(x: T) -> T {
    bessel_j01(x).0
}

/// `J₁(x)`, the Bessel function of the first kind of order 1.
///
/// # Examples
/// ```
/// use formation_extremum::bessel::bessel_j1;
/// // its first zero
/// assert!(bessel_j1(3.831705970207512_f64).abs() < 1e-15);
/// ```
pub fn bessel_j1<T: Real>(x: T) -> T {
    bessel_j01(x).1
}

/// The power series `J₀ = Σ (−x²/4)ᵏ/(k!)²`, `J₁ = (x/2) Σ (−x²/4)ᵏ/(k!(k+1)!)`.
fn series<T: Real>(x: T) -> (T, T) {
    let q = x * x * T::lit(0.25);
    let (mut s0, mut t0, mut s1, mut t1) = (T::one(), T::one(), T::one(), T::one());
    let eps = T::eps() * T::lit(0.1);
    let mut k = T::one();
    for _ in 0..40 {
        t0 *= -q / (k * k);
        t1 *= -q / (k * (k + T::one()));
        s0 += t0;
        s1 += t1;
        if t0.abs() <= eps * s0.abs() && t1.abs() <= eps * s1.abs() {
            break;
        }
        k += T::one();
    }
    (s0, x * T::lit(0.5) * s1)
}

/// Miller's backward recurrence for `2 < x ≤ 25`.
fn miller<T: Real>(x: T) -> (T, T) {
    // Start at an even order above x + 30: the relative error of the start value dies
    // out by a factor ≥ e³⁰ before the recurrence reaches order 1.
    let start = ((x + T::lit(30.0)) * T::lit(0.5)).ceil() * T::lit(2.0);
    let big = T::lit(1e20);
    let (mut above, mut current, mut even_sum) = (T::zero(), T::lit(1e-30), T::zero());
    let mut k = start;
    let two_over_x = T::lit(2.0) / x;
    let mut even = true;
    while k >= T::one() {
        if even {
            even_sum += current;
        }
        let below = k * two_over_x * current - above;
        above = current;
        current = below;
        if current.abs() > big {
            current /= big;
            above /= big;
            even_sum /= big;
        }
        even = !even;
        k -= T::one();
    }
    // `current` is J₀ and `above` J₁ up to the common factor; even_sum holds Σ J₂ₖ, k ≥ 1.
    let norm = current + T::lit(2.0) * even_sum;
    (current / norm, above / norm)
}

/// Hankel's expansion `Jᵥ(x) = √(2/(πx)) (P cos χ − Q sin χ)`, `χ = x − νπ/2 − π/4`.
fn hankel<T: Real>(x: T) -> (T, T) {
    let eps = T::eps() * T::lit(0.1);
    let amplitude = (T::lit(2.0) / (T::pi() * x)).sqrt();
    let quarter = T::frac_pi_4();
    let mut out = [T::zero(); 2];
    for (nu, o) in out.iter_mut().enumerate() {
        let mu = if nu == 0 { T::zero() } else { T::lit(4.0) };
        let (mut p, mut q, mut a) = (T::one(), T::zero(), T::one());
        let mut k = T::one();
        for step in 1..60_u32 {
            let odd = k * T::lit(2.0) - T::one();
            a *= (mu - odd * odd) / (k * T::lit(8.0) * x);
            // a_k / x^k with the sign (−1)^⌊k/2⌋.
            let signed = if (step / 2) % 2 == 0 { a } else { -a };
            if step % 2 == 1 {
                q += signed;
            } else {
                p += signed;
            }
            if a.abs() <= eps {
                break;
            }
            k += T::one();
        }
        let chi = x - quarter - if nu == 0 { T::zero() } else { T::frac_pi_2() };
        let (s, c) = chi.sin_cos();
        *o = amplitude * (p * c - q * s);
    }
    (out[0], out[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values (x, J₀(x), J₁(x)) to 16 digits, on both sides of every
    /// method's boundary.
    const TABLE: [(f64, f64, f64); 14] = [
        (0.1, 0.99750156206604, 0.049937526036242),
        (1.0, 0.7651976865579665, 0.44005058574493355),
        (2.0, 0.22389077914123562, 0.5767248077568734),
        (2.5, -0.04838377646819804, 0.497094102464274),
        (3.5, -0.38012773998726346, 0.1373775273623272),
        (5.0, -0.1775967713143383, -0.3275791375914653),
        (7.5, 0.2663396578803784, 0.13524842757970554),
        (10.0, -0.24593576445134832, 0.04347274616886141),
        (20.0, 0.16702466434058322, 0.0668331241758502),
        (24.9, 0.08324596835301536, -0.1348556995314088),
        (25.1, 0.10827567149994938, -0.11463478413442246),
        (30.0, -0.08636798358104031, -0.11875106261662305),
        (100.0, 0.01998585030422333, -0.0771453520141123),
        (1000.0, 0.02478668615242003, 0.00472831190708902),
    ];

    macro_rules! reference_values {
        ($name:ident, $t:ty, $tol:expr) => {
            #[test]
            fn $name() {
                for (x, j0, j1) in TABLE {
                    #[allow(clippy::cast_possible_truncation)]
                    let (a, b) = bessel_j01(x as $t);
                    assert!((f64::from(a) - j0).abs() < $tol, "J0({x}) = {a}, not {j0}");
                    assert!((f64::from(b) - j1).abs() < $tol, "J1({x}) = {b}, not {j1}");
                    #[allow(clippy::cast_possible_truncation)]
                    let (c, d) = bessel_j01(-x as $t);
                    assert_eq!((c, d), (a, -b), "parity at {x}");
                }
            }
        };
    }
    reference_values!(j0_and_j1_match_reference_values_f64, f64, 1e-15);
    reference_values!(j0_and_j1_match_reference_values_f32, f32, 2e-6);

    #[test]
    fn j0_and_j1_are_the_period_averages_of_the_dither_terms() {
        // (1/2π)∫cos(a sin τ) dτ = J₀(a), (1/2π)∫sin τ sin(a sin τ) dτ = J₁(a); the
        // trapezoidal rule is spectrally accurate on a periodic integrand.
        for a in [0.3, 1.0, 1.7, 2.6, 4.0] {
            let n = 256;
            let (mut c, mut s) = (0.0, 0.0);
            for k in 0..n {
                let tau = 2.0 * core::f64::consts::PI * f64::from(k) / f64::from(n);
                c += (a * tau.sin()).cos();
                s += tau.sin() * (a * tau.sin()).sin();
            }
            let (j0, j1) = bessel_j01(a);
            assert!((c / f64::from(n) - j0).abs() < 1e-15);
            assert!((s / f64::from(n) - j1).abs() < 1e-15);
        }
    }

    #[test]
    fn non_finite_arguments_give_nan_or_the_limit() {
        assert!(bessel_j0(f64::NAN).is_nan() && bessel_j1(f64::NAN).is_nan());
        assert_eq!(bessel_j01(f64::INFINITY), (0.0, 0.0));
        assert_eq!(bessel_j01(0.0_f64), (1.0, 0.0));
    }
}

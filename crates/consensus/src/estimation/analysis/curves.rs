//! The two shapes of the guaranteed rate against the consensus measure `x`, whose
//! curves are Figs. 4.1–4.4 of the thesis, with their worst cases (4.63)–(4.68).
//!
//! `x = √n ‖η̄‖ ∈ [0, 1]`, with `η̄ = (1/n) Σᵢ η̃ᵢ / ‖η̃‖` (4.28), measures consensus:
//! `x = 1` when all agents' errors agree, `x = 0` when they sum to zero. The figures
//! plot `x ∈ [−1, 1]`; the curves are even in `x`.

/// `γ'₁(x) = a + b x² − c |x| √(1 − x²)` (4.62): the sum form of the rate bound, with
/// `a ≥ 0` the consensus term, `b` the excitation term less `a`, `c ≥ 0` the cross
/// term. Figs. 4.1 (`b ≥ 0`) and 4.2 (`b < 0`).
///
/// # Examples
/// ```
/// use formation_consensus::estimation::analysis::SumForm;
/// let f = SumForm { a: 1.0, b: 0.5, c: 1.0 };
/// let w = f.worst();
/// assert!((w.value - (1.0 + 0.25 - (1.25_f64).sqrt() / 2.0)).abs() < 1e-15); // (4.65)
/// assert!(w.x * w.x < 0.5); // b ≥ 0: the minimum lies nearer disagreement (4.63)
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SumForm {
    /// `a`.
    pub a: f64,
    /// `b`.
    pub b: f64,
    /// `c`.
    pub c: f64,
}

/// `γ₂`-shaped bound `max(a(1 − x²), b x² − c |x| √(1 − x²))` (4.61), (4.67): the
/// consensus term against the excitation term, `a, b, c ≥ 0`. Figs. 4.3 and 4.4.
///
/// # Examples
/// ```
/// use formation_consensus::estimation::analysis::MaxForm;
/// let weak = MaxForm { a: 0.2, b: 1.0, c: 1.0 }.worst();
/// let strong = MaxForm { a: 2.0, b: 1.0, c: 1.0 }.worst();
/// assert!(strong.x > weak.x); // more connectivity pushes the worst case towards x = 1
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaxForm {
    /// `a`: the coefficient of the consensus term (`∝ λ₂`).
    pub a: f64,
    /// `b`: the coefficient of `x²` in the excitation term (`∝ α₀`).
    pub b: f64,
    /// `c`: the cross coefficient (`∝ β₀`).
    pub c: f64,
}

/// Where a bound is smallest over `x ∈ [0, 1]`, and its value there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Worst {
    /// `x` of the minimum (`−x` too).
    pub x: f64,
    /// The minimum.
    pub value: f64,
}

/// `|x| √(1 − x²)`, 0 outside `[−1, 1]`.
fn cross(x: f64) -> f64 {
    let u = x * x;
    if u >= 1.0 {
        0.0
    } else {
        (u * (1.0 - u)).sqrt()
    }
}

/// `points ≥ 2` samples of `f` on `[−1, 1]`, ends included.
fn sample(points: usize, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let last = points.max(2) - 1;
    (0..=last)
        .map(|k| {
            let x = -1.0 + 2.0 * super::count(k) / super::count(last);
            (x, f(x))
        })
        .collect()
}

impl SumForm {
    /// `γ'₁(x)`.
    pub fn value(&self, x: f64) -> f64 {
        self.a + self.b * x * x - self.c * cross(x)
    }

    /// The minimum over `x ∈ [0, 1]` (4.63), (4.65): at
    /// `x² = (1 − b/√(b² + c²))/2`, `γ'₁ = a + b/2 − √(b² + c²)/2`, for either sign of
    /// `b` (`x² < ½` for `b > 0`, Case 1; `x² > ½` for `b < 0`, Case 2). The function
    /// of `u = x²` is convex, so this critical point is the minimum.
    pub fn worst(&self) -> Worst {
        let d = self.b.hypot(self.c);
        if d == 0.0 {
            return Worst {
                x: 0.0,
                value: self.a,
            };
        }
        let u = (0.5 * (1.0 - self.b / d)).clamp(0.0, 1.0);
        Worst {
            x: u.sqrt(),
            value: self.a + 0.5 * self.b - 0.5 * d,
        }
    }

    /// `(x, γ'₁(x))` at `points` evenly spaced `x ∈ [−1, 1]`.
    pub fn curve(&self, points: usize) -> Vec<(f64, f64)> {
        sample(points, |x| self.value(x))
    }
}

impl MaxForm {
    /// The bound at `x`.
    pub fn value(&self, x: f64) -> f64 {
        (self.a * (1.0 - x * x)).max(self.b * x * x - self.c * cross(x))
    }

    /// The minimum over `x ∈ [0, 1]`: where the falling consensus term meets the
    /// excitation term (4.68),
    /// ```text
    /// x² = (2a² + 2ab + c² + c√(c² + 4ab)) / (2((a + b)² + c²))
    /// ```
    /// Left of it the consensus term (decreasing) is the larger, right of it the
    /// excitation term (increasing there), so the crossing is the minimum.
    pub fn worst(&self) -> Worst {
        let (a, b, c) = (self.a, self.b, self.c);
        let den = 2.0 * ((a + b) * (a + b) + c * c);
        if den <= 0.0 || a <= 0.0 {
            // no consensus term: the excitation branch alone, never below 0 at x = 1
            return Worst {
                x: 1.0,
                value: self.value(1.0),
            };
        }
        let root = c * (c * c + 4.0 * a * b).max(0.0).sqrt();
        let u = ((2.0 * a * a + 2.0 * a * b + c * c + root) / den).clamp(0.0, 1.0);
        let x = u.sqrt();
        Worst {
            x,
            value: self.value(x),
        }
    }

    /// `(x, bound(x))` at `points` evenly spaced `x ∈ [−1, 1]`.
    pub fn curve(&self, points: usize) -> Vec<(f64, f64)> {
        sample(points, |x| self.value(x))
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // the ends of a curve are exact
mod tests {
    use super::*;

    fn grid_min(f: impl Fn(f64) -> f64) -> (f64, f64) {
        (0..=200_000)
            .map(|k| {
                let x = f64::from(k) / 200_000.0;
                (x, f(x))
            })
            .fold((0.0, f64::INFINITY), |m, p| if p.1 < m.1 { p } else { m })
    }

    #[test]
    fn sum_form_minimum_is_where_the_thesis_puts_it_for_both_signs_of_b() {
        for (a, b, c) in [
            (1.0, 0.5, 1.0),
            (0.3, 0.0, 2.0),
            (1.0, -0.4, 0.8),
            (2.0, -1.5, 0.2),
        ] {
            let f = SumForm { a, b, c };
            let w = f.worst();
            let (x, v) = grid_min(|x| f.value(x));
            assert!((w.value - v).abs() < 1e-9, "{f:?}: {w:?} vs {v}");
            assert!((w.x - x).abs() < 1e-3, "{f:?}: {w:?} vs {x}");
            if b > 0.0 {
                assert!(w.x * w.x < 0.5, "Case 1 {f:?}");
            } else if b < 0.0 {
                assert!(w.x * w.x > 0.5, "Case 2 {f:?}");
            }
        }
    }

    #[test]
    fn max_form_minimum_is_the_crossing_of_its_branches() {
        for (a, b, c) in [
            (0.2, 1.0, 1.0),
            (2.0, 1.0, 1.0),
            (1.0, 0.1, 3.0),
            (0.5, 4.0, 0.0),
        ] {
            let f = MaxForm { a, b, c };
            let w = f.worst();
            let (x, v) = grid_min(|x| f.value(x));
            // the minimum is a kink: the grid comes within its slope times the spacing
            assert!(
                w.value <= v + 1e-12 && v - w.value < 1e-4,
                "{f:?}: {w:?} vs {v}"
            );
            assert!((w.x - x).abs() < 1e-3, "{f:?}: {w:?} vs {x}");
        }
    }

    #[test]
    fn a_larger_upper_excitation_bound_lowers_the_worst_case() {
        // "increasing the upper bound in (4.31) decreases the worst γ₁" (c ∝ β₀)
        let lo = MaxForm {
            a: 1.0,
            b: 1.0,
            c: 0.5,
        }
        .worst()
        .value;
        let hi = MaxForm {
            a: 1.0,
            b: 1.0,
            c: 2.0,
        }
        .worst()
        .value;
        assert!(hi < lo, "{hi} vs {lo}");
        let lo = SumForm {
            a: 1.0,
            b: 0.5,
            c: 0.5,
        }
        .worst()
        .value;
        let hi = SumForm {
            a: 1.0,
            b: 0.5,
            c: 2.0,
        }
        .worst()
        .value;
        assert!(hi < lo, "{hi} vs {lo}");
    }

    #[test]
    fn curves_span_minus_one_to_one_and_are_even() {
        let c = SumForm {
            a: 1.0,
            b: 0.5,
            c: 1.0,
        }
        .curve(101);
        assert_eq!(c.len(), 101);
        assert_eq!(c[0].0, -1.0);
        assert_eq!(c[100].0, 1.0);
        for k in 0..50 {
            assert!((c[k].1 - c[100 - k].1).abs() < 1e-12);
        }
    }
}

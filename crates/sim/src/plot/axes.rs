//! The axis ranges of a panel: the finite span of its data, padded, and for a view of a
//! plane the same scale on both axes.

use std::ops::Range;

/// The finite range of values, widened when flat or empty.
pub(super) fn range(values: impl Iterator<Item = f64>, pad_fraction: f64) -> Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return 0.0..1.0;
    }
    let span = hi - lo;
    if span <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
        let pad = (lo.abs() * 0.1).max(0.5);
        return (lo - pad)..(hi + pad);
    }
    (lo - pad_fraction * span)..(hi + pad_fraction * span)
}

/// The ranges `x` and `y` widened about their centres so that one unit spans as many
/// pixels on either axis of a plotting area `pixels = (width, height)` px: the axis
/// with more units per pixel keeps its range, the other grows to match, so a circle
/// in the plane is drawn as a circle. Ranges that are empty or not finite, and an area
/// without pixels, are returned as they are.
pub(super) fn equal_scale(
    x: Range<f64>,
    y: Range<f64>,
    pixels: (u32, u32),
) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(pixels.0), f64::from(pixels.1));
    let (dx, dy) = (x.end - x.start, y.end - y.start);
    if !(w > 0.0 && h > 0.0 && dx > 0.0 && dy > 0.0 && dx.is_finite() && dy.is_finite()) {
        return (x, y);
    }
    // Units per pixel: the larger of the two is the common scale.
    let scale = (dx / w).max(dy / h);
    let widen = |r: Range<f64>, span: f64, px: f64| {
        let want = scale * px;
        if want <= span {
            return r;
        }
        let mid = 0.5 * (r.start + r.end);
        (mid - 0.5 * want)..(mid + 0.5 * want)
    };
    (widen(x, dx, w), widen(y, dy, h))
}

/// Splits a polyline at non-finite points.
pub(super) fn finite_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points
        .split(|(t, v)| !(t.is_finite() && v.is_finite()))
        .filter(|run| !run.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_pads_flat_and_empty_data() {
        assert_eq!(range([].into_iter(), 0.0), 0.0..1.0);
        assert_eq!(range([f64::NAN].into_iter(), 0.0), 0.0..1.0);
        let r = range([2.0, 2.0].into_iter(), 0.0);
        assert!(r.start < 2.0 && r.end > 2.0);
        let r = range([0.0, f64::INFINITY, 1.0].into_iter(), 0.0);
        assert_eq!(r, 0.0..1.0);
    }

    #[test]
    fn lines_break_at_non_finite_points() {
        let p = [(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0), (3.0, 4.0)];
        let runs: Vec<_> = finite_runs(&p).collect();
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[1].len(), 2);
    }

    /// Units per pixel of a range drawn over `px` pixels.
    fn per_pixel(r: &Range<f64>, px: u32) -> f64 {
        (r.end - r.start) / f64::from(px)
    }

    #[test]
    fn plane_ranges_get_one_scale_on_both_axes_about_their_centres() {
        // a wide panel (800 × 200 px) of a circle of radius 1 about (3, −2): the y range
        // (4 units over 200 px) sets the scale and x widens to 16 units
        let (x, y) = equal_scale(2.0..4.0, -4.0..0.0, (800, 200));
        assert_eq!(y, -4.0..0.0);
        assert!((per_pixel(&x, 800) - per_pixel(&y, 200)).abs() < 1e-15);
        assert!((x.start - (3.0 - 8.0)).abs() < 1e-12 && (x.end - (3.0 + 8.0)).abs() < 1e-12);
        // a tall panel: x sets the scale, y widens, both still hold their data
        let (x, y) = equal_scale(0.0..10.0, 5.0..6.0, (300, 600));
        assert_eq!(x, 0.0..10.0);
        assert!((per_pixel(&x, 300) - per_pixel(&y, 600)).abs() < 1e-15);
        assert!(y.start <= 5.0 && y.end >= 6.0);
        assert!((0.5 * (y.start + y.end) - 5.5).abs() < 1e-12);
        // already equal: unchanged
        assert_eq!(
            equal_scale(0.0..4.0, 0.0..2.0, (400, 200)),
            (0.0..4.0, 0.0..2.0)
        );
    }

    #[test]
    fn degenerate_ranges_and_areas_are_left_alone() {
        assert_eq!(
            equal_scale(0.0..1.0, 0.0..1.0, (0, 100)),
            (0.0..1.0, 0.0..1.0)
        );
        let (x, y) = equal_scale(0.0..f64::INFINITY, 0.0..1.0, (100, 100));
        assert_eq!((x.start, x.end, y), (0.0, f64::INFINITY, 0.0..1.0));
        assert_eq!(
            equal_scale(1.0..1.0, 0.0..1.0, (100, 100)),
            (1.0..1.0, 0.0..1.0)
        );
    }
}

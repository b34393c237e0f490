//! Contour lines of a plane panel's backdrop (the field the agents sense), by
//! marching squares on a lattice over the panel's box.

use std::ops::Range;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::DrawResult;
use crate::kinds::Backdrop;

/// Nodes per axis of the lattice a backdrop is sampled on.
const CONTOUR_NODES: usize = 64;
/// Contour levels drawn, evenly spaced strictly inside the map's range.
const CONTOUR_LEVELS: usize = 12;

/// One line segment of a contour.
type Segment = ((f64, f64), (f64, f64));

/// A map sampled on the lattice of `n × n` nodes over the box `x × y`.
struct Lattice {
    x: Range<f64>,
    y: Range<f64>,
    n: usize,
    /// `values[i n + j]` at the node `(xᵢ, yⱼ)`.
    values: Vec<f64>,
}

impl Lattice {
    fn sample(map: &dyn Fn(f64, f64) -> f64, x: &Range<f64>, y: &Range<f64>, n: usize) -> Self {
        let n = n.max(2);
        let mut l = Self {
            x: x.clone(),
            y: y.clone(),
            n,
            values: Vec::with_capacity(n * n),
        };
        for i in 0..n {
            for j in 0..n {
                let v = map(l.at_x(i), l.at_y(j));
                l.values.push(v);
            }
        }
        l
    }

    #[allow(clippy::cast_precision_loss)]
    fn at_x(&self, i: usize) -> f64 {
        self.x.start + (self.x.end - self.x.start) * i as f64 / (self.n - 1) as f64
    }

    #[allow(clippy::cast_precision_loss)]
    fn at_y(&self, j: usize) -> f64 {
        self.y.start + (self.y.end - self.y.start) * j as f64 / (self.n - 1) as f64
    }

    fn value(&self, i: usize, j: usize) -> f64 {
        self.values.get(i * self.n + j).copied().unwrap_or(f64::NAN)
    }

    /// The finite range of the values, `None` if flat or empty.
    fn span(&self) -> Option<(f64, f64)> {
        let (lo, hi) = self
            .values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        (lo < hi).then_some((lo, hi))
    }

    /// The contour segments at `levels`, by marching squares (cells with a non-finite
    /// corner are skipped; a saddle cell joins its crossings in edge order).
    fn contours(&self, levels: &[f64]) -> Vec<Segment> {
        let mut out = Vec::new();
        for i in 0..self.n - 1 {
            for j in 0..self.n - 1 {
                // corners counter-clockwise from (i, j)
                let corners = [
                    ((self.at_x(i), self.at_y(j)), self.value(i, j)),
                    ((self.at_x(i + 1), self.at_y(j)), self.value(i + 1, j)),
                    (
                        (self.at_x(i + 1), self.at_y(j + 1)),
                        self.value(i + 1, j + 1),
                    ),
                    ((self.at_x(i), self.at_y(j + 1)), self.value(i, j + 1)),
                ];
                if corners.iter().any(|c| !c.1.is_finite()) {
                    continue;
                }
                for &level in levels {
                    let mut crossings = Vec::with_capacity(4);
                    for (e, &(p, a)) in corners.iter().enumerate() {
                        let Some(&(q, b)) = corners.get((e + 1) % 4) else {
                            continue;
                        };
                        if (a < level) != (b < level) {
                            let s = (level - a) / (b - a);
                            crossings.push((p.0 + s * (q.0 - p.0), p.1 + s * (q.1 - p.1)));
                        }
                    }
                    for pair in crossings.chunks_exact(2) {
                        if let [a, b] = pair {
                            out.push((*a, *b));
                        }
                    }
                }
            }
        }
        out
    }
}

/// Draws `backdrop`'s contour lines over the box `x × y` of `chart` (and its mark).
pub(super) fn draw_backdrop<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    backdrop: &Backdrop,
    x: &Range<f64>,
    y: &Range<f64>,
) -> DrawResult<DB> {
    let lattice = Lattice::sample(&*backdrop.map, x, y, CONTOUR_NODES);
    if let Some((lo, hi)) = lattice.span() {
        #[allow(clippy::cast_precision_loss)]
        let levels: Vec<f64> = (1..=CONTOUR_LEVELS)
            .map(|k| lo + (hi - lo) * k as f64 / (CONTOUR_LEVELS + 1) as f64)
            .collect();
        let style = ShapeStyle::from(&RGBColor(170, 170, 170)).stroke_width(1);
        chart.draw_series(
            lattice
                .contours(&levels)
                .into_iter()
                .map(|(a, b)| PathElement::new(vec![a, b], style)),
        )?;
    }
    if let Some([mx, my]) = backdrop.mark {
        let style = ShapeStyle::from(&BLACK).stroke_width(2);
        chart.draw_series(std::iter::once(Cross::new((mx, my), 7, style)))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contours_of_a_cone_are_circles_at_their_level() {
        let cone = |x: f64, y: f64| x.hypot(y);
        let segments = Lattice::sample(&cone, &(-2.0..2.0), &(-2.0..2.0), 41).contours(&[1.0, 1.5]);
        assert!(segments.len() > 40);
        for (a, b) in &segments {
            let r = a.0.hypot(a.1);
            assert!((r - 1.0).abs() < 0.02 || (r - 1.5).abs() < 0.02, "{r}");
            assert!(b.0.is_finite() && b.1.is_finite());
        }
        let holes = |x: f64, _: f64| if x > 0.0 { f64::NAN } else { x };
        let s = Lattice::sample(&holes, &(-1.0..1.0), &(-1.0..1.0), 11).contours(&[-0.5]);
        assert!(s.iter().all(|(a, b)| a.0 <= 0.0 && b.0 <= 0.0));
    }
}

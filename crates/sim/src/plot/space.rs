//! The 3-D panel: agents' paths in an oblique view of a cube, with a shape drawn in.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{DASH, DrawResult, colour, dashed};

/// Grey of the drawn-in shape.
const SHAPE: RGBColor = RGBColor(60, 60, 60);

/// A cube that holds every finite coordinate of `points`, so the three axes share one
/// scale (a formation keeps its proportions).
fn cube<'a>(points: &(impl Iterator<Item = &'a [f64; 3]> + Clone)) -> [Range<f64>; 3] {
    let axis = |k: usize| {
        points
            .clone()
            .map(|p| p[k])
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let axes = [axis(0), axis(1), axis(2)];
    let side = axes
        .iter()
        .map(|(lo, hi)| hi - lo)
        .filter(|s| s.is_finite())
        .fold(0.0, f64::max)
        .max(1.0)
        * 1.05;
    axes.map(|(lo, hi)| {
        let mid = if lo <= hi { 0.5 * (lo + hi) } else { 0.0 };
        (mid - 0.5 * side)..(mid + 0.5 * side)
    })
}

/// Draws `paths` (one per agent, `(x, y, z)` with `z` up) and the segments `shape`
/// (dashed) in `cell`.
pub(super) fn draw<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    caption: &str,
    label: &str,
    paths: &[Vec<[f64; 3]>],
    shape: &[[[f64; 3]; 2]],
) -> DrawResult<DB> {
    let all = paths.iter().flatten().chain(shape.iter().flatten());
    let [x, y, z] = cube(&all);
    let empty = all.clone().all(|p| !p.iter().all(|v| v.is_finite()));
    let caption = if empty {
        format!("{caption} (no data)")
    } else {
        caption.to_owned()
    };
    // Plotters' third-dimension charts draw their second axis upwards: (x, z, y).
    let mut chart = ChartBuilder::on(cell)
        .caption(caption, ("sans-serif", 20))
        .margin(10)
        .build_cartesian_3d(x, z, y)?;
    chart.with_projection(|mut p| {
        p.yaw = 0.6;
        p.pitch = 0.35;
        p.scale = 0.8;
        p.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 12))
        .light_grid_style(RGBColor(235, 235, 235))
        .bold_grid_style(RGBColor(205, 205, 205))
        .max_light_lines(1)
        .x_labels(5)
        .y_labels(5)
        .z_labels(5)
        .draw()?;
    let up = |p: &[f64; 3]| (p[0], p[2], p[1]);
    for (k, path) in paths.iter().enumerate() {
        let style = ShapeStyle::from(&colour(k)).stroke_width(2);
        for run in path
            .split(|p| !p.iter().all(|v| v.is_finite()))
            .filter(|r| !r.is_empty())
        {
            let points = run.iter().map(up);
            if dashed(k) {
                chart.draw_series(DashedLineSeries::new(points, DASH.0, DASH.1, style))?;
            } else {
                chart.draw_series(LineSeries::new(points, style))?;
            }
        }
    }
    let style = ShapeStyle::from(&SHAPE).stroke_width(2);
    for [a, b] in shape {
        chart.draw_series(DashedLineSeries::new([up(a), up(b)], 6, 4, style))?;
    }
    if !label.is_empty() {
        let (w, h) = cell.dim_in_pixel();
        let text = format!("x, y, z {label}");
        cell.draw_text(
            &text,
            &TextStyle::from(("sans-serif", 14)),
            (
                i32::try_from(w).unwrap_or(0) - 120,
                i32::try_from(h).unwrap_or(0) - 24,
            ),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cube_holds_every_point_with_one_side() {
        let points = [[0.0, 0.0, 0.0], [10.0, 2.0, f64::NAN], [5.0, -1.0, 3.0]];
        let [x, y, z] = cube(&points.iter());
        for r in [&x, &y, &z] {
            assert!((r.end - r.start - 10.5).abs() < 1e-12);
        }
        assert!(x.start <= 0.0 && x.end >= 10.0 && y.start <= -1.0 && z.end >= 3.0);
    }
}

//! Figures of a run in the thesis's kinds, as PNG or SVG.
//!
//! [`render`] stacks the chosen [`Panel`]s in one figure: the body-rate components
//! `Ω₁, Ω₂, Ω₃` against time with one line per agent (three panels), the network's
//! attitude disagreement against time, its rate error, and the value of the law's
//! Lyapunov function against time. The format follows the file's extension (`.png` or
//! `.svg`).
//!
//! The titles and axis labels name what the metrics measure ([`Metrics`]): for a
//! synchronization law the disagreement and `max‖Ω_k − Ω_d‖`, for the tracking law
//! (3.108) the attitude tracking error `Ψ` (3.101), `‖e_ω‖` (3.100) and the Lyapunov
//! function (3.106). [`PlotOptions::for_scenario`] picks them from the scenario.
//!
//! Text is laid out and rasterised with DejaVu Sans, which is compiled into the crate
//! (its licence is in `assets/fonts/LICENSE-DejaVu.txt`), so figures render the same on a
//! machine with no fonts installed. SVG files name the font family `sans-serif`.
//!
//! Non-finite values (a diverging run) break the lines instead of spoiling the axes.
//!
//! # Examples
//! ```
//! use formation_sim::plot::{self, PlotOptions};
//! use formation_sim::sample::{NetworkSample, RunLog};
//!
//! let log = RunLog {
//!     network: (0..50)
//!         .map(|i| {
//!             let time = 0.1 * f64::from(i);
//!             NetworkSample { time, disagreement: (-time).exp(), ..NetworkSample::default() }
//!         })
//!         .collect(),
//!     ..RunLog::default()
//! };
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("run.svg");
//! plot::render(&log, &path, &PlotOptions::default())?;
//! assert!(std::fs::read_to_string(&path)?.contains("Disagreement"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::sample::RunLog;
use crate::scenario::{LawSpec, Scenario};

/// DejaVu Sans, embedded so that text renders without system fonts.
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// A plotting failure, naming the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The extension is neither `.png` nor `.svg`.
    #[error("{}: unsupported figure format (expected a .png or .svg file)", path.display())]
    UnsupportedFormat {
        /// The requested file.
        path: PathBuf,
    },
    /// The options cannot give a figure.
    #[error("{}: {field} = {value}: {expected}", path.display())]
    BadOption {
        /// The requested file.
        path: PathBuf,
        /// The option.
        field: &'static str,
        /// Its value.
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// The embedded font could not be loaded.
    #[error("{}: the embedded font could not be loaded", path.display())]
    Font {
        /// The requested file.
        path: PathBuf,
    },
    /// Drawing or writing the file failed.
    #[error("{}: {message}", path.display())]
    Draw {
        /// The requested file.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}

/// One panel (or group of panels) of a figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Panel {
    /// Body rates `Ω₁, Ω₂, Ω₃` \[rad/s\] against time, one panel each, one line per agent.
    Rates,
    /// Attitude disagreement of the network against time (for the tracking law, the
    /// attitude tracking error `Ψ` (3.101)).
    Disagreement,
    /// Rate error against time: `max_k ‖Ω_k − Ω_d‖` (for the tracking law `‖e_ω‖` (3.100)).
    RateError,
    /// Value of the law's Lyapunov function against time.
    Lyapunov,
}

impl Panel {
    fn rows(self) -> u32 {
        match self {
            Self::Rates => 3,
            Self::Disagreement | Self::RateError | Self::Lyapunov => 1,
        }
    }
}

/// What the network metrics of a run measure, for the titles and axis labels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Metrics {
    /// A synchronization law: disagreement of the agents, rates against `Ω_d`.
    #[default]
    Synchronization,
    /// The tracking law (3.108): errors against the reference `R_r(t)`, `ω_r(t)`.
    Tracking,
}

impl Metrics {
    /// `(caption, y-axis label)` of a panel of one network metric.
    fn network_labels(self, panel: Panel) -> (&'static str, &'static str) {
        match (self, panel) {
            (Self::Synchronization, Panel::Disagreement) => {
                ("Attitude disagreement", "Disagreement")
            }
            (Self::Synchronization, Panel::RateError) => {
                ("Rate error max‖Ω − Ω_d‖", "Rate error [rad/s]")
            }
            (Self::Synchronization, _) => ("Lyapunov function", "V"),
            (Self::Tracking, Panel::Disagreement) => ("Attitude tracking error Ψ (3.101)", "Ψ"),
            (Self::Tracking, Panel::RateError) => (
                "Angular velocity tracking error ‖e_ω‖ (3.100)",
                "‖e_ω‖ [rad/s]",
            ),
            (Self::Tracking, _) => ("Lyapunov function V (3.106)", "V"),
        }
    }

    /// The name of body-rate component `axis` (0-based).
    fn rate_name(self, axis: usize) -> &'static str {
        let names = match self {
            Self::Synchronization => ["Ω₁", "Ω₂", "Ω₃"],
            Self::Tracking => ["ω₁", "ω₂", "ω₃"],
        };
        names.get(axis).copied().unwrap_or("?")
    }
}

/// What a figure shows and how big it is.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Figure width \[px\] (SVG user units).
    pub width: u32,
    /// Height of one panel row \[px\]; the figure is as tall as its rows plus the title.
    pub row_height: u32,
    /// Title over the figure, if any.
    pub title: Option<String>,
    /// Legend labels of the agents; agent `k` is `"agent k"` where missing.
    pub agent_labels: Vec<String>,
    /// Most agents that get a legend; with more, the legend is left out.
    pub max_legend_entries: usize,
    /// What the network metrics measure (titles and axis labels).
    pub metrics: Metrics,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            panels: vec![Panel::Rates, Panel::Disagreement, Panel::Lyapunov],
            width: 1000,
            row_height: 260,
            title: None,
            agent_labels: Vec::new(),
            max_legend_entries: 16,
            metrics: Metrics::Synchronization,
        }
    }
}

impl PlotOptions {
    /// The figure of a run of `scenario`: for a synchronization law the default
    /// panels; for the tracking law the body rates, the attitude tracking error `Ψ`
    /// (3.101), `‖e_ω‖` (3.100) and the Lyapunov function (3.106), labelled as such.
    ///
    /// # Examples
    /// ```
    /// use formation_sim::plot::{Metrics, PlotOptions};
    /// use formation_sim::scenario::{Scenario, bundled};
    /// let s = Scenario::from_toml(bundled("tracking_fuel_depletion").unwrap())?;
    /// assert_eq!(PlotOptions::for_scenario(&s).metrics, Metrics::Tracking);
    /// let s = Scenario::from_toml(bundled("tree13").unwrap())?;
    /// assert_eq!(PlotOptions::for_scenario(&s), PlotOptions::default());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn for_scenario(scenario: &Scenario) -> Self {
        match scenario.law {
            LawSpec::GeometricTracking(_) => Self {
                panels: vec![
                    Panel::Rates,
                    Panel::Disagreement,
                    Panel::RateError,
                    Panel::Lyapunov,
                ],
                metrics: Metrics::Tracking,
                ..Self::default()
            },
            _ => Self::default(),
        }
    }
}

/// Ten distinguishable line colours (Matplotlib's "tab10").
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn colour(index: usize) -> RGBColor {
    COLOURS.get(index % COLOURS.len()).copied().unwrap_or(BLACK)
}

/// Lines of the second ten agents (and every other ten after) are dashed, so that no two
/// of twenty agents look alike.
fn dashed(index: usize) -> bool {
    (index / COLOURS.len()) % 2 == 1
}

/// Dash and gap of a dashed line [px].
const DASH: (u32, u32) = (9, 5);

#[derive(Clone, Copy)]
enum Format {
    Png,
    Svg,
}

/// Draws the figure of `log` described by `options` to `path` (PNG or SVG by extension).
///
/// # Errors
/// [`PlotError::UnsupportedFormat`] for another extension, [`PlotError::BadOption`] for
/// no panels or a zero size, [`PlotError::Draw`] if drawing or writing fails.
pub fn render(
    log: &RunLog,
    path: impl AsRef<Path>,
    options: &PlotOptions,
) -> Result<(), PlotError> {
    let path = path.as_ref();
    let format = match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("png") => Format::Png,
        Some("svg") => Format::Svg,
        _ => {
            return Err(PlotError::UnsupportedFormat {
                path: path.to_path_buf(),
            });
        }
    };
    let bad = |field, value: String, expected| PlotError::BadOption {
        path: path.to_path_buf(),
        field,
        value,
        expected,
    };
    if options.panels.is_empty() {
        return Err(bad("panels", "[]".to_owned(), "at least one panel"));
    }
    if !(200..=20_000).contains(&options.width) {
        return Err(bad("width", options.width.to_string(), "200 to 20000 px"));
    }
    if !(100..=5_000).contains(&options.row_height) {
        return Err(bad(
            "row_height",
            options.row_height.to_string(),
            "100 to 5000 px",
        ));
    }
    register_font().map_err(|()| PlotError::Font {
        path: path.to_path_buf(),
    })?;
    let layout = Layout::new(log, options);
    let size = (options.width, layout.height);
    let draw_error = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    match format {
        Format::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw(&root, log, options, &layout).map_err(|e| draw_error(&e))?;
            root.present().map_err(|e| draw_error(&e))
        }
        Format::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw(&root, log, options, &layout).map_err(|e| draw_error(&e))?;
            root.present().map_err(|e| draw_error(&e))
        }
    }
}

/// Font size of the legend entries [px].
const LEGEND_FONT: u32 = 15;
/// Height of one legend line [px].
const LEGEND_LINE: u32 = 24;
/// Length of the line sample in front of a legend label [px].
const LEGEND_SAMPLE: u32 = 26;
/// Height of the title band [px].
const TITLE_HEIGHT: u32 = 50;

/// Where the parts of a figure go, decided before the backend exists.
struct Layout {
    /// Title band height [px] (0 without a title).
    title: u32,
    /// Legend labels, one per agent; empty for no legend.
    labels: Vec<String>,
    /// Legend entries per line and the width of one entry [px].
    columns: u32,
    entry_width: u32,
    /// Legend band height [px] (0 without a legend).
    legend: u32,
    /// Whole figure height [px].
    height: u32,
}

impl Layout {
    fn new(log: &RunLog, options: &PlotOptions) -> Self {
        let title = if options.title.is_some() {
            TITLE_HEIGHT
        } else {
            0
        };
        let shows_agents = options.panels.contains(&Panel::Rates);
        let labels: Vec<String> = if shows_agents
            && !log.agents.is_empty()
            && log.agents.len() <= options.max_legend_entries
        {
            (0..log.agents.len())
                .map(|k| {
                    options
                        .agent_labels
                        .get(k)
                        .cloned()
                        .unwrap_or_else(|| format!("agent {k}"))
                })
                .collect()
        } else {
            Vec::new()
        };
        let font = ("sans-serif", LEGEND_FONT).into_font();
        let widest = labels
            .iter()
            .map(|l| font.box_size(l).map_or(8 * LEGEND_FONT, |(w, _)| w))
            .max()
            .unwrap_or(0);
        let entry_width = widest + LEGEND_SAMPLE + 24;
        let columns = ((options.width.saturating_sub(40)) / entry_width.max(1)).max(1);
        let count = u32::try_from(labels.len()).unwrap_or(u32::MAX);
        let lines = count.div_ceil(columns);
        let legend = if lines == 0 {
            0
        } else {
            lines * LEGEND_LINE + 12
        };
        let rows: u32 = options.panels.iter().map(|p| p.rows()).sum();
        Self {
            title,
            labels,
            columns,
            entry_width,
            legend,
            height: title + legend + rows * options.row_height,
        }
    }
}

fn register_font() -> Result<(), ()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok { Ok(()) } else { Err(()) }
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// One line of a panel: colour index, points.
struct Series {
    colour: usize,
    points: Vec<(f64, f64)>,
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    log: &RunLog,
    options: &PlotOptions,
    layout: &Layout,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (title, rest) = root.split_vertically(layout.title);
    if let Some(text) = &options.title {
        let style = TextStyle::from(("sans-serif", 28)).pos(Pos::new(HPos::Center, VPos::Center));
        let x = i32::try_from(options.width / 2).unwrap_or(0);
        let y = i32::try_from(layout.title / 2).unwrap_or(0);
        title.draw_text(text, &style, (x, y))?;
    }
    let (legend, area) = rest.split_vertically(layout.legend);
    draw_legend(&legend, layout)?;
    let rows: u32 = options.panels.iter().map(|p| p.rows()).sum();
    let row_count = usize::try_from(rows).unwrap_or(usize::MAX);
    let cells = area.split_evenly((row_count, 1));
    let mut cells = cells.iter();
    for panel in &options.panels {
        match panel {
            Panel::Rates => {
                for axis in 0..3 {
                    let name = options.metrics.rate_name(axis);
                    let series = log
                        .agents
                        .iter()
                        .enumerate()
                        .map(|(k, samples)| Series {
                            colour: k,
                            points: samples
                                .iter()
                                .map(|s| (s.time, s.omega.get(axis).copied().unwrap_or(f64::NAN)))
                                .collect(),
                        })
                        .collect::<Vec<_>>();
                    if let Some(cell) = cells.next() {
                        let y_desc = format!("{name} [rad/s]");
                        let caption = format!("Body rate {name}");
                        draw_panel(cell, &caption, &y_desc, &series)?;
                    }
                }
            }
            Panel::Disagreement | Panel::RateError | Panel::Lyapunov => {
                let (caption, y_desc) = options.metrics.network_labels(*panel);
                let value: fn(&crate::sample::NetworkSample) -> f64 = match panel {
                    Panel::Disagreement => |n| n.disagreement,
                    Panel::RateError => |n| n.rate_error,
                    _ => |n| n.lyapunov,
                };
                let series = [Series {
                    colour: 0,
                    points: log.network.iter().map(|n| (n.time, value(n))).collect(),
                }];
                if let Some(cell) = cells.next() {
                    draw_panel(cell, caption, y_desc, &series)?;
                }
            }
        }
    }
    Ok(())
}

/// The finite range of values, widened when flat or empty.
fn range(values: impl Iterator<Item = f64>, pad_fraction: f64) -> Range<f64> {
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

/// Splits a polyline at non-finite points.
fn finite_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points
        .split(|(t, v)| !(t.is_finite() && v.is_finite()))
        .filter(|run| !run.is_empty())
}

fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    caption: &str,
    y_desc: &str,
    series: &[Series],
) -> DrawResult<DB> {
    let all = || series.iter().flat_map(|s| s.points.iter());
    let x = range(all().map(|p| p.0), 0.0);
    let y = range(all().map(|p| p.1), 0.05);
    let empty = all().all(|(t, v)| !(t.is_finite() && v.is_finite()));
    let caption = if empty {
        format!("{caption} (no data)")
    } else {
        caption.to_owned()
    };
    let mut chart = ChartBuilder::on(cell)
        .caption(caption, ("sans-serif", 20))
        .margin(10)
        .margin_right(35)
        .x_label_area_size(42)
        .y_label_area_size(75)
        .build_cartesian_2d(x.clone(), y.clone())?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_desc)
        .axis_desc_style(("sans-serif", 17))
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .max_light_lines(1)
        .x_labels(10)
        .y_labels(6)
        .draw()?;
    chart.plotting_area().draw(&Rectangle::new(
        [(x.start, y.start), (x.end, y.end)],
        ShapeStyle::from(&RGBColor(90, 90, 90)).stroke_width(1),
    ))?;
    for s in series {
        let style = ShapeStyle::from(&colour(s.colour)).stroke_width(2);
        for run in finite_runs(&s.points) {
            if dashed(s.colour) {
                let points = run.iter().copied();
                chart.draw_series(DashedLineSeries::new(points, DASH.0, DASH.1, style))?;
            } else {
                chart.draw_series(LineSeries::new(run.iter().copied(), style))?;
            }
        }
    }
    Ok(())
}

/// The agents' legend: a band of entries (line sample, label), wrapped into lines.
fn draw_legend<DB: DrawingBackend>(
    band: &DrawingArea<DB, Shift>,
    layout: &Layout,
) -> DrawResult<DB> {
    if layout.labels.is_empty() {
        return Ok(());
    }
    let font = TextStyle::from(("sans-serif", LEGEND_FONT)).pos(Pos::new(HPos::Left, VPos::Center));
    let px = |v: u32| i32::try_from(v).unwrap_or(i32::MAX);
    let total = px(layout
        .columns
        .min(u32::try_from(layout.labels.len()).unwrap_or(u32::MAX))
        * layout.entry_width);
    let (width, _) = band.dim_in_pixel();
    let left = (px(width) - total).max(0) / 2;
    for ((k, label), index) in layout.labels.iter().enumerate().zip(0u32..) {
        let (line, column) = (index / layout.columns, index % layout.columns);
        let x = left + px(column * layout.entry_width);
        let y = px(6 + line * LEGEND_LINE + LEGEND_LINE / 2);
        let style = ShapeStyle::from(&colour(k)).stroke_width(3);
        if dashed(k) {
            let dash = px(DASH.0);
            let step = px(DASH.0 + DASH.1);
            for start in (0..px(LEGEND_SAMPLE)).step_by(usize::try_from(step).unwrap_or(1)) {
                let end = (start + dash).min(px(LEGEND_SAMPLE));
                band.draw(&PathElement::new(vec![(x + start, y), (x + end, y)], style))?;
            }
        } else {
            band.draw(&PathElement::new(
                vec![(x, y), (x + px(LEGEND_SAMPLE), y)],
                style,
            ))?;
        }
        band.draw_text(label, &font, (x + px(LEGEND_SAMPLE) + 8, y))?;
    }
    Ok(())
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

    #[test]
    fn unknown_extension_is_refused() {
        let e = render(&RunLog::default(), "figure.jpg", &PlotOptions::default()).unwrap_err();
        assert!(matches!(e, PlotError::UnsupportedFormat { .. }));
        assert!(e.to_string().contains("figure.jpg"), "{e}");
    }

    #[test]
    fn no_panels_is_refused() {
        let options = PlotOptions {
            panels: Vec::new(),
            ..PlotOptions::default()
        };
        let e = render(&RunLog::default(), "figure.svg", &options).unwrap_err();
        assert!(matches!(
            e,
            PlotError::BadOption {
                field: "panels",
                ..
            }
        ));
    }
}

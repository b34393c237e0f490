//! Figures of a run, as PNG or SVG.
//!
//! [`render`] stacks the panels of the agent kind ([`Layout::panels`]) in one figure:
//! a word of every agent against time (body rates, positions, headings), a network
//! metric against time (disagreement, the law's Lyapunov function), or the agents'
//! paths in a plane, bare or over the contour lines of a map the kind supplies (the
//! field its agents sense), at one scale on both axes (a metre spans as many pixels
//! across as up, so an orbit is drawn round). The format follows the file's extension
//! (`.png` or `.svg`).
//!
//! The data come from a [`PlotBuffer`], the run's hooks that keep what the panels need
//! within a fixed budget (at most [`PlotBuffer::MAX_POINTS`] instants, thinned by two
//! whenever it fills, and the first [`PlotBuffer::MAX_AGENTS`] agents), so a long run
//! or a large network plots in bounded memory.
//!
//! Text is laid out and rasterised with DejaVu Sans, which is compiled into the crate
//! (its licence is in `assets/fonts/LICENSE-DejaVu.txt`), so figures render the same on a
//! machine with no fonts installed. SVG files name the font family `sans-serif`.
//!
//! Non-finite values (a diverging run) break the lines instead of spoiling the axes.
//!
//! # Examples
//! ```
//! use formation_sim::plot::{self, PlotBuffer, PlotOptions};
//! use formation_sim::runner::Runner;
//! use formation_sim::scenario::{Scenario, bundled};
//!
//! let mut scenario = Scenario::from_toml(bundled("tree13").unwrap())?;
//! scenario.duration = 0.5;
//! let runner = Runner::new(scenario)?;
//! let mut buffer = PlotBuffer::new(runner.layout());
//! runner.run(&mut buffer)?;
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("run.svg");
//! plot::render(&buffer, &path, &PlotOptions::default())?;
//! assert!(std::fs::read_to_string(&path)?.contains("Attitude disagreement"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::kinds::{Backdrop, Layout, Panel, Word};

mod axes;
mod contours;
use crate::runner::RunHooks;
use crate::sample::{AgentSample, Event, NetworkSample, RunLog};
use axes::{equal_scale, finite_runs, range};
use contours::draw_backdrop;

mod space;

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

/// What a figure shows, kept as a run streams by, within a fixed budget.
#[derive(Clone, Debug)]
pub struct PlotBuffer {
    layout: Layout,
    /// The words the panels read.
    words: Vec<Word>,
    /// Times of the kept instants.
    times: Vec<f64>,
    /// Per kept instant, per metric.
    network: Vec<Vec<f64>>,
    /// Per plotted agent, per kept instant, the words (NaN where the agent had no sample).
    agents: Vec<Vec<Vec<f64>>>,
    /// Keep every `stride`-th instant.
    stride: u64,
    seen: u64,
    agent_count: usize,
}

impl PlotBuffer {
    /// Most instants kept: past it, every other one is dropped and the stride doubles.
    pub const MAX_POINTS: usize = 4096;
    /// Most agents drawn.
    pub const MAX_AGENTS: usize = 64;

    /// A buffer for the panels of `layout`.
    pub fn new(layout: &Layout) -> Self {
        let mut words = Vec::new();
        for p in &layout.panels {
            match p {
                Panel::Agents { word, .. } => words.push(*word),
                Panel::Plane { x, y, .. } | Panel::Map { x, y, .. } => {
                    words.push(*x);
                    words.push(*y);
                }
                Panel::Metric(_) => {}
                Panel::Space { x, y, z, .. } => words.extend([*x, *y, *z]),
            }
        }
        words.dedup();
        Self {
            layout: layout.clone(),
            words,
            times: Vec::new(),
            network: Vec::new(),
            agents: Vec::new(),
            stride: 1,
            seen: 0,
            agent_count: 0,
        }
    }

    /// A buffer filled from a whole run log.
    pub fn from_log(layout: &Layout, log: &RunLog) -> Self {
        let mut b = Self::new(layout);
        for (i, net) in log.network.iter().enumerate() {
            let samples: Vec<AgentSample> = log
                .agents
                .iter()
                .filter_map(|series| series.get(i).cloned())
                .filter(|s| s.time.total_cmp(&net.time).is_eq())
                .collect();
            b.agent_count = b.agent_count.max(log.agents.len());
            b.instant(&samples, net);
        }
        b
    }

    /// The layout the buffer was made for.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    fn thin(&mut self) {
        fn every_other<T>(v: &mut Vec<T>) {
            let mut i = 0;
            v.retain(|_| {
                i += 1;
                (i - 1) % 2 == 0
            });
        }
        every_other(&mut self.times);
        every_other(&mut self.network);
        for a in &mut self.agents {
            every_other(a);
        }
        self.stride *= 2;
    }

    /// Agent `k`'s points of the words at `w` (indices into the kept words).
    fn points(&self, k: usize, w: [usize; 3]) -> Vec<[f64; 3]> {
        self.agents.get(k).map_or_else(Vec::new, |rows| {
            rows.iter()
                .map(|row| w.map(|i| row.get(i).copied().unwrap_or(f64::NAN)))
                .collect()
        })
    }

    fn word_series(&self, k: usize, w: usize) -> Vec<(f64, f64)> {
        self.agents.get(k).map_or_else(Vec::new, |rows| {
            self.times
                .iter()
                .zip(rows)
                .map(|(t, row)| (*t, row.get(w).copied().unwrap_or(f64::NAN)))
                .collect()
        })
    }
}

impl RunHooks for PlotBuffer {
    fn instant(&mut self, agents: &[AgentSample], network: &NetworkSample) {
        let keep = self.seen.is_multiple_of(self.stride);
        self.seen += 1;
        if let Some(last) = agents.last() {
            self.agent_count = self.agent_count.max(last.agent as usize + 1);
        }
        if !keep {
            return;
        }
        let plotted = self.agent_count.min(Self::MAX_AGENTS);
        while self.agents.len() < plotted {
            self.agents
                .push(vec![vec![f64::NAN; self.words.len()]; self.times.len()]);
        }
        self.times.push(network.time);
        self.network.push(network.values.clone());
        let nan = vec![f64::NAN; self.words.len()];
        for row in &mut self.agents {
            row.push(nan.clone());
        }
        for s in agents {
            if let Some(row) = self
                .agents
                .get_mut(s.agent as usize)
                .and_then(|a| a.last_mut())
            {
                for (slot, w) in row.iter_mut().zip(&self.words) {
                    *slot = w.of(s).unwrap_or(f64::NAN);
                }
            }
        }
        if self.times.len() > Self::MAX_POINTS {
            self.thin();
        }
    }

    fn event(&mut self, _event: &Event) {}
}

/// How big a figure is and what it says.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Panels, top to bottom; `None`: the kind's own ([`Layout::panels`]).
    pub panels: Option<Vec<Panel>>,
    /// Figure width \[px\] (SVG user units).
    pub width: u32,
    /// Height of one panel \[px\]; the figure is as tall as its panels plus the title.
    pub row_height: u32,
    /// Title over the figure, if any.
    pub title: Option<String>,
    /// Legend labels of the agents; agent `k` is `"agent k"` where missing.
    pub agent_labels: Vec<String>,
    /// Most agents that get a legend; with more, the legend is left out.
    pub max_legend_entries: usize,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            panels: None,
            width: 1000,
            row_height: 260,
            title: None,
            agent_labels: Vec::new(),
            max_legend_entries: 16,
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

/// Points of a line above which it is drawn 1 px wide.
const DENSE: usize = 1500;

/// Dash and gap of a dashed line [px].
const DASH: (u32, u32) = (9, 5);

#[derive(Clone, Copy)]
enum Format {
    Png,
    Svg,
}

/// Draws the figure of `data` described by `options` to `path` (PNG or SVG by extension).
///
/// # Errors
/// [`PlotError::UnsupportedFormat`] for another extension, [`PlotError::BadOption`] for
/// no panels or a zero size, [`PlotError::Draw`] if drawing or writing fails.
pub fn render(
    data: &PlotBuffer,
    path: impl AsRef<Path>,
    options: &PlotOptions,
) -> Result<(), PlotError> {
    let path = path.as_ref();
    check_path(path)?;
    let format = match extension(path).as_deref() {
        Some("png") => Format::Png,
        _ => Format::Svg,
    };
    let bad = |field, value: String, expected| PlotError::BadOption {
        path: path.to_path_buf(),
        field,
        value,
        expected,
    };
    let panels = options.panels.as_ref().unwrap_or(&data.layout.panels);
    if panels.is_empty() {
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
    let frame = Frame::new(data, panels, options);
    let size = (options.width, frame.height);
    let draw_error = |e: &dyn std::fmt::Display| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    match format {
        Format::Png => {
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw(&root, data, panels, options, &frame).map_err(|e| draw_error(&e))?;
            root.present().map_err(|e| draw_error(&e))
        }
        Format::Svg => {
            let root = SVGBackend::new(path, size).into_drawing_area();
            draw(&root, data, panels, options, &frame).map_err(|e| draw_error(&e))?;
            root.present().map_err(|e| draw_error(&e))
        }
    }
}

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// Checks that `path` names a figure this module can write (`.png` or `.svg`), before a
/// run spends any time.
///
/// # Errors
/// [`PlotError::UnsupportedFormat`] for another extension.
pub fn check_path(path: &Path) -> Result<(), PlotError> {
    match extension(path).as_deref() {
        Some("png" | "svg") => Ok(()),
        _ => Err(PlotError::UnsupportedFormat {
            path: path.to_path_buf(),
        }),
    }
}

/// Where the parts of a figure go, decided before the backend exists.
struct Frame {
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

impl Frame {
    fn new(data: &PlotBuffer, panels: &[Panel], options: &PlotOptions) -> Self {
        let title = if options.title.is_some() {
            TITLE_HEIGHT
        } else {
            0
        };
        let shows_agents = panels.iter().any(|p| !matches!(p, Panel::Metric(_)));
        let n = data.agents.len();
        let labels: Vec<String> = if shows_agents && n > 0 && n <= options.max_legend_entries {
            (0..n)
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
        let rows: u32 = panels.iter().map(rows_of).sum();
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

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// One line of a panel: colour index, points.
struct Series {
    colour: usize,
    points: Vec<(f64, f64)>,
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    data: &PlotBuffer,
    panels: &[Panel],
    options: &PlotOptions,
    frame: &Frame,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let (title, rest) = root.split_vertically(frame.title);
    if let Some(text) = &options.title {
        let style = TextStyle::from(("sans-serif", 28)).pos(Pos::new(HPos::Center, VPos::Center));
        let x = i32::try_from(options.width / 2).unwrap_or(0);
        let y = i32::try_from(frame.title / 2).unwrap_or(0);
        title.draw_text(text, &style, (x, y))?;
    }
    let (legend, area) = rest.split_vertically(frame.legend);
    draw_legend(&legend, frame)?;
    let mut cells = Vec::with_capacity(panels.len());
    let mut rest = area;
    for p in panels {
        let (cell, below) = rest.split_vertically(rows_of(p) * options.row_height);
        cells.push(cell);
        rest = below;
    }
    let index = |w: &Word| data.words.iter().position(|x| x == w);
    for (panel, cell) in panels.iter().zip(cells.iter()) {
        match panel {
            Panel::Agents { title, label, word } => {
                let series: Vec<Series> = (0..data.agents.len())
                    .map(|k| Series {
                        colour: k,
                        points: index(word).map_or_else(Vec::new, |w| data.word_series(k, w)),
                    })
                    .collect();
                draw_panel(cell, title, ("t [s]", label), &series, None, Scale::Free)?;
            }
            Panel::Metric(m) => {
                let (title, label) = data
                    .layout
                    .metrics
                    .get(*m)
                    .map_or(("?", ""), |x| (x.title.as_str(), x.label.as_str()));
                let series = [Series {
                    colour: 0,
                    points: data
                        .times
                        .iter()
                        .zip(&data.network)
                        .map(|(t, v)| (*t, v.get(*m).copied().unwrap_or(f64::NAN)))
                        .collect(),
                }];
                draw_panel(cell, title, ("t [s]", label), &series, None, Scale::Free)?;
            }
            Panel::Plane { title, x, y, label } => {
                let series = paths(data, index(x), index(y));
                draw_panel(
                    cell,
                    title,
                    (&format!("x {label}"), &format!("y {label}")),
                    &series,
                    None,
                    Scale::Equal,
                )?;
            }
            Panel::Map {
                title,
                x,
                y,
                labels: [x_label, y_label],
                backdrop,
            } => {
                let series = paths(data, index(x), index(y));
                draw_panel(
                    cell,
                    title,
                    (x_label, y_label),
                    &series,
                    backdrop.as_ref(),
                    Scale::Equal,
                )?;
            }
            Panel::Space {
                title,
                x,
                y,
                z,
                label,
                shape,
            } => {
                let paths: Vec<Vec<[f64; 3]>> = match (index(x), index(y), index(z)) {
                    (Some(a), Some(b), Some(c)) => (0..data.agents.len())
                        .map(|k| data.points(k, [a, b, c]))
                        .collect(),
                    _ => Vec::new(),
                };
                space::draw(cell, title, label, &paths, shape)?;
            }
        }
    }
    Ok(())
}

/// Every plotted agent's path through the words at `x` and `y` of the buffer.
fn paths(data: &PlotBuffer, x: Option<usize>, y: Option<usize>) -> Vec<Series> {
    (0..data.agents.len())
        .map(|k| {
            let (xs, ys) = match (x, y) {
                (Some(a), Some(b)) => (data.word_series(k, a), data.word_series(k, b)),
                _ => (Vec::new(), Vec::new()),
            };
            Series {
                colour: k,
                points: xs.iter().zip(&ys).map(|(a, b)| (a.1, b.1)).collect(),
            }
        })
        .collect()
}

/// The rows a panel takes: two for a view in space, one for the others.
fn rows_of(panel: &Panel) -> u32 {
    if matches!(panel, Panel::Space { .. }) {
        2
    } else {
        1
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

fn register_font() -> Result<(), ()> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok { Ok(()) } else { Err(()) }
}

/// How a panel scales its axes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Scale {
    /// Each axis spans its own data (a value against time).
    Free,
    /// One unit spans as many pixels on either axis (a view of a plane).
    Equal,
}

fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    caption: &str,
    (x_desc, y_desc): (&str, &str),
    series: &[Series],
    backdrop: Option<&Backdrop>,
    scale: Scale,
) -> DrawResult<DB> {
    let all = || series.iter().flat_map(|s| s.points.iter());
    let mark = backdrop.and_then(|b| b.mark).map(|[a, b]| (a, b));
    // A map is shown with a margin around the paths (and its mark).
    let pad = if backdrop.is_some() { 0.1 } else { 0.0 };
    let x = range(all().map(|p| p.0).chain(mark.map(|m| m.0)), pad);
    let y = range(all().map(|p| p.1).chain(mark.map(|m| m.1)), 0.05 + pad);
    let empty = all().all(|(t, v)| !(t.is_finite() && v.is_finite()));
    let caption = if empty {
        format!("{caption} (no data)")
    } else {
        caption.to_owned()
    };
    // The frame and the caption first, so that the chart can be built twice (the
    // second time at the ranges that fit its plotting area's pixels) without drawing
    // anything twice.
    let area = cell
        .margin(10, 10, 10, 35)
        .titled(&caption, ("sans-serif", 20))?;
    let mut builder = ChartBuilder::on(&area);
    builder.x_label_area_size(42).y_label_area_size(75);
    let (x, y) = match scale {
        Scale::Free => (x, y),
        Scale::Equal => {
            let probe = builder.build_cartesian_2d(x.clone(), y.clone())?;
            equal_scale(x, y, probe.plotting_area().dim_in_pixel())
        }
    };
    let mut chart = builder.build_cartesian_2d(x.clone(), y.clone())?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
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
    if let Some(b) = backdrop {
        draw_backdrop(&mut chart, b, &x, &y)?;
    }
    for s in series {
        // A dense, noisy line drawn thick gets spikes at its sharp corners in a bitmap
        // (the joins of a wide polyline); thin lines have none.
        let width = if s.points.len() > DENSE { 1 } else { 2 };
        let style = ShapeStyle::from(&colour(s.colour)).stroke_width(width);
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
    layout: &Frame,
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
    fn unknown_extension_is_refused() {
        let b = PlotBuffer::new(&Layout::default());
        let e = render(&b, "figure.jpg", &PlotOptions::default()).unwrap_err();
        assert!(matches!(e, PlotError::UnsupportedFormat { .. }));
        assert!(e.to_string().contains("figure.jpg"), "{e}");
    }

    #[test]
    fn no_panels_is_refused() {
        let b = PlotBuffer::new(&Layout::default());
        let e = render(&b, "figure.svg", &PlotOptions::default()).unwrap_err();
        assert!(matches!(
            e,
            PlotError::BadOption {
                field: "panels",
                ..
            }
        ));
    }

    #[test]
    fn a_long_run_is_thinned_within_the_budget() {
        let layout = Layout {
            metrics: vec![crate::kinds::Metric::new("m", "m", "m")],
            panels: vec![Panel::Metric(0)],
            ..Layout::default()
        };
        let mut b = PlotBuffer::new(&layout);
        for i in 0..100_000_u32 {
            let t = f64::from(i);
            b.instant(
                &[],
                &NetworkSample {
                    time: t,
                    values: vec![t],
                },
            );
        }
        assert!(b.times.len() <= PlotBuffer::MAX_POINTS);
        assert!(b.times.len() > PlotBuffer::MAX_POINTS / 2);
        assert_eq!(b.times.first(), Some(&0.0));
        // evenly spaced
        let d = b.times[1] - b.times[0];
        assert!(b.times.windows(2).all(|w| (w[1] - w[0] - d).abs() < 1e-9));
    }
}

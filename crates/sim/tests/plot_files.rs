//! Figures are written as PNG and SVG with the thesis's panels.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    reason = "test helpers may fail loudly"
)]

#[allow(dead_code, reason = "shared with the example and other tests")]
mod record_support;

use std::path::Path;

use formation_sim::kinds::Panel;
use formation_sim::plot::{self, PlotBuffer, PlotError, PlotOptions};
use record_support::synthetic::{
    synthetic_layout, synthetic_log, synthetic_log_sized, synthetic_plot,
};

/// Decodes a PNG: (width, height, RGB(A) pixels, bytes per pixel).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf, info.color_type.samples())
}

fn has_colour(pixels: &[u8], samples: usize, rgb: [u8; 3]) -> bool {
    pixels.chunks_exact(samples).any(|p| p[..3] == rgb)
}

#[test]
fn given_a_run_when_plotted_to_png_then_it_decodes_at_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.png");
    let options = PlotOptions::default();
    plot::render(&synthetic_plot(&synthetic_log()), &path, &options).unwrap();
    let (w, h, pixels, samples) = decode_png(&path);
    assert_eq!(w, options.width);
    // Three rate panels, disagreement, Lyapunov, and one line of legend above them.
    let legend = h - 5 * options.row_height;
    assert!((20..60).contains(&legend), "legend band {legend} px");
    // The three agents' lines are drawn in their colours, and text in black.
    for rgb in [[31, 119, 180], [255, 127, 14], [44, 160, 44], [0, 0, 0]] {
        assert!(
            has_colour(&pixels, samples, rgb),
            "no pixel of colour {rgb:?}"
        );
    }
}

#[test]
fn given_a_run_when_plotted_to_svg_then_it_has_the_panels_axes_and_legend() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.SVG");
    let options = PlotOptions {
        title: Some("Three craft".to_owned()),
        agent_labels: vec!["leader".to_owned()],
        ..PlotOptions::default()
    };
    plot::render(&synthetic_plot(&synthetic_log()), &path, &options).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.starts_with("<svg"));
    for text in [
        "Three craft",
        "Body rate Ω₁",
        "Body rate Ω₂",
        "Body rate Ω₃",
        "Ω₁ [rad/s]",
        "t [s]",
        "Attitude disagreement",
        "Lyapunov function",
        "leader",
        "agent 1",
        "agent 2",
    ] {
        assert!(svg.contains(text), "the SVG lacks {text:?}");
    }
    assert!(svg.matches("<polyline").count() >= 3 * 3 + 2);
}

#[test]
fn given_one_panel_then_the_figure_is_one_row_tall() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("disagreement.png");
    let options = PlotOptions {
        panels: Some(vec![Panel::Metric(
            synthetic_layout().metric("disagreement").unwrap(),
        )]),
        width: 640,
        row_height: 300,
        ..PlotOptions::default()
    };
    plot::render(&synthetic_plot(&synthetic_log()), &path, &options).unwrap();
    let (w, h, _, _) = decode_png(&path);
    assert_eq!((w, h), (640, 300));
}

#[test]
fn given_thirteen_agents_then_the_legend_wraps_over_lines() {
    let dir = tempfile::tempdir().unwrap();
    let (three, thirteen) = (dir.path().join("3.png"), dir.path().join("13.png"));
    let options = PlotOptions {
        width: 600,
        ..PlotOptions::default()
    };
    plot::render(
        &synthetic_plot(&synthetic_log_sized(3, 30)),
        &three,
        &options,
    )
    .unwrap();
    plot::render(
        &synthetic_plot(&synthetic_log_sized(13, 30)),
        &thirteen,
        &options,
    )
    .unwrap();
    let (_, h3, _, _) = decode_png(&three);
    let (_, h13, _, _) = decode_png(&thirteen);
    assert!(
        h13 > h3,
        "13 agents need more legend lines in 600 px than 3"
    );
}

#[test]
fn given_many_agents_then_the_legend_is_left_out() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("many.svg");
    plot::render(
        &synthetic_plot(&synthetic_log_sized(20, 30)),
        &path,
        &PlotOptions::default(),
    )
    .unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(!svg.contains("agent 19"));
    assert!(svg.contains("Body rate Ω₃"));
}

#[test]
fn given_non_finite_values_or_no_data_then_the_figure_is_still_drawn() {
    let dir = tempfile::tempdir().unwrap();
    // A diverged agent (non-finite rates) and no finite network value at all.
    let mut log = synthetic_log();
    log.agents[1][40].state[4..7].copy_from_slice(&[f64::NAN, f64::INFINITY, f64::NAN]);
    for n in &mut log.network {
        n.values.fill(f64::NAN);
    }
    let path = dir.path().join("diverged.svg");
    plot::render(&synthetic_plot(&log), &path, &PlotOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    assert!(svg.contains("Attitude disagreement (no data)"));
    assert!(svg.contains("Body rate Ω₁") && !svg.contains("Body rate Ω₁ (no data)"));
    assert!(!svg.contains("NaN"));
    // A run that never sampled: every panel says so.
    let path = dir.path().join("empty.svg");
    let empty = PlotBuffer::new(&synthetic_layout());
    plot::render(&empty, &path, &PlotOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    for title in ["Body rate Ω₃", "Attitude disagreement", "Lyapunov function"] {
        assert!(svg.contains(&format!("{title} (no data)")), "{title}");
    }
}

#[test]
fn given_a_bad_size_or_directory_then_the_error_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let options = PlotOptions {
        width: 0,
        ..PlotOptions::default()
    };
    let e = plot::render(
        &synthetic_plot(&synthetic_log()),
        dir.path().join("a.png"),
        &options,
    )
    .unwrap_err();
    assert!(
        matches!(e, PlotError::BadOption { field: "width", .. }),
        "{e}"
    );
    assert!(e.to_string().contains("a.png"));
    let missing = dir.path().join("missing").join("b.png");
    let e = plot::render(
        &synthetic_plot(&synthetic_log()),
        &missing,
        &PlotOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, PlotError::Draw { .. }), "{e}");
    assert!(e.to_string().contains("b.png"), "{e}");
}

#[test]
#[ignore = "writes figures for a person to look at: FORMATION_FIGURE_DIR=dir"]
fn write_figures_for_inspection() {
    let dir = std::path::PathBuf::from(std::env::var_os("FORMATION_FIGURE_DIR").unwrap());
    let options = PlotOptions {
        title: Some("Thirteen agents".to_owned()),
        ..PlotOptions::default()
    };
    plot::render(
        &synthetic_plot(&synthetic_log_sized(13, 200)),
        dir.join("thirteen.png"),
        &options,
    )
    .unwrap();
    plot::render(
        &synthetic_plot(&synthetic_log_sized(13, 200)),
        dir.join("thirteen.svg"),
        &options,
    )
    .unwrap();
}

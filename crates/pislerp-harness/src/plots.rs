//! The PNG plots of `pislerp run`: yaw, pitch and roll error against time for gyro-only and the
//! filter (the paper's figures 5-7), the flight track, and a histogram of the total error.
//!
//! Long series are reduced to the minimum and maximum of each pixel column before drawing, so a
//! 180,000-sample flight plots fast and keeps every spike visible.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::drive::EstimatorRun;
use crate::error::CliError;
use crate::io::replace_atomically;
use crate::metrics::attitude_error;
use crate::scenario::Scenario;

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`), embedded so plots have
/// text on machines without system fonts.
pub(crate) const FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 500;
const COLOURS: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 90, 200),
    RGBColor(30, 150, 60),
    RGBColor(150, 60, 170),
    RGBColor(230, 130, 0),
    RGBColor(90, 90, 90),
];

fn plot_error(e: impl std::fmt::Display, path: &Path) -> CliError {
    CliError::new(format!("{}: cannot draw the plot: {e}", path.display()))
}

/// Min/max envelope of `(x, y)` in `columns` buckets of x, as a polyline through both.
fn envelope(points: &[(f64, f64)], columns: usize) -> Vec<(f64, f64)> {
    if points.len() <= 2 * columns {
        return points.to_vec();
    }
    let per = points.len().div_ceil(columns);
    let mut out = Vec::with_capacity(2 * columns);
    for chunk in points.chunks(per) {
        let (mut lo, mut hi) = (chunk[0], chunk[0]);
        for p in chunk {
            if p.1 < lo.1 {
                lo = *p;
            }
            if p.1 > hi.1 {
                hi = *p;
            }
        }
        if lo.0 <= hi.0 {
            out.extend([lo, hi]);
        } else {
            out.extend([hi, lo]);
        }
    }
    out
}

/// Writes `error_roll.png`, `error_pitch.png`, `error_yaw.png`, `track.png` and
/// `error_histogram.png` into `dir`.
/// The files [`write_all`] writes into its directory.
pub const PLOT_FILES: [&str; 5] =
    ["error_yaw.png", "error_pitch.png", "error_roll.png", "track.png", "error_histogram.png"];

/// Writes the plots of [`PLOT_FILES`] into `dir`, each atomically (drawn into a temporary file
/// renamed into place: [`replace_atomically`]).
pub fn write_all(dir: &Path, scenario: &Scenario, runs: &[EstimatorRun]) -> Result<(), CliError> {
    // Registering twice (several runs in one process) is harmless; failure means no text.
    let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    let shown: Vec<&EstimatorRun> = {
        let pick: Vec<&EstimatorRun> =
            runs.iter().filter(|r| r.label == "gyro-only" || r.label == "pi-slerp").collect();
        if pick.is_empty() { runs.iter().take(2).collect() } else { pick }
    };
    let t_min: Vec<f64> = scenario.rows.iter().map(|r| r.t_s / 60.0).collect();
    let errors: Vec<Vec<[f64; 4]>> = shown
        .iter()
        .map(|run| {
            run.estimates
                .iter()
                .zip(&scenario.rows)
                .map(|(q, r)| {
                    let e = attitude_error(*q, r.truth.unwrap_or(*q));
                    [e.roll_deg, e.pitch_deg, e.yaw_deg, e.total_deg]
                })
                .collect()
        })
        .collect();
    for (axis, name) in [(2, "yaw"), (1, "pitch"), (0, "roll")] {
        let series: Vec<(String, Vec<(f64, f64)>)> = shown
            .iter()
            .zip(&errors)
            .map(|(run, e)| (run.label.clone(), t_min.iter().zip(e).map(|(t, v)| (*t, v[axis])).collect()))
            .collect();
        let path = dir.join(format!("error_{name}.png"));
        replace_atomically(&path, |tmp| {
            line_chart(
                tmp,
                &format!("{name} error"),
                "time (min)",
                &format!("{name} error (deg)"),
                &series,
                Layout::TimeSeries,
            )
        })?;
    }
    replace_atomically(&dir.join("track.png"), |tmp| track_chart(tmp, scenario))?;
    replace_atomically(&dir.join("error_histogram.png"), |tmp| histogram_chart(tmp, runs, scenario))
}

/// How a series is reduced and scaled before drawing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    /// y against time: min/max envelope per pixel column, independent axis scales.
    TimeSeries,
    /// A path in the plane (the track): every k-th point, equal scales on both axes.
    Path,
}

/// Every `k`-th point (and the last), at most about `max` points.
fn stride(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    let k = points.len().div_ceil(max.max(1)).max(1);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(k).copied().collect();
    if let Some(last) = points.last()
        && out.last() != Some(last)
    {
        out.push(*last);
    }
    out
}

fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
    layout: Layout,
) -> Result<(), CliError> {
    let e = |err| plot_error(err, path);
    let reduced: Vec<(String, Vec<(f64, f64)>)> = series
        .iter()
        .map(|(n, p)| {
            let r = match layout {
                Layout::TimeSeries => envelope(p, WIDTH as usize),
                Layout::Path => stride(p, 8 * WIDTH as usize),
            };
            (n.clone(), r)
        })
        .collect();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (_, pts) in &reduced {
        for &(x, y) in pts.iter().filter(|(x, y)| x.is_finite() && y.is_finite()) {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    if x0 > x1 {
        (x0, x1, y0, y1) = (0.0, 1.0, -1.0, 1.0);
    }
    if layout == Layout::Path {
        // Equal metres per pixel on both axes (plot area about (WIDTH - 100) x (HEIGHT - 100)).
        let (w, h) = (f64::from(WIDTH - 100), f64::from(HEIGHT - 100));
        let scale = ((x1 - x0) / w).max((y1 - y0) / h).max(1e-9);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1, y0, y1) =
            (cx - scale * w / 2.0, cx + scale * w / 2.0, cy - scale * h / 2.0, cy + scale * h / 2.0);
    }
    let pad = ((y1 - y0) * 0.05).max(1e-6);
    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))
        .map_err(e)?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw().map_err(e)?;
    for (i, (name, pts)) in reduced.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(1)))
            .map_err(e)?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(e)?;
    root.present().map_err(e)
}

fn track_chart(path: &Path, scenario: &Scenario) -> Result<(), CliError> {
    let Some(first) = scenario.truth.first() else {
        return Ok(());
    };
    let (lat0, lon0) = (first.lat_deg.to_radians(), first.lon_deg.to_radians());
    // Local flat-Earth north/east offsets, m (WGS84 mean radius: ample for a plot).
    let r = 6_371_000.0;
    let pts: Vec<(f64, f64)> = scenario
        .truth
        .iter()
        .map(|s| ((s.lon_deg.to_radians() - lon0) * lat0.cos() * r, (s.lat_deg.to_radians() - lat0) * r))
        .collect();
    line_chart(path, "flight track", "east (m)", "north (m)", &[("track".to_string(), pts)], Layout::Path)
}

fn histogram_chart(path: &Path, runs: &[EstimatorRun], scenario: &Scenario) -> Result<(), CliError> {
    let e = |err| plot_error(err, path);
    let bins = 60usize;
    let totals: Vec<(String, Vec<f64>)> = runs
        .iter()
        .map(|run| {
            let v = run
                .estimates
                .iter()
                .zip(&scenario.rows)
                .filter_map(|(q, r)| r.truth.map(|t| attitude_error(*q, t).total_deg))
                .collect();
            (run.label.clone(), v)
        })
        .collect();
    // Range: up to the 99th percentile of the filter-like estimators (gyro-only drifts far).
    let mut all: Vec<f64> =
        totals.iter().filter(|(n, _)| n != "gyro-only").flat_map(|(_, v)| v.iter().copied()).collect();
    if all.is_empty() {
        all = totals.iter().flat_map(|(_, v)| v.iter().copied()).collect();
    }
    all.retain(|x| x.is_finite());
    all.sort_by(f64::total_cmp);
    let top = all.get(all.len().saturating_sub(1) * 99 / 100).copied().unwrap_or(1.0).max(1e-6);
    let width = top / bins as f64;
    let counts: Vec<(String, Vec<f64>)> = totals
        .iter()
        .map(|(n, v)| {
            let mut c = vec![0.0; bins];
            for x in v {
                let b = ((x / width) as usize).min(bins - 1);
                c[b] += 1.0;
            }
            let total = v.len().max(1) as f64;
            (n.clone(), c.into_iter().map(|k| 100.0 * k / total).collect())
        })
        .collect();
    let y_max = counts.iter().flat_map(|(_, c)| c.iter().copied()).fold(1.0, f64::max);
    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut chart = ChartBuilder::on(&root)
        .caption("total error distribution (last bin: everything beyond)", ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..top, 0.0..y_max * 1.05)
        .map_err(e)?;
    chart.configure_mesh().x_desc("total error (deg)").y_desc("samples (%)").draw().map_err(e)?;
    for (i, (name, c)) in counts.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let steps =
            c.iter().enumerate().flat_map(|(b, v)| [(b as f64 * width, *v), ((b + 1) as f64 * width, *v)]);
        chart
            .draw_series(LineSeries::new(steps, colour.stroke_width(2)))
            .map_err(e)?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(e)?;
    root.present().map_err(e)
}

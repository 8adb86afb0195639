//! The PNG plots of `pislerp run`: yaw, pitch and roll error against time for gyro-only and the
//! filter (the paper's figures 5-7), the flight track, and a histogram of the total error.
//!
//! Long series are reduced to the minimum and maximum of each pixel column before drawing, so a
//! 180,000-sample flight plots fast and keeps every spike visible.

use std::path::Path;

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use rayon::prelude::*;

use crate::error::CliError;
use crate::estimation::drive::EstimatorRun;
use crate::estimation::metrics::AttitudeError;
use crate::estimation::scoring::Scored;
use crate::io::replace_atomically;
use crate::io::stream::StreamRow;
use crate::scenario::Scenario;

/// DejaVu Sans (Bitstream Vera licence, `assets/DejaVuSans-LICENSE.txt`), embedded so plots have
/// text on machines without system fonts.
pub(crate) const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 500;
const COLOURS: [RGBColor; 10] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 90, 200),
    RGBColor(30, 150, 60),
    RGBColor(150, 60, 170),
    RGBColor(230, 130, 0),
    RGBColor(90, 90, 90),
    RGBColor(0, 170, 190),
    RGBColor(140, 90, 40),
    RGBColor(230, 90, 170),
    RGBColor(150, 150, 20),
];
/// The bottom of the log-scale total-error plot, deg: smaller errors are drawn on it.
const LOG_FLOOR_DEG: f64 = 1e-3;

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

/// The indices of the estimators of the per-axis error plots (the paper's pair): gyro-only and
/// pi-slerp when the run has them, else the first two.
pub fn plotted(runs: &[EstimatorRun]) -> Vec<usize> {
    plotted_labels(&runs.iter().map(|r| r.label.clone()).collect::<Vec<_>>())
}

/// [`plotted`] from the estimators' labels.
pub fn plotted_labels(labels: &[String]) -> Vec<usize> {
    let pick: Vec<usize> =
        (0..labels.len()).filter(|&k| labels[k] == "gyro-only" || labels[k] == "pi-slerp").collect();
    if pick.is_empty() { (0..labels.len().min(2)).collect() } else { pick }
}

/// Axis `axis` of an error (0 roll, 1 pitch, 2 yaw, 3 total), deg.
fn axis_of(e: &AttitudeError, axis: usize) -> f64 {
    [e.roll_deg, e.pitch_deg, e.yaw_deg, e.total_deg][axis]
}

/// `label (RMSE x.xxx deg)` for axis `axis` (0 roll, 1 pitch, 2 yaw, 3 total) of a run.
fn legend(run: &EstimatorRun, axis: usize) -> String {
    match run.stats.map(|s| s.rmse()) {
        Some(r) => format!("{} (RMSE {:.3} deg)", run.label, [r.roll, r.pitch, r.yaw, r.total][axis]),
        None => run.label.clone(),
    }
}

/// The files [`write_all`] writes into its directory.
pub const PLOT_FILES: [&str; 6] = [
    "error_yaw.png",
    "error_pitch.png",
    "error_roll.png",
    "error_total.png",
    "track.png",
    "error_histogram.png",
];

/// Writes into `dir`, each atomically (drawn into a temporary file renamed into place:
/// [`replace_atomically`]), drawn in parallel: `error_yaw.png`, `error_pitch.png`, `error_roll.png`
/// (the [`plotted`] pair against time in minutes, the paper's figures 5-7), `error_total.png`
/// (the total error of every estimator, log scale), `track.png` and `error_histogram.png`.
pub fn write_all(dir: &Path, scenario: &Scenario, runs: &[EstimatorRun]) -> Result<(), CliError> {
    // Registering twice (several runs in one process) is harmless; failure means no text.
    let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    let t_min: Vec<f64> = scenario.rows.iter().map(|r| r.t_s / 60.0).collect();
    let shown = plotted(runs);
    let every: Vec<usize> = (0..runs.len()).collect();
    let series = |axis: usize, of: &[usize]| -> Vec<(String, Vec<(f64, f64)>)> {
        of.iter()
            .map(|&k| {
                let pts = t_min.iter().zip(&runs[k].errors).map(|(t, e)| (*t, axis_of(e, axis))).collect();
                (legend(&runs[k], axis), pts)
            })
            .collect()
    };
    let axis_chart = |axis: usize, name: &str| {
        let path = dir.join(format!("error_{name}.png"));
        let title = format!("{name} error against time");
        replace_atomically(&path, |tmp| {
            line_chart(
                tmp,
                &title,
                "time (min)",
                &format!("{name} error (deg)"),
                &series(axis, &shown),
                Layout::TimeSeries,
            )
        })
    };
    let jobs: Vec<Box<dyn Fn() -> Result<(), CliError> + Send + Sync + '_>> = vec![
        Box::new(|| axis_chart(2, "yaw")),
        Box::new(|| axis_chart(1, "pitch")),
        Box::new(|| axis_chart(0, "roll")),
        Box::new(|| {
            replace_atomically(&dir.join("error_total.png"), |tmp| {
                line_chart(
                    tmp,
                    "total error of every estimator against time",
                    "time (min)",
                    "total error (deg, log scale)",
                    &series(3, &every),
                    Layout::LogTimeSeries,
                )
            })
        }),
        Box::new(|| replace_atomically(&dir.join("track.png"), |tmp| track_chart(tmp, scenario))),
        Box::new(|| replace_atomically(&dir.join("error_histogram.png"), |tmp| histogram_chart(tmp, runs))),
    ];
    jobs.par_iter().map(|job| job()).collect()
}

/// Writes `error_roll.png`, `error_pitch.png` and `error_yaw.png` into `dir`: each run's error
/// against its reference (truth or the log's estimator, as scored) over time in seconds; rows
/// without a scored error are left out.
pub fn write_error_plots(dir: &Path, rows: &[StreamRow], runs: &[(&str, &Scored)]) -> Result<(), CliError> {
    let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    let against = runs.first().map_or("", |(_, s)| s.kind.against());
    for (axis, name) in [(2, "yaw"), (1, "pitch"), (0, "roll")] {
        let series: Vec<(String, Vec<(f64, f64)>)> = runs
            .iter()
            .map(|(label, scored)| {
                let points = rows
                    .iter()
                    .zip(&scored.errors)
                    .filter_map(|(r, e)| {
                        let e = e.as_ref()?;
                        Some((r.t_s, [e.roll_deg, e.pitch_deg, e.yaw_deg][axis]))
                    })
                    .collect();
                (label.to_string(), points)
            })
            .collect();
        let path = dir.join(format!("error_{name}.png"));
        replace_atomically(&path, |tmp| {
            line_chart(
                tmp,
                &format!("{name} error {against}"),
                "time (s)",
                &format!("{name} error (deg)"),
                &series,
                Layout::TimeSeries,
            )
        })?;
    }
    Ok(())
}

/// How a series is reduced and scaled before drawing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Layout {
    /// y against time: min/max envelope per pixel column, independent axis scales.
    TimeSeries,
    /// As `TimeSeries` with a logarithmic y axis (values below [`LOG_FLOOR_DEG`] drawn there).
    LogTimeSeries,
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
                Layout::LogTimeSeries => {
                    let floored: Vec<(f64, f64)> =
                        p.iter().map(|&(x, y)| (x, y.max(LOG_FLOOR_DEG))).collect();
                    envelope(&floored, WIDTH as usize)
                }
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
    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut builder = ChartBuilder::on(&root);
    builder.caption(title, ("sans-serif", 24)).margin(12).x_label_area_size(40).y_label_area_size(70);
    let x_range = x0..x1.max(x0 + 1e-9);
    if layout == Layout::LogTimeSeries {
        let (lo, hi) = (y0.max(LOG_FLOOR_DEG), y1.max(10.0 * LOG_FLOOR_DEG));
        let mut chart = builder.build_cartesian_2d(x_range, (lo / 1.2..hi * 1.2).log_scale()).map_err(e)?;
        draw_lines(&mut chart, &reduced, x_label, y_label, path)?;
    } else {
        let pad = ((y1 - y0) * 0.05).max(1e-6);
        let mut chart = builder.build_cartesian_2d(x_range, (y0 - pad)..(y1 + pad)).map_err(e)?;
        draw_lines(&mut chart, &reduced, x_label, y_label, path)?;
    }
    root.present().map_err(e)
}

/// The mesh, one line per series and the legend, on a chart with any y scale.
fn draw_lines<'a, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    series: &[(String, Vec<(f64, f64)>)],
    x_label: &str,
    y_label: &str,
    path: &Path,
) -> Result<(), CliError>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |err| plot_error(err, path);
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).draw().map_err(e)?;
    for (i, (name, pts)) in series.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(1)))
            .map_err(e)?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(e)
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

fn histogram_chart(path: &Path, runs: &[EstimatorRun]) -> Result<(), CliError> {
    let e = |err| plot_error(err, path);
    let bins = 60usize;
    let totals: Vec<(String, Vec<f64>)> = runs
        .iter()
        .map(|run| (run.label.clone(), run.errors.iter().map(|e| e.total_deg).collect()))
        .collect();
    // Range: up to the 99th percentile of the filter-like estimators (gyro-only drifts far).
    let mut all: Vec<f64> =
        totals.iter().filter(|(n, _)| n != "gyro-only").flat_map(|(_, v)| v.iter().copied()).collect();
    if all.is_empty() {
        all = totals.iter().flat_map(|(_, v)| v.iter().copied()).collect();
    }
    all.retain(|x| x.is_finite());
    let rank = all.len().saturating_sub(1) * 99 / 100;
    let top =
        if all.is_empty() { 1.0 } else { *all.select_nth_unstable_by(rank, f64::total_cmp).1 }.max(1e-6);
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

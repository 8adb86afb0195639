//! The heat map of `pislerp sweep` (`heatmap.png`, plotters): the first varied parameter along x,
//! the second along y (one row when only one is varied), the mean score as colour and as the
//! number in each cell, the best common parameter set's cell framed in red, a colour bar.
//!
//! With more than two varied parameters each cell shows the minimum of the mean over the other
//! parameters (the best the cell can do), and the title says so. The colour scale is
//! logarithmic in the score (viridis, dark = low = good), because one bad corner of a grid can
//! be ten times the best and would flatten a linear scale; cells without a finite score are grey.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, register_font};

use crate::error::CliError;
use crate::sweep::grid::{Grid, value_text};
use crate::sweep::result::SweepResult;

const WIDTH: u32 = 1100;
const HEIGHT: u32 = 720;
/// Cells above this count get no number written in them (unreadable).
const MAX_LABELLED_CELLS: usize = 400;

/// Viridis at five stops (matplotlib's colour map, CC0), interpolated linearly.
const VIRIDIS: [(f64, f64, f64); 5] =
    [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];

/// The colour of `t` in [0, 1] (clamped).
fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The cells: `cells[j][i]` for x value `i` and y value `j`, the minimum over the other axes of
/// the mean score (NaN when none is finite).
pub fn heatmap_cells(grid: &Grid, result: &SweepResult) -> Vec<Vec<f64>> {
    let nx = grid.axes[0].values.len();
    let ny = grid.axes.get(1).map_or(1, |a| a.values.len());
    let mut cells = vec![vec![f64::NAN; nx]; ny];
    for k in 0..result.scores.len() {
        let idx = grid.indices(k);
        let (i, j) = (idx[0], idx.get(1).copied().unwrap_or(0));
        let m = result.mean(k);
        if m.is_finite() && !(cells[j][i] <= m) {
            cells[j][i] = m;
        }
    }
    cells
}

fn plot_error(e: impl std::fmt::Display, path: &Path) -> CliError {
    CliError::new(format!("{}: cannot draw the heat map: {e}", path.display()))
}

/// Writes the heat map of `result` to `path`.
pub fn write_heatmap(path: &Path, grid: &Grid, result: &SweepResult) -> Result<(), CliError> {
    // Registering twice is harmless; failure means no text.
    let _ = register_font("sans-serif", FontStyle::Normal, crate::report::plots::FONT);
    let e = |err| plot_error(err, path);
    let cells = heatmap_cells(grid, result);
    let (nx, ny) = (cells[0].len(), cells.len());
    let x_labels: Vec<String> = grid.axes[0].values.iter().map(value_text).collect();
    let y_labels: Vec<String> =
        grid.axes.get(1).map_or_else(|| vec![String::new()], |a| a.values.iter().map(value_text).collect());
    let finite: Vec<f64> = cells.iter().flatten().copied().filter(|v| v.is_finite() && *v > 0.0).collect();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (llo, lhi) = if finite.is_empty() { (0.0, 1.0) } else { (lo.ln(), hi.ln().max(lo.ln() + 1e-9)) };
    let t_of = |v: f64| (v.ln() - llo) / (lhi - llo);

    let best = result.best();
    let mut title =
        format!("{}: mean total RMSE (deg) over {} trials/flights", grid.label(), result.items.len());
    if grid.axes.len() > 2 {
        let others: Vec<&str> = grid.axes[2..].iter().map(|a| a.name.as_str()).collect();
        title.push_str(&format!("; each cell: minimum over {}", others.join(", ")));
    }
    let subtitle = match best {
        Some(k) => format!("best common set (red): {}: {:.3} deg", grid.describe(k), result.mean(k)),
        None => "no parameter set has a finite mean".to_string(),
    };

    let root = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (head, body) = root.split_vertically(70);
    head.draw(&Text::new(title, (20, 10), ("sans-serif", 22))).map_err(e)?;
    head.draw(&Text::new(subtitle, (20, 40), ("sans-serif", 18))).map_err(e)?;
    let (main, bar) = body.split_horizontally(WIDTH - 150);

    let mut chart = ChartBuilder::on(&main)
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(90)
        // Cell (i, j) spans [i, i + 1] x [j, j + 1]; the value labels sit at the cells' centres
        // (drawn below: plotters' own ticks fall on round numbers, not on cells).
        .build_cartesian_2d(0.0..nx as f64, 0.0..ny as f64)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(0)
        .y_labels(0)
        .x_label_formatter(&|_| String::new())
        .y_label_formatter(&|_| String::new())
        .x_desc(grid.axes[0].name.as_str())
        .y_desc(grid.axes.get(1).map_or("", |a| a.name.as_str()))
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(e)?;
    let corner = |i: usize, j: usize| (i as f64, j as f64);
    let label_cells = nx * ny <= MAX_LABELLED_CELLS;
    for (j, row) in cells.iter().enumerate() {
        for (i, v) in row.iter().enumerate() {
            let colour = if v.is_finite() { viridis(t_of(*v)) } else { RGBColor(190, 190, 190) };
            chart
                .draw_series([Rectangle::new([corner(i, j), corner(i + 1, j + 1)], colour.filled())])
                .map_err(e)?;
            if label_cells {
                let text = if v.is_finite() { format!("{v:.2}") } else { "-".to_string() };
                let ink = if v.is_finite() && t_of(*v) < 0.6 { WHITE } else { BLACK };
                let style = TextStyle::from(("sans-serif", 16).into_font())
                    .color(&ink)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                chart.draw_series([Text::new(text, (i as f64 + 0.5, j as f64 + 0.5), style)]).map_err(e)?;
            }
        }
    }
    let tick = |h: HPos, v: VPos| TextStyle::from(("sans-serif", 16).into_font()).pos(Pos::new(h, v));
    for (i, l) in x_labels.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(i as f64 + 0.5, 0.0));
        root.draw(&Text::new(l.clone(), (px, py + 8), tick(HPos::Center, VPos::Top))).map_err(e)?;
    }
    for (j, l) in y_labels.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(0.0, j as f64 + 0.5));
        root.draw(&Text::new(l.clone(), (px - 8, py), tick(HPos::Right, VPos::Center))).map_err(e)?;
    }
    if let Some(k) = best {
        let idx = grid.indices(k);
        let (i, j) = (idx[0], idx.get(1).copied().unwrap_or(0));
        chart
            .draw_series([Rectangle::new([corner(i, j), corner(i + 1, j + 1)], RED.stroke_width(5))])
            .map_err(e)?;
    }

    // Colour bar: labels on a linear axis from the lowest to the highest cell, each colour the
    // cells' (logarithmic) one at that value.
    let (lo, hi) = if finite.is_empty() { (1.0, 2.0) } else { (lo, hi.max(lo * (1.0 + 1e-9) + 1e-12)) };
    let mut bar_chart = ChartBuilder::on(&bar)
        .margin_top(15)
        .margin_bottom(70)
        .margin_right(10)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(e)?;
    bar_chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .y_label_formatter(&|v| format!("{v:.2}"))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    let steps = 200;
    bar_chart
        .draw_series((0..steps).map(|s| {
            let (a, b) = (s as f64 / steps as f64, (s + 1) as f64 / steps as f64);
            let (va, vb) = (lo + (hi - lo) * a, lo + (hi - lo) * b);
            Rectangle::new([(0.0, va), (1.0, vb)], viridis(t_of((va + vb) / 2.0)).filled())
        }))
        .map_err(e)?;
    root.present().map_err(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_clamps() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(7.0), viridis(1.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }

    #[test]
    fn cells_take_the_minimum_over_the_other_axes() {
        let grid = Grid::parse(
            "[data]\nbroad = \"d\"\n[estimator]\nname = \"pi-slerp\"\n[grid]\ntau_s = [1, 2]\nbias_tau_s = [10]\nacc_lowpass_tau_s = [0, 1]\n",
            "g.toml",
            Path::new(""),
        )
        .unwrap();
        let result = SweepResult {
            items: vec!["a".into()],
            scores: vec![vec![5.0], vec![4.0], vec![f64::NAN], vec![f64::NAN]],
            groups: Vec::new(),
        };
        let cells = heatmap_cells(&grid, &result);
        assert_eq!(cells.len(), 1);
        assert_eq!(cells[0][0], 4.0);
        assert!(cells[0][1].is_nan());
    }
}

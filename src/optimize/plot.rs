//! `convergence.png`: above, every evaluation's objective in evaluation
//! order (feasible points coloured by restart, infeasible ones grey) and
//! each restart's best feasible objective so far as a line; below, the
//! parameters' paths, each as its share of its range (a list's values by
//! their place in it), so that a search that settles on a bound shows. The
//! title names the searched paths. Drawn like `sweep.png`, with the
//! report's plot helpers.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::params::{Domain, Param, Setting};
use super::search::Row;
use crate::report::plot::{ensure_font, io_error, labelled_chart, padded_range, render_png};

/// Writes the plot of `rows` (in file order) to `path`.
pub fn convergence(
    rows: &[Row],
    params: &[Param],
    objective: &str,
    minimize: bool,
    path: &Path,
) -> std::io::Result<()> {
    ensure_font();
    let points: Vec<(f64, f64, &Row)> = (rows.iter().enumerate())
        .filter_map(|(k, r)| r.evaluation.objective.map(|v| ((k + 1) as f64, v, r)))
        .collect();
    let xs = 0.0..(rows.len().max(1) as f64 + 1.0);
    // The feasible points set the scale (a worm that runs away backwards
    // would squash them); infeasible ones outside it are left out.
    let feasible = points.iter().filter(|p| p.2.evaluation.feasible);
    let ys = match feasible.clone().count() {
        0 => padded_range(points.iter().map(|p| p.1)),
        _ => padded_range(feasible.map(|p| p.1)),
    };
    let restarts: Vec<usize> = {
        let mut r: Vec<usize> = rows.iter().map(|r| r.restart).collect();
        r.dedup();
        r
    };
    let range = ys.clone();
    render_png(path, (1000, 900), |root| {
        let (above, below) = root.split_vertically(600);
        parameter_paths(&below, rows, params)?;
        let root = &above;
        let goal = if minimize { "minimised" } else { "maximised" };
        let paths: Vec<&str> = params.iter().map(|p| p.path.as_str()).collect();
        let caption = format!("{objective} ({goal}) over {}", paths.join(", "));
        let mut chart = labelled_chart(
            root,
            &caption,
            (xs.clone(), range),
            ("evaluation", objective),
        )?;
        let grey = RGBColor(170, 170, 170);
        let infeasible = (points.iter()).filter(|p| !p.2.evaluation.feasible && ys.contains(&p.1));
        chart
            .draw_series(infeasible.map(|p| Cross::new((p.0, p.1), 3, grey.stroke_width(1))))
            .map_err(io_error)?;
        for (series, restart) in restarts.iter().enumerate() {
            let color = Palette99::pick(series).to_rgba();
            let mine: Vec<&(f64, f64, &Row)> = (points.iter())
                .filter(|p| p.2.restart == *restart && p.2.evaluation.feasible)
                .collect();
            chart
                .draw_series(
                    mine.iter()
                        .map(|p| Circle::new((p.0, p.1), 3, color.filled())),
                )
                .map_err(io_error)?;
            let better = |a: f64, b: f64| if minimize { a.min(b) } else { a.max(b) };
            let line = mine.iter().scan(None, |best: &mut Option<f64>, p| {
                let b = best.map_or(p.1, |b| better(b, p.1));
                *best = Some(b);
                Some((p.0, b))
            });
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(2)))
                .map_err(io_error)?
                .label(format!("restart {restart}: best so far"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight)
    })
}

/// Every evaluation's parameters as shares of their ranges, one colour a
/// parameter, in evaluation order.
fn parameter_paths(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    rows: &[Row],
    params: &[Param],
) -> std::io::Result<()> {
    let xs = 0.0..(rows.len().max(1) as f64 + 1.0);
    let labels = ("evaluation", "share of its range");
    let mut chart = labelled_chart(area, "the parameters' paths", (xs, -0.05..1.05), labels)?;
    for (i, param) in params.iter().enumerate() {
        let color = Palette99::pick(i + 3).to_rgba();
        let path = (rows.iter().enumerate())
            .filter_map(|(k, row)| share(param, &row.point[i]).map(|v| ((k + 1) as f64, v)));
        chart
            .draw_series(path.map(|p| Circle::new(p, 2, color.filled())))
            .map_err(io_error)?
            .label(param.path.clone())
            .legend(move |(x, y)| Circle::new((x + 9, y), 3, color.filled()));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)
}

/// The series' labels in a framed box at `position`.
fn legend<'a, 'b: 'a>(
    chart: &mut ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    position: SeriesLabelPosition,
) -> std::io::Result<()> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(io_error)
}

/// Where `value` lies in `param`'s range: (v − lo)/(hi − lo), or a listed
/// value's place in the list from 0 to 1.
fn share(param: &Param, value: &Setting) -> Option<f64> {
    match (&param.domain, value) {
        (Domain::Continuous { lo, hi }, Setting::Number(v)) => Some((v - lo) / (hi - lo)),
        (Domain::Enumerated(values), value) => {
            let place = values.iter().position(|v| v == value)?;
            Some(place as f64 / (values.len() - 1).max(1) as f64)
        }
        _ => None,
    }
}

//! PNG plots of a run, in the manner of the book's Fig. 2.14: every point's
//! position over time, simulated (solid) and predicted (dashed), and below it
//! the ground force (spike) resultant Σλ against the theory's (N λ* on spikes);
//! under λ-tracking also the gain k(t) and the error ‖e(t)‖ against the
//! reference's (the book's Figs. 4.2–4.4).

use std::path::Path;
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use super::recorder::Recorder;

const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER_FONT: Once = Once::new();

/// Registers the embedded font as "sans-serif" (once per process).
pub fn ensure_font() {
    REGISTER_FONT.call_once(|| {
        // The embedded font is valid; a failure would only leave labels blank.
        let _ = register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// plotters' errors as I/O errors.
pub fn io_error(e: impl std::fmt::Display) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// Draws with `draw` on a `size` RGB bitmap and writes it as a PNG to `path`.
/// (PNG encoding by the `png` crate, the one Bevy uses too, rather than
/// plotters' `image`-based encoder: one image stack to compile, not two.)
pub fn render_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, plotters::coord::Shift>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let mut pixels = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        draw(&root)?;
        root.present().map_err(io_error)?;
    }
    write_rgb_png(path, size, &pixels)
}

/// Writes 8-bit RGB `pixels` of `size` (rows top down) as a PNG to `path`.
pub fn write_rgb_png(path: &Path, size: (u32, u32), pixels: &[u8]) -> std::io::Result<()> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    let mut encoder = png::Encoder::new(file, size.0, size.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(io_error)?;
    writer.write_image_data(pixels).map_err(io_error)?;
    writer.finish().map_err(io_error)
}

/// A chart on `root`, white, with `caption`, the ranges and the axes'
/// labels drawn: the frame of `sweep.png` and `convergence.png`.
pub fn labelled_chart<'a, 'b>(
    root: &'a DrawingArea<BitMapBackend<'b>, plotters::coord::Shift>,
    caption: &str,
    (xs, ys): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_desc, y_desc): (&str, &str),
) -> std::io::Result<
    ChartContext<
        'a,
        BitMapBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
> {
    root.fill(&WHITE).map_err(io_error)?;
    let mut chart = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(xs, ys)
        .map_err(io_error)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()
        .map_err(io_error)?;
    Ok(chart)
}

/// The range of `values` with 5 % padding (a unit range if they are all equal).
pub fn padded_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad)..(hi + pad)
}

/// Points beyond which the legend names only the head and the tail.
const LEGEND_POINTS: usize = 12;

/// A drawing area of a plot.
type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Writes the plot of worm `w` of `recorder` to `path` (PNG, 1200 × 800;
/// 1200 × 1100 with the λ-tracking loop's panels). `peak_force_sum` is the
/// largest Σλ of any step (report.json's `max_spike_force_sum`): the force
/// panel's axis reaches it and marks it, since a peak between samples (an
/// impact of a long worm's skid) is in no sample.
pub fn plot_worm(
    recorder: &Recorder,
    w: usize,
    peak_force_sum: f64,
    path: &Path,
) -> std::io::Result<()> {
    ensure_font();
    if recorder.is_empty() {
        return Err(io_error("no samples to plot"));
    }
    let tracked = recorder.sample(0, w).feedback().is_some();
    let height = if tracked { 1100 } else { 800 };
    render_png(path, (1200, height), |root| {
        root.fill(&WHITE).map_err(io_error)?;
        let (top, rest) = root.split_vertically(520);
        let (bottom, loops) = rest.split_vertically(280);
        plot_positions(&top, recorder, w)?;
        plot_forces(&bottom, recorder, w, peak_force_sum)?;
        if tracked {
            plot_loops(&loops, recorder, w)?;
        }
        Ok(())
    })
}

/// The run's time span.
fn time_span(recorder: &Recorder) -> std::ops::Range<f64> {
    recorder.times()[0]..recorder.times()[recorder.len() - 1]
}

/// Every point's x_i(t), simulated (solid, coloured) and predicted (dashed).
fn plot_positions(area: &Area<'_>, recorder: &Recorder, w: usize) -> std::io::Result<()> {
    let samples = || recorder.worm(w);
    let positions = padded_range(samples().flat_map(|(_, s)| {
        let (x, theory) = (s.positions(), s.theory_positions());
        x.iter().chain(theory).copied()
    }));
    let caption = format!(
        "worm `{}`: positions x_i(t), simulation (solid) and theory (dashed)",
        recorder.names[w]
    );
    let ranges = (time_span(recorder), positions);
    let mut chart = labelled_chart(area, &caption, ranges, ("t", "x_i"))?;
    let points = recorder.sample(0, w).positions().len();
    for i in 0..points {
        let color = Palette99::pick(i).to_rgba();
        let sim = samples().map(|(t, s)| (t, s.positions()[i]));
        let series = chart
            .draw_series(LineSeries::new(sim, color.stroke_width(2)))
            .map_err(io_error)?;
        // A worm of many cells names only its head and its tail.
        if points <= LEGEND_POINTS || i == 0 || i + 1 == points {
            series.label(format!("x{i}")).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
        }
        let theory = samples().map(|(t, s)| (t, s.theory_positions()[i]));
        chart
            .draw_series(DashedLineSeries::new(theory, 5, 5, BLACK.stroke_width(1)))
            .map_err(io_error)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(io_error)
}

/// The simulated Σλ of every sample of worm `w`.
fn sampled_force_sums(recorder: &Recorder, w: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
    (recorder.worm(w)).map(|(t, s)| (t, s.spike_forces().iter().sum::<f64>()))
}

/// The force panel's axis: every sampled Σλ, the theory's, and the
/// largest Σλ of any step, `peak_force_sum`.
pub fn force_axis(recorder: &Recorder, w: usize, peak_force_sum: f64) -> std::ops::Range<f64> {
    let theory = recorder.worm(w).map(|(_, s)| s.theory_spike_sum());
    let sampled = sampled_force_sums(recorder, w).map(|(_, f)| f);
    padded_range(sampled.chain(theory).chain([peak_force_sum]))
}

/// The ground force resultant Σλ(t), simulated (solid) and predicted
/// (dashed), and the largest Σλ of any step (dotted) where no sample
/// holds it.
fn plot_forces(
    area: &Area<'_>,
    recorder: &Recorder,
    w: usize,
    peak_force_sum: f64,
) -> std::io::Result<()> {
    let theory = || recorder.worm(w).map(|(t, s)| (t, s.theory_spike_sum()));
    let caption = "ground force resultant Σλ: simulated (solid), theory (dashed; N λ* on spikes)";
    let time = time_span(recorder);
    let ranges = (time.clone(), force_axis(recorder, w, peak_force_sum));
    let mut chart = labelled_chart(area, caption, ranges, ("t", "force"))?;
    chart
        .draw_series(LineSeries::new(
            sampled_force_sums(recorder, w),
            BLUE.stroke_width(2),
        ))
        .map_err(io_error)?;
    chart
        .draw_series(DashedLineSeries::new(theory(), 5, 5, BLACK.stroke_width(1)))
        .map_err(io_error)?;
    let sampled = sampled_force_sums(recorder, w)
        .map(|(_, f)| f)
        .fold(f64::NEG_INFINITY, f64::max);
    if peak_force_sum > sampled {
        let line = [(time.start, peak_force_sum), (time.end, peak_force_sum)];
        chart
            .draw_series(DashedLineSeries::new(line, 2, 4, RED.stroke_width(1)))
            .map_err(io_error)?
            .label(format!(
                "largest Σλ of any step, between samples: {peak_force_sum:.4e}"
            ))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], RED.stroke_width(1)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::MiddleRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(io_error)?;
    }
    Ok(())
}

/// The λ-tracking loop of worm `w` on `area`: the gain k(t) left, the
/// error ‖e(t)‖ right; the simulation solid, the reference dashed.
fn plot_loops(area: &Area<'_>, recorder: &Recorder, w: usize) -> std::io::Result<()> {
    let (left, right) = area.split_horizontally(600);
    let time = time_span(recorder);
    type Pick = fn(&super::recorder::FeedbackView<'_>) -> f64;
    let gain: Pick = |f| f.gain;
    let error: Pick = |f| f.errors.iter().map(|x| x * x).sum::<f64>().sqrt();
    for (area, pick, caption, y) in [
        (&left, gain, "gain k(t)", "k"),
        (&right, error, "error ‖e(t)‖", "‖e‖"),
    ] {
        let sim =
            |(t, s): (f64, super::recorder::WormSample<'_>)| s.feedback().map(|f| (t, pick(&f)));
        let reference = |(t, s): (f64, super::recorder::WormSample<'_>)| {
            s.theory_feedback().map(|f| (t, pick(&f)))
        };
        let values = (recorder.worm(w).filter_map(sim))
            .chain(recorder.worm(w).filter_map(reference))
            .map(|(_, v)| v);
        let caption = format!("{caption}: simulation (solid), reference (dashed)");
        let mut chart = labelled_chart(
            area,
            &caption,
            (time.clone(), padded_range(values)),
            ("t", y),
        )?;
        chart
            .draw_series(LineSeries::new(
                recorder.worm(w).filter_map(sim),
                BLUE.stroke_width(2),
            ))
            .map_err(io_error)?;
        chart
            .draw_series(DashedLineSeries::new(
                recorder.worm(w).filter_map(reference),
                5,
                5,
                BLACK.stroke_width(1),
            ))
            .map_err(io_error)?;
    }
    Ok(())
}

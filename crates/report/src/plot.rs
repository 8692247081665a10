//! Line and time-coloured scatter plots written as PNG files, in a bundled font (no system fonts
//! needed).

use plotters::prelude::*;
use std::path::Path;

/// One line of a plot.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed (for reference data).
    pub dashed: bool,
}

const PALETTE: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // DejaVu Sans (Bitstream Vera licence, see examples/fonts/LICENSE-DejaVu): no system fonts needed.
        let _ =
            plotters::style::register_font("sans-serif", FontStyle::Normal, include_bytes!("../fonts/DejaVuSans.ttf"));
    });
}

/// A line plot written as a PNG, each series in its own colour (beyond the palette, the second
/// round dashed); `pair_colours` gives series 2k and 2k+1 one colour where one of the two is
/// dashed (ours solid beside a reference dashed), so that the legend still tells them apart. The
/// y range does not shrink to rounding noise (a flight with no lateral motion draws its flat lines
/// in ±1), and the ticks carry the decimals a narrow range needs.
pub fn line_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    pair_colours: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    register_font();
    let points = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y) in points.filter(|(x, y)| x.is_finite() && y.is_finite()) {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    if !(x1 > x0) {
        x1 = x0 + 1.0;
    }
    // A floor on the range: rounding noise (1e-17 in a symmetric flight's lateral states) is not
    // a curve to magnify; a flat line is drawn in a range of ±1 (or ±10 %) about its value.
    let scale = y0.abs().max(y1.abs());
    if !(y1 - y0 > 1e-9 * (1.0 + scale)) {
        let middle = if scale < 1e-9 { 0.0 } else { 0.5 * (y0 + y1) };
        let half = (0.1 * middle.abs()).max(1.0);
        (y0, y1) = (middle - half, middle + half);
    }
    let pad = 0.05 * (y1 - y0);
    let (y0, y1) = (y0 - pad, y1 + pad);
    // Enough decimals for the ticks of a narrow range.
    let decimals = (2.0 - (y1 - y0).log10().floor()).clamp(1.0, 12.0) as usize;
    let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        // No "-0.00": a tick within half the last decimal of zero is zero.
        .y_label_formatter(&|v| {
            let v = if v.abs() < 0.5 * 10f64.powi(-(decimals as i32)) { 0.0 } else { *v };
            format!("{v:.decimals$}")
        })
        .label_style(("sans-serif", 14))
        .draw()?;
    // Pairs share a colour only where their line styles differ.
    let paired = pair_colours && series.chunks(2).all(|p| p.len() == 1 || p[0].dashed != p[1].dashed);
    for (k, s) in series.iter().enumerate() {
        let index = if paired { k / 2 } else { k };
        let colour = PALETTE[index % PALETTE.len()];
        let style = ShapeStyle { color: colour.to_rgba(), filled: false, stroke_width: 2 };
        let dashed = s.dashed || (!paired && index / PALETTE.len() % 2 == 1);
        let drawn = if dashed {
            chart.draw_series(DashedLineSeries::new(s.points.iter().copied(), 6, 4, style))?
        } else {
            chart.draw_series(LineSeries::new(s.points.iter().copied(), style))?
        };
        // The legend's sample drawn like its line: one stroke, or two dashes.
        let (end, start) = if dashed { (8, 13) } else { (11, 10) };
        drawn.label(s.label.clone()).legend(move |(x, y)| {
            EmptyElement::at((x, y))
                + PathElement::new(vec![(0, 0), (end, 0)], style)
                + PathElement::new(vec![(start, 0), (21, 0)], style)
        });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()?;
    root.present()?;
    Ok(())
}

/// Points of one series of a [`time_coloured_plot`]: (x, y, time).
pub struct TimedSeries {
    /// Legend label (the marker's).
    pub label: String,
    /// Points with their times.
    pub points: Vec<(f64, f64, f64)>,
}

/// A scatter plot written as a PNG whose points are coloured by their time, from dark blue at the
/// earliest to yellow at the latest (a colour bar on the right), one marker shape per series.
pub fn time_coloured_plot(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[TimedSeries],
) -> Result<(), Box<dyn std::error::Error>> {
    register_font();
    let all = || series.iter().flat_map(|s| s.points.iter()).filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1, mut t0, mut t1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for &(x, y, t) in all() {
        (x0, x1, y0, y1, t0, t1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y), t0.min(t), t1.max(t));
    }
    if !(x1 > x0) {
        x1 = x0 + 1.0;
    }
    if !(t1 > t0) {
        t1 = t0 + 1.0;
    }
    let pad = if y1 > y0 { 0.05 * (y1 - y0) } else { 0.5 * y0.abs().max(1e-6) };
    let (y0, y1) = (y0 - pad, y1 + pad);
    // A viridis-like ramp through three anchors.
    let colour = |t: f64| {
        let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        let anchors = [(68.0, 1.0, 84.0), (33.0, 145.0, 140.0), (253.0, 231.0, 37.0)];
        let (k, f) = if s < 0.5 { (0, 2.0 * s) } else { (1, 2.0 * s - 1.0) };
        let (a, b) = (anchors[k], anchors[k + 1]);
        let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
        RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
    };
    let root = BitMapBackend::new(path, (960, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (plot, bar) = root.split_horizontally(860);
    let mut chart = ChartBuilder::on(&plot)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().x_desc(x_label).y_desc(y_label).label_style(("sans-serif", 14)).draw()?;
    for (k, s) in series.iter().enumerate() {
        let points: Vec<(f64, f64, f64)> = s.points.clone();
        let shape = k % 3;
        chart
            .draw_series(points.iter().map(move |&(x, y, t)| {
                let style = ShapeStyle { color: colour(t).to_rgba(), filled: true, stroke_width: 1 };
                match shape {
                    0 => EmptyElement::at((x, y)) + Circle::new((0, 0), 3, style),
                    1 => EmptyElement::at((x, y)) + Circle::new((0, 0), 3, ShapeStyle { filled: false, ..style }),
                    _ => EmptyElement::at((x, y)) + Circle::new((0, 0), 1, style),
                }
            }))?
            .label(s.label.clone())
            .legend(move |(x, y)| {
                let style = ShapeStyle { color: BLACK.to_rgba(), filled: shape != 1, stroke_width: 1 };
                EmptyElement::at((x + 8, y)) + Circle::new((0, 0), if shape == 2 { 1 } else { 3 }, style)
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .draw()?;
    // The colour bar: time from bottom to top.
    let mut scale = ChartBuilder::on(&bar)
        .margin_top(40)
        .margin_bottom(56)
        .margin_right(12)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..1.0, t0..t1)?;
    scale
        .configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc("time (s)")
        .label_style(("sans-serif", 12))
        .draw()?;
    let steps = 100;
    scale.draw_series((0..steps).map(|i| {
        let (a, b) = (t0 + (t1 - t0) * i as f64 / steps as f64, t0 + (t1 - t0) * (i + 1) as f64 / steps as f64);
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            ShapeStyle { color: colour(0.5 * (a + b)).to_rgba(), filled: true, stroke_width: 0 },
        )
    }))?;
    root.present()?;
    Ok(())
}

//! Log–log charts (plotters), written as PNG and SVG: cost against error for chapter 7,
//! throughput against triangle count for chapter 8.

use crate::error::{Error, Result};
use crate::io::files::{write_atomic, write_image};
use plotters::coord::Shift;
pub use plotters::prelude::SeriesLabelPosition;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// One named line of points.
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend's label.
    pub name: String,
    /// (x, y) points, both positive (log axes).
    pub points: Vec<(f64, f64)>,
    /// Draw a line through the points (else markers only).
    pub line: bool,
}

/// A log–log chart with a title, labelled axes and any number of series.
#[derive(Debug, Clone)]
pub struct Chart {
    /// Title at the top.
    pub title: String,
    /// x axis label, with units.
    pub x_label: String,
    /// y axis label, with units.
    pub y_label: String,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Points to ring in black and join (e.g. the Pareto front), named in the legend.
    pub highlight: Option<Series>,
    /// Where the legend goes: a corner the data leave empty.
    pub legend: SeriesLabelPosition,
}

/// A tick label: 100, 10k, 1M, 0.01 (no trailing ".0").
fn tick(v: &f64) -> String {
    let v = *v;
    match v.abs() {
        a if a >= 1e6 => format!("{}M", v / 1e6),
        a if a >= 1e4 => format!("{}k", v / 1e3),
        a if a >= 1.0 => format!("{}", (v * 100.0).round() / 100.0),
        a if a >= 1e-3 || a == 0.0 => format!("{}", (v * 1e4).round() / 1e4),
        _ => format!("{v:.0e}"),
    }
}

/// Chart size in pixels.
const SIZE: (u32, u32) = (900, 600);

/// DejaVu Sans, embedded so charts render the same on every machine.
static FONT: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font, checked by the chart tests.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
];

/// Writes `chart` as a PNG at `png` and an SVG beside it (same name, `.svg`).
pub fn write_chart(chart: &Chart, png: &Path) -> Result<()> {
    register_font();
    let fail = |e: String| Error::new(format!("{}: cannot draw the chart: {e}", png.display()));
    let mut pixels = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
        draw(chart, &root).map_err(fail)?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    let image = image::RgbImage::from_raw(SIZE.0, SIZE.1, pixels)
        .ok_or_else(|| fail("the bitmap has the wrong size".into()))?;
    write_image(png, &image)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        draw(chart, &root).map_err(fail)?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    write_atomic(&png.with_extension("svg"), svg.as_bytes())
}

/// The smallest and largest positive finite values, widened to whole decades, so each axis
/// runs from one power of ten to another.
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return 0.1..10.0;
    }
    let lo = 10f64.powf((lo / 1.2).log10().floor());
    let hi = 10f64.powf((hi * 1.2).log10().ceil());
    lo..hi
}

/// The labelled ticks of a log axis over `range`: every power of ten in it, and 2 and 5 times
/// each when the axis spans three decades or fewer (so a narrow axis still reads).
pub fn log_ticks(range: &std::ops::Range<f64>) -> Vec<f64> {
    let (first, last) = (
        range.start.log10().floor() as i32,
        range.end.log10().ceil() as i32,
    );
    let steps: &[f64] = if last - first <= 3 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    (first..=last)
        .flat_map(|d| steps.iter().map(move |m| m * 10f64.powi(d)))
        .filter(|v| *v >= range.start * (1.0 - 1e-9) && *v <= range.end * (1.0 + 1e-9))
        .collect()
}

fn draw<DB: DrawingBackend>(
    chart: &Chart,
    root: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let all = || {
        chart
            .series
            .iter()
            .chain(&chart.highlight)
            .flat_map(|s| s.points.iter())
    };
    let xs = log_range(all().map(|p| p.0));
    let ys = log_range(all().map(|p| p.1));
    let mut c = ChartBuilder::on(root)
        .caption(&chart.title, ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(
            xs.clone().log_scale().with_key_points(log_ticks(&xs)),
            ys.clone().log_scale().with_key_points(log_ticks(&ys)),
        )
        .map_err(e)?;
    c.configure_mesh()
        .x_desc(&chart.x_label)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .y_desc(&chart.y_label)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(e)?;
    let positive = |s: &Series| -> Vec<(f64, f64)> {
        s.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > 0.0)
            .collect()
    };
    for (i, s) in chart.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let points = positive(s);
        if s.line {
            c.draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
                .map_err(e)?;
        }
        c.draw_series(points.iter().map(|&p| Circle::new(p, 4, color.filled())))
            .map_err(e)?
            .label(&s.name)
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
    }
    if let Some(front) = &chart.highlight {
        let points = positive(front);
        c.draw_series(LineSeries::new(points.clone(), BLACK.stroke_width(1)))
            .map_err(e)?;
        c.draw_series(
            points
                .iter()
                .map(|&p| Circle::new(p, 8, BLACK.stroke_width(2))),
        )
        .map_err(e)?
        .label(&front.name)
        .legend(|(x, y)| Circle::new((x + 10, y), 7, BLACK.stroke_width(2)));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(chart.legend.clone())
        .draw()
        .map_err(e)?;
    Ok(())
}

//! Figures as SVG and PNG: a figure is a column of panels, each with labelled axes (units in
//! the labels), solid and dashed series and a legend. The font is DejaVu Sans embedded in the
//! binary (`assets/`, Bitstream Vera licence), so no system font or fontconfig is needed.
//!
//! What is plotted (which series, which units) is decided by the commands (`solve.rs`,
//! `simulate.rs`); this module only draws. Both images are rendered in memory and written
//! through pvc-io (temporary name and rename), so a failed render leaves nothing behind.
//! A panel whose values are infinite or span more than `f64` can hold is refused with a
//! message (NaN points are gaps).

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::error::CliError;

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Line style of a series.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line.
    Solid,
    /// A dashed line (nominal values, limits).
    Dashed,
}

/// One line: `(x, y)` points, a legend label, a colour index into the palette.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (non-finite points are skipped).
    pub y: Vec<f64>,
    /// Colour index (the palette repeats).
    pub color: usize,
    /// Solid or dashed.
    pub stroke: Stroke,
}

impl Series {
    /// A series from points.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>, color: usize, stroke: Stroke) -> Self {
        Self { label: label.into(), x, y, color, stroke }
    }
}

/// The dashed lines at `±1` of a panel of inputs normalised to their limits, over `x`.
pub fn unit_limit_lines(x: &[f64]) -> [Series; 2] {
    let at = |level: f64, label: &str| Series::new(label, x.to_vec(), vec![level; x.len()], 7, Stroke::Dashed);
    [at(1.0, "limits"), at(-1.0, "")]
}

/// One chart: title, axis labels (with units) and series.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// x-axis label, with unit.
    pub x_label: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// A column of panels saved as `<stem>.svg` and `<stem>.png`.
#[derive(Clone, Debug)]
pub struct Figure {
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

const WIDTH: u32 = 1000;
const PANEL_HEIGHT: u32 = 300;

fn palette(i: usize) -> RGBColor {
    const COLORS: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(23, 190, 207),
        RGBColor(80, 80, 80),
    ];
    COLORS[i % COLORS.len()]
}

fn register() {
    REGISTER.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold] {
            // The embedded font is a valid TTF; a failure leaves text undrawn, not a crash.
            let _ = register_font("sans-serif", style, FONT);
        }
    });
}

/// Range of all finite values, padded by 5 %; a flat range is widened to stay drawable.
/// `None` when a value is infinite or the span overflows (no axis can show it).
fn range(values: impl Iterator<Item = f64>, pad: bool) -> Option<(f64, f64)> {
    let (lo, hi) =
        values.filter(|v| !v.is_nan()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo == f64::INFINITY && hi == f64::NEG_INFINITY {
        return Some((0.0, 1.0));
    }
    let span = hi - lo;
    if !(lo.is_finite() && hi.is_finite() && (1.1 * span).is_finite() && (1.1 * hi.abs().max(lo.abs())).is_finite()) {
        return None;
    }
    Some(padded(lo, hi, span, pad))
}

fn padded(lo: f64, hi: f64, span: f64, pad: bool) -> (f64, f64) {
    if span <= 1e-12 * (1.0 + lo.abs()) {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - d, hi + d);
    }
    if pad {
        (lo - 0.05 * span, hi + 0.05 * span)
    } else {
        (lo, hi)
    }
}

/// Tick labels with as many decimals as the axis span needs, and no `-0`.
fn tick_format(span: f64) -> impl Fn(&f64) -> String {
    let decimals = if span > 0.0 { (1.0 - span.log10().floor()).clamp(0.0, 9.0) as usize } else { 2 };
    move |v: &f64| {
        let text = format!("{v:.decimals$}");
        if text.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
            text.trim_start_matches('-').to_string()
        } else {
            text
        }
    }
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, plotters::coord::Shift>, panel: &Panel) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let unplottable = |axis: &str, label: &str| {
        format!("panel `{}`: the {axis} values ({label}) are infinite or too large to plot", panel.title)
    };
    let xr = range(panel.series.iter().flat_map(|s| s.x.iter().copied()), false)
        .ok_or_else(|| unplottable("x", &panel.x_label))?;
    let yr = range(panel.series.iter().flat_map(|s| s.y.iter().copied()), true)
        .ok_or_else(|| unplottable("y", &panel.y_label))?;
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(err)?;
    let (xf, yf) = (tick_format(xr.1 - xr.0), tick_format(yr.1 - yr.0));
    chart
        .configure_mesh()
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for s in &panel.series {
        let color = palette(s.color);
        let style = ShapeStyle { color: color.to_rgba(), filled: false, stroke_width: 2 };
        let points: Vec<(f64, f64)> =
            s.x.iter().zip(&s.y).filter(|(x, y)| x.is_finite() && y.is_finite()).map(|(x, y)| (*x, *y)).collect();
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 20, y)], style);
        let drawn = match s.stroke {
            Stroke::Solid => chart.draw_series(LineSeries::new(points, style)).map_err(err)?,
            Stroke::Dashed => chart.draw_series(DashedLineSeries::new(points, 8, 5, style)).map_err(err)?,
        };
        if !s.label.is_empty() {
            drawn.label(s.label.clone()).legend(legend);
        }
    }
    if panel.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(RGBColor(180, 180, 180))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, fig: &Figure) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((fig.panels.len().max(1), 1));
    for (area, panel) in areas.iter().zip(&fig.panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(|e| e.to_string())
}

fn size(fig: &Figure) -> (u32, u32) {
    (WIDTH, PANEL_HEIGHT * fig.panels.len().max(1) as u32)
}

/// Renders `fig` as `dir/<stem>.svg` and `dir/<stem>.png`; returns both paths.
pub fn save(fig: &Figure, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, CliError> {
    register();
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    let mut svg = String::new();
    // data no axis can show is bad input (exit 2), found before either file is written
    draw(SVGBackend::with_string(&mut svg, size(fig)).into_drawing_area(), fig)
        .map_err(|message| CliError::Unplottable { file: svg_path.clone(), message })?;
    let png = png_bytes(fig).map_err(|message| CliError::Write { file: png_path.clone(), message })?;
    crate::output::write_file(&svg_path, svg.as_bytes())?;
    crate::output::write_file(&png_path, &png)?;
    Ok(vec![svg_path, png_path])
}

/// Renders `fig` into an RGB buffer and encodes it as PNG, in memory.
fn png_bytes(fig: &Figure) -> Result<Vec<u8>, String> {
    use image::ImageEncoder;
    let (w, h) = size(fig);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    draw(BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(), fig)?;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| format!("cannot encode the PNG: {e}"))?;
    Ok(png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_figure_is_saved_as_svg_with_its_labels_and_as_png() {
        let dir = tempfile::tempdir().unwrap();
        let x: Vec<f64> = (0..50).map(|i| i as f64 / 49.0).collect();
        let y: Vec<f64> = x.iter().map(|s| s * (1.0 - s)).collect();
        let panel = Panel {
            title: "test panel".into(),
            x_label: "path parameter s [-]".into(),
            y_label: "v1 [1/s]".into(),
            series: vec![
                Series::new("v1", x.clone(), y, 0, Stroke::Solid),
                Series::new("", x, vec![0.1; 50], 7, Stroke::Dashed),
            ],
        };
        let files = save(&Figure { panels: vec![panel] }, dir.path(), "f").unwrap();
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        assert!(svg.contains("v1 [1/s]") && svg.contains("path parameter s [-]"));
        let png = std::fs::read(&files[1]).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2, "no temporary file left");
    }

    #[test]
    fn ranges_are_padded_and_flat_data_stays_drawable() {
        assert_eq!(range([0.0, 1.0].into_iter(), false), Some((0.0, 1.0)));
        let (lo, hi) = range([2.0, 2.0, f64::NAN].into_iter(), true).unwrap();
        assert!(lo < 2.0 && hi > 2.0);
        assert_eq!(range(std::iter::empty(), true), Some((0.0, 1.0)));
    }

    #[test]
    fn values_that_no_axis_can_span_are_refused_not_drawn_forever() {
        assert_eq!(range([1e308, -1e308].into_iter(), true), None);
        assert_eq!(range([0.0, f64::INFINITY].into_iter(), false), None);
        assert!(range([1e300, -1e300].into_iter(), true).is_some());
    }
}

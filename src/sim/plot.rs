//! Deterministic SVG line charts (plotters, SVG backend without font files: text is laid
//! out by a fixed estimate, so the same data gives the same bytes everywhere).

use plotters::prelude::*;

use super::SimError;

/// One named curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
}

impl Curve {
    /// A curve from x and y columns.
    pub fn new(label: &str, x: &[f64], y: &[f64]) -> Curve {
        Curve {
            label: label.to_owned(),
            points: x.iter().copied().zip(y.iter().copied()).collect(),
        }
    }
}

/// One panel: title, axis labels (with units), curves, and a linear or logarithmic y axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub curves: Vec<Curve>,
    /// Logarithmic y axis (values ≤ 0 are skipped).
    pub log_y: bool,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Compact tick labels: 3 significant digits, exponent form outside [1e-2, 1e4).
fn tick(v: &f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        "0".to_owned()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_owned()
    } else {
        format!("{v:.1e}")
    }
}

fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if hi > lo {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - pad, hi + pad)
    }
}

/// At most about [`MAX_POINTS`] points per curve (every k-th point and the last one), so
/// long simulations give SVGs small enough to inline in a page.
pub const MAX_POINTS: usize = 600;

fn thin(points: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    let stride = points.len().div_ceil(MAX_POINTS).max(1);
    let last = points.len().saturating_sub(1);
    points
        .iter()
        .enumerate()
        .filter(move |(i, _)| i % stride == 0 || *i == last)
        .map(|(_, p)| *p)
}

macro_rules! draw_panel {
    ($area:expr, $chart:expr, $x:expr, $y:expr) => {{
        let mut ctx = ChartBuilder::on($area)
            .caption(&$chart.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(72)
            .build_cartesian_2d($x, $y)?;
        ctx.configure_mesh()
            .x_desc($chart.x_label.as_str())
            .y_desc($chart.y_label.as_str())
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()?;
        for (k, curve) in $chart.curves.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            let points: Vec<(f64, f64)> = thin(&curve.points)
                .filter(|(x, y)| x.is_finite() && y.is_finite() && (!$chart.log_y || *y > 0.0))
                .collect();
            ctx.draw_series(LineSeries::new(points, color.stroke_width(2)))?
                .label(curve.label.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
                });
        }
        ctx.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()?;
    }};
}

fn draw_all(
    svg: &mut String,
    charts: &[Chart],
    width: u32,
    panel_height: u32,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::with_string(svg, (width, panel_height * charts.len() as u32))
        .into_drawing_area();
    root.fill(&WHITE)?;
    let areas = root.split_evenly((charts.len(), 1));
    for (area, chart) in areas.iter().zip(charts) {
        let xs = bounds(
            chart
                .curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.0))
                .filter(|x| x.is_finite()),
        );
        let (x0, x1) = xs.unwrap_or((0.0, 1.0));
        let (x0, x1) = if x1 > x0 { (x0, x1) } else { padded(x0, x1) };
        let ys = chart
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1))
            .filter(|y| y.is_finite());
        if chart.log_y {
            let (lo, hi) = bounds(ys.filter(|y| *y > 0.0)).unwrap_or((1e-3, 1.0));
            let (lo, hi) = if hi > lo {
                (lo / 1.5, hi * 1.5)
            } else {
                (lo / 10.0, hi * 10.0)
            };
            draw_panel!(area, chart, x0..x1, (lo..hi).log_scale());
        } else {
            let (lo, hi) = bounds(ys).unwrap_or((0.0, 1.0));
            let (lo, hi) = padded(lo, hi);
            draw_panel!(area, chart, x0..x1, lo..hi);
        }
    }
    root.present()?;
    Ok(())
}

/// Renders the panels stacked vertically into one SVG document (`width` × `panel_height`
/// pixels per panel). Deterministic: the same charts give the same bytes.
pub fn render_svg(charts: &[Chart], width: u32, panel_height: u32) -> Result<String, SimError> {
    let title = charts.first().map(|c| c.title.clone()).unwrap_or_default();
    if charts.is_empty() {
        return Err(SimError::Plot {
            title,
            message: "no chart to draw".to_owned(),
        });
    }
    let mut svg = String::new();
    let result = draw_all(&mut svg, charts, width, panel_height).map_err(|e| e.to_string());
    match result {
        Ok(()) => Ok(svg),
        Err(message) => Err(SimError::Plot { title, message }),
    }
}

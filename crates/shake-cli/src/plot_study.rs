//! The plots of `shake-cli study` that are not lines over a common x axis
//! (those use [`crate::plot`]): a tornado chart (one horizontal bar per
//! parameter from the metric at its low to its high value, sorted by
//! length, around the metric at the base design) and scatter plots of a
//! metric against a parameter. SVG through plotters, text as `<text>`.

use plotters::prelude::*;

const BLUE: RGBColor = RGBColor(0, 114, 178);
const ORANGE: RGBColor = RGBColor(213, 94, 0);

/// One tornado bar: the metric with the parameter at its low and its high value.
#[derive(Debug, Clone)]
pub struct Bar {
    /// Parameter path.
    pub label: String,
    /// Metric at the parameter's low value.
    pub at_lo: f64,
    /// Metric at the parameter's high value.
    pub at_hi: f64,
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        lo.abs().max(1.0) * 0.05
    };
    (lo - pad, hi + pad)
}

/// A tornado chart of `bars` about `base` (the metric at the base design).
pub fn tornado(title: &str, x_label: &str, base: f64, bars: &[Bar]) -> Result<String, String> {
    let mut bars = bars.to_vec();
    let len = |b: &Bar| {
        let l = (b.at_hi - b.at_lo).abs();
        if l.is_finite() {
            l
        } else {
            -1.0
        }
    };
    bars.sort_by(|a, b| len(b).total_cmp(&len(a)));
    let n = bars.len().max(1);
    let h = 140 + 40 * n as u32;
    let (x0, x1) = range(
        bars.iter()
            .flat_map(|b| [b.at_lo, b.at_hi])
            .chain(std::iter::once(base)),
    );
    let label_w = bars.iter().map(|b| b.label.len()).max().unwrap_or(8) as u32 * 8 + 20;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900 + label_w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        // Bar k (from the top) fills segment n - 1 - k of the y axis; the
        // top segment (n) is left for the legend.
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(14)
            .x_label_area_size(45)
            .y_label_area_size(label_w)
            .build_cartesian_2d(x0..x1, (0..n).into_segmented())
            .map_err(|e| e.to_string())?;
        let labels: Vec<String> = bars.iter().map(|b| b.label.clone()).collect();
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_labels(n + 1)
            .y_label_formatter(&|y| match *y {
                SegmentValue::CenterOf(s) if s < n => {
                    labels.get(n - 1 - s).cloned().unwrap_or_default()
                }
                _ => String::new(),
            })
            .disable_y_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        for (k, b) in bars.iter().enumerate() {
            let s = n - 1 - k;
            for (v, color) in [(b.at_lo, ORANGE), (b.at_hi, BLUE)] {
                if v.is_finite() {
                    let mut r = Rectangle::new(
                        [
                            (base.min(v), SegmentValue::Exact(s)),
                            (base.max(v), SegmentValue::Exact(s + 1)),
                        ],
                        color.mix(0.8).filled(),
                    );
                    r.set_margin(6, 6, 0, 0);
                    chart
                        .draw_series(std::iter::once(r))
                        .map_err(|e| e.to_string())?;
                }
            }
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(base, SegmentValue::Exact(0)), (base, SegmentValue::Last)],
                BLACK.stroke_width(1),
            )))
            .map_err(|e| e.to_string())?;
        // Legend: which colour is which end.
        for (text, color) in [("parameter at lo", ORANGE), ("parameter at hi", BLUE)] {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, SegmentValue::Exact(0)), (x0, SegmentValue::Exact(0))],
                    color.filled(),
                )))
                .map_err(|e| e.to_string())?
                .label(text)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 16, y + 5)], color.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// One scatter panel: a metric against a parameter.
#[derive(Debug, Clone)]
pub struct Scatter {
    /// Panel title (the metric).
    pub title: String,
    /// Y label with unit.
    pub y_label: String,
    /// `(parameter value, metric)` points; non-finite ones are left out.
    pub points: Vec<(f64, f64)>,
}

/// Scatter panels, one row each, over a common x axis labelled `x_label`.
pub fn scatter(title: &str, x_label: &str, panels: &[Scatter]) -> Result<String, String> {
    let rows = panels.len().max(1);
    let (w, h) = (900u32, 40 + 360 * rows as u32);
    let (x0, x1) = range(panels.iter().flat_map(|p| p.points.iter().map(|q| q.0)));
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 20))
            .map_err(|e| e.to_string())?;
        for (area, p) in root.split_evenly((rows, 1)).iter().zip(panels) {
            let (y0, y1) = range(p.points.iter().map(|q| q.1));
            let mut chart = crate::plot::panel_chart(
                area,
                (&p.title, 16),
                (x0..x1, y0..y1),
                (x_label, &p.y_label),
                None,
            )?;
            chart
                .draw_series(
                    p.points
                        .iter()
                        .filter(|q| q.0.is_finite() && q.1.is_finite())
                        .map(|&q| Circle::new(q, 3, BLUE.filled())),
                )
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

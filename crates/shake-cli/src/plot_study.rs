//! The plots of `shake-cli study` that are not lines over a common x axis
//! (those use [`crate::plot`]): a tornado chart (one horizontal bar per
//! parameter from the metric at its low to its high value, sorted by
//! length, around the metric at the base design) and scatter plots of a
//! metric against a parameter. SVG through plotters, text as `<text>`.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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
        // Bar k (from the top) fills [n - 1 - k, n - k] of the y axis,
        // whose n rows hold the bars and nothing else (the legend sits under
        // the x axis); the labels are drawn beside the rows' centres.
        let legend_h = 26;
        let (plot_area, legend_area) = root.split_vertically(h - legend_h);
        let rows = n as f64;
        let mut chart = ChartBuilder::on(&plot_area)
            .caption(title, ("sans-serif", 20))
            .margin(14)
            .x_label_area_size(45)
            .y_label_area_size(label_w)
            .build_cartesian_2d(x0..x1, 0.0..rows)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_labels(0)
            .disable_y_mesh()
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| e.to_string())?;
        let label_style = TextStyle::from(("sans-serif", 13).into_font())
            .pos(Pos::new(HPos::Right, VPos::Center));
        for (k, b) in bars.iter().enumerate() {
            let s = (n - 1 - k) as f64;
            let (px, py) = chart.backend_coord(&(x0, s + 0.5));
            plot_area
                .draw(&Text::new(
                    b.label.clone(),
                    (px - 8, py),
                    label_style.clone(),
                ))
                .map_err(|e| e.to_string())?;
            for (v, color) in [(b.at_lo, ORANGE), (b.at_hi, BLUE)] {
                if v.is_finite() {
                    let mut r = Rectangle::new(
                        [(base.min(v), s), (base.max(v), s + 1.0)],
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
                vec![(base, 0.0), (base, rows)],
                BLACK.stroke_width(1),
            )))
            .map_err(|e| e.to_string())?;
        // Legend, under the x axis: which colour is which end.
        let mut x = label_w as i32;
        for (text, color) in [("parameter at lo", ORANGE), ("parameter at hi", BLUE)] {
            legend_area
                .draw(&Rectangle::new([(x, 6), (x + 16, 16)], color.filled()))
                .map_err(|e| e.to_string())?;
            legend_area
                .draw(&Text::new(text, (x + 22, 4), ("sans-serif", 13)))
                .map_err(|e| e.to_string())?;
            x += 150;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The y extent (top, bottom) of the rectangles filled with `color`'s hex.
    fn bars_y(svg: &str, hex: &str) -> Vec<(f64, f64)> {
        svg.split("<rect")
            .skip(1)
            .filter(|r| r.contains(hex))
            .filter_map(|r| {
                let num = |k: &str| -> Option<f64> {
                    let i = r.find(&format!(" {k}=\""))? + k.len() + 3;
                    r[i..].split('"').next()?.parse().ok()
                };
                Some((num("y")?, num("y")? + num("height")?))
            })
            .collect()
    }

    /// The bars fill the y axis: no empty row above the top bar (the
    /// legend is under the x axis), with one bar or several.
    #[test]
    fn the_bars_fill_the_axis_from_the_top() {
        for n in [1usize, 3, 7] {
            let bars: Vec<Bar> = (0..n)
                .map(|k| Bar {
                    label: format!("p{k}"),
                    at_lo: 1.0 - 0.1 * (k + 1) as f64,
                    at_hi: 1.0 + 0.1 * (k + 1) as f64,
                })
                .collect();
            let svg = tornado("t", "m", 1.0, &bars).unwrap();
            // ORANGE (#D55E00): one bar per parameter at lo, and one legend square.
            let orange = bars_y(&svg, "#D55E00");
            assert_eq!(orange.len(), n + 1, "{svg}");
            let plot: Vec<&(f64, f64)> = orange.iter().filter(|b| b.1 - b.0 > 12.0).collect();
            assert_eq!(plot.len(), n);
            let height = plot[0].1 - plot[0].0;
            let top = plot.iter().map(|b| b.0).fold(f64::INFINITY, f64::min);
            let bottom = plot.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
            // n bars of height s - 12 in n segments of s: they span n s - 12.
            let s = height + 12.0;
            assert!(
                (bottom - top - (n as f64 * s - 12.0)).abs() < 2.0,
                "n {n}: {top} {bottom} {s}"
            );
            // The axis (the base line) spans exactly those n segments.
            let i = svg.find("<polyline").unwrap();
            let points = &svg[i..svg[i..].find("/>").unwrap() + i];
            let ys: Vec<f64> = points
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .split_whitespace()
                .filter_map(|p| p.split(',').nth(1)?.parse().ok())
                .collect();
            let axis = ys.iter().fold(f64::NEG_INFINITY, |a: f64, &b| a.max(b))
                - ys.iter().fold(f64::INFINITY, |a: f64, &b| a.min(b));
            assert!(
                (axis - n as f64 * s).abs() < 2.0,
                "n {n}: axis {axis}, segments {s}"
            );
        }
    }
}

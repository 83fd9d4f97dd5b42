//! The plot of `shake-cli static --out`: one mount's static curves, a
//! panel per axis with a curve, force (N) against deflection (mm), the
//! data points as small circles, the stops as dashed vertical lines and each
//! load case's operating point as a filled marker named in the legend.

use crate::plot::{draw_legend, panel_chart, COLORS};
use plotters::prelude::*;

/// The curve in the palette's first colour, the operating points in the others.
const CURVE: RGBColor = COLORS[0];
const STOP: RGBColor = RGBColor(120, 120, 120);
/// Most operating points named in a legend (the rest are drawn unnamed).
const MAX_NAMED: usize = 8;

/// One axis's static curve and its operating points.
#[derive(Debug, Clone)]
pub struct CurvePanel {
    /// e.g. `left.w`.
    pub title: String,
    /// The curve sampled finely: (deflection m, force N).
    pub curve: Vec<(f64, f64)>,
    /// The data points: (deflection m, force N).
    pub data: Vec<(f64, f64)>,
    /// m, where given.
    pub stops: Option<[f64; 2]>,
    /// Per load case: its name and (deflection m, force N).
    pub points: Vec<(String, f64, f64)>,
}

fn span(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(lo.is_finite() && hi > lo) {
        let c = if lo.is_finite() { lo } else { 0.0 };
        return c - 1.0..c + 1.0;
    }
    let pad = 0.05 * (hi - lo);
    lo - pad..hi + pad
}

/// The SVG of `panels` (one mount), titled `title`.
pub fn curves_svg(title: &str, panels: &[CurvePanel]) -> Result<String, String> {
    let (pw, ph) = (640u32, 420u32);
    let n = panels.len().max(1) as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (pw * n, ph + 40)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(title, ("sans-serif", 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((1, n as usize));
        for (area, p) in areas.iter().zip(panels) {
            let mm = |d: f64| d * 1e3;
            let xs = p
                .curve
                .iter()
                .map(|q| mm(q.0))
                .chain(p.points.iter().map(|q| mm(q.1)))
                .chain(p.stops.iter().flatten().map(|&s| mm(s)));
            let ys = p
                .curve
                .iter()
                .map(|q| q.1)
                .chain(p.points.iter().map(|q| q.2));
            let (x, y) = (span(xs), span(ys));
            let mut chart = panel_chart(
                area,
                (&p.title, 17),
                (x, y.clone()),
                ("Deflection (mm)", "Force on the body (N)"),
                None,
            )?;
            chart
                .draw_series(LineSeries::new(
                    p.curve.iter().map(|&(d, f)| (mm(d), f)),
                    CURVE.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label("static curve")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], CURVE.stroke_width(2))
                });
            chart
                .draw_series(
                    p.data
                        .iter()
                        .map(|&(d, f)| Circle::new((mm(d), f), 3, CURVE.stroke_width(1))),
                )
                .map_err(|e| e.to_string())?;
            for s in p.stops.iter().flatten() {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(mm(*s), y.start), (mm(*s), y.end)],
                        6,
                        4,
                        STOP.stroke_width(1),
                    ))
                    .map_err(|e| e.to_string())?;
            }
            for (k, (name, d, f)) in p.points.iter().enumerate() {
                let color = COLORS[1 + k % (COLORS.len() - 1)];
                let drawn = chart
                    .draw_series(std::iter::once(Circle::new(
                        (mm(*d), *f),
                        6,
                        color.filled(),
                    )))
                    .map_err(|e| e.to_string())?;
                if k < MAX_NAMED {
                    drawn
                        .label(name.as_str())
                        .legend(move |(x, y)| Circle::new((x + 11, y), 5, color.filled()));
                }
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_plot_names_its_operating_points_and_escapes_text() {
        let p = CurvePanel {
            title: "left.w".into(),
            curve: (0..=20)
                .map(|i| (-0.01 + 0.001 * i as f64, 1e5 * (-0.01 + 0.001 * i as f64)))
                .collect(),
            data: vec![(-0.01, -1000.0), (0.0, 0.0), (0.01, 1000.0)],
            stops: Some([-0.008, 0.008]),
            points: vec![
                ("gravity".into(), -0.004, -400.0),
                ("a<b".into(), 0.002, 200.0),
            ],
        };
        let svg = curves_svg("m: static curves", &[p]).unwrap();
        assert!(svg.contains("gravity"), "{svg}");
        assert!(svg.contains("a&lt;b"), "{svg}");
        assert!(!svg.contains("a<b"));
    }
}

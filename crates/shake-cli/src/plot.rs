//! SVG plots (plotters, SVG backend only: text is emitted as `<text>`
//! elements and laid out by the viewer, so no system fonts are needed).
//!
//! A [`Figure`] is a titled grid of [`Panel`]s over a common x axis
//! (frequency, or engine speed with [`render_against`]);
//! each panel has a title, a y-axis label with its unit and one or more
//! labelled lines. Long sweeps are thinned to a min/max envelope per pixel
//! column, so peaks survive and the files stay small.

use plotters::prelude::*;

/// Line colours, in order of use (colour-blind friendly, Okabe-Ito).
pub const COLORS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// One labelled line.
#[derive(Debug, Clone)]
pub struct Line {
    /// Legend text.
    pub label: String,
    /// Values, one per frequency of the figure.
    pub y: Vec<f64>,
    /// Colour index.
    pub color: usize,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// One chart.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Chart title.
    pub title: String,
    /// Y-axis label, with unit.
    pub y_label: String,
    /// Start the y axis at 0 (magnitudes).
    pub y_from_zero: bool,
    /// The lines.
    pub lines: Vec<Line>,
}

/// A titled grid of panels over one frequency axis.
#[derive(Debug, Clone)]
pub struct Figure<'a> {
    /// Figure title (includes the model name).
    pub title: String,
    /// Frequencies, Hz, ascending.
    pub x: &'a [f64],
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
}

/// Two lines set against each other (A vs B, unweighted vs weighted): the
/// first solid in colour 0, the second dashed in colour 1.
pub fn two_lines(first: (String, Vec<f64>), second: (String, Vec<f64>)) -> Vec<Line> {
    vec![
        Line {
            label: first.0,
            y: first.1,
            color: 0,
            dashed: false,
        },
        Line {
            label: second.0,
            y: second.1,
            color: 1,
            dashed: true,
        },
    ]
}

/// Lines of one colour per input, labelled by input name.
pub fn lines_per_input(inputs: &[String], y: impl Fn(usize) -> Vec<f64>) -> Vec<Line> {
    inputs
        .iter()
        .enumerate()
        .map(|(j, name)| Line {
            label: name.clone(),
            y: y(j),
            color: j,
            dashed: false,
        })
        .collect()
}

const PANEL_W: u32 = 900;
const PANEL_H: u32 = 400;
const TITLE_H: u32 = 40;

/// Indices of the points to draw: all of them when there are few, else per
/// bucket of about one pixel the first, minimum, maximum and last point.
fn thin(x: &[f64], ys: &[&[f64]], width_px: usize) -> Vec<usize> {
    let n = x.len();
    let buckets = width_px.max(1);
    if n <= 4 * buckets {
        return (0..n).collect();
    }
    let mut keep = Vec::with_capacity(4 * buckets * ys.len().max(1));
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        if lo >= hi {
            continue;
        }
        keep.push(lo);
        for y in ys {
            let seg = &y[lo..hi];
            let finite = |i: &usize| seg[*i].is_finite();
            let idx: Vec<usize> = (0..seg.len()).filter(finite).collect();
            if let Some(&imax) = idx.iter().max_by(|&&a, &&b| seg[a].total_cmp(&seg[b])) {
                keep.push(lo + imax);
            }
            if let Some(&imin) = idx.iter().min_by(|&&a, &&b| seg[a].total_cmp(&seg[b])) {
                keep.push(lo + imin);
            }
        }
        keep.push(hi - 1);
    }
    keep.sort_unstable();
    keep.dedup();
    keep
}

fn y_range(panel: &Panel) -> (f64, f64) {
    let finite = panel
        .lines
        .iter()
        .flat_map(|l| l.y.iter().copied())
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if panel.y_from_zero {
        lo = lo.min(0.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        hi.abs().max(1.0) * 0.05
    };
    hi += pad;
    if !panel.y_from_zero || lo < 0.0 {
        lo -= pad;
    }
    (lo, hi)
}

/// Renders `fig`, over frequency, to SVG text.
pub fn render(fig: &Figure<'_>) -> Result<String, String> {
    render_over(fig, "Frequency (Hz)", Legend::UpperRight)
}

/// Where a panel's legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Legend {
    /// Top right (lines that fall or peak inside).
    UpperRight,
    /// Top left (lines that rise to the right, such as a_w against speed).
    UpperLeft,
}

/// How a panel's y axis is scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum YScale {
    /// Linear.
    Linear,
    /// Logarithmic where the panel's positive values span more than a
    /// decade (forces against rpm, spectra), else linear.
    LogWhereWide,
    /// Logarithmic (values <= 0 are left out).
    Log,
}

/// Whether `panel` is drawn on a log axis under `scale`.
pub fn is_log(panel: &Panel, scale: YScale) -> bool {
    match scale {
        YScale::Linear => false,
        YScale::Log => true,
        YScale::LogWhereWide => {
            let (lo, hi) = panel
                .lines
                .iter()
                .flat_map(|l| l.y.iter().copied())
                .filter(|v| v.is_finite() && *v > 0.0)
                .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
            hi > 10.0 * lo
        }
    }
}

/// `panel` with every y as `log10(y)` (values <= 0 or not finite become
/// NaN, left out of the lines and the range), drawn linearly with the
/// tick labels `10^v`.
fn log_panel(panel: &Panel) -> Panel {
    let mut p = panel.clone();
    p.y_from_zero = false;
    p.y_label = format!("{} (log scale)", panel.y_label);
    for line in &mut p.lines {
        for v in &mut line.y {
            *v = if v.is_finite() && *v > 0.0 {
                v.log10()
            } else {
                f64::NAN
            };
        }
    }
    p
}

/// Renders `fig` to SVG text, its common x axis labelled `x_label` (with
/// its unit) instead of frequency, the legends at `legend`.
pub fn render_over(fig: &Figure<'_>, x_label: &str, legend: Legend) -> Result<String, String> {
    render_scaled(fig, x_label, legend, YScale::Linear)
}

/// [`render_over`] with the y axes scaled by `scale`.
pub fn render_scaled(
    fig: &Figure<'_>,
    x_label: &str,
    legend: Legend,
    scale: YScale,
) -> Result<String, String> {
    let legend_at = || match legend {
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
    };
    let columns = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(columns).max(1);
    let (w, h) = (PANEL_W * columns as u32, TITLE_H + PANEL_H * rows as u32);
    let x0 = fig.x.first().copied().unwrap_or(0.0);
    let mut x1 = fig.x.last().copied().unwrap_or(1.0);
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let root = root
            .titled(&fig.title, ("sans-serif", 22))
            .map_err(|e| e.to_string())?;
        let areas = root.split_evenly((rows, columns));
        for (area, panel) in areas.iter().zip(&fig.panels) {
            let log = is_log(panel, scale);
            let logged;
            let panel = if log {
                logged = log_panel(panel);
                &logged
            } else {
                panel
            };
            let (y0, y1) = y_range(panel);
            let decade = |v: &f64| crate::output::format::sig(10f64.powf(*v), 3);
            let mut chart = panel_chart(
                area,
                (&panel.title, 17),
                (x0..x1, y0..y1),
                (x_label, &panel.y_label),
                log.then_some(&decade as &dyn Fn(&f64) -> String),
            )?;
            let ys: Vec<&[f64]> = panel.lines.iter().map(|l| l.y.as_slice()).collect();
            let keep = thin(fig.x, &ys, PANEL_W as usize);
            for line in &panel.lines {
                let color = COLORS[line.color % COLORS.len()];
                let style = color.stroke_width(2);
                let points: Vec<(f64, f64)> = keep
                    .iter()
                    .filter_map(|&i| Some((fig.x[i], *line.y.get(i)?)))
                    .filter(|(_, y)| y.is_finite())
                    .collect();
                let legend = move |(x, y): (i32, i32)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
                };
                let drawn = if line.dashed {
                    chart.draw_series(DashedLineSeries::new(points, 9, 5, style))
                } else {
                    chart.draw_series(LineSeries::new(points, style))
                };
                drawn
                    .map_err(|e| e.to_string())?
                    .label(line.label.as_str())
                    .legend(legend);
            }
            if panel.lines.len() > 1 {
                draw_legend(&mut chart, legend_at())?;
            }
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// A chart's legend at `position`, in the style every plot shares.
pub fn draw_legend<'a, 'b: 'a>(
    chart: &mut ChartContext<
        'a,
        SVGBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    position: SeriesLabelPosition,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .label_font(("sans-serif", 13))
        .draw()
        .map_err(|e| e.to_string())
}

/// One panel's chart on `area`, in the style every plot shares: its
/// caption `(text, size)`, margins, the `(x, y)` ranges and a light mesh
/// with the axis labels `(x_label, y_label)`.
pub fn panel_chart<'a, 'b>(
    area: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    (caption, caption_size): (&str, u32),
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    (x_label, y_label): (&str, &str),
    y_format: Option<&dyn Fn(&f64) -> String>,
) -> Result<
    ChartContext<
        'a,
        SVGBackend<'b>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    String,
> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", caption_size))
        .margin(12)
        .margin_right(28)
        .x_label_area_size(45)
        .y_label_area_size(75)
        .build_cartesian_2d(x, y)
        .map_err(|e| e.to_string())?;
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235));
    if let Some(format) = y_format {
        mesh.y_label_formatter(format);
    }
    mesh.draw().map_err(|e| e.to_string())?;
    Ok(chart)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn panel_of(y: Vec<f64>) -> Panel {
        Panel {
            title: "p".into(),
            y_label: "|F| (N)".into(),
            y_from_zero: true,
            lines: vec![Line {
                label: "a".into(),
                y,
                color: 0,
                dashed: false,
            }],
        }
    }

    #[test]
    fn a_log_axis_where_a_panel_spans_more_than_a_decade() {
        let wide = panel_of(vec![0.5, 3.0, 25.0]);
        let narrow = panel_of(vec![2.0, 3.0, 19.9]);
        assert!(is_log(&wide, YScale::LogWhereWide));
        assert!(!is_log(&narrow, YScale::LogWhereWide));
        assert!(is_log(&narrow, YScale::Log) && !is_log(&wide, YScale::Linear));
        // zeros and negatives neither widen the span nor reach the log axis
        let with_zero = panel_of(vec![0.0, -1.0, 2.0, 3.0]);
        assert!(!is_log(&with_zero, YScale::LogWhereWide));
        let logged = log_panel(&panel_of(vec![0.0, 10.0, 1000.0]));
        assert!(logged.lines[0].y[0].is_nan());
        assert_eq!(&logged.lines[0].y[1..], [1.0, 3.0]);
        assert!(logged.y_label.ends_with("(log scale)") && !logged.y_from_zero);
        let x = [1.0, 2.0, 3.0];
        let fig = Figure {
            title: "t".into(),
            x: &x,
            panels: vec![wide],
            columns: 1,
        };
        let svg = render_scaled(&fig, "rpm", Legend::UpperRight, YScale::LogWhereWide).unwrap();
        assert!(svg.contains("(log scale)"));
    }

    #[test]
    fn renders_text_without_system_fonts() {
        let x: Vec<f64> = (0..100).map(|i| i as f64 * 0.1).collect();
        let fig = Figure {
            title: "model-x: test".into(),
            x: &x,
            panels: vec![Panel {
                title: "panel".into(),
                y_label: "|a| ((m/s^2)/m)".into(),
                y_from_zero: true,
                lines: lines_per_input(&["LF".into(), "RF".into()], |j| {
                    x.iter().map(|v| v * (j + 1) as f64).collect()
                }),
            }],
            columns: 1,
        };
        let svg = render(&fig).unwrap();
        assert!(svg.starts_with("<svg"));
        assert!(svg.trim_end().ends_with("</svg>"));
        for text in ["model-x: test", "Frequency (Hz)", "LF", "RF", "((m/s^2)/m)"] {
            assert!(svg.contains(text), "missing {text}");
        }
    }

    #[test]
    fn thinning_keeps_the_peak() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y = vec![0.0; n];
        y[54_321] = 7.0;
        let keep = thin(&x, &[&y], 900);
        assert!(keep.len() < 4000);
        assert!(keep.contains(&54_321));
        assert_eq!(keep.first(), Some(&0));
        assert_eq!(keep.last(), Some(&(n - 1)));
    }

    #[test]
    fn non_finite_values_do_not_break_the_range() {
        let p = Panel {
            title: String::new(),
            y_label: String::new(),
            y_from_zero: false,
            lines: vec![Line {
                label: "a".into(),
                y: vec![f64::NAN, 2.0, f64::INFINITY],
                color: 0,
                dashed: false,
            }],
        };
        let (lo, hi) = y_range(&p);
        assert!(lo < 2.0 && hi > 2.0);
    }
}

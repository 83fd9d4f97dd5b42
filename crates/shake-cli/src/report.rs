//! `report.html`: one self-contained page per result that a colleague opens
//! offline in any browser. It holds what was run (the command line, shake's
//! version, each model's SHA-256 of its SI form), each model as shake
//! understood it (a mount table in SI units and VCS axes, the plausibility
//! notes, the converted model file), the command's tables, and its plots as
//! interactive plotly.js charts (zoom, hover, legend toggles, a linear/log
//! switch) with units on every axis.
//!
//! The page makes no network request: plotly.js is embedded (the `plotly`
//! crate's copy), the figures are JSON in `<script type="application/json">`
//! elements, and the only hand-written script is glue: it hands each figure
//! to `Plotly.newPlot` and sorts a sortable table on a click on a header. Text from a model or the command line is escaped
//! wherever it lands (HTML text and attributes; `<` in JSON as `\u003c`), so
//! no name can open a tag or close a script.

use crate::commands::Loaded;
use crate::plot::{Figure, YScale};
use plotly::common::{DashType, Line as PlotLine, Mode, Title};
use plotly::layout::update_menu::{Button, ButtonMethod, UpdateMenu, UpdateMenuType};
use plotly::layout::{Axis, AxisType, Layout, Legend};
use plotly::{Plot, Scatter};
use serde_json::json;
use sha2::{Digest, Sha256};
use std::fmt::Write as _;

/// The report's file name in an output directory.
pub const REPORT_FILE: &str = "report.html";

/// Colour `k` of the SVG plots' palette as `#rrggbb`, so both views of a
/// line agree.
fn color(k: usize) -> String {
    let c = crate::plot::COLORS[k % crate::plot::COLORS.len()];
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// `v` for a plotly trace: a value that is not finite (no value) becomes
/// null, a gap, as in the SVG.
fn finite(v: &[f64]) -> Vec<Option<f64>> {
    v.iter().map(|x| x.is_finite().then_some(*x)).collect()
}

/// `s` escaped for HTML text and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() && c != '\n' && c != '\t' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// JSON text safe inside a `<script>` element: no `<` (so no `</script>`).
fn script_json(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('\u{2028}', "\\u2028")
        .replace('\u{2029}', "\\u2029")
}

/// The plotly.js library alone, as the `plotly` crate embeds it (its
/// offline sources also carry MathJax, which the report does not use).
fn plotly_js() -> String {
    let sources = Plot::offline_js_sources();
    match sources.find("</script>") {
        Some(end) => sources[..end + "</script>".len()].to_string(),
        None => sources,
    }
}

/// The SHA-256 of `text`, hex.
pub fn sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .fold(String::new(), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

/// A table: caption, header and rows of text cells (escaped when rendered).
pub struct Table {
    /// What the table shows.
    pub caption: String,
    /// Column names, units in them.
    pub header: Vec<String>,
    /// The cells, row by row.
    pub rows: Vec<Vec<String>>,
}

/// A report being built: sections of HTML in order.
pub struct Report {
    title: String,
    meta: Vec<(String, String)>,
    body: String,
    figures: usize,
}

impl Report {
    /// A report of `command` over `models` (what was run and each model as
    /// understood).
    pub fn new(command: &str, models: &[&Loaded]) -> Self {
        // The program by its name (where it was installed is no part of the result).
        // args_os: an argument that is no UTF-8 shows as replacement characters, never a panic.
        let mut args: Vec<String> = std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        if let Some(program) = args.first_mut() {
            if let Some(name) = std::path::Path::new(program.as_str()).file_name() {
                *program = name.to_string_lossy().into_owned();
            }
        }
        let mut report = Report {
            title: if models.is_empty() {
                format!("shake {command}")
            } else {
                format!(
                    "shake {command}: {}",
                    models
                        .iter()
                        .map(|m| m.model.name())
                        .collect::<Vec<_>>()
                        .join(" vs ")
                )
            },
            meta: vec![
                ("command".into(), args.join(" ")),
                ("shake".into(), env!("CARGO_PKG_VERSION").into()),
            ],
            body: String::new(),
            figures: 0,
        };
        for m in models {
            report.meta.push((
                format!("model {}", m.model.name()),
                format!(
                    "{} (SHA-256 of its SI form {})",
                    m.source,
                    sha256(&m.model.to_yaml_string())
                ),
            ));
        }
        report
    }

    /// A line of what was run (`key`: `value`), after the command line.
    pub fn meta(&mut self, key: &str, value: &str) {
        self.meta.push((key.into(), value.into()));
    }

    /// Preformatted text (a terminal summary, a file snippet).
    pub fn preformatted(&mut self, text: &str) {
        let _ = writeln!(self.body, "<pre>{}</pre>", escape(text));
    }

    /// A heading.
    pub fn heading(&mut self, text: &str) {
        let _ = writeln!(self.body, "<h2>{}</h2>", escape(text));
    }

    /// A paragraph of text.
    pub fn text(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
    }

    /// A table.
    pub fn table(&mut self, table: &Table) {
        self.table_with_class(table, "data");
    }

    /// A table whose rows sort by a column on a click on its header
    /// (numerically where every cell of the column is a number).
    pub fn sortable_table(&mut self, table: &Table) {
        self.table_with_class(table, "data sortable");
    }

    fn table_with_class(&mut self, table: &Table, class: &str) {
        let b = &mut self.body;
        let _ = writeln!(
            b,
            "<table class=\"{class}\"><caption>{}</caption>",
            escape(&table.caption)
        );
        b.push_str("<thead><tr>");
        for h in &table.header {
            let _ = write!(b, "<th>{}</th>", escape(h));
        }
        b.push_str("</tr></thead>\n<tbody>\n");
        for row in &table.rows {
            b.push_str("<tr>");
            for cell in row {
                let _ = write!(b, "<td>{}</td>", escape(cell));
            }
            b.push_str("</tr>\n");
        }
        b.push_str("</tbody></table>\n");
    }

    /// Each model as shake understood it: the mounts in SI units and VCS
    /// axes, the plausibility notes, and the converted model file.
    pub fn models(&mut self, models: &[&Loaded]) {
        for m in models {
            self.heading(&format!("Model {} ({})", m.model.name(), m.source));
            if let Some(op) = &m.operating_point {
                self.text(op);
            }
            let axis =
                |v: &nalgebra::Vector3<f64>| format!("[{}, {}, {}]", num(v.x), num(v.y), num(v.z));
            let rows = m
                .model
                .mounts()
                .iter()
                .map(|mount| {
                    let three =
                        |v: &[f64; 3]| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ");
                    let complex = mount
                        .complex_stiffness
                        .iter()
                        .map(|k| match k {
                            None => "-".to_string(),
                            Some(shake_core::model::ComplexStiffness::LossFactor {
                                loss_factor,
                                ..
                            }) => format!("eta {}", num(*loss_factor)),
                            Some(shake_core::model::ComplexStiffness::Table(_)) => "table".into(),
                        })
                        .collect::<Vec<_>>()
                        .join(", ");
                    vec![
                        mount.name.clone(),
                        mount.kind_label().to_string(),
                        axis(&mount.position),
                        axis(&mount.axes.column(0).into_owned()),
                        axis(&mount.axes.column(2).into_owned()),
                        three(&mount.stiffness),
                        three(&mount.damping),
                        complex,
                    ]
                })
                .collect();
            self.table(&Table {
                caption: "Mounts as understood: SI units, VCS axes (X rearward, Y right, Z up)"
                    .into(),
                header: [
                    "mount",
                    "kind",
                    "position (m)",
                    "axis u",
                    "axis w",
                    "k_u, k_v, k_w (N/m)",
                    "c_u, c_v, c_w (N s/m)",
                    "loss factor or table (u, v, w)",
                ]
                .map(String::from)
                .to_vec(),
                rows,
            });
            let notes: Vec<String> = m
                .warnings
                .iter()
                .chain(m.model.notes())
                .map(|n| n.to_string())
                .collect();
            if notes.is_empty() {
                self.text("Plausibility: no warnings.");
            } else {
                self.body.push_str("<ul class=\"notes\">\n");
                for n in notes {
                    let _ = writeln!(self.body, "<li>{}</li>", escape(&n));
                }
                self.body.push_str("</ul>\n");
            }
            let _ = writeln!(
                self.body,
                "<details><summary>The model file as understood (SI, VCS)</summary><pre>{}</pre></details>",
                escape(&m.model.to_yaml_string())
            );
        }
    }

    /// Each panel of `fig` as an interactive chart over `x_label` (its unit
    /// in it), y linear or log as `scale` chooses for the SVG (a switch
    /// toggles).
    pub fn figure(&mut self, fig: &Figure<'_>, x_label: &str, scale: YScale) {
        for panel in &fig.panels {
            let mut plot = Plot::new();
            for line in &panel.lines {
                let mut style = PlotLine::new().color(color(line.color)).width(2.0);
                if line.dashed {
                    style = style.dash(DashType::Dash);
                }
                plot.add_trace(
                    Scatter::new(fig.x.to_vec(), finite(&line.y))
                        .name(&line.label)
                        .mode(Mode::Lines)
                        .line(style),
                );
            }
            let log = crate::plot::is_log(panel, scale);
            let switch = |label: &str, kind: &str| {
                Button::new()
                    .label(label)
                    .method(ButtonMethod::Relayout)
                    .args(json!([{ "yaxis.type": kind }]))
            };
            let layout = Layout::new()
                .title(Title::with_text(format!("{}: {}", fig.title, panel.title)))
                .x_axis(Axis::new().title(Title::with_text(x_label)))
                .y_axis(
                    Axis::new()
                        .title(Title::with_text(&panel.y_label))
                        .type_(if log { AxisType::Log } else { AxisType::Linear }),
                )
                .legend(Legend::new())
                .update_menus(vec![UpdateMenu::new()
                    .ty(UpdateMenuType::Buttons)
                    .active(i32::from(log))
                    .buttons(vec![switch("linear y", "linear"), switch("log y", "log")])
                    .x(1.0)
                    .y(1.15)]);
            plot.set_layout(layout);
            self.push_plot(&plot);
        }
    }

    /// One mount's static curves, a chart per axis: force (N) against
    /// deflection (mm), the curve as a line, its data points and each load
    /// case's operating point as markers, the stops as dashed lines.
    pub fn static_curves(&mut self, title: &str, panels: &[crate::plot_static::CurvePanel]) {
        let mm = |v: &[f64]| finite(&v.iter().map(|d| d * 1e3).collect::<Vec<_>>());
        for p in panels {
            let mut plot = Plot::new();
            let (x, y): (Vec<f64>, Vec<f64>) = p.curve.iter().copied().unzip();
            plot.add_trace(
                Scatter::new(mm(&x), finite(&y))
                    .name("static curve")
                    .mode(Mode::Lines)
                    .line(PlotLine::new().color(color(0)).width(2.0)),
            );
            let (x, y): (Vec<f64>, Vec<f64>) = p.data.iter().copied().unzip();
            plot.add_trace(
                Scatter::new(mm(&x), finite(&y))
                    .name("data")
                    .mode(Mode::Markers)
                    .marker(plotly::common::Marker::new().color(color(0)).size(5)),
            );
            if let Some([a, b]) = p.stops {
                // Both stops in one trace, a gap between them.
                let (lo, hi) = y
                    .iter()
                    .fold((0.0f64, 0.0f64), |(l, h), v| (l.min(*v), h.max(*v)));
                plot.add_trace(
                    Scatter::new(
                        mm(&[a, a, f64::NAN, b, b]),
                        finite(&[lo, hi, f64::NAN, lo, hi]),
                    )
                    .name("stops")
                    .mode(Mode::Lines)
                    .line(PlotLine::new().color("#787878").dash(DashType::Dash)),
                );
            }
            for (k, (case, d, f)) in p.points.iter().enumerate() {
                plot.add_trace(
                    Scatter::new(mm(&[*d]), finite(&[*f]))
                        .name(case)
                        .mode(Mode::Markers)
                        .marker(plotly::common::Marker::new().color(color(k + 1)).size(10)),
                );
            }
            plot.set_layout(
                Layout::new()
                    .title(Title::with_text(format!("{title}: {}", p.title)))
                    .x_axis(Axis::new().title(Title::with_text("Deflection (mm)")))
                    .y_axis(Axis::new().title(Title::with_text("Force on the body (N)")))
                    .legend(Legend::new()),
            );
            self.push_plot(&plot);
        }
    }

    /// A scatter chart: each of `traces` (name, x, y) as markers, axis
    /// titles with their units; `front`, when given, drawn as a line over
    /// them (a Pareto front).
    pub fn scatter(
        &mut self,
        title: &str,
        (x_label, y_label): (&str, &str),
        traces: &[(String, Vec<f64>, Vec<f64>)],
        front: Option<(String, Vec<f64>, Vec<f64>)>,
    ) {
        let mut plot = Plot::new();
        for (k, (name, x, y)) in traces.iter().enumerate() {
            plot.add_trace(
                Scatter::new(finite(x), finite(y))
                    .name(name)
                    .mode(Mode::Markers)
                    .marker(plotly::common::Marker::new().color(color(k)).size(6)),
            );
        }
        if let Some((name, x, y)) = front {
            plot.add_trace(
                Scatter::new(finite(&x), finite(&y))
                    .name(&name)
                    .mode(Mode::LinesMarkers)
                    .line(PlotLine::new().color("#000000").width(2.0)),
            );
        }
        plot.set_layout(
            Layout::new()
                .title(Title::with_text(title))
                .x_axis(Axis::new().title(Title::with_text(x_label)))
                .y_axis(Axis::new().title(Title::with_text(y_label))),
        );
        self.push_plot(&plot);
    }

    /// A horizontal bar chart of `(label, low, high)` as changes from
    /// `base` (a tornado: the metric with each parameter at its bounds),
    /// sorted by the bar's length; `x_label` names the change and its unit.
    pub fn tornado(&mut self, title: &str, x_label: &str, base: f64, bars: &[(String, f64, f64)]) {
        let mut bars = bars.to_vec();
        let len = |b: &(String, f64, f64)| {
            let l = (b.2 - b.1).abs();
            if l.is_finite() {
                l
            } else {
                -1.0
            }
        };
        bars.sort_by(|a, b| len(a).total_cmp(&len(b)));
        let labels: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
        let mut plot = Plot::new();
        for (k, (name, pick)) in [("at the low bound", 1usize), ("at the high bound", 2)]
            .into_iter()
            .enumerate()
        {
            let value = |b: &(String, f64, f64)| if pick == 1 { b.1 } else { b.2 };
            plot.add_trace(
                plotly::Bar::new(
                    bars.iter().map(|b| value(b) - base).collect::<Vec<f64>>(),
                    labels.clone(),
                )
                .name(name)
                .orientation(plotly::common::Orientation::Horizontal)
                .marker(plotly::common::Marker::new().color(color(k))),
            );
        }
        plot.set_layout(
            Layout::new()
                .title(Title::with_text(title))
                .bar_mode(plotly::layout::BarMode::Overlay)
                .x_axis(Axis::new().title(Title::with_text(x_label)))
                .y_axis(Axis::new().title(Title::with_text("parameter (at its bounds)"))),
        );
        self.push_plot(&plot);
    }

    /// Appends `plot` as a figure: its div and its JSON.
    fn push_plot(&mut self, plot: &Plot) {
        self.figures += 1;
        let id = format!("figure-{}", self.figures);
        let _ = writeln!(
            self.body,
            "<div class=\"plot\" id=\"{id}\"></div>\n<script type=\"application/json\" class=\"figure\" data-target=\"{id}\">{}</script>",
            script_json(&plot.to_json())
        );
    }

    /// The whole page.
    pub fn render(&self) -> String {
        let mut s = String::new();
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; \
             script-src 'unsafe-inline' 'unsafe-eval'; style-src 'unsafe-inline'; img-src data:; \
             font-src data:\">\n<title>{}</title>\n<style>{STYLE}</style>\n",
            escape(&self.title)
        );
        s.push_str(&plotly_js());
        let _ = write!(
            s,
            "\n</head>\n<body>\n<h1>{}</h1>\n<table class=\"meta\">\n",
            escape(&self.title)
        );
        for (k, v) in &self.meta {
            let _ = writeln!(s, "<tr><th>{}</th><td>{}</td></tr>", escape(k), escape(v));
        }
        s.push_str("</table>\n");
        s.push_str(&self.body);
        s.push_str(GLUE);
        s.push_str("</body>\n</html>\n");
        s
    }
}

/// Where `--report FILE` goes, checked before any work: a new or regular
/// file (the single-file rule of `convert`; not standard output, which
/// holds the command's tables).
pub fn report_file(
    path: Option<&std::path::Path>,
) -> crate::error::Result<Option<std::path::PathBuf>> {
    use crate::output::single_file::{destination, Destination};
    match path.map(|p| destination(p, "--report")).transpose()? {
        None => Ok(None),
        Some(Destination::File(target)) => Ok(Some(target)),
        Some(Destination::Stdout) => Err(crate::error::CliError::Input(
            "--report -: the report is a file (standard output holds the tables); give a path"
                .into(),
        )),
    }
}

/// Writes `report` to `target` (from [`report_file`]) atomically.
pub fn write_report_file(target: &std::path::Path, report: &Report) -> crate::error::Result<()> {
    crate::output::single_file::write_atomic(target, report.render().as_bytes())
}

/// A number for a table cell: shortest round-trip text.
pub fn num(v: f64) -> String {
    crate::output::format::Num(v).to_string()
}

const STYLE: &str = "body{font-family:sans-serif;margin:1.5em;max-width:1200px}\
table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #ccc;padding:2px 8px;\
text-align:left}caption{text-align:left;font-weight:bold;padding:4px 0}\
td{font-variant-numeric:tabular-nums;white-space:nowrap}.plot{width:100%;height:460px}table.sortable th{cursor:pointer}pre{background:#f6f6f6;\
padding:8px;overflow:auto}";

/// The glue: each figure's JSON to `Plotly.newPlot`, and a click on a
/// sortable table's header sorts its rows by that column (numbers as
/// numbers; again for the other direction).
const GLUE: &str = "<script>\n\
for (const el of document.querySelectorAll('script.figure')) {\n\
  const fig = JSON.parse(el.textContent);\n\
  Plotly.newPlot(document.getElementById(el.dataset.target), fig.data, fig.layout,\n\
    {responsive: true, displaylogo: false});\n\
}\n\
for (const table of document.querySelectorAll('table.sortable')) {\n\
  table.querySelectorAll('th').forEach((th, col) => th.addEventListener('click', () => {\n\
    const body = table.tBodies[0], rows = Array.from(body.rows);\n\
    const cell = r => r.cells[col].textContent, num = rows.every(r => cell(r) === '' || !isNaN(Number(cell(r))));\n\
    const up = th.dataset.order !== 'up'; th.dataset.order = up ? 'up' : 'down';\n\
    rows.sort((a, b) => (num ? Number(cell(a)) - Number(cell(b)) : cell(a).localeCompare(cell(b))) * (up ? 1 : -1));\n\
    rows.forEach(r => body.appendChild(r));\n\
  }));\n\
}\n\
</script>\n";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_from_a_model_cannot_open_a_tag_or_close_a_script() {
        assert_eq!(escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
        assert_eq!(
            script_json(r#"{"name":"</script><b>"}"#),
            r#"{"name":"\u003c/script>\u003cb>"}"#
        );
    }

    #[test]
    fn plotly_js_is_embedded_without_mathjax() {
        let js = plotly_js();
        assert!(js.starts_with("<script") && js.ends_with("</script>"));
        assert_eq!(js.matches("<script").count(), 1, "one library");
        assert!(js.contains("plotly.js"), "not plotly.js");
        // the first of the crate's scripts (plotly.js), not the second (MathJax)
        assert!(Plot::offline_js_sources().starts_with(&js));
    }

    #[test]
    fn sha256_of_a_known_text() {
        assert_eq!(
            sha256("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}

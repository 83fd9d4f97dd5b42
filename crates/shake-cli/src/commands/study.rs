//! `shake-cli study MODEL STUDY.yaml --out DIR`: a design of experiments or
//! an optimisation of the model (docs/study-cli.md).
//!
//! Everything is read and checked (model, study file, design table) before
//! any work, and computed (designs, metrics, sensitivities, plots) before
//! the first file is written, so bad input (exit 2) or an interruption
//! leaves no output behind. A design that fails (invalid model, failed
//! solve) is a row with NaN metrics and its error in `designs.csv`; the
//! others are kept.

use super::{load_model_at, Loaded};
use crate::error::{printable, CliError, Result};
use crate::output::format::{sig, Num};
use crate::output::names::plot_file;
use crate::output::study_csv::{self, SensitivityRow};
use crate::output::OutputDir;
use crate::plot::{self, Figure, Line, Panel};
use crate::plot_study::{self, Bar, Scatter};
use crate::report::{Report, Table, REPORT_FILE};
use crate::study_file::{self, Plan, Spec, MAX_TABLE_BYTES};
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use shake_core::study::doe::{full_factorial, latin_hypercube, read_design_table};
use shake_core::study::optimize::{self, Objective, Optimum, Problem};
use shake_core::SweepOptions;
use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::PathBuf;

/// Help after the options of `shake-cli study`.
pub const STUDY_AFTER_HELP: &str = "\
STUDY.yaml names the parameters (path and range), the metrics, the grid and band, and either
`doe:` (full_factorial | latin_hypercube: {n, seed} | table: designs.csv) or `optimize:`
(objective, constraints, method gradient | differential_evolution); see docs/study-cli.md.

Files of the result in --out:
  designs.csv       design,<parameter paths>,<metrics>,error, each header `NAME [UNIT]` (SI);
                    one row per design (DOE), or the start (0) and best (1) designs
                    (optimisation); a failed design has NaN metrics and its reason in `error`
  best.yaml         the best design as a model file (DOE: smallest first metric)
  sensitivity.csv   metric,parameter,parameter_value,metric_value,derivative,elasticity,
                    derivative_unit,parameter_unit,metric_unit at the base (DOE) or best
                    (optimisation) design
  tornado.svg       the first metric (DOE) or the objective with each parameter at its bounds
  param_<path>.svg  each metric against the parameter (DOE)
  history.csv/.svg  best objective and constraint violation per iteration (optimisation)
  report.html       one page: the model, every design in a sortable table, the Pareto front
                    of the first two metrics, the tornado, the metrics against each
                    parameter or the history, interactive
  study.txt, .shake-output.json

--out (default shake-study) is checked and locked before any design is evaluated; it must be
new, empty or a previous shake output, and must not hold the model, the study file or its
design table (docs/output-directory.md). A study in which every design fails exits 1 and
writes nothing.

Examples:
  shake-cli study example:sedan-hem study.yaml --out study-out
  shake-cli study car.yaml doe.yaml --out doe-out --json";

/// `shake-cli study`.
/// `study`'s default `--out`: its own, so that a study never replaces the
/// result of `run` in `run`'s default directory.
pub const DEFAULT_STUDY_OUT: &str = "shake-study";

#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    #[command(flatten)]
    pub operating_point: crate::args::OperatingPointArgs,
    /// Study file (YAML, docs/study-cli.md).
    #[arg(value_name = "STUDY")]
    pub study: PathBuf,
    /// Output directory: created if missing, locked while written, replaced
    /// as a whole on success; must be new, empty or a previous shake output.
    #[arg(long, short, value_name = "DIR", default_value = DEFAULT_STUDY_OUT)]
    pub out: PathBuf,
    /// Print a JSON summary (designs, failures, best design, files) instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Evaluate on one thread (the results are identical).
    #[arg(long)]
    pub serial: bool,
}

/// A progress bar on stderr when it is a terminal.
fn progress(len: Option<usize>, what: &str) -> Option<ProgressBar> {
    if !std::io::stderr().is_terminal() || crate::quiet::is_quiet() {
        return None;
    }
    let bar = ProgressBar::with_draw_target(len.map(|n| n as u64), ProgressDrawTarget::stderr());
    let template = if len.is_some() {
        "{msg} [{wide_bar}] {human_pos}/{human_len} designs, {eta} left"
    } else {
        "{msg} {spinner} {human_pos} designs"
    };
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    Some(bar)
}

/// The designs (SI) a DOE plan evaluates.
fn doe_designs(spec: &Spec) -> Result<Vec<f64>> {
    let input = |e: shake_core::ArgumentError| CliError::Input(e.to_string());
    let mut designs = match &spec.plan {
        Plan::FullFactorial => {
            let bounds = spec.own_bounds().unwrap_or_default();
            let levels: Vec<usize> = spec.params.iter().map(|p| p.levels).collect();
            full_factorial(&bounds, &levels).map_err(input)?
        }
        Plan::LatinHypercube { n, seed } => {
            let bounds = spec.own_bounds().unwrap_or_default();
            latin_hypercube(&bounds, *n, *seed).map_err(input)?
        }
        Plan::Table(path) => {
            let shown = path.display().to_string();
            let text = crate::table_file::read_text(path, &shown, MAX_TABLE_BYTES)?;
            read_design_table(&text, spec.study.params())
                .map_err(|e| CliError::Input(format!("{}: {}", printable(&shown), e.message)))?
        }
        Plan::Optimize { .. } => unreachable!("not a DOE"),
    };
    spec.to_si(&mut designs);
    Ok(designs)
}

/// What the study found.
struct Found {
    /// Designs, row-major SI.
    designs: Vec<f64>,
    /// Their metrics, NaN rows for failures.
    metrics: Vec<f64>,
    /// Per design, why it failed.
    errors: Vec<Option<String>>,
    /// The best design's row.
    best: Option<usize>,
    /// The ranking metric (objective, or the first metric for a DOE).
    objective: Objective,
    /// The optimum, for an optimisation.
    optimum: Option<Optimum>,
}

fn run_doe(spec: &Spec, loaded: &Loaded, serial: bool) -> Result<Found> {
    let designs = doe_designs(spec)?;
    let n = designs.len() / spec.params.len();
    let bar = progress(Some(n), "evaluating");
    let control = |k: usize| {
        if let Some(b) = &bar {
            b.inc(k as u64);
        }
        ControlFlow::Continue(())
    };
    let eval = spec
        .study
        .evaluate_controlled(&designs, SweepOptions { parallel: !serial }, &control)
        .map_err(|e| CliError::core(&loaded.source, e));
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let eval = eval?;
    let mut errors = vec![None; n];
    for e in &eval.errors {
        errors[e.design] = Some(e.error.to_string());
    }
    let objective = Objective {
        metric: 0,
        maximize: false,
    };
    let best = optimize::best_design(&eval.values, eval.n_metrics, objective, &[]);
    Ok(Found {
        designs,
        metrics: eval.values,
        errors,
        best,
        objective,
        optimum: None,
    })
}

fn run_optimize(spec: &Spec, loaded: &Loaded) -> Result<Found> {
    let Plan::Optimize {
        objective,
        constraints,
        method,
    } = &spec.plan
    else {
        unreachable!("an optimisation")
    };
    let bounds = spec.bounds().unwrap_or_default();
    // The start: the base design, clamped into the bounds.
    let x0: Vec<f64> = spec
        .study
        .base_values()
        .iter()
        .zip(&bounds)
        .map(|(&b, &(lo, hi))| b.clamp(lo, hi))
        .collect();
    let bar = progress(None, "optimising");
    let control = |_: usize| {
        if let Some(b) = &bar {
            b.inc(1);
        }
        ControlFlow::Continue(())
    };
    let optimum = optimize::optimize_controlled(
        &spec.study,
        *objective,
        &bounds,
        constraints,
        *method,
        &x0,
        &control,
    )
    .map_err(|e| CliError::core(&loaded.source, e));
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let optimum = optimum?;
    let nm = spec.study.metrics().len();
    let (start_metrics, start_error) = match spec.study.evaluate_one(&x0) {
        Ok(m) => (m, None),
        Err(e) => (vec![f64::NAN; nm], Some(e.error.to_string())),
    };
    let mut designs = x0;
    designs.extend_from_slice(&optimum.values);
    let mut metrics = start_metrics;
    metrics.extend_from_slice(&optimum.metrics);
    Ok(Found {
        designs,
        metrics,
        errors: vec![start_error, None],
        best: Some(1),
        objective: *objective,
        optimum: Some(optimum),
    })
}

/// Sensitivity rows and tornado bars at `x` (SI).
fn sensitivity(
    spec: &Spec,
    loaded: &Loaded,
    x: &[f64],
    metric: usize,
) -> Result<(Vec<SensitivityRow>, f64, Vec<Bar>)> {
    let model = spec.study.base();
    let (m, jac) = Problem::gradient(&spec.study, x).map_err(|e| {
        CliError::Solve(format!(
            "{}: sensitivities at the design: {e}",
            loaded.source
        ))
    })?;
    let names = spec.study.metric_names();
    let params = spec.study.params();
    let np = params.len();
    let mut rows = Vec::with_capacity(names.len() * np);
    for (i, metric) in spec.study.metrics().iter().enumerate() {
        for (j, p) in params.iter().enumerate() {
            rows.push(SensitivityRow {
                metric: names[i].clone(),
                parameter: p.path().to_string(),
                parameter_value: x[j],
                metric_value: m[i],
                derivative: jac[i * np + j],
                parameter_unit: p.unit(),
                metric_unit: metric.unit(model),
            });
        }
    }
    // Tornado: each parameter alone at its bounds.
    let bounds = spec.bounds().unwrap_or_else(|| {
        // A table study without ranges: +-10 % of the value.
        x.iter()
            .map(|&v| ((0.9 * v).min(1.1 * v), (0.9 * v).max(1.1 * v)))
            .collect()
    });
    let (lo, hi): (Vec<f64>, Vec<f64>) = bounds.into_iter().unzip();
    let bars = shake_core::study::tornado(&spec.study, x, &lo, &hi, metric)
        .map_err(|e| CliError::core(&loaded.source, e))?
        .into_iter()
        .map(|b| Bar {
            label: b.param,
            at_lo: b.metric_lo,
            at_hi: b.metric_hi,
        })
        .collect();
    Ok((rows, m[metric], bars))
}

fn render_err(file: &str) -> impl Fn(String) -> CliError + '_ {
    move |message| CliError::Plot {
        file: file.to_string(),
        message,
    }
}

/// Runs `shake-cli study`.
pub fn study(args: &StudyArgs) -> Result<String> {
    let loaded = load_model_at(&args.model, &args.operating_point)?;
    let spec = study_file::read(&args.study, &loaded.model)?;
    // Locked and checked before the work, so a run that cannot write (or
    // would replace one of its inputs) fails at once.
    let mut inputs = loaded.inputs.clone();
    inputs.push(args.study.clone());
    if let Plan::Table(p) = &spec.plan {
        inputs.push(p.clone());
    }
    let mut dir = OutputDir::create(&args.out, "study", &inputs)?;
    let model = spec.study.base();
    let name = model.name().to_string();
    let param_names: Vec<String> = spec
        .study
        .params()
        .iter()
        .map(|p| p.path().to_string())
        .collect();
    let metric_names = spec.study.metric_names();
    let units: Vec<String> = spec.study.metrics().iter().map(|m| m.unit(model)).collect();
    let np = param_names.len();
    let nm = metric_names.len();

    let found = match spec.plan {
        Plan::Optimize { .. } => run_optimize(&spec, &loaded)?,
        _ => run_doe(&spec, &loaded, args.serial)?,
    };
    let n = found.errors.len();
    let n_failed = found.errors.iter().filter(|e| e.is_some()).count();
    if n > 0 && n_failed == n {
        // Nothing to report: a failure, not a result (exit 1, nothing written).
        let first = found
            .errors
            .iter()
            .flatten()
            .next()
            .cloned()
            .unwrap_or_default();
        return Err(CliError::Solve(format!(
            "{}: all {n} designs failed, so the study has no result; the first: {}",
            loaded.source,
            printable(&first)
        )));
    }
    let best_values = found
        .best
        .map(|b| found.designs[b * np..(b + 1) * np].to_vec());
    let best_yaml = match &best_values {
        Some(x) => {
            let m = spec
                .study
                .model_at(x)
                .map_err(|e| CliError::core(&loaded.source, e.error))?;
            let mut text = format!(
                "# the best design of shake-cli study {} on {}\n",
                printable(&args.study.display().to_string()),
                printable(&loaded.source)
            );
            for (p, v) in param_names.iter().zip(x) {
                text.push_str(&format!("#   {} = {v}\n", printable(p)));
            }
            Some(text + &m.to_yaml_string())
        }
        None => None,
    };
    let at = match (&found.optimum, &best_values) {
        (Some(_), Some(x)) => x.clone(),
        _ => spec.study.base_values(),
    };
    // A design whose sensitivities cannot be computed (say, a base model
    // whose solve fails) does not cost the designs: the files are left out.
    let (sens, sens_note) = if spec.sensitivity {
        match sensitivity(&spec, &loaded, &at, found.objective.metric) {
            Ok(s) => (Some(s), None),
            Err(e) => (None, Some(format!("no sensitivities: {e}"))),
        }
    } else {
        (None, None)
    };

    // Plots.
    let mut plots: Vec<(String, String)> = Vec::new();
    let mut history: Option<Figure> = None;
    let history_x: Vec<f64> = found
        .optimum
        .iter()
        .flat_map(|o| o.history.iter().map(|h| h.iteration as f64))
        .collect();
    if let Some((_, base, bars)) = &sens {
        let k = found.objective.metric;
        let file = "tornado.svg".to_string();
        let svg = plot_study::tornado(
            &format!(
                "{name}: {} with each parameter at its bounds",
                metric_names[k]
            ),
            &format!("{} ({})", metric_names[k], units[k]),
            *base,
            bars,
        )
        .map_err(render_err(&file))?;
        plots.push((file, svg));
    }
    match &found.optimum {
        None => {
            for (j, (p, param)) in param_names.iter().zip(spec.study.params()).enumerate() {
                let file = plot_file("param_", p);
                let panels: Vec<Scatter> = (0..nm)
                    .map(|k| Scatter {
                        title: metric_names[k].clone(),
                        y_label: format!("{} ({})", metric_names[k], units[k]),
                        points: (0..n)
                            .map(|i| (found.designs[i * np + j], found.metrics[i * nm + k]))
                            .collect(),
                    })
                    .collect();
                let svg = plot_study::scatter(
                    &format!("{name}: metrics against {p}"),
                    &format!("{p} ({})", param.unit()),
                    &panels,
                )
                .map_err(render_err(&file))?;
                plots.push((file, svg));
            }
        }
        Some(o) if !o.history.is_empty() => {
            let k = found.objective.metric;
            let line = |label: &str, y: Vec<f64>| Line {
                label: label.to_string(),
                y,
                color: 0,
                dashed: false,
            };
            let mut panels = vec![Panel {
                title: format!("Best design so far: {}", metric_names[k]),
                y_label: format!("{} ({})", metric_names[k], units[k]),
                y_from_zero: false,
                lines: vec![line(
                    "best",
                    o.history.iter().map(|h| h.best_objective).collect(),
                )],
            }];
            if matches!(&spec.plan, Plan::Optimize { constraints, .. } if !constraints.is_empty()) {
                panels.push(Panel {
                    title: "Largest constraint violation of the iteration".into(),
                    y_label: "relative violation (1)".into(),
                    y_from_zero: true,
                    lines: vec![line(
                        "max violation",
                        o.history.iter().map(|h| h.max_violation.min(1e3)).collect(),
                    )],
                });
            }
            let fig = Figure {
                title: format!("{name}: optimisation history"),
                x: &history_x,
                panels,
                columns: 1,
            };
            let file = "history.svg".to_string();
            let svg = plot::render_over(&fig, "Iteration", plot::Legend::UpperRight)
                .map_err(render_err(&file))?;
            plots.push((file, svg));
            history = Some(fig);
        }
        Some(_) => {}
    }

    // Write.
    let param_units: Vec<&str> = spec.study.params().iter().map(|p| p.unit()).collect();
    let columns = study_csv::Column::zip;
    let metric_units: Vec<&str> = units.iter().map(String::as_str).collect();
    dir.write("designs.csv", |w| {
        study_csv::write_designs(
            w,
            &columns(&param_names, &param_units),
            &columns(&metric_names, &metric_units),
            &found.designs,
            &found.metrics,
            &found.errors,
        )
    })?;
    if let Some(text) = &best_yaml {
        dir.write_bytes("best.yaml", text.as_bytes())?;
    }
    if let Some((rows, _, _)) = &sens {
        dir.write("sensitivity.csv", |w| study_csv::write_sensitivity(w, rows))?;
    }
    if let Some(o) = &found.optimum {
        dir.write("history.csv", |w| {
            study_csv::write_history(w, &o.history, &units[found.objective.metric])
        })?;
    }
    for (file, svg) in &plots {
        dir.write_bytes(file, svg.as_bytes())?;
    }
    let mut report = Report::new("study", &[&loaded]);
    report.meta("study", &args.study.display().to_string());
    report.models(&[&loaded]);
    report.heading(&format!("Designs: {n}, failed: {n_failed}"));
    if let Some(b) = found.best {
        report.text(&format!(
            "best design: {} ({} {} {})",
            b,
            if found.objective.maximize {
                "largest"
            } else {
                "smallest"
            },
            metric_names[found.objective.metric],
            sig(found.metrics[b * nm + found.objective.metric], 6)
        ));
    }
    if let Some((_, base, bars)) = &sens {
        let k = found.objective.metric;
        let bars: Vec<(String, f64, f64)> = bars
            .iter()
            .map(|b| (b.label.clone(), b.at_lo, b.at_hi))
            .collect();
        report.tornado(
            &format!(
                "{name}: {} with each parameter at its bounds",
                metric_names[k]
            ),
            &format!(
                "change of {} from {} ({})",
                metric_names[k],
                sig(*base, 6),
                units[k]
            ),
            *base,
            &bars,
        );
    }
    let column = |k: usize| -> Vec<f64> { (0..n).map(|i| found.metrics[i * nm + k]).collect() };
    if nm >= 2 {
        // The Pareto front of the first two metrics, each as the objective ranks it.
        let sense = |k: usize| {
            if k == found.objective.metric && found.objective.maximize {
                -1.0
            } else {
                1.0
            }
        };
        let (a, b) = (column(0), column(1));
        let ok: Vec<usize> = (0..n)
            .filter(|&i| found.errors[i].is_none() && a[i].is_finite() && b[i].is_finite())
            .collect();
        let mut front: Vec<usize> = ok
            .iter()
            .copied()
            .filter(|&i| {
                !ok.iter().any(|&j| {
                    let (da, db) = (sense(0) * (a[j] - a[i]), sense(1) * (b[j] - b[i]));
                    da <= 0.0 && db <= 0.0 && (da < 0.0 || db < 0.0)
                })
            })
            .collect();
        front.sort_by(|&i, &j| a[i].total_cmp(&a[j]));
        report.scatter(
            &format!(
                "{name}: {} against {} for every design",
                metric_names[1], metric_names[0]
            ),
            (
                &format!("{} ({})", metric_names[0], units[0]),
                &format!("{} ({})", metric_names[1], units[1]),
            ),
            &[("designs".to_string(), a.clone(), b.clone())],
            Some((
                "Pareto front".to_string(),
                front.iter().map(|&i| a[i]).collect(),
                front.iter().map(|&i| b[i]).collect(),
            )),
        );
    }
    if found.optimum.is_none() {
        for (j, (p, param)) in param_names.iter().zip(spec.study.params()).enumerate() {
            let x: Vec<f64> = (0..n).map(|i| found.designs[i * np + j]).collect();
            for k in 0..nm {
                report.scatter(
                    &format!("{name}: {} against {p}", metric_names[k]),
                    (
                        &format!("{p} ({})", param.unit()),
                        &format!("{} ({})", metric_names[k], units[k]),
                    ),
                    &[(metric_names[k].clone(), x.clone(), column(k))],
                    None,
                );
            }
        }
    }
    if let Some(fig) = &history {
        report.figure(fig, "Iteration", plot::YScale::Linear);
    }
    let mut header_row = vec!["design".to_string()];
    header_row.extend(param_names.iter().map(|p| p.to_string()));
    header_row.extend(
        metric_names
            .iter()
            .zip(&units)
            .map(|(m, u)| format!("{m} ({u})")),
    );
    header_row.push("error".into());
    report.sortable_table(&Table {
        caption: "Every design (designs.csv); click a column's header to sort by it".into(),
        header: header_row,
        rows: (0..n)
            .map(|i| {
                let mut row = vec![i.to_string()];
                row.extend(
                    found.designs[i * np..(i + 1) * np]
                        .iter()
                        .map(|v| Num(*v).to_string()),
                );
                row.extend(
                    found.metrics[i * nm..(i + 1) * nm]
                        .iter()
                        .map(|v| Num(*v).to_string()),
                );
                row.push(found.errors[i].clone().unwrap_or_default());
                row
            })
            .collect(),
    });
    dir.write_bytes(REPORT_FILE, report.render().as_bytes())?;
    let what = match &spec.plan {
        Plan::FullFactorial => "full factorial".to_string(),
        Plan::LatinHypercube { n, seed } => format!("Latin hypercube of {n}, seed {seed}"),
        Plan::Table(p) => format!("design table {}", p.display()),
        Plan::Optimize { method, .. } => match method {
            optimize::Method::Gradient => "optimisation, gradient method".to_string(),
            optimize::Method::DifferentialEvolution {
                seed,
                population,
                generations,
            } => format!(
                "optimisation, differential evolution (seed {seed}, population {population}, \
                 {generations} generations)"
            ),
        },
    };
    let mut header = vec![
        format!("model: {name} ({})", loaded.source),
        format!("study: {} ({what})", args.study.display()),
        format!("grid: {} Hz, {} points", spec.grid, spec.grid.len()),
        format!("band: {} Hz", spec.band),
        format!("designs: {n}, failed: {n_failed}"),
    ];
    header.extend(sens_note.iter().cloned());
    let mut files: Vec<String> = dir.files().to_vec();
    files.push("study.txt".into());
    let wrote = dir.finish(&header)?;

    let best_metrics = found
        .best
        .map(|b| found.metrics[b * nm..(b + 1) * nm].to_vec());
    if args.json {
        let obj = |keys: &[String], vals: &[f64]| {
            serde_json::Value::Object(
                keys.iter()
                    .zip(vals)
                    .map(|(k, &v)| (k.clone(), json_num(v)))
                    .collect(),
            )
        };
        let mut summary = serde_json::json!({
            "model": loaded.source,
            "operating_point": loaded.operating_point,
            "designs": n,
            "failed": n_failed,
            "files": files,
            "out": args.out.display().to_string(),
        });
        if let (Some(x), Some(m)) = (&best_values, &best_metrics) {
            summary["best"] = serde_json::json!({
                "design": found.best,
                "values": obj(&param_names, x),
                "metrics": obj(&metric_names, m),
            });
        }
        if let Some(note) = &sens_note {
            summary["note"] = note.clone().into();
        }
        if let Some(o) = &found.optimum {
            summary["best"]["feasible"] = o.feasible.into();
            summary["best"]["violation"] = json_num(o.violation);
            summary["stopped"] = o.stop_reason().into();
            summary["evaluations"] = o.evaluations.into();
        }
        return Ok(format!("{summary:#}\n"));
    }
    let mut out = String::new();
    loaded.write_operating_point(&mut out);
    match &found.optimum {
        None => outln!(out, "{name}: {what}: {n} designs, {n_failed} failed"),
        Some(_) => outln!(out, "{name}: {what}"),
    }
    if let Some(o) = &found.optimum {
        outln!(
            out,
            "  {} designs evaluated, {}, {}",
            o.evaluations,
            o.stop_reason(),
            if o.feasible {
                "feasible".to_string()
            } else {
                format!(
                    "infeasible: no design met the constraints (smallest violation {})",
                    sig(o.violation, 3)
                )
            }
        );
    }
    if let (Some(x), Some(m)) = (&best_values, &best_metrics) {
        outln!(out, "best design ({}):", found.best.unwrap_or(0));
        for ((p, v), param) in param_names.iter().zip(x).zip(spec.study.params()) {
            outln!(
                out,
                "  {:<40} {:>14} {}",
                printable(p),
                sig(*v, 6),
                param.unit()
            );
        }
        for ((k, v), u) in metric_names.iter().zip(m).zip(&units) {
            outln!(out, "  {:<40} {:>14} {u}", printable(k), sig(*v, 6));
        }
    }
    if let Some(note) = &sens_note {
        outln!(out, "{}", printable(note));
    }
    outln!(out, "{wrote}");
    Ok(out)
}

/// A JSON number (a non-finite one as a string, never null).
fn json_num(v: f64) -> serde_json::Value {
    crate::output::format::json_f64(v)
}

//! `shake-cli ride MODEL --road C --speed-kmh 60`: how much the seat shakes
//! on a road (shake-core's [`shake_core::ride`]; formulas in docs/ride.md).
//!
//! Frequency domain: the seat tracks' RMS and ISO 2631-1 weighted RMS a_w
//! with the Annex C comfort reaction, at one speed or against speed, and
//! the part of the weighting's band the grid covers. Time domain
//! (`--profile`, or `--time-domain` on a spectral road): the seat-track
//! acceleration history and its metrics. Everything is computed before the
//! first file is written, so a failing input leaves no output behind.

use super::{load_model_at, sweep, Loaded};
use crate::error::{CliError, Result};
use crate::output::format::{json_f64, sig, Num};
use crate::output::ride_csv;
use crate::output::OutputDir;
use crate::plot::{self, Figure, Legend, Line, Panel};
use crate::report::{Report, Table, REPORT_FILE};
use crate::ride_args::{RideArgs, RoadArgs};
use crate::table_file::read_table;
use serde_json::json;
use shake_core::ride::{
    comfort_reaction, BandCoverage, Coherence, RideResponse, RideSpeedSweep, Road, Weighting,
};
use shake_core::ResponseId;

/// Columns of a `--road-table` file.
pub const ROAD_TABLE_COLUMNS: [&str; 2] = ["n_cycles_per_m", "gd_m3"];
/// Columns of a `--profile` file.
pub const PROFILE_COLUMNS: [&str; 3] = ["distance_m", "left_m", "right_m"];

/// The command-line option of each argument of shake-core's ride API, so
/// that an error names what the user typed.
const OPTIONS: [(&str, &str); 10] = [
    ("class", "--road"),
    ("gd_n0", "--road-gd-n0"),
    ("waviness", "--road-waviness"),
    ("coherence", "--coherence"),
    ("weighting", "--weighting"),
    ("frequency_hz", "--freq"),
    ("speed_m_s", "--speed-kmh"),
    ("duration_s", "--duration-s"),
    ("dt_s", "--dt-s"),
    ("seed", "--seed"),
];

/// A shake-core argument error, named by its command-line option (bad
/// input, exit 2). Speeds are checked in km/h on the command line, so a
/// core speed error is one the parser let through (a speed above the
/// core's limit).
pub fn option_error(e: shake_core::ArgumentError) -> CliError {
    match OPTIONS.iter().find(|(arg, _)| *arg == e.argument) {
        Some((_, flag)) => CliError::Input(format!("{flag}: {}", e.message)),
        None => CliError::Input(e.to_string()),
    }
}

/// The spectral road `args` describe (`None`: none given). Core errors are
/// reported against the option or file they came from.
pub fn spectral_road(args: &RoadArgs) -> Result<Option<Road>> {
    if args.road_waviness.is_some() && args.road_gd_n0.is_none() {
        return Err(CliError::Input(
            "--road-waviness shapes the custom power law of --road-gd-n0 only; \
             an ISO 8608 class or a table has its own"
                .into(),
        ));
    }
    let road = if let Some(class) = &args.road {
        Road::iso8608(class).map_err(option_error)?
    } else if let Some(gd) = args.road_gd_n0 {
        Road::power_law(gd, args.road_waviness.unwrap_or(DEFAULT_WAVINESS)).map_err(option_error)?
    } else if let Some(path) = &args.road_table {
        let t = read_table(path, &ROAD_TABLE_COLUMNS)?;
        Road::table(&t.columns[0], &t.columns[1])
            .map_err(|e| t.error(&path.display().to_string(), &ROAD_TABLE_COLUMNS, e))?
    } else {
        return Ok(None);
    };
    Ok(Some(road.extrapolate(args.extrapolate)))
}

/// A short name of `road` for plot titles: `ISO 8608 class C`, or the
/// core's description.
pub fn road_title(road: &Road) -> String {
    match road.class() {
        Some(c) => format!("ISO 8608 class {c}"),
        None => road.describe(),
    }
}

/// `--coherence`, as the core names it.
pub fn coherence(args: &RoadArgs) -> Result<Coherence> {
    Coherence::parse(args.coherence.as_deref().unwrap_or("isotropic")).map_err(option_error)
}

/// The waviness of `--road-gd-n0` without `--road-waviness` (ISO 8608's).
pub const DEFAULT_WAVINESS: f64 = 2.0;

/// `--weighting`, as the core names it.
pub fn weighting(name: &str) -> Result<Weighting> {
    Weighting::parse(name).map_err(option_error)
}

/// One row of `ride.csv` and of the printed table.
#[derive(Debug, Clone)]
pub struct RideRow {
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Seat track index.
    pub seat: usize,
    /// RMS, m/s^2.
    pub rms: f64,
    /// Weighted RMS a_w, m/s^2.
    pub weighted_rms: f64,
}

impl RideRow {
    /// ISO 2631-1 Annex C's reaction to this row's a_w.
    pub fn comfort(&self) -> &'static str {
        comfort_reaction(self.weighted_rms)
    }
}

/// Rows of a speed sweep, speed outermost.
pub fn sweep_rows(s: &RideSpeedSweep, speeds_kmh: &[f64]) -> Vec<RideRow> {
    let mut rows = Vec::new();
    for (i, &v) in speeds_kmh.iter().enumerate() {
        for seat in 0..s.seat_tracks.len() {
            rows.push(RideRow {
                speed_kmh: v,
                seat,
                rms: s.rms[[i, seat]],
                weighted_rms: s.weighted_rms[[i, seat]],
            });
        }
    }
    rows
}

/// Runs `shake-cli ride`.
pub fn ride(args: &RideArgs) -> Result<String> {
    let loaded = load_model_at(&args.model, &args.operating_point)?;
    let w = weighting(&args.weighting)?;
    let coh = coherence(&args.road)?;
    if (args.duration_s.is_some() || args.dt_s.is_some() || args.seed.is_some())
        && !(args.time_domain || args.profile.is_some())
    {
        return Err(CliError::Input(
            "--duration-s, --dt-s and --seed set up a time history: add --time-domain, or give \
             a --profile"
                .into(),
        ));
    }
    if args.profile.is_some() || args.time_domain {
        return super::ride_time::ride_time(args, &loaded, w, coh);
    }
    let Some(road) = spectral_road(&args.road)? else {
        return Err(CliError::Input(
            "give a road: --road CLASS, --road-gd-n0, --road-table or --profile".into(),
        ));
    };
    let freqs = args.grid().points();
    let speeds_m_s = args.speed.m_s();
    // Locked and checked before the work, so a run that cannot write fails at once.
    let mut dir = match &args.out {
        Some(d) => Some(OutputDir::create(
            d,
            "ride",
            &[&loaded.inputs[..], &args.input_files()].concat(),
        )?),
        None => None,
    };
    let solver = super::response_solver(&loaded)?;
    solver
        .check_road()
        .map_err(|e| CliError::core(&loaded.source, e.into()))?;
    // The road's band first: a grid outside it fails before the sweep.
    let layout = loaded.model.wheel_layout();
    for &v in &speeds_m_s {
        shake_core::ride::spectral::input_psd(&layout, &road, v, &freqs, coh)
            .map_err(option_error)?;
    }
    let frf = sweep(&loaded, &solver, &freqs, false)?;
    let seats = frf.labels.seat_tracks.clone();
    let core = option_error;

    let (rows, coverage, single) = if args.speed.is_sweep() {
        let s = RideSpeedSweep::new(&frf, &layout, &road, &speeds_m_s, coh, w).map_err(core)?;
        (sweep_rows(&s, &args.speed.kmh), s.coverage, None)
    } else {
        let r = RideResponse::new(frf, &layout, &road, speeds_m_s[0], coh).map_err(core)?;
        let rows = (0..r.labels().seat_tracks.len())
            .map(|seat| {
                let id = ResponseId::SeatTrack(seat);
                Ok(RideRow {
                    speed_kmh: args.speed.kmh[0],
                    seat,
                    rms: r.rms(id).map_err(core)?,
                    weighted_rms: r.weighted_rms(id, w).map_err(core)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let coverage = r.band_coverage(w);
        (rows, coverage, Some(r))
    };
    let seats = &seats;

    let mut out = String::new();
    if args.json {
        outln!(
            out,
            "{}",
            json_text(&loaded, seats, args, &road, coh, w, &rows, &coverage)
        );
    } else {
        loaded.write_operating_point(&mut out);
        outln!(
            out,
            "{}: ride on {}, {} coherence, {}",
            loaded.model.name(),
            road.describe(),
            coh.name(),
            args.speed
        );
        outln!(
            out,
            "  grid {} Hz ({} points); {}",
            args.grid(),
            args.grid().len(),
            coverage.describe()
        );
        table(&mut out, seats, w, &rows, args.speed.is_sweep());
    }

    if let Some(mut d) = dir.take() {
        let mut report = Report::new("ride", &[&loaded]);
        report.models(&[&loaded]);
        report.heading(&format!("Ride on {}", road.describe()));
        report.text(&format!(
            "{} coherence, {}; grid {} Hz ({} points); {}",
            coh.name(),
            args.speed,
            args.grid(),
            args.grid().len(),
            coverage.describe()
        ));
        report.table(&ride_table(seats, w, &rows));
        let plots = match &single {
            Some(r) => vec![(
                "ride_psd.svg".to_string(),
                psd_plot(&loaded, r, w, &road, args, &mut report)?,
            )],
            None => vec![(
                "ride_speed.svg".to_string(),
                speed_plot(
                    &loaded,
                    seats,
                    &rows,
                    &args.speed.kmh,
                    w,
                    &road,
                    &mut report,
                )?,
            )],
        };
        d.write_bytes(REPORT_FILE, report.render().as_bytes())?;
        d.write("ride.csv", |f| {
            ride_csv::write_ride(f, seats, &rows, w, &coverage)
        })?;
        if let Some(r) = &single {
            d.write("ride_psd.csv", |f| ride_csv::write_ride_psd(f, r))?;
        }
        for (name, svg) in &plots {
            d.write_bytes(name, svg.as_bytes())?;
        }
        let header = [
            loaded.model_line(),
            format!("road: {}", road.describe()),
            format!("coherence: {}", coh.name()),
            format!("speed: {}", args.speed),
            format!("grid: {} Hz, {} points", args.grid(), args.grid().len()),
            format!("weighting: {}; {}", w.name(), coverage.describe()),
        ];
        let wrote = d.finish(&header)?;
        if !args.json {
            outln!(out, "{wrote}");
        }
    }
    Ok(out)
}

/// The report's table: per speed and seat track, RMS, a_w and the reaction.
fn ride_table(seats: &[String], w: Weighting, rows: &[RideRow]) -> Table {
    Table {
        caption: "Seat-track vertical acceleration (ride.csv)".into(),
        header: vec![
            "speed (km/h)".into(),
            "response".into(),
            "rms (m/s^2)".into(),
            format!("a_w {} (m/s^2)", w.name()),
            "comfort (ISO 2631-1 Annex C)".into(),
        ],
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    Num(r.speed_kmh).to_string(),
                    format!("accel:seat.{}", seats[r.seat]),
                    sig(r.rms, 4),
                    sig(r.weighted_rms, 4),
                    r.comfort().to_string(),
                ]
            })
            .collect(),
    }
}

/// The printed table: per speed and seat track, RMS, a_w and the reaction.
pub fn table(out: &mut String, seats: &[String], w: Weighting, rows: &[RideRow], sweep: bool) {
    let names: Vec<String> = seats.iter().map(|s| format!("accel:seat.{s}")).collect();
    let wr = names.iter().map(String::len).max().unwrap_or(0).max(8);
    let aw = format!("a_w {} (m/s^2)", w.name());
    if rows.is_empty() {
        outln!(out, "  (the model has no seat tracks)");
        return;
    }
    if sweep {
        outln!(
            out,
            "  {:>9}  {:<wr$}  {:>11}  {:>16}  comfort (ISO 2631-1 Annex C)",
            "speed_kmh",
            "response",
            "rms (m/s^2)",
            aw
        );
    } else {
        outln!(
            out,
            "  {:<wr$}  {:>11}  {:>16}  comfort (ISO 2631-1 Annex C)",
            "response",
            "rms (m/s^2)",
            aw
        );
    }
    for r in rows {
        let name = &names[r.seat];
        if sweep {
            outln!(
                out,
                "  {:>9}  {:<wr$}  {:>11}  {:>16}  {}",
                Num(r.speed_kmh).to_string(),
                name,
                sig(r.rms, 4),
                sig(r.weighted_rms, 4),
                r.comfort()
            );
        } else {
            outln!(
                out,
                "  {:<wr$}  {:>11}  {:>16}  {}",
                name,
                sig(r.rms, 4),
                sig(r.weighted_rms, 4),
                r.comfort()
            );
        }
    }
}

pub fn coverage_json(c: &BandCoverage) -> serde_json::Value {
    json!({
        "weighting": c.weighting.name(),
        "band_hz": [c.band_hz.0, c.band_hz.1],
        "grid_hz": [c.grid_hz.0, c.grid_hz.1],
        "covered_hz": c.covered_hz.map(|(a, b)| vec![a, b]),
        "complete": c.is_complete(),
        "note": c.describe(),
    })
}

#[allow(clippy::too_many_arguments)] // one JSON object of the run's facts
fn json_text(
    loaded: &Loaded,
    seats: &[String],
    args: &RideArgs,
    road: &Road,
    coh: Coherence,
    w: Weighting,
    rows: &[RideRow],
    coverage: &BandCoverage,
) -> String {
    let results: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            json!({
                "speed_kmh": r.speed_kmh,
                "response": format!("accel:seat.{}", seats[r.seat]),
                "rms": json_f64(r.rms),
                "weighted_rms": json_f64(r.weighted_rms),
                "comfort": r.comfort(),
            })
        })
        .collect();
    json!({
        "model": loaded.model.name(),
        "operating_point": loaded.operating_point,
        "road": road.describe(),
        "coherence": coh.name(),
        "weighting": w.name(),
        "frequency_hz": {"start": args.grid().start, "stop": args.grid().last(), "step": args.grid().step, "points": args.grid().len()},
        "band_coverage": coverage_json(coverage),
        "unit": "m/s^2",
        "results": results,
    })
    .to_string()
}

/// Renders a ride plot, a log axis where a panel spans more than a decade
/// (a PSD over 0-100 Hz does).
fn render(
    file: &str,
    fig: &Figure<'_>,
    x_label: &str,
    legend: Legend,
    report: &mut Report,
) -> Result<String> {
    report.figure(fig, x_label, plot::YScale::LogWhereWide);
    plot::render_scaled(fig, x_label, legend, plot::YScale::LogWhereWide).map_err(|message| {
        CliError::Plot {
            file: file.to_string(),
            message,
        }
    })
}

/// Seat-track PSDs, unweighted (solid) and weighted (dashed), one panel per seat.
fn psd_plot(
    loaded: &Loaded,
    r: &RideResponse,
    w: Weighting,
    road: &Road,
    args: &RideArgs,
    report: &mut Report,
) -> Result<String> {
    let psd = r.seat_track_psd();
    let f = &r.frequency_hz;
    let w2: Vec<f64> = f.iter().map(|&f| w.response(f).norm_sqr()).collect();
    let panels = r
        .labels()
        .seat_tracks
        .iter()
        .enumerate()
        .map(|(s, seat)| {
            let p: Vec<f64> = psd.column(s).to_vec();
            Panel {
                title: format!("accel:seat.{seat}"),
                y_label: "PSD ((m/s^2)^2/Hz)".into(),
                y_from_zero: true,
                lines: plot::two_lines(
                    ("unweighted".into(), p.clone()),
                    (
                        format!("{}-weighted", w.name()),
                        p.iter().zip(&w2).map(|(p, w)| p * w).collect(),
                    ),
                ),
            }
        })
        .collect();
    let fig = Figure {
        title: format!(
            "{}: seat-track acceleration PSD, {}, {}",
            loaded.model.name(),
            road_title(road),
            args.speed
        ),
        x: f,
        panels,
        columns: 1,
    };
    render(
        "ride_psd.svg",
        &fig,
        "Frequency (Hz)",
        Legend::UpperRight,
        report,
    )
}

/// a_w of each seat track against speed.
fn speed_plot(
    loaded: &Loaded,
    seats: &[String],
    rows: &[RideRow],
    speeds_kmh: &[f64],
    w: Weighting,
    road: &Road,
    report: &mut Report,
) -> Result<String> {
    let lines = seats
        .iter()
        .enumerate()
        .map(|(s, seat)| Line {
            label: format!("accel:seat.{seat}"),
            y: rows
                .iter()
                .filter(|r| r.seat == s)
                .map(|r| r.weighted_rms)
                .collect(),
            color: s,
            dashed: false,
        })
        .collect();
    let fig = Figure {
        title: format!(
            "{}: {}-weighted seat-track acceleration against speed, {}",
            loaded.model.name(),
            w.name(),
            road_title(road)
        ),
        x: speeds_kmh,
        panels: vec![Panel {
            title: format!("a_w ({})", w.name()),
            y_label: "a_w (m/s^2)".into(),
            y_from_zero: true,
            lines,
        }],
        columns: 1,
    };
    render(
        "ride_speed.svg",
        &fig,
        "Speed (km/h)",
        Legend::UpperLeft,
        report,
    )
}

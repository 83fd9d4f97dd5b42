//! `shake-cli ride --profile road.csv` (a measured profile) or
//! `--time-domain` (a random realisation of a spectral road, from
//! `--seed`): the seat-track acceleration history at one speed, unweighted
//! and weighted, and its metrics (RMS, weighted RMS, MTVV, VDV, crest
//! factor; shake-core's [`shake_core::ride::time`]).

use super::ride::{option_error, spectral_road, PROFILE_COLUMNS};
use super::Loaded;
use crate::error::{CliError, Result};
use crate::output::format::{json_f64, sig, Num};
use crate::output::ride_csv;
use crate::output::OutputDir;
use crate::plot::{self, Figure, Legend, Line, Panel};
use crate::report::{Report, Table, REPORT_FILE};
use crate::ride_args::{RideArgs, DT_DEFAULT_S, DURATION_DEFAULT_S};
use crate::table_file::read_table;
use serde_json::json;
use shake_core::ride::{BandCoverage, Coherence, RideMetrics, Road, TimeHistory, Weighting};
use shake_core::ResponseId;

/// The road of a time history: the measured profile, or the spectral road.
fn road(args: &RideArgs) -> Result<Road> {
    if let Some(path) = &args.profile {
        let t = read_table(path, &PROFILE_COLUMNS)?;
        return Road::profile(&t.columns[0], &t.columns[1], &t.columns[2])
            .map_err(|e| t.error(&path.display().to_string(), &PROFILE_COLUMNS, e));
    }
    spectral_road(&args.road)?.ok_or_else(|| {
        CliError::Input("--time-domain needs a road: --road, --road-gd-n0 or --road-table".into())
    })
}

/// A core error of the time history: about the road, it names the
/// profile file (the profile is too short, ...); else its option.
fn profile_error(args: &RideArgs, e: shake_core::ArgumentError) -> CliError {
    match (&args.profile, e.argument.as_str()) {
        (Some(path), "road") => CliError::Input(format!("{}: {}", path.display(), e.message)),
        _ => option_error(e),
    }
}

/// Where the road came from, for messages: the profile file or the option.
fn road_source(args: &RideArgs) -> String {
    match &args.profile {
        Some(p) => crate::error::printable(&p.display().to_string()).into_owned(),
        None => "--time-domain".into(),
    }
}

/// The largest absolute wheel input of `h`, m.
fn largest_input_m(h: &TimeHistory) -> f64 {
    h.input_m.iter().fold(0.0, |a: f64, v| a.max(v.abs()))
}

/// Options a time history would ignore are refused (exit 2): `--freq`
/// (its frequencies are `1 / duration` apart up to `1 / (2 dt)`), and with
/// a measured profile `--coherence` and `--seed` (a profile is one road,
/// measured, with its own left and right tracks).
fn refuse_frequency_domain_options(args: &RideArgs) -> Result<()> {
    if args.freq.is_some() {
        return Err(CliError::Input(
            "--freq sets the frequency-domain grid; a time history's frequencies follow from \
             --duration-s and --dt-s: leave out --freq"
                .into(),
        ));
    }
    if args.profile.is_some() {
        for (given, flag) in [
            (args.road.coherence.is_some(), "--coherence"),
            (args.seed.is_some(), "--seed"),
        ] {
            if given {
                return Err(CliError::Input(format!(
                    "{flag} applies to a random road; a measured --profile has its own left \
                     and right tracks: leave out {flag}"
                )));
            }
        }
    }
    Ok(())
}

/// The part of `w`'s band a record of `duration_s` at `dt_s` resolves:
/// from its frequency spacing `1 / duration` to its Nyquist frequency
/// `1 / (2 dt)`. None of it is bad input (every metric would be 0).
fn time_coverage(w: Weighting, duration_s: f64, dt_s: f64) -> Result<BandCoverage> {
    if !(duration_s > 0.0 && dt_s > 0.0) {
        // The core words these errors.
        return Ok(BandCoverage::new(w, 0.0, f64::INFINITY));
    }
    let c = BandCoverage::new(w, 1.0 / duration_s, 0.5 / dt_s);
    if c.covered_hz.is_none() {
        let advice = if 0.5 / dt_s < c.band_hz.0 {
            format!(
                "take a shorter --dt-s (at most {} s)",
                sig(0.5 / c.band_hz.0, 3)
            )
        } else {
            format!(
                "take a longer --duration-s (at least {} s)",
                sig(1.0 / c.band_hz.1, 3)
            )
        };
        return Err(CliError::Input(format!(
            "--dt-s {} s, --duration-s {} s: the record resolves {}..{} Hz, none of the {} \
             band {}..{} Hz, so every weighted metric would be 0: {advice}",
            Num(dt_s),
            Num(duration_s),
            sig(1.0 / duration_s, 3),
            sig(0.5 / dt_s, 3),
            w.name(),
            Num(c.band_hz.0),
            Num(c.band_hz.1),
        )));
    }
    Ok(c)
}

/// Runs the time-domain ride.
pub fn ride_time(args: &RideArgs, loaded: &Loaded, w: Weighting, coh: Coherence) -> Result<String> {
    if args.speed.is_sweep() {
        return Err(CliError::Input(
            "--speed-kmh: a time history is at one speed, got a sweep".into(),
        ));
    }
    refuse_frequency_domain_options(args)?;
    let road = road(args)?;
    let speed_m_s = args.speed.m_s()[0];
    let dt_s = args.dt_s.unwrap_or(DT_DEFAULT_S);
    let duration_s = match args.duration_s {
        Some(d) => d,
        // The whole profile: until the rear wheels reach its end.
        None if road.is_profile() => loaded
            .model
            .profile_duration_s(&road, speed_m_s)
            .map_err(|e| profile_error(args, e))?,
        None => DURATION_DEFAULT_S,
    };
    let coverage = time_coverage(w, duration_s, dt_s)?;
    let mut dir = match &args.out {
        Some(d) => Some(OutputDir::create(
            d,
            "ride",
            &[&loaded.inputs[..], &args.input_files()].concat(),
        )?),
        None => None,
    };
    let h = loaded
        .model
        .ride_time_history(&road, speed_m_s, duration_s, dt_s, args.seed(), coh)
        .map_err(|e| match e {
            shake_core::Error::Argument(e) => profile_error(args, e),
            e => CliError::core(&loaded.source, e),
        })?;
    // A record that overflowed (a profile of 1e300 m) has no metrics:
    // refused with its cause, never printed as inf or NaN.
    let metrics = |id: ResponseId| {
        let m = h.metrics_weighted(id, w).map_err(option_error)?;
        let values = [m.rms, m.weighted_rms, m.mtvv, m.vdv, m.crest_factor];
        if values.iter().all(|v| v.is_finite()) {
            Ok(m)
        } else {
            Err(CliError::Input(format!(
                "{}: the metrics of {} are not finite numbers: the road's heights (largest \
                 {} m) are too large for the arithmetic; check the road's units",
                road_source(args),
                id.name(h.labels()),
                sig(largest_input_m(&h), 3)
            )))
        }
    };
    let seats = h.labels().seat_tracks.clone();
    let ids: Vec<ResponseId> = (0..seats.len()).map(ResponseId::SeatTrack).collect();

    let mut out = String::new();
    let random = !road.is_profile();
    let what = if random {
        format!(
            "random realisation (seed {}) of {}",
            args.seed(),
            road.describe()
        )
    } else {
        road.describe()
    };
    if args.json {
        let results: Vec<serde_json::Value> = ids
            .iter()
            .map(|&id| {
                let m = metrics(id)?;
                Ok(json!({
                    "response": id.name(h.labels()),
                    "rms": json_f64(m.rms),
                    "weighted_rms": json_f64(m.weighted_rms),
                    "mtvv": json_f64(m.mtvv),
                    "vdv": json_f64(m.vdv),
                    "crest_factor": json_f64(m.crest_factor),
                }))
            })
            .collect::<Result<_>>()?;
        let text = json!({
            "model": loaded.model.name(),
            "road": what,
            "coherence": coh.name(),
            "speed_kmh": args.speed.kmh[0],
            "duration_s": duration_s,
            "dt_s": dt_s,
            "weighting": w.name(),
            "units": {"rms": "m/s^2", "weighted_rms": "m/s^2", "mtvv": "m/s^2", "vdv": "m/s^1.75", "crest_factor": "1"},
            "band_coverage": super::ride::coverage_json(&coverage),
            "results": results,
        });
        outln!(out, "{text}");
    } else {
        outln!(
            out,
            "{}: time history on {what}, {} coherence, {}",
            loaded.model.name(),
            coh.name(),
            args.speed
        );
        outln!(
            out,
            "  {} s at dt = {} s ({} samples); weighting {}",
            sig(duration_s, 5),
            Num(dt_s),
            h.time_s.len(),
            w.name()
        );
        outln!(out, "  FFT grid: {}", coverage.describe());
        let names: Vec<String> = ids.iter().map(|id| id.name(h.labels())).collect();
        let wr = names.iter().map(String::len).max().unwrap_or(0).max(8);
        outln!(
            out,
            "  {:<wr$}  {:>11}  {:>18}  {:>12}  {:>16}  {:>12}",
            "response",
            "rms (m/s^2)",
            "weighted (m/s^2)",
            "mtvv (m/s^2)",
            "vdv (m/s^1.75)",
            "crest_factor"
        );
        for (&id, name) in ids.iter().zip(&names) {
            let m = metrics(id)?;
            outln!(
                out,
                "  {:<wr$}  {:>11}  {:>18}  {:>12}  {:>16}  {:>12}",
                name,
                sig(m.rms, 4),
                sig(m.weighted_rms, 4),
                sig(m.mtvv, 4),
                sig(m.vdv, 4),
                sig(m.crest_factor, 4)
            );
        }
    }

    if let Some(mut d) = dir.take() {
        let fig = time_figure(loaded, &h, &ids, w, &what, args)?;
        let svg = plot::render_over(&fig, "Time (s)", Legend::UpperRight).map_err(|message| {
            CliError::Plot {
                file: "ride_time.svg".into(),
                message,
            }
        })?;
        let mut report = Report::new("ride", &[loaded]);
        report.models(&[loaded]);
        report.heading(&format!("Ride time history on {what}"));
        report.text(&format!(
            "{} coherence, {}; {} s at dt = {} s ({} samples); weighting {}; {}",
            coh.name(),
            args.speed,
            sig(duration_s, 5),
            Num(dt_s),
            h.time_s.len(),
            w.name(),
            coverage.describe()
        ));
        report.table(&metrics_table(&h, &ids, w, &metrics)?);
        report.figure(&fig, "Time (s)", plot::YScale::Linear);
        d.write("ride_time.csv", |f| {
            ride_csv::write_ride_time(f, &h, &ids, w)
        })?;
        d.write_bytes("ride_time.svg", svg.as_bytes())?;
        d.write_bytes(REPORT_FILE, report.render().as_bytes())?;
        let header = [
            format!("model: {} ({})", loaded.model.name(), loaded.source),
            format!("road: {what}"),
            format!("coherence: {}", coh.name()),
            format!("speed: {}", args.speed),
            format!(
                "time history: {} s at dt = {} s; weighting {}; {}",
                Num(duration_s),
                Num(dt_s),
                w.name(),
                coverage.describe()
            ),
        ];
        let wrote = d.finish(&header)?;
        if !args.json {
            outln!(out, "{wrote}");
        }
    }
    Ok(out)
}

/// The report's table of the metrics per seat track.
fn metrics_table(
    h: &TimeHistory,
    ids: &[ResponseId],
    w: Weighting,
    metrics: &dyn Fn(ResponseId) -> Result<RideMetrics>,
) -> Result<Table> {
    let rows = ids
        .iter()
        .map(|&id| {
            let m = metrics(id)?;
            Ok(vec![
                id.name(h.labels()),
                sig(m.rms, 4),
                sig(m.weighted_rms, 4),
                sig(m.mtvv, 4),
                sig(m.vdv, 4),
                sig(m.crest_factor, 4),
            ])
        })
        .collect::<Result<_>>()?;
    Ok(Table {
        caption: "Seat-track vertical acceleration, time domain (ride_time.csv)".into(),
        header: vec![
            "response".into(),
            "rms (m/s^2)".into(),
            format!("a_w {} (m/s^2)", w.name()),
            "MTVV (m/s^2)".into(),
            "VDV (m/s^1.75)".into(),
            "crest factor".into(),
        ],
        rows,
    })
}

/// The seat-track histories, unweighted and weighted, one panel each.
fn time_figure<'a>(
    loaded: &Loaded,
    h: &'a TimeHistory,
    ids: &[ResponseId],
    w: Weighting,
    what: &str,
    args: &RideArgs,
) -> Result<Figure<'a>> {
    let panels = ids
        .iter()
        .map(|&id| {
            Ok(Panel {
                title: id.name(h.labels()),
                y_label: "acceleration (m/s^2)".into(),
                y_from_zero: false,
                lines: vec![
                    Line {
                        label: "unweighted".into(),
                        y: h.response(id).map_err(option_error)?,
                        color: 0,
                        dashed: false,
                    },
                    Line {
                        label: format!("{}-weighted", w.name()),
                        y: h.weighted(id, w).map_err(option_error)?,
                        color: 1,
                        dashed: false,
                    },
                ],
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Figure {
        title: format!(
            "{}: seat-track acceleration, {what}, {}",
            loaded.model.name(),
            args.speed
        ),
        x: &h.time_s,
        panels,
        columns: 1,
    })
}

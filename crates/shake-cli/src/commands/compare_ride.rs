//! `shake-cli compare A B --road C --speed-kmh 60`: the ride comparison of
//! two models, a_w of each seat track common to both (matched by name) on
//! one road at each speed, and its change `100 (B - A) / A`, on the ride
//! grid [`RIDE_FREQ_DEFAULT`] (the peak table keeps `--freq`).

use super::ride::{coherence, option_error, spectral_road, weighting, RideRow};
use super::{sweep, Loaded};
use crate::error::{CliError, Result};
use crate::grid::Grid;
use crate::output::format::{field, percent, sig, Num};
use crate::plot::{self, Figure, Legend, Line, Panel};
use crate::ride_args::{CompareRideArgs, RIDE_FREQ_DEFAULT};
use shake_core::ride::{BandCoverage, RideSpeedSweep, Road};
use shake_core::Quantity;
use std::fmt::Write as _;

/// Header of `compare_ride.csv`.
pub const COMPARE_RIDE_HEADER: &str =
    "speed_kmh,response,weighting,a_model,a_rms,a_weighted_rms,b_model,b_rms,b_weighted_rms,weighted_change_percent,unit";

/// The ride comparison: its table text, its CSV text and, for a speed
/// sweep, the plot of a_w against speed.
pub struct RideComparison {
    /// The printed table.
    pub table: String,
    /// `compare_ride.csv`.
    pub csv: String,
    /// `compare_ride_speed.svg` (a speed sweep only).
    pub plot: Option<String>,
    /// Summary lines for `compare.txt`.
    pub header: Vec<String>,
}

struct Side<'a> {
    loaded: &'a Loaded,
    seats: Vec<String>,
    rows: Vec<RideRow>,
}

fn side<'a>(
    loaded: &'a Loaded,
    road: &Road,
    speeds_kmh: &[f64],
    speeds_m_s: &[f64],
    grid: &[f64],
    args: &CompareRideArgs,
    serial: bool,
) -> Result<(Side<'a>, BandCoverage)> {
    let coh = coherence(&args.road)?;
    let w = weighting(&args.weighting)?;
    let layout = loaded.model.wheel_layout();
    for &v in speeds_m_s {
        shake_core::ride::spectral::input_psd(&layout, road, v, grid, coh).map_err(option_error)?;
    }
    let solver = super::response_solver(loaded)?;
    solver
        .check_road()
        .map_err(|e| CliError::core(&loaded.source, e.into()))?;
    let frf = sweep(loaded, &solver, grid, serial)?;
    let s = RideSpeedSweep::new(&frf, &layout, road, speeds_m_s, coh, w).map_err(option_error)?;
    let rows = super::ride::sweep_rows(&s, speeds_kmh);
    Ok((
        Side {
            loaded,
            seats: s.seat_tracks.clone(),
            rows,
        },
        s.coverage,
    ))
}

/// Compares the ride of `a` and `b` as `args` ask.
pub fn compare_ride(
    a: &Loaded,
    b: &Loaded,
    args: &CompareRideArgs,
    serial: bool,
) -> Result<RideComparison> {
    let Some(speeds) = &args.speed else {
        return Err(CliError::Input("--road needs --speed-kmh".into()));
    };
    let Some(road) = spectral_road(&args.road)? else {
        return Err(CliError::Input(
            "--speed-kmh needs a road: --road, --road-gd-n0 or --road-table".into(),
        ));
    };
    let w = weighting(&args.weighting)?;
    let coh = coherence(&args.road)?;
    let grid = Grid::parse(RIDE_FREQ_DEFAULT).map_err(CliError::Input)?;
    let f = grid.points();
    let m_s = speeds.m_s();
    let (sa, coverage) = side(a, &road, &speeds.kmh, &m_s, &f, args, serial)?;
    let (sb, _) = side(b, &road, &speeds.kmh, &m_s, &f, args, serial)?;

    // Seat tracks of A that B has too, as (index in A, index in B).
    let pairs: Vec<(usize, usize)> = sa
        .seats
        .iter()
        .enumerate()
        .filter_map(|(i, s)| Some((i, sb.seats.iter().position(|t| t == s)?)))
        .collect();
    let row = |s: &Side, speed: usize, seat: usize| -> RideRow {
        s.rows[speed * s.seats.len() + seat].clone()
    };

    let mut table = String::new();
    outln!(
        table,
        "Ride on {}, {} coherence, {}-weighted; grid {grid} Hz: {}",
        road.describe(),
        coh.name(),
        w.name(),
        coverage.describe()
    );
    let aw = format!("a_w {} A (m/s^2)", w.name());
    let bw = format!("a_w {} B (m/s^2)", w.name());
    let names: Vec<String> = pairs
        .iter()
        .map(|&(i, _)| format!("accel:seat.{}", sa.seats[i]))
        .collect();
    let wr = names.iter().map(String::len).max().unwrap_or(0).max(8);
    if pairs.is_empty() {
        outln!(table, "  (no common seat tracks)");
    } else {
        outln!(
            table,
            "  {:>9}  {:<wr$}  {:>18}  {:>18}  {:>7}  comfort A -> B",
            "speed_kmh",
            "response",
            aw,
            bw,
            "change"
        );
    }
    let mut csv = String::new();
    let _ = writeln!(csv, "{COMPARE_RIDE_HEADER}");
    for (k, &v) in speeds.kmh.iter().enumerate() {
        for (&(i, j), name) in pairs.iter().zip(&names) {
            let (ra, rb) = (row(&sa, k, i), row(&sb, k, j));
            let change = 100.0 * (rb.weighted_rms - ra.weighted_rms) / ra.weighted_rms;
            outln!(
                table,
                "  {:>9}  {:<wr$}  {:>18}  {:>18}  {:>7}  {} -> {}",
                Num(v).to_string(),
                name,
                sig(ra.weighted_rms, 4),
                sig(rb.weighted_rms, 4),
                percent(change),
                ra.comfort(),
                rb.comfort()
            );
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{},{}",
                Num(v),
                field(name),
                w.name(),
                field(sa.loaded.model.name()),
                Num(ra.rms),
                Num(ra.weighted_rms),
                field(sb.loaded.model.name()),
                Num(rb.rms),
                Num(rb.weighted_rms),
                Num(change),
                Quantity::Acceleration.unit(),
            );
        }
    }

    let plot = if speeds.is_sweep() && !pairs.is_empty() {
        let mut lines = Vec::new();
        for (c, (&(i, j), name)) in pairs.iter().zip(&names).enumerate() {
            let series = |s: &Side, seat: usize| -> Vec<f64> {
                (0..speeds.kmh.len())
                    .map(|k| row(s, k, seat).weighted_rms)
                    .collect()
            };
            lines.push(Line {
                label: format!("A: {} {name}", a.model.name()),
                y: series(&sa, i),
                color: 2 * c,
                dashed: false,
            });
            lines.push(Line {
                label: format!("B: {} {name}", b.model.name()),
                y: series(&sb, j),
                color: 2 * c + 1,
                dashed: true,
            });
        }
        let fig = Figure {
            title: format!(
                "{} (A) vs {} (B): {}-weighted seat-track acceleration, {}",
                a.model.name(),
                b.model.name(),
                w.name(),
                super::ride::road_title(&road)
            ),
            x: &speeds.kmh,
            panels: vec![Panel {
                title: format!("a_w ({}) against speed", w.name()),
                y_label: "a_w (m/s^2)".into(),
                y_from_zero: true,
                lines,
            }],
            columns: 1,
        };
        Some(
            plot::render_over(&fig, "Speed (km/h)", Legend::UpperLeft).map_err(|message| {
                CliError::Plot {
                    file: "compare_ride_speed.svg".into(),
                    message,
                }
            })?,
        )
    } else {
        None
    };
    let header = vec![
        format!("ride road: {} ({} coherence)", road.describe(), coh.name()),
        format!("ride speed: {speeds}"),
        format!(
            "ride grid: {grid} Hz, {} points; weighting {}; {}",
            grid.len(),
            w.name(),
            coverage.describe()
        ),
    ];
    Ok(RideComparison {
        table,
        csv,
        plot,
        header,
    })
}

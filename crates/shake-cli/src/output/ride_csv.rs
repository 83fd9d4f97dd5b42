//! The CSV files of `shake-cli ride` (numbers exact, as every CSV of shake:
//! see [`super::format`]).

use super::format::{field, Num};
use crate::commands::ride::RideRow;
use shake_core::ride::{BandCoverage, RideResponse, TimeHistory, Weighting};
use shake_core::{Quantity, ResponseId};
use std::io::{self, Write};

/// Header of `ride.csv`: one row per speed (outer) and seat track.
pub const RIDE_HEADER: &str =
    "speed_kmh,response,rms,weighting,weighted_rms,comfort,covered_lo_hz,covered_hi_hz,band_complete,unit";
/// Header of `ride_psd.csv`.
pub const RIDE_PSD_HEADER: &str = "frequency_hz,response,psd,unit";
/// Header of `ride_time.csv`.
pub const RIDE_TIME_HEADER: &str = "time_s,response,value,weighted,unit";

/// `ride.csv`: RMS and weighted RMS (m/s^2, the `unit` column) of each seat track per speed
/// (km/h), the Annex C reaction, and the part of the weighting's band the
/// grid covers (empty when it covers none of it).
pub fn write_ride(
    w: &mut dyn Write,
    seats: &[String],
    rows: &[RideRow],
    weighting: Weighting,
    coverage: &BandCoverage,
) -> io::Result<()> {
    writeln!(w, "{RIDE_HEADER}")?;
    let (lo, hi) = match coverage.covered_hz {
        Some((lo, hi)) => (Num(lo).to_string(), Num(hi).to_string()),
        None => (String::new(), String::new()),
    };
    for r in rows {
        writeln!(
            w,
            "{},{},{},{},{},{},{lo},{hi},{},{}",
            Num(r.speed_kmh),
            field(&format!("accel:seat.{}", seats[r.seat])),
            Num(r.rms),
            weighting.name(),
            Num(r.weighted_rms),
            r.comfort(),
            coverage.is_complete(),
            Quantity::Acceleration.unit(),
        )?;
    }
    Ok(())
}

/// `ride_psd.csv`: the PSD of every response ((its unit)^2/Hz, e.g.
/// (m/s^2)^2/Hz for an acceleration, the `unit` column), frequency outermost.
pub fn write_ride_psd(w: &mut dyn Write, r: &RideResponse) -> io::Result<()> {
    writeln!(w, "{RIDE_PSD_HEADER}")?;
    let ids = r.psd_order();
    let psd: Vec<Vec<f64>> = ids
        .iter()
        .map(|&id| r.psd(id).map_err(|e| io::Error::other(e.to_string())))
        .collect::<io::Result<_>>()?;
    let names: Vec<String> = ids
        .iter()
        .map(|id| field(&id.name(r.labels())).into_owned())
        .collect();
    let units: Vec<String> = ids
        .iter()
        .map(|&id| field(&r.psd_unit(id)).into_owned())
        .collect();
    for (k, &f) in r.frequency_hz.iter().enumerate() {
        for ((p, name), unit) in psd.iter().zip(&names).zip(&units) {
            writeln!(w, "{},{name},{},{unit}", Num(f), Num(p[k]))?;
        }
    }
    Ok(())
}

/// `ride_time.csv`: the time history of each of `ids` (in its SI unit, the
/// `unit` column: m/s^2 for a seat track), unweighted and weighted by
/// `weighting`, time outermost.
pub fn write_ride_time(
    w: &mut dyn Write,
    h: &TimeHistory,
    ids: &[ResponseId],
    weighting: Weighting,
) -> io::Result<()> {
    writeln!(w, "{RIDE_TIME_HEADER}")?;
    let names: Vec<String> = ids
        .iter()
        .map(|id| field(&id.name(h.labels())).into_owned())
        .collect();
    let units: Vec<&str> = ids.iter().map(|id| id.si_unit(h.labels())).collect();
    let series: Vec<(Vec<f64>, Vec<f64>)> = ids
        .iter()
        .map(|&id| Ok((h.response(id)?, h.weighted(id, weighting)?)))
        .collect::<Result<_, shake_core::ArgumentError>>()
        .map_err(|e| io::Error::other(e.to_string()))?;
    for (k, &t) in h.time_s.iter().enumerate() {
        for (((a, aw), name), unit) in series.iter().zip(&names).zip(&units) {
            writeln!(w, "{},{name},{},{},{unit}", Num(t), Num(a[k]), Num(aw[k]))?;
        }
    }
    Ok(())
}

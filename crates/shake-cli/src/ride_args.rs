//! Arguments of `shake-cli ride` and the road options `compare` shares
//! (clap derive; hooked into [`crate::args::Command`]). Speeds and grids are
//! parsed here, so a malformed `--speed-kmh` or `--freq` is a usage error
//! (exit 2) before any model or file is read.

use crate::grid::Grid;
use crate::speed::Speeds;
use clap::Args;
use std::path::PathBuf;

/// Default frequency grid of the ride analysis, Hz: the band 0.4..100 Hz of
/// the ISO 2631-1 weightings of seat and body vibration (Wk, Wd, Wc, We,
/// Wj), so that the grid covers their whole band (the output says which
/// part of the chosen weighting's band a grid covers).
pub const RIDE_FREQ_DEFAULT: &str = "0.4:100:0.05";

/// Default record length of a random road's time history, s.
pub const DURATION_DEFAULT_S: f64 = 60.0;

/// Default time step of a time history, s (Nyquist 100 Hz, the top of the
/// weightings' band).
pub const DT_DEFAULT_S: f64 = 0.005;

pub(crate) const RIDE_AFTER_HELP: &str = "\
The road (exactly one): --road CLASS (ISO 8608 class A..H: Gd(n) = Gd(n0) (n/n0)^-2,
n0 = 0.1 cycles/m, on 0.011..2.83 cycles/m; --extrapolate continues the power law
outside that band), --road-gd-n0 GD --road-waviness W (custom power law, m^3),
--road-table FILE (CSV n_cycles_per_m,gd_m3, interpolated log-log), or --profile FILE
(a measured profile, CSV distance_m,left_m,right_m: time domain).

Frequency domain (default): per seat track the RMS and the ISO 2631-1 weighted RMS a_w
(m/s^2) with the comfort reaction of ISO 2631-1 Annex C, and the part of the
weighting band the grid covers. A speed sweep (--speed-kmh 20:130:5) gives a_w
against speed.

Time domain (--profile, or --time-domain for a random realisation of the road,
reproducible from --seed): the seat-track acceleration history, unweighted and
weighted, with RMS, weighted RMS, MTVV, VDV and crest factor.

Files of the result in --out (replaced as a whole, see docs/output-directory.md):
  ride.csv          one row per speed and seat track: speed_kmh,response,rms,weighting,
                    weighted_rms,comfort,covered_lo_hz,covered_hi_hz,band_complete,unit
                    (RMS in m/s^2; the part of the weighting's band the grid covers)
  ride_psd.csv      frequency_hz,response,psd,unit: PSD of every response ((unit)^2/Hz;
                    one speed only)
  ride_psd.svg      seat-track acceleration PSD, unweighted and weighted (one speed)
  ride_speed.svg    a_w of each seat track against speed (a speed sweep)
  ride_time.csv     time_s,response,value,weighted,unit: the time history (time domain)
  ride_time.svg     seat-track acceleration against time, unweighted and weighted
  report.html       the model, the a_w (or time-domain metrics) table and the plot, interactive
  ride.txt          what was run
  .shake-output.json  the manifest

Examples:
  shake-cli ride example:sedan-hem --road C --speed-kmh 60
  shake-cli ride example:sedan-hem --road B --speed-kmh 20:130:5 --out ride-out
  shake-cli ride car.yaml --profile road.csv --speed-kmh 50 --out measured";

/// A spectral road and the lateral coherence of its two tracks, shared by
/// `ride` and `compare`. The road source is one of `--road`,
/// `--road-gd-n0`, `--road-table` (and, for `ride`, `--profile`): the
/// commands put them in the group `road_source`.
#[derive(Debug, Clone, Args)]
pub struct RoadArgs {
    /// ISO 8608 road class, A (very good) .. H (very poor).
    #[arg(long, value_name = "CLASS", group = "road_source")]
    pub road: Option<String>,
    /// Custom power-law road: Gd(n0) at n0 = 0.1 cycles/m, m^3.
    #[arg(
        long = "road-gd-n0",
        value_name = "M3",
        group = "road_source",
        allow_hyphen_values = true
    )]
    pub road_gd_n0: Option<f64>,
    /// Waviness w of the custom power law Gd(n) = Gd(n0) (n/n0)^-w
    /// (with --road-gd-n0 only) [default: 2].
    #[arg(
        long = "road-waviness",
        value_name = "W",
        requires = "road_gd_n0",
        allow_hyphen_values = true
    )]
    pub road_waviness: Option<f64>,
    /// Road PSD table: CSV with header n_cycles_per_m,gd_m3 (m^3),
    /// interpolated log-log between its points.
    #[arg(long = "road-table", value_name = "FILE.csv", group = "road_source")]
    pub road_table: Option<PathBuf>,
    /// Continue the road's power law (or the table's end segments) outside
    /// its band instead of taking zero there.
    #[arg(long)]
    pub extrapolate: bool,
    /// Lateral coherence of the left and right tracks: isotropic (the
    /// homogeneous isotropic road), correlated (both tracks the same
    /// profile) or independent; a spectral road's only [default: isotropic].
    #[arg(long, value_name = "KIND")]
    pub coherence: Option<String>,
}

/// `shake-cli ride`.
impl RoadArgs {
    /// The files these options read (the road table).
    pub fn input_files(&self) -> Vec<PathBuf> {
        self.road_table.iter().cloned().collect()
    }
}

impl RideArgs {
    /// The frequency-domain grid: `--freq`, or [`RIDE_FREQ_DEFAULT`].
    pub fn grid(&self) -> Grid {
        self.freq
            .unwrap_or_else(|| Grid::parse(RIDE_FREQ_DEFAULT).expect("the default grid parses"))
    }

    /// The random road's seed: `--seed`, or 0.
    pub fn seed(&self) -> u64 {
        self.seed.unwrap_or(0)
    }

    /// The files `ride` reads besides the model: road table, profile.
    pub fn input_files(&self) -> Vec<PathBuf> {
        let mut files = self.road.input_files();
        files.extend(self.profile.iter().cloned());
        files
    }
}

#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("road_source").required(true).multiple(false))]
pub struct RideArgs {
    /// Model file, `-` for standard input, or `example:NAME` for a built-in model.
    #[arg(value_name = "MODEL")]
    pub model: String,
    #[command(flatten)]
    pub operating_point: crate::args::OperatingPointArgs,
    #[command(flatten)]
    pub road: RoadArgs,
    /// Measured road profile (time domain): CSV with header
    /// distance_m,left_m,right_m, distance increasing (not necessarily
    /// uniformly), at least as long as the wheelbase plus the record.
    #[arg(long, value_name = "FILE.csv", group = "road_source")]
    pub profile: Option<PathBuf>,
    /// Vehicle speed in km/h, or a sweep START:STOP:STEP (e.g. 20:130:5).
    #[arg(
        long = "speed-kmh",
        value_name = "KMH",
        allow_hyphen_values = true,
        value_parser = Speeds::parse
    )]
    pub speed: Speeds,
    /// Frequency grid in Hz, START:STOP:STEP (the FRFs and PSDs; the
    /// frequency domain only: a time history's frequencies follow from
    /// --duration-s and --dt-s) [default: 0.4:100:0.05].
    #[arg(
        long,
        value_name = "START:STOP:STEP",
        allow_hyphen_values = true,
        value_parser = Grid::parse
    )]
    pub freq: Option<Grid>,
    /// ISO 2631-1 frequency weighting of the weighted RMS: Wk (vertical,
    /// seat), Wd (horizontal), or another the core knows.
    #[arg(long, value_name = "W", default_value = "Wk")]
    pub weighting: String,
    /// Time domain on a random realisation of the (spectral) road.
    #[arg(long = "time-domain")]
    pub time_domain: bool,
    /// Length of the time history, s [default: 60 s for a random road; the
    /// profile's length less the wheelbase, over the speed, for --profile].
    #[arg(long = "duration-s", value_name = "S", allow_hyphen_values = true)]
    pub duration_s: Option<f64>,
    /// Time step of the time history, s [default: 0.005].
    #[arg(long = "dt-s", value_name = "S", allow_hyphen_values = true)]
    pub dt_s: Option<f64>,
    /// Seed of the random road realisation (the same seed, the same road;
    /// --time-domain only) [default: 0].
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Print the result as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Also write CSV files and plots into DIR (see below).
    #[arg(long, short, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// The road options of `shake-cli compare`: with them, the table shows
/// a_w of each seat track for both models.
#[derive(Debug, Args)]
#[command(group = clap::ArgGroup::new("road_source").multiple(false).requires("ride_speed"))]
pub struct CompareRideArgs {
    #[command(flatten)]
    pub road: RoadArgs,
    /// Vehicle speed in km/h (or START:STOP:STEP) for the ride comparison,
    /// on the default grid of `shake-cli ride`; needs a road.
    #[arg(
        id = "ride_speed",
        long = "speed-kmh",
        value_name = "KMH",
        allow_hyphen_values = true,
        requires = "road_source",
        value_parser = Speeds::parse
    )]
    pub speed: Option<Speeds>,
    /// ISO 2631-1 weighting of the ride comparison's a_w.
    #[arg(long, value_name = "W", default_value = "Wk")]
    pub weighting: String,
}

impl CompareRideArgs {
    /// Whether a ride comparison was asked for.
    pub fn requested(&self) -> bool {
        self.speed.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::ride_csv::{RIDE_HEADER, RIDE_PSD_HEADER, RIDE_TIME_HEADER};

    #[test]
    fn the_help_names_the_files_columns() {
        let help: String = RIDE_AFTER_HELP.split_whitespace().collect();
        for header in [RIDE_HEADER, RIDE_PSD_HEADER, RIDE_TIME_HEADER] {
            assert!(help.contains(header), "{header}");
        }
    }

    #[test]
    fn the_default_grid_covers_the_seat_weightings_band() {
        let g = Grid::parse(RIDE_FREQ_DEFAULT).unwrap();
        for w in ["Wk", "Wd"] {
            let w = shake_core::ride::Weighting::parse(w).unwrap();
            let c = shake_core::ride::BandCoverage::new(w, g.start, g.last());
            assert!(c.is_complete(), "{}", c.describe());
        }
    }
}

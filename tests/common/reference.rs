//! The independent reference numbers of the built-in pair, read from their
//! one copy, `tests/data/reference.json` at the repository root (which states
//! their provenance, precision and tolerance). Shared by the test suites of
//! the workspace through `#[path = ...] mod reference;`.
#![allow(dead_code)]

use serde_json::Value;
use std::path::PathBuf;

/// A seat-track acceleration peak of the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct SeatPeak {
    /// Built-in model name (`sedan-hem`, `sedan-rubber`).
    pub model: String,
    /// Wheel input (`LF`, `RF`).
    pub input: String,
    /// Peak frequency, Hz.
    pub frequency_hz: f64,
    /// Peak magnitude, (m/s^2)/m.
    pub magnitude: f64,
}

/// The reference file, parsed.
#[derive(Debug, Clone)]
pub struct Reference {
    /// Largest accepted |computed - reference| of a frequency, Hz.
    pub frequency_tolerance_hz: f64,
    /// Largest accepted |computed - reference| of a peak magnitude, (m/s^2)/m.
    pub magnitude_tolerance: f64,
    /// The band the seat-track peaks were searched in, Hz.
    pub band_hz: (f64, f64),
    /// The seat track of the peaks.
    pub seat_track: String,
    doc: Value,
}

/// `tests/data/reference.json`, found from the compiling crate's directory upwards.
pub fn path() -> PathBuf {
    let start = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    start
        .ancestors()
        .map(|d| d.join("tests").join("data").join("reference.json"))
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("no tests/data/reference.json above {}", start.display()))
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("reference.json: {what} is not a number"))
}

impl Reference {
    /// Reads and parses the reference file.
    pub fn load() -> Self {
        let p = path();
        let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let doc: Value = serde_json::from_str(&text).expect("reference.json is JSON");
        let band = doc["band_hz"].as_array().expect("band_hz");
        Self {
            frequency_tolerance_hz: num(
                &doc["tolerance"]["frequency_hz"],
                "tolerance.frequency_hz",
            ),
            magnitude_tolerance: num(&doc["tolerance"]["magnitude"], "tolerance.magnitude"),
            band_hz: (num(&band[0], "band_hz[0]"), num(&band[1], "band_hz[1]")),
            seat_track: doc["seat_track"].as_str().expect("seat_track").to_string(),
            doc,
        }
    }

    /// The built-in models the file has numbers for.
    pub fn models(&self) -> Vec<String> {
        self.doc["models"]
            .as_object()
            .expect("models")
            .keys()
            .cloned()
            .collect()
    }

    /// Undamped natural frequencies of `model`, Hz, ascending.
    pub fn natural_frequencies_hz(&self, model: &str) -> Vec<f64> {
        self.doc["models"][model]["natural_frequencies_hz"]
            .as_array()
            .unwrap_or_else(|| panic!("no natural frequencies of {model}"))
            .iter()
            .map(|v| num(v, "natural frequency"))
            .collect()
    }

    /// The seat-track peak of `model` for wheel `input`.
    pub fn seat_peak(&self, model: &str, input: &str) -> SeatPeak {
        let p = &self.doc["models"][model]["seat_track_peaks"][input];
        assert!(p.is_object(), "no seat-track peak of {model} {input}");
        SeatPeak {
            model: model.to_string(),
            input: input.to_string(),
            frequency_hz: num(&p["frequency_hz"], "frequency_hz"),
            magnitude: num(&p["magnitude"], "magnitude"),
        }
    }

    /// Every seat-track peak of the file, model by model.
    pub fn seat_peaks(&self) -> Vec<SeatPeak> {
        let mut out = Vec::new();
        for model in self.models() {
            let peaks = self.doc["models"][&model]["seat_track_peaks"]
                .as_object()
                .expect("seat_track_peaks");
            for input in peaks.keys() {
                out.push(self.seat_peak(&model, input));
            }
        }
        out
    }

    /// Panics unless `computed` matches `reference` within the frequency tolerance.
    pub fn assert_frequency(&self, computed: f64, reference: f64, what: &str) {
        assert!(
            (computed - reference).abs() <= self.frequency_tolerance_hz,
            "{what}: {computed} Hz, reference {reference} Hz (tolerance {} Hz)",
            self.frequency_tolerance_hz
        );
    }

    /// Panics unless `computed` matches `reference` within the magnitude tolerance.
    pub fn assert_magnitude(&self, computed: f64, reference: f64, what: &str) {
        assert!(
            (computed - reference).abs() <= self.magnitude_tolerance,
            "{what}: {computed}, reference {reference} (tolerance {})",
            self.magnitude_tolerance
        );
    }
}

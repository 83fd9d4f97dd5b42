//! Embedding shake-core: load a model (a file given on the command line, or
//! the built-in `sedan-hem`), sweep its frequency response, and print the
//! driver seat-track peak per wheel input and the model's modes with their
//! plain names and damping.
//!
//! ```sh
//! cargo run --release -p shake-core --example embed [MODEL.yaml]
//! ```
use shake_core::{find_peak, Model, ResponseId, DEFAULT_PEAK_BAND_HZ};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = match std::env::args().nth(1) {
        Some(path) => Model::from_path(&path)?,
        None => Model::example("sedan-hem")?,
    };
    // 0.5 to 30 Hz in 0.05 Hz steps.
    let f: Vec<f64> = (0..591).map(|i| 0.5 + 0.05 * i as f64).collect();
    let solver = model.solver();
    let r = model.frequency_response(&f)?;
    let seat = ResponseId::parse("accel:seat.driver", &r.labels)?;
    println!(
        "{}: driver seat-track peaks, (m/s^2)/m of road input",
        model.name()
    );
    for wheel in ["LF", "RF", "LR", "RR"] {
        let input = r.input_index(wheel).ok_or("no such input")?;
        let p = find_peak(&solver, &r, seat, input, DEFAULT_PEAK_BAND_HZ)?;
        println!("  {wheel}: {:.1} at {:.2} Hz", p.magnitude, p.frequency_hz);
    }
    let modes = model.modes()?;
    println!("modes: undamped natural frequency, damping ratio, name");
    for ((f, zeta), name) in modes
        .frequency_hz
        .iter()
        .zip(&modes.damping_ratio)
        .zip(&modes.names)
    {
        println!("  {f:6.2} Hz  {:5.1} %  {name}", 100.0 * zeta);
    }
    Ok(())
}

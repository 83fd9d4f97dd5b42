//! Runs the in-place solve many times, for profiling (`valgrind --tool=callgrind`).
fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20000);
    let model = shake_core::Model::example("sedan-hem").unwrap();
    let solver = model.solver();
    let mut ws = solver.workspace();
    let mut out =
        shake_core::FrequencyResponse::zeros(vec![0.0], solver.outputs().labels().clone());
    let t = std::time::Instant::now();
    for i in 0..n {
        let f = 0.5 + 29.5 * i as f64 / n as f64;
        solver.solve_frequency(f, &mut ws, out.at_mut(0)).unwrap();
    }
    println!(
        "{:.3} us per frequency",
        t.elapsed().as_secs_f64() * 1e6 / n as f64
    );
}

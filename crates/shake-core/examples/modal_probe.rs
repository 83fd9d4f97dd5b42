//! Steady loops of the modal form and the LU on sedan-hem for instruction
//! counts, which a shared machine's load does not change:
//! `valgrind --tool=callgrind target/release/examples/modal_probe WHAT N`,
//! WHAT one of `none` (setup only), `build` (ModalForm::new), `lu`
//! (solve_in_place, 4 inputs), `lu-outputs` (solve_frequency), `modal`
//! (solve_into, 4 inputs), `modal-outputs` (solve_into and every output),
//! `response-at` (the LU for one response and input), `projected` (the
//! projected seat track, one input), `grid` (the projected seat track for
//! LF and RF on 591 frequencies). Figures in docs/performance.md.
use num_complex::Complex64;
use shake_core::solve::ModalForm;
use shake_core::{assemble, FrequencyResponse, Model, ResponseId};
use std::f64::consts::TAU;
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map_or("none", String::as_str);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let model = Model::example("sedan-hem").unwrap();
    let s = assemble(&model);
    let solver = model.solver();
    let form = ModalForm::new(&s).unwrap();
    let mut ws = solver.workspace();
    let mut x = faer::Mat::<Complex64>::zeros(form.n_dof(), form.n_inputs());
    form.solve_into(1.0, &mut x);
    let mut out = FrequencyResponse::zeros(vec![0.0], solver.outputs().labels().clone());
    let seat = ResponseId::SeatTrack(0);
    let p = form.projected(solver.outputs(), seat, &[0, 1]).unwrap();
    let grid: Vec<f64> = (0..591).map(|i| 0.5 + 0.05 * i as f64).collect();
    let mut mags = vec![0.0; 2 * grid.len()];
    let f = |i: usize| 0.5 + 29.5 * (i % 1000) as f64 / 1000.0;
    for i in 0..n {
        let fi = black_box(f(i));
        match what {
            "build" => drop(black_box(ModalForm::new(black_box(&s)).unwrap())),
            "lu" => solver.solve_in_place(fi, &mut ws).unwrap(),
            "lu-outputs" => solver.solve_frequency(fi, &mut ws, out.at_mut(0)).unwrap(),
            "modal" => form.solve_into(TAU * fi, &mut x),
            "modal-outputs" => {
                form.solve_into(TAU * fi, &mut x);
                solver.outputs().write(TAU * fi, &x, out.at_mut(0));
            }
            "response-at" => drop(black_box(solver.response_at(fi, seat, 0, &mut ws).unwrap())),
            "projected" => drop(black_box(p.value(TAU * fi, 0))),
            "grid" => p.magnitudes_into(black_box(&grid), &mut mags),
            _ => {}
        }
    }
    black_box((&x, &out, &mags));
}

mod common;
use common::*;
#[test]
fn scratch() {
    for t_end in [1.0, 2.0, 3.0, 4.0, 5.0] {
        for h0 in [0.2, 0.1] {
        let hs: Vec<f64> = (0..4).map(|k| h0 / 2f64.powi(k)).collect();
        let e: Vec<f64> = hs.iter().map(|&h| {
            let sol = run_steps(&Riccati, (0.0, t_end), &[1.0], &fixed_step_options(h));
            (sol.y_last().unwrap()[0] - Riccati::exact(t_end)).abs()
        }).collect();
        eprintln!("T {t_end} h0 {h0}: {} slope {:.3}", sci(&e), log_log_slope(&hs, &e));
        }
    }
}

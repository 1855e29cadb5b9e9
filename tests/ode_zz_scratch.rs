mod common;
use common::*;
use stickslip::ode::*;
struct Forced(f64);
impl System for Forced {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = -self.0 * (y[0] - t.cos());
    }
}
#[test]
fn scratch() {
    for (lam, t_end) in [(1e4, 10.0), (1e5, 1.0), (1e5, 3.0)] {
        for atol in [1e-6, 1e-9] {
            let mut o = tol_options(1e-6);
            o.atol = vec![atol];
            let a = run_steps(&Forced(lam), (0.0, t_end), &[1.0], &o);
            let b = run_steps(&StiffLinear { lambda: lam }, (0.0, t_end), &[1.0], &o);
            let hl: Vec<f64> = a.t.windows(2).map(|w| (w[1] - w[0]) * lam).collect();
            let above = hl.iter().filter(|&&x| x > 3.25).count();
            eprintln!(
                "lam {lam} T {t_end} atol {atol}: forced {} above {above}/{} | PR {}",
                a.stats,
                hl.len(),
                b.stats
            );
        }
    }
}

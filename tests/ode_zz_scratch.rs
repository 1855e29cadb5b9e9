mod common;
use common::*;
use stickslip::ode::*;

struct Kink { declare: bool }
impl System for Kink {
    fn dim(&self) -> usize { 1 }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = if y[0] < 1.0 { 1.0 } else { -2.0 * (y[0] - 2.0) };
    }
    fn n_switches(&self) -> usize { if self.declare {1} else {0} }
    fn switches(&self, _t: f64, y: &[f64], out: &mut [f64]) { if self.declare { out[0] = y[0] - 1.0; } }
}
fn ex(t: f64) -> f64 { if t < 1.0 { t } else { 2.0 - (-2.0 * (t - 1.0)).exp() } }

#[test]
fn scratch() {
    for tol in [1e-6, 1e-9, 1e-12] {
        for declare in [false, true] {
            let sol = run_steps(&Kink{declare}, (0.0, 3.0), &[0.0], &tol_options(tol));
            eprintln!("kink tol {tol} declare {declare}: {}", sol.stats);
            for (i, &t) in sol.t.iter().enumerate() {
                if (t - 1.0).abs() < 0.1 { eprintln!("   t-1 {:.3e} y-1 {:.3e} err {:.3e}", t-1.0, sol.y_at(i)[0]-1.0, sol.y_at(i)[0]-ex(t)); }
            }
        }
    }
    for lam in [1000.0] {
        let mut o = tol_options(1e-6); o.stiffness_interval = 1000;
        let sol = run_steps(&StiffLinear{lambda: lam}, (0.0, 10.0), &[1.0], &o);
        let hl: Vec<f64> = sol.t.windows(2).map(|w| (w[1]-w[0])*lam).collect();
        eprintln!("{:?}", &hl[990..1030]);
        let above = hl.iter().filter(|&&x| x > 3.25).count();
        eprintln!("above {above} of {}", hl.len());
    }
}

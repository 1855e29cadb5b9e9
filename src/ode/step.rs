//! One explicit Runge-Kutta step as a free function, and the error norm of `dopri5.f`.
//!
//! Like scipy's `rk_step`, the step knows nothing of step-size control: it takes `h`, fills the
//! stage derivatives and the new state, and leaves acceptance to the controller. The stage buffers
//! are owned by the caller and reused, so no step allocates.

use super::system::System;
use super::tableau::{Tableau, N_STAGES};

/// Reusable buffers of one step: the stage derivatives `k[0..7]` and two state-sized vectors.
#[derive(Debug, Clone)]
pub struct StepWork {
    /// Stage derivatives; `k[0]` must hold `f(t, y)` on entry, `k[6]` holds `f(t+h, y_new)` on exit.
    pub k: [Vec<f64>; N_STAGES],
    /// Argument of the last stage before the FSAL one (`YSTI` of `dopri5.f`), kept for the
    /// stiffness test.
    pub y_stage: Vec<f64>,
    /// The propagated (order-5) solution at `t + h`.
    pub y_new: Vec<f64>,
}

impl StepWork {
    /// Buffers for a system of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
        }
    }
}

/// Advances `y` by one step of size `h` (signed) with the FSAL pair `tab`.
///
/// On entry `work.k[0] = f(t, y)`; on exit `work.y_new` is the order-5 solution and
/// `work.k[6] = f(t + h, y_new)`, which the next step reuses as its `k[0]`. Six evaluations.
pub fn rk_step<S: System + ?Sized>(
    sys: &S,
    tab: &Tableau,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut StepWork,
) {
    let StepWork { k, y_stage, y_new } = work;
    for s in 1..N_STAGES - 1 {
        stage_state(&tab.a[s], y, h, k, s, y_stage);
        sys.rhs(t + tab.c[s] * h, y_stage, &mut k[s]);
    }
    // The last row of `a` is `b` (FSAL): the final stage argument is the new solution.
    stage_state(&tab.a[N_STAGES - 1], y, h, k, N_STAGES - 1, y_new);
    sys.rhs(t + h, y_new, &mut k[N_STAGES - 1]);
}

/// `out = y + h * (sum_{j < s} a_j k_j)`, skipping zero coefficients.
///
/// The order of the floating-point operations is that of `dopri5.f` (sum the weighted stages
/// first, then scale by `h`; the single-term second stage as `(h a_21) k_1`), so that the
/// accept/reject decisions, which in stability-limited runs sit at the edge of `err = 1`, are
/// taken exactly as by the reference code and step counts can be compared with it.
#[inline]
fn stage_state(a: &[f64; N_STAGES], y: &[f64], h: f64, k: &[Vec<f64>], s: usize, out: &mut [f64]) {
    if s == 1 {
        let ha = h * a[0];
        for ((o, yi), k0) in out.iter_mut().zip(y).zip(&k[0]) {
            *o = yi + ha * k0;
        }
        return;
    }
    for (i, (o, yi)) in out.iter_mut().zip(y).enumerate() {
        let mut acc = 0.0;
        for (aj, kj) in a.iter().zip(k).take(s) {
            if *aj != 0.0 {
                acc += aj * kj[i];
            }
        }
        *o = yi + h * acc;
    }
}

/// Componentwise tolerances, expanded once to the dimension so the norm has no branches.
#[derive(Debug, Clone)]
pub struct Tolerances {
    /// Relative tolerance per component.
    pub rtol: Vec<f64>,
    /// Absolute tolerance per component.
    pub atol: Vec<f64>,
}

impl Tolerances {
    /// Expands scalar (length-1) or per-component tolerances to length `n`.
    pub fn new(rtol: &[f64], atol: &[f64], n: usize) -> Self {
        let expand = |v: &[f64]| -> Vec<f64> {
            if v.len() == 1 {
                vec![v[0]; n]
            } else {
                v.to_vec()
            }
        };
        Self {
            rtol: expand(rtol),
            atol: expand(atol),
        }
    }
}

/// Hairer's error norm of the step: the RMS over components of
/// `err_i / (atol_i + rtol_i max(|y_i|, |y_new_i|))` with `err_i = h sum_j e_j k_j[i]`
/// (`dopri5.f`, label 27; HNW I, Eq. (II.4.11)).
pub fn error_norm(tab: &Tableau, h: f64, y: &[f64], work: &StepWork, tol: &Tolerances) -> f64 {
    let n = y.len();
    let mut sum = 0.0;
    for i in 0..n {
        let mut e = 0.0;
        for (j, kj) in work.k.iter().enumerate() {
            e += tab.e[j] * kj[i];
        }
        let sk = tol.atol[i] + tol.rtol[i] * y[i].abs().max(work.y_new[i].abs());
        // A component that overflowed would pass the test (err_i / inf = 0): not finite.
        if work.y_new[i].is_infinite() {
            return f64::INFINITY;
        }
        let r = h * e / sk;
        sum += r * r;
    }
    (sum / n as f64).sqrt()
}

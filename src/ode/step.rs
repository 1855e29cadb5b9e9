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
    /// The error estimate `sum_j e_j k_j` of the last step (before scaling by `h`).
    pub err: Vec<f64>,
}

impl StepWork {
    /// Buffers for a system of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
            err: vec![0.0; n],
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
    let StepWork {
        k, y_stage, y_new, ..
    } = work;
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
/// first, left to right, then scale by `h`; the single-term second stage as `(h a_21) k_1`), so
/// that the accept/reject decisions, which in stability-limited runs sit at the edge of
/// `err = 1`, are taken exactly as by the reference code and step counts can be compared with
/// it.
#[inline]
fn stage_state(a: &[f64; N_STAGES], y: &[f64], h: f64, k: &[Vec<f64>], s: usize, out: &mut [f64]) {
    let n = y.len();
    let out = &mut out[..n];
    if s == 1 {
        let ha = h * a[0];
        for ((o, yi), k0) in out.iter_mut().zip(y).zip(&k[0][..n]) {
            *o = yi + ha * k0;
        }
        return;
    }
    weighted_sum(&a[..s], k, out);
    for (o, yi) in out.iter_mut().zip(y) {
        *o = yi + h * *o;
    }
}

/// `out = sum_j w_j k_j` over the non-zero weights, added left to right in `j` (zero if every
/// weight is zero).
///
/// The non-zero terms are gathered first and summed by [`sum_of`] for their number, a constant
/// there: one pass over the components with every term's load, multiply and add in registers,
/// no branch and no bounds check inside, which the compiler unrolls and vectorises.
#[inline]
fn weighted_sum(w: &[f64], k: &[Vec<f64>], out: &mut [f64]) {
    let n = out.len();
    let mut ws = [0.0; N_STAGES];
    let mut ks: [&[f64]; N_STAGES] = [&[]; N_STAGES];
    let mut m = 0;
    for (wj, kj) in w.iter().zip(k) {
        if *wj != 0.0 {
            ws[m] = *wj;
            ks[m] = &kj[..n];
            m += 1;
        }
    }
    match m {
        0 => out.fill(0.0),
        1 => sum_of::<1>(&ws, &ks, out),
        2 => sum_of::<2>(&ws, &ks, out),
        3 => sum_of::<3>(&ws, &ks, out),
        4 => sum_of::<4>(&ws, &ks, out),
        5 => sum_of::<5>(&ws, &ks, out),
        6 => sum_of::<6>(&ws, &ks, out),
        _ => sum_of::<7>(&ws, &ks, out),
    }
}

/// `out[i] = w_0 k_0[i] + w_1 k_1[i] + ... + w_{M-1} k_{M-1}[i]`, left to right; every `k_j`
/// has the length of `out`.
#[inline(always)]
fn sum_of<const M: usize>(w: &[f64; N_STAGES], k: &[&[f64]; N_STAGES], out: &mut [f64]) {
    let n = out.len();
    let k: [&[f64]; M] = std::array::from_fn(|j| &k[j][..n]);
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = w[0] * k[0][i];
        for j in 1..M {
            acc += w[j] * k[j][i];
        }
        *o = acc;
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
/// (`dopri5.f`, label 27; HNW I, Eq. (II.4.11)). `work.err` receives `sum_j e_j k_j`.
pub fn error_norm(tab: &Tableau, h: f64, y: &[f64], work: &mut StepWork, tol: &Tolerances) -> f64 {
    let n = y.len();
    let StepWork { k, y_new, err, .. } = work;
    weighted_sum(&tab.e, k, &mut err[..n]);
    let (y_new, rtol, atol) = (&y_new[..n], &tol.rtol[..n], &tol.atol[..n]);
    let mut sum = 0.0;
    // A component that overflowed would pass the test (err_i / inf = 0): not finite.
    let mut overflow = false;
    for i in 0..n {
        let sk = atol[i] + rtol[i] * y[i].abs().max(y_new[i].abs());
        let r = h * err[i] / sk;
        sum += r * r;
        overflow |= y_new[i].is_infinite();
    }
    if overflow {
        return f64::INFINITY;
    }
    (sum / n as f64).sqrt()
}

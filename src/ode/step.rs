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
    /// The scaled error estimate `h sum_j e_j k_j[i] / sk_i` of the last step.
    pub err: Vec<f64>,
    /// The error weights `1 / sk_i` of the last step (see [`rk_step_with_error`]).
    pub weight: Vec<f64>,
}

impl StepWork {
    /// Buffers for a system of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
            err: vec![0.0; n],
            weight: vec![0.0; n],
        }
    }
}

/// Advances `y` by one step of size `h` (signed) with the FSAL pair `tab`.
///
/// On entry `work.k[0] = f(t, y)`; on exit `work.y_new` is the order-5 solution and
/// `work.k[6] = f(t + h, y_new)`, which the next step reuses as its `k[0]`. Six evaluations.
///
/// Each stage argument is `y + h * (a_s1 k_1 + ... )` written out for its number of terms, as
/// `dopri5.f` writes its stages: the sum for each component in registers, left to right, then
/// scaled by `h` (the single-term second stage as `(h a_21) k_1`), so that the accept/reject
/// decisions, which in stability-limited runs sit at the edge of `err = 1`, are taken exactly
/// as by the reference code and step counts can be compared with it. A fixed number of terms
/// per stage leaves loops without branches or bounds checks, which the compiler unrolls and
/// vectorises; the FSAL row skips its zero weight `b_2` as `dopri5.f` does.
pub fn rk_step<S: System + ?Sized>(
    sys: &S,
    tab: &Tableau,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut StepWork,
) {
    rk_stages(sys, tab, t, y, h, work);
    sys.rhs(t + h, &work.y_new, &mut work.k[N_STAGES - 1]);
}

/// The stages of [`rk_step`] up to `y_new`, without the last (FSAL) evaluation.
#[inline(always)]
fn rk_stages<S: System + ?Sized>(
    sys: &S,
    tab: &Tableau,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut StepWork,
) {
    let n = y.len();
    let StepWork {
        k, y_stage, y_new, ..
    } = work;
    let a = &tab.a;
    {
        let (out, k0, ha) = (&mut y_stage[..n], &k[0][..n], h * a[1][0]);
        for ((o, yi), kv) in out.iter_mut().zip(y).zip(k0) {
            *o = yi + ha * kv;
        }
    }
    sys.rhs(t + tab.c[1] * h, y_stage, &mut k[1]);
    stage::<2>(y, h, [a[2][0], a[2][1]], [&k[0], &k[1]], y_stage);
    sys.rhs(t + tab.c[2] * h, y_stage, &mut k[2]);
    stage::<3>(y, h, row(&a[3]), [&k[0], &k[1], &k[2]], y_stage);
    sys.rhs(t + tab.c[3] * h, y_stage, &mut k[3]);
    stage::<4>(y, h, row(&a[4]), [&k[0], &k[1], &k[2], &k[3]], y_stage);
    sys.rhs(t + tab.c[4] * h, y_stage, &mut k[4]);
    let k5 = [&k[0], &k[1], &k[2], &k[3], &k[4]];
    stage::<5>(y, h, row(&a[5]), k5, y_stage);
    sys.rhs(t + tab.c[5] * h, y_stage, &mut k[5]);
    // The last row of `a` is `b` (FSAL): the final stage argument is the new solution.
    let b = &a[N_STAGES - 1];
    if b[1] == 0.0 {
        let w = [b[0], b[2], b[3], b[4], b[5]];
        stage::<5>(y, h, w, [&k[0], &k[2], &k[3], &k[4], &k[5]], y_new);
    } else {
        let k6 = [&k[0], &k[1], &k[2], &k[3], &k[4], &k[5]];
        stage::<6>(y, h, row(b), k6, y_new);
    }
}

/// [`rk_step`] and [`error_norm`] in one: the error weights `1 / sk_i` depend on `y_new` only,
/// so they are computed before the last evaluation `f(t + h, y_new)` instead of after it, and
/// the error norm that follows that evaluation multiplies instead of dividing. The chain from
/// the last stage to the next step size (error sum, norm, controller) is the part of a step
/// that nothing else overlaps; this shortens it by the latency of a division.
pub fn rk_step_with_error<S: System + ?Sized>(
    sys: &S,
    tab: &Tableau,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut StepWork,
    tol: &Tolerances,
) -> f64 {
    rk_stages(sys, tab, t, y, h, work);
    let n = y.len();
    error_weights(y, work, tol);
    sys.rhs(t + h, &work.y_new, &mut work.k[N_STAGES - 1]);
    error_sum(tab, work, n);
    let StepWork {
        y_new, err, weight, ..
    } = work;
    weighted_rms(h, &y_new[..n], &mut err[..n], &weight[..n])
}

/// The first `M` coefficients of a row of `a`.
#[inline(always)]
fn row<const M: usize>(a: &[f64; N_STAGES]) -> [f64; M] {
    std::array::from_fn(|j| a[j])
}

/// `out = y + h * (w_0 k_0 + w_1 k_1 + ... + w_{M-1} k_{M-1})`, the sum left to right.
#[inline(always)]
fn stage<const M: usize>(y: &[f64], h: f64, w: [f64; M], k: [&Vec<f64>; M], out: &mut [f64]) {
    let n = y.len();
    let k: [&[f64]; M] = k.map(|kj| &kj[..n]);
    for (i, (o, yi)) in out[..n].iter_mut().zip(y).enumerate() {
        *o = yi + h * sum_at(&w, &k, i);
    }
}

/// `w_0 k_0[i] + w_1 k_1[i] + ...`, left to right.
#[inline(always)]
fn sum_at<const M: usize>(w: &[f64; M], k: &[&[f64]; M], i: usize) -> f64 {
    let mut acc = w[0] * k[0][i];
    for j in 1..M {
        acc += w[j] * k[j][i];
    }
    acc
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
/// (`dopri5.f`, label 27; HNW I, Eq. (II.4.11)). `work.err` receives the scaled errors
/// `h sum_j e_j k_j[i] / sk_i`. [`rk_step_with_error`] computes the same in one with the step.
///
/// Each `err_i` is summed over the stages left to right as `dopri5.f` sums it, then multiplied
/// by the weight `1 / sk_i` (`dopri5.f` divides: the two differ by rounding). The squares are
/// summed in [`LANES`] interleaved partial sums instead of one running sum: a single chain of
/// 16 dependent additions is the longest latency of the step end, and the order of a sum of
/// squares (all positive) changes the norm by rounding only, an ulp or two, as scipy's
/// `norm(x) / sqrt(n)` differs from `dopri5.f`'s loop (the step counts of
/// `tests/dopri5_reference.rs` are the same either way).
pub fn error_norm(tab: &Tableau, h: f64, y: &[f64], work: &mut StepWork, tol: &Tolerances) -> f64 {
    let n = y.len();
    error_weights(y, work, tol);
    error_sum(tab, work, n);
    let StepWork {
        y_new, err, weight, ..
    } = work;
    weighted_rms(h, &y_new[..n], &mut err[..n], &weight[..n])
}

/// `work.weight = 1 / sk` with `sk_i = atol_i + rtol_i max(|y_i|, |y_new_i|)`.
#[inline(always)]
fn error_weights(y: &[f64], work: &mut StepWork, tol: &Tolerances) {
    let n = y.len();
    let (y_new, w) = (&work.y_new[..n], &mut work.weight[..n]);
    let (rtol, atol) = (&tol.rtol[..n], &tol.atol[..n]);
    for i in 0..n {
        w[i] = 1.0 / (atol[i] + rtol[i] * y[i].abs().max(y_new[i].abs()));
    }
}

/// `work.err = sum_j e_j k_j`, the unscaled error estimate of the step divided by `h`.
#[inline(always)]
fn error_sum(tab: &Tableau, work: &mut StepWork, n: usize) {
    let StepWork { k, err, .. } = work;
    let e = &tab.e;
    // `dopri5.f`'s sum E1 K1 + E3 K3 + ... + E7 K7, skipping its zero weight E2.
    if e[1] == 0.0 {
        let (w, kk) = (
            [e[0], e[2], e[3], e[4], e[5], e[6]],
            [&k[0], &k[2], &k[3], &k[4], &k[5], &k[6]],
        );
        let kk: [&[f64]; 6] = kk.map(|kj| &kj[..n]);
        for (i, o) in err[..n].iter_mut().enumerate() {
            *o = sum_at(&w, &kk, i);
        }
    } else {
        let kk: [&[f64]; N_STAGES] = std::array::from_fn(|j| &k[j][..n]);
        for (i, o) in err[..n].iter_mut().enumerate() {
            *o = sum_at(e, &kk, i);
        }
    }
}

/// Partial sums of [`weighted_rms`]: two SSE2 registers' worth, enough to hide the latency of
/// an addition behind the next components (the final sum below is written for four).
const LANES: usize = 4;

/// `sqrt(mean((h e_i w_i)^2))`, leaving the scaled errors in `e`; infinite if `y_new`
/// overflowed (a component at infinity would otherwise pass the test, `e_i / inf = 0`).
#[inline]
fn weighted_rms(h: f64, y_new: &[f64], e: &mut [f64], w: &[f64]) -> f64 {
    let n = y_new.len();
    let (e, w) = (&mut e[..n], &w[..n]);
    let mut acc = [0.0; LANES];
    let mut overflow = false;
    let full = n - n % LANES;
    for base in (0..full).step_by(LANES) {
        for (lane, a) in acc.iter_mut().enumerate() {
            let i = base + lane;
            let r = h * e[i] * w[i];
            e[i] = r;
            *a += r * r;
            overflow |= y_new[i].abs() == f64::INFINITY;
        }
    }
    for i in full..n {
        let r = h * e[i] * w[i];
        e[i] = r;
        acc[i - full] += r * r;
        overflow |= y_new[i].abs() == f64::INFINITY;
    }
    if overflow {
        return f64::INFINITY;
    }
    let sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    (sum / n as f64).sqrt()
}

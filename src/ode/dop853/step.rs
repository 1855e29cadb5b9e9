//! One DOP853 step as free functions: the twelve stages, the combined error estimate of
//! `dop853.f`, and the three extra stages of the dense output.
//!
//! The floating-point operations are ordered as in `dop853.f` (stage arguments `y + h (sum_j
//! a_ij k_j)` summed in stage order, the new solution `y + h (sum b_j k_j)`), so that
//! accept/reject decisions at the edge of `err = 1` fall as in the reference code and step counts
//! can be compared with it (`tests/dop853_reference.rs`).

use super::tableau::{Dop853Tableau, FSAL_STAGE, N_STAGES, N_STEP_STAGES};
use crate::ode::step::Tolerances;
use crate::ode::system::System;

/// Reusable buffers of one step: the 16 stage derivatives and three state-sized vectors.
#[derive(Debug, Clone)]
pub struct Dop853Work {
    /// Stage derivatives: `k[0] = f(t, y)` on entry, `k[1..12]` the step's stages, `k[12] =
    /// f(t + h, y_new)` after acceptance, `k[13..16]` the dense-output stages.
    pub k: [Vec<f64>; N_STAGES],
    /// Argument of stage 12 (at `c = 1`), kept for the stiffness test (`dop853.f`'s `Y1`).
    pub y_stage: Vec<f64>,
    /// The order-8 solution at `t + h`.
    pub y_new: Vec<f64>,
    /// Scratch: stage arguments of the dense-output stages, and the weighted stage sums; after
    /// a step, the sum `sum_j b_j k_j` of its new solution (`dop853.f`'s `K4`).
    pub scratch: Vec<f64>,
    /// The order-5 error sum `sum_j e5_j k_j` of the last error estimate.
    pub err5: Vec<f64>,
}

impl Dop853Work {
    /// Buffers for a system of dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            k: std::array::from_fn(|_| vec![0.0; n]),
            y_stage: vec![0.0; n],
            y_new: vec![0.0; n],
            scratch: vec![0.0; n],
            err5: vec![0.0; n],
        }
    }
}

/// `out = y + h * (sum_j row[j] k[j])` over the nonzero `row[j]`, in stage order.
///
/// The sum runs component-wise in the same order as `dop853.f`'s one-line formulas (starting
/// from zero is exact), one stage at a time so that the inner loop is over components.
#[inline]
fn combine(
    row: &[f64; N_STAGES],
    y: &[f64],
    h: f64,
    k: &[Vec<f64>],
    acc: &mut [f64],
    out: &mut [f64],
) {
    acc.fill(0.0);
    for (aj, kj) in row.iter().zip(k) {
        if *aj != 0.0 {
            for (s, kv) in acc.iter_mut().zip(kj) {
                *s += aj * kv;
            }
        }
    }
    for ((o, yi), s) in out.iter_mut().zip(y).zip(acc.iter()) {
        *o = yi + h * s;
    }
}

/// The twelve stages and the new solution of a step of size `h` from `(t, y)`; `work.k[0]` must
/// hold `f(t, y)`. Eleven evaluations.
pub fn dop853_step<S: System + ?Sized>(
    sys: &S,
    tab: &Dop853Tableau,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut Dop853Work,
) {
    let Dop853Work {
        k,
        y_stage,
        y_new,
        scratch,
        ..
    } = work;
    // Stage 2 is `y + (h a21) k1` in the reference code (one product less).
    let ha = h * tab.a[1][0];
    for ((o, yi), k0) in y_stage.iter_mut().zip(y.iter()).zip(&k[0]) {
        *o = yi + ha * k0;
    }
    sys.rhs(t + tab.c[1] * h, y_stage, &mut k[1]);
    for s in 2..N_STEP_STAGES {
        let (done, rest) = k.split_at_mut(s);
        combine(&tab.a[s], y, h, done, scratch, y_stage);
        sys.rhs(t + tab.c[s] * h, y_stage, &mut rest[0]);
    }
    // The last stage sits at t + h: its argument stays in `y_stage` for the stiffness test.
    combine(
        &tab.a[FSAL_STAGE],
        y,
        h,
        &k[..N_STEP_STAGES],
        scratch,
        y_new,
    );
}

/// The error norm of `dop853.f`: with `err5_i = sum_j e5_j k_j` and `err3_i = sum_j (b_j -
/// bhat3_j) k_j`, each scaled by `sk_i = atol_i + rtol_i max(|y_i|, |y_new_i|)`,
/// `err = |h| E5 / sqrt(n (E5 + 0.01 E3))` with `E5, E3` the sums of squares: the order-5
/// estimate, corrected by the order-3 one where the latter is large (HNW I, Sec. II.10).
///
/// The b-sum is the one the step left in `work.scratch` (the same terms in the same order), and
/// the e5-sum is accumulated stage by stage over whole vectors like the stages: the additions
/// of `dop853.f` in its order for every component, in loops the compiler vectorises.
pub fn dop853_error(
    tab: &Dop853Tableau,
    h: f64,
    y: &[f64],
    work: &mut Dop853Work,
    tol: &Tolerances,
) -> f64 {
    let n = y.len();
    let Dop853Work {
        k,
        y_new,
        scratch,
        err5: e5,
        ..
    } = work;
    let e5 = &mut e5[..n];
    e5.fill(0.0);
    for (ej, kj) in tab.e5.iter().zip(k.iter()) {
        if *ej != 0.0 {
            for (s, kv) in e5.iter_mut().zip(&kj[..n]) {
                *s += ej * kv;
            }
        }
    }
    let (bsum, y_new) = (&scratch[..n], &y_new[..n]);
    let (k0, k8, k11) = (&k[0][..n], &k[8][..n], &k[11][..n]);
    let (bh0, bh8, bh11) = (tab.bhat3[0], tab.bhat3[8], tab.bhat3[11]);
    let (mut err5, mut err3) = (0.0, 0.0);
    // A component that overflowed would pass the test (err_i / inf = 0): not finite.
    let mut overflow = false;
    for i in 0..n {
        let sk = tol.atol[i] + tol.rtol[i] * y[i].abs().max(y_new[i].abs());
        overflow |= y_new[i].is_infinite();
        // dop853.f: ERRI = K4 - BHH1 K1 - BHH2 K9 - BHH3 K3 (K4 the b-sum, K3 stage 12).
        let e3 = bsum[i] - bh0 * k0[i] - bh8 * k8[i] - bh11 * k11[i];
        let r3 = e3 / sk;
        let r5 = e5[i] / sk;
        err3 += r3 * r3;
        err5 += r5 * r5;
    }
    if overflow {
        return f64::INFINITY;
    }
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    h.abs() * err5 * (1.0 / (y.len() as f64 * deno)).sqrt()
}

/// The three stages 14-16 of the dense output (`work.k[12] = f(t + h, y_new)` must be set).
pub fn dense_stages<S: System + ?Sized>(
    sys: &S,
    tab: &Dop853Tableau,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut Dop853Work,
) {
    let Dop853Work { k, scratch, .. } = work;
    // Few evaluations happen here (only where a value inside the step is needed), so a plain
    // component-wise sum is enough.
    for s in FSAL_STAGE + 1..N_STAGES {
        let (done, rest) = k.split_at_mut(s);
        let row = &tab.a[s];
        for (i, o) in scratch.iter_mut().enumerate() {
            let mut acc = 0.0;
            for (aj, kj) in row.iter().zip(done.iter()) {
                if *aj != 0.0 {
                    acc += aj * kj[i];
                }
            }
            *o = y[i] + h * acc;
        }
        sys.rhs(t + tab.c[s] * h, scratch, &mut rest[0]);
    }
}

//! The dense output of DOP853 on one step, in the form of `dop853.f`'s `CONTD8`.
//!
//! With `s = (t - t0)/h` and `s1 = 1 - s` the polynomial is
//! `r1 + s (r2 + s1 (r3 + s (r4 + s1 (r5 + s (r6 + s1 (r7 + s r8))))))`, where `r1..r4` are the
//! cubic Hermite interpolant of `y0, y1, f0, f1` (`r1 = y0`, `r2 = y1 - y0`, `r3 = h f0 - r2`,
//! `r4 = r2 - h f1 - r3`) and `r5..r8 = h sum_j d_kj k_j` lift it to order 7 with the three extra
//! stages 14-16 (HNW I, Sec. II.6, "Dense output for DOP853").
//!
//! Those three stages cost three evaluations per step, a fifth more than the step itself, and
//! most steps of a run need no value inside them. So the segment is first built with `r5..r8 =
//! 0`, the Hermite interpolant (order 3, free), which is what the driver scans for sign changes
//! of events and switching functions; it is completed only when a value inside the step is
//! needed (dense output, an output time, a crossing to locate). A run without those costs exactly
//! what `dop853.f` with `IOUT = 1` costs.

use super::step::{stages, sum_at, weights, Dop853Work, Pattern};
use super::tableau::Dop853Tableau;
use crate::ode::interpolant::{DenseKind, Interpolant};

/// Number of coefficient vectors per segment.
pub const N_COEFFS: usize = 8;

/// The interpolant of one DOP853 step `[t0, t0 + h]`.
#[derive(Debug, Clone)]
pub struct Dop853Segment {
    /// Start of the step.
    pub t0: f64,
    /// Signed step size.
    pub h: f64,
    /// Coefficients `r1..r8`, component-major blocks of length `n` each.
    pub r: Vec<f64>,
    /// Whether `r5..r8` have been computed (order 7) or are zero (cubic Hermite, order 3).
    pub complete: bool,
}

impl Dop853Segment {
    /// An empty segment for dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            t0: 0.0,
            h: 0.0,
            r: vec![0.0; N_COEFFS * n],
            complete: false,
        }
    }

    /// The cubic Hermite part from the step `y -> work.y_new` of size `h` from `t0`; `f1` is
    /// `f(t0 + h, y_new)` for an accepted step (stage 13), or the last stage (also at `t0 + h`)
    /// for a rejected attempt, whose interpolant only serves to aim the retry.
    pub fn build_hermite(&mut self, t0: f64, h: f64, y: &[f64], work: &Dop853Work, f1: &[f64]) {
        let n = y.len();
        self.t0 = t0;
        self.h = h;
        hermite(h, y, &work.y_new, &work.k[0], f1, &mut self.r[..4 * n]);
        // r5..r8 are zero unless the previous segment was completed (`new` zeroes them): most
        // steps skip rewriting them.
        if self.complete {
            self.r[4 * n..].fill(0.0);
            self.complete = false;
        }
    }

    /// Fills `r5..r8` from all 16 stages (`work.k[13..16]` computed by
    /// [`super::step::dense_stages`]), making the segment order 7.
    ///
    /// `dop853.f` forms each `h (d_k1 K1 + d_k6 K6 + ... + d_k16 K16)` in two parts (labels 62
    /// and 63: the terms of the step's stages, then those of stages 13-16 added on); both are
    /// one sum over the stages in order, written out here over its twelve terms like the step's
    /// stages, for the four coefficients at once so that each stage value is loaded once.
    pub fn complete(&mut self, tab: &Dop853Tableau, work: &Dop853Work) {
        let n = work.y_new.len();
        let h = self.h;
        let cols = Pattern::D;
        let kk = stages(&work.k, cols, n);
        let w = [
            weights(&tab.d[0], cols),
            weights(&tab.d[1], cols),
            weights(&tab.d[2], cols),
            weights(&tab.d[3], cols),
        ];
        high_coeffs(h, &w, &kk, &mut self.r[4 * n..]);
        self.complete = true;
    }
}

/// `r_m[i] = h sum_j w_m[j] k_j[i]` (left to right) for the four blocks `r = [r5 r6 r7 r8]`;
/// `r` is a `&mut` argument of its own so that the compiler knows it aliases no stage.
#[inline(always)]
fn high_coeffs(h: f64, w: &[[f64; 12]; 4], k: &[&[f64]; 12], r: &mut [f64]) {
    let n = k[0].len();
    let (r5, rest) = r.split_at_mut(n);
    let (r6, rest) = rest.split_at_mut(n);
    let (r7, r8) = rest.split_at_mut(n);
    let (r7, r8) = (&mut r7[..n], &mut r8[..n]);
    for i in 0..n {
        r5[i] = h * sum_at(&w[0], k, i);
        r6[i] = h * sum_at(&w[1], k, i);
        r7[i] = h * sum_at(&w[2], k, i);
        r8[i] = h * sum_at(&w[3], k, i);
    }
}

/// `r1..r4` of `dop853.f`'s dense output (`CONT(1..4N)`, label 63 and before): `y0`, `y1 - y0`,
/// `h f0 - (y1 - y0)`, `(y1 - y0) - h f1 - (h f0 - (y1 - y0))`, into `r = [r1 r2 r3 r4]`.
#[inline(always)]
fn hermite(h: f64, y: &[f64], y_new: &[f64], f0: &[f64], f1: &[f64], r: &mut [f64]) {
    let n = y.len();
    let (y_new, f0, f1) = (&y_new[..n], &f0[..n], &f1[..n]);
    let (r1, rest) = r.split_at_mut(n);
    let (r2, rest) = rest.split_at_mut(n);
    let (r3, r4) = rest.split_at_mut(n);
    let (r3, r4) = (&mut r3[..n], &mut r4[..n]);
    for i in 0..n {
        let ydiff = y_new[i] - y[i];
        let bspl = h * f0[i] - ydiff;
        r1[i] = y[i];
        r2[i] = ydiff;
        r3[i] = bspl;
        r4[i] = ydiff - h * f1[i] - bspl;
    }
}

impl Interpolant for Dop853Segment {
    #[inline]
    fn t0(&self) -> f64 {
        self.t0
    }
    #[inline]
    fn h(&self) -> f64 {
        self.h
    }
    #[inline]
    fn kind(&self) -> DenseKind {
        DenseKind::Dop853
    }
    #[inline]
    fn coeffs(&self) -> &[f64] {
        &self.r
    }
    #[inline]
    fn eval_theta(&self, s: f64, out: &mut [f64]) {
        contd8(&self.r, s, out);
    }
}

/// Evaluates one segment's polynomial (coefficients `r`, [`N_COEFFS`] blocks of `out.len()`) at
/// the step fraction `s`, in the nested form of `dop853.f`'s `CONTD8`.
#[inline]
pub(crate) fn contd8(r: &[f64], s: f64, out: &mut [f64]) {
    let n = out.len();
    let s1 = 1.0 - s;
    for (i, o) in out.iter_mut().enumerate() {
        let c = |k: usize| r[k * n + i];
        let conpar = c(4) + s * (c(5) + s1 * (c(6) + s * c(7)));
        *o = c(0) + s * (c(1) + s1 * (c(2) + s * (c(3) + s1 * conpar)));
    }
}

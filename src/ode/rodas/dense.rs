//! The dense output of a Rosenbrock method of the family on one step, in the form of `rodas.f`'s
//! `CONTRO`.
//!
//! With `s = (t - t0)/h` the polynomial is `(1 - s) r1 + s (r2 + (1 - s) (r3 + s r4))` for RODAS
//! and `(1 - s) r1 + s (r2 + (1 - s) (r3 + s (r4 + s r5)))` for Rodas5P, with `r1 = y0`,
//! `r2 = y1` and `r3, r4 (, r5)` the weighted sums `sum_j dense_kj u_j` of the stages (HNW II,
//! Sec. VI.4, Eq. (4.23); Steinebach 2023): interpolants of order 3 and 4 that, unlike a
//! Hermite polynomial, need no derivative at the step end, and stay bounded on stiff components
//! since the `u_j` are.

use super::tableau::{RodasTableau, MAX_DENSE, MAX_STAGES};
use crate::ode::interpolant::{DenseKind, Interpolant};

/// Most coefficient vectors per segment (Rodas5P's five).
pub const MAX_COEFFS: usize = 2 + MAX_DENSE;

/// The interpolant of one step `[t0, t0 + h]`.
#[derive(Debug, Clone)]
pub struct RodasSegment {
    /// Start of the step.
    pub t0: f64,
    /// Signed step size.
    pub h: f64,
    /// [`DenseKind::Rodas`] (4 coefficient vectors) or [`DenseKind::Rodas5p`] (5).
    pub kind: DenseKind,
    /// Coefficients `r1..r5`, component-major blocks of length `n` each (the first
    /// `kind.n_coeffs()` of them in use).
    pub r: Vec<f64>,
    /// The state's dimension.
    n: usize,
}

impl RodasSegment {
    /// An empty segment of kind `kind` for dimension `n`.
    pub fn new(kind: DenseKind, n: usize) -> Self {
        Self {
            t0: 0.0,
            h: 0.0,
            kind,
            r: vec![0.0; MAX_COEFFS * n],
            n,
        }
    }

    /// Fills the coefficients from a step `y -> y_new` of size `h` from `t0` with stages `u`.
    pub fn build(
        &mut self,
        tab: &RodasTableau,
        t0: f64,
        h: f64,
        y: &[f64],
        y_new: &[f64],
        u: &[Vec<f64>; MAX_STAGES],
    ) {
        let n = y.len();
        self.t0 = t0;
        self.h = h;
        let (r1, rest) = self.r.split_at_mut(n);
        let (r2, rest) = rest.split_at_mut(n);
        let (r3, rest) = rest.split_at_mut(n);
        let (r4, rest) = rest.split_at_mut(n);
        r1.copy_from_slice(y);
        r2.copy_from_slice(y_new);
        let s = tab.stages;
        if tab.n_dense == 2 {
            dense_sums(r3, r4, &tab.dense, &u[..s]);
        } else {
            let r5 = &mut rest[..n];
            dense_sums3(r3, r4, r5, &tab.dense, &u[..s]);
        }
    }
}

/// `q_k = sum_j dense_kj u_j` (`k = 1, 2`), summed over `j` in order for each component from
/// zero, as `rodas.f`. A function of its own so that the compiler knows the outputs not to overlap
/// the stages, and keeps the sums in registers across the stages.
#[inline(always)]
fn dense_sums(
    q1: &mut [f64],
    q2: &mut [f64],
    dense: &[[f64; MAX_STAGES]; MAX_DENSE],
    u: &[Vec<f64>],
) {
    let n = q1.len();
    for (i, (a, b)) in q1.iter_mut().zip(q2.iter_mut()).enumerate() {
        let (mut s1, mut s2) = (0.0, 0.0);
        for (j, uj) in u.iter().enumerate() {
            let v = uj[..n][i];
            s1 += dense[0][j] * v;
            s2 += dense[1][j] * v;
        }
        *a = s1;
        *b = s2;
    }
}

/// [`dense_sums`] with a third sum (Rodas5P).
#[inline(always)]
fn dense_sums3(
    q1: &mut [f64],
    q2: &mut [f64],
    q3: &mut [f64],
    dense: &[[f64; MAX_STAGES]; MAX_DENSE],
    u: &[Vec<f64>],
) {
    let n = q1.len();
    for i in 0..n {
        let (mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0);
        for (j, uj) in u.iter().enumerate() {
            let v = uj[..n][i];
            s1 += dense[0][j] * v;
            s2 += dense[1][j] * v;
            s3 += dense[2][j] * v;
        }
        q1[i] = s1;
        q2[i] = s2;
        q3[i] = s3;
    }
}

impl Interpolant for RodasSegment {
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
        self.kind
    }
    #[inline]
    fn coeffs(&self) -> &[f64] {
        &self.r[..self.kind.n_coeffs() * self.n]
    }
    #[inline]
    fn eval_theta(&self, s: f64, out: &mut [f64]) {
        self.kind.eval(self.coeffs(), s, out);
    }
}

/// Evaluates one RODAS segment's cubic (coefficients `r`, 4 blocks of `out.len()`) at the step
/// fraction `s`, as `rodas.f`'s `CONTRO`.
#[inline]
pub(crate) fn contro(r: &[f64], s: f64, out: &mut [f64]) {
    let n = out.len();
    let s1 = 1.0 - s;
    for (i, o) in out.iter_mut().enumerate() {
        *o = r[i] * s1 + s * (r[n + i] + s1 * (r[2 * n + i] + s * r[3 * n + i]));
    }
}

/// Evaluates one Rodas5P segment's quartic (coefficients `r`, 5 blocks of `out.len()`) at the
/// step fraction `s`.
#[inline]
pub(crate) fn contro5(r: &[f64], s: f64, out: &mut [f64]) {
    let n = out.len();
    let s1 = 1.0 - s;
    for (i, o) in out.iter_mut().enumerate() {
        let inner = r[2 * n + i] + s * (r[3 * n + i] + s * r[4 * n + i]);
        *o = r[i] * s1 + s * (r[n + i] + s1 * inner);
    }
}

//! The dense output of RODAS on one step, in the form of `rodas.f`'s `CONTRO`.
//!
//! With `s = (t - t0)/h` the cubic is `(1 - s) r1 + s (r2 + (1 - s) (r3 + s r4))` with `r1 = y0`,
//! `r2 = y1` and `r3, r4` the weighted sums `sum_j dense_kj u_j` of the stages (HNW II,
//! Sec. VI.4, Eq. (4.23)): an interpolant of order 3 that, unlike a Hermite cubic, needs no
//! derivative at the step end, and stays bounded on stiff components since the `u_j` are.

use super::tableau::{RodasTableau, N_STAGES};
use crate::ode::interpolant::{DenseKind, Interpolant};

/// Number of coefficient vectors per segment.
pub const N_COEFFS: usize = 4;

/// The interpolant of one RODAS step `[t0, t0 + h]`.
#[derive(Debug, Clone)]
pub struct RodasSegment {
    /// Start of the step.
    pub t0: f64,
    /// Signed step size.
    pub h: f64,
    /// Coefficients `r1..r4`, component-major blocks of length `n` each.
    pub r: Vec<f64>,
}

impl RodasSegment {
    /// An empty segment for dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            t0: 0.0,
            h: 0.0,
            r: vec![0.0; N_COEFFS * n],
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
        u: &[Vec<f64>; N_STAGES],
    ) {
        let n = y.len();
        self.t0 = t0;
        self.h = h;
        let (r1, rest) = self.r.split_at_mut(n);
        let (r2, rest) = rest.split_at_mut(n);
        let (r3, r4) = rest.split_at_mut(n);
        r1.copy_from_slice(y);
        r2.copy_from_slice(y_new);
        dense_sums(r3, r4, &tab.dense, u);
    }
}

/// `q_k = sum_j dense_kj u_j` (`k = 1, 2`), summed over `j` in order for each component from
/// zero, as `rodas.f`. A function of its own so that the compiler knows the outputs not to overlap
/// the stages, and keeps the sums in registers across the stages.
#[inline(always)]
fn dense_sums(
    q1: &mut [f64],
    q2: &mut [f64],
    dense: &[[f64; N_STAGES]; 2],
    u: &[Vec<f64>; N_STAGES],
) {
    let n = q1.len();
    let u: [&[f64]; N_STAGES] = std::array::from_fn(|j| &u[j][..n]);
    for (i, (a, b)) in q1.iter_mut().zip(q2.iter_mut()).enumerate() {
        let (mut s1, mut s2) = (0.0, 0.0);
        for (j, uj) in u.iter().enumerate() {
            s1 += dense[0][j] * uj[i];
            s2 += dense[1][j] * uj[i];
        }
        *a = s1;
        *b = s2;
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
        DenseKind::Rodas
    }
    #[inline]
    fn coeffs(&self) -> &[f64] {
        &self.r
    }
    #[inline]
    fn eval_theta(&self, s: f64, out: &mut [f64]) {
        contro(&self.r, s, out);
    }
}

/// Evaluates one segment's cubic (coefficients `r`, [`N_COEFFS`] blocks of `out.len()`) at the
/// step fraction `s`, as `rodas.f`'s `CONTRO`.
#[inline]
pub(crate) fn contro(r: &[f64], s: f64, out: &mut [f64]) {
    let n = out.len();
    let s1 = 1.0 - s;
    for (i, o) in out.iter_mut().enumerate() {
        *o = r[i] * s1 + s * (r[n + i] + s1 * (r[2 * n + i] + s * r[3 * n + i]));
    }
}

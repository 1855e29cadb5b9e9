//! Dense output: the order-4 continuous extension of DOPRI5 on one step (`DenseSegment`), and the
//! piecewise interpolant of a whole run (`DenseOutput`), whose segments may come from any method
//! of the family (each tagged with its [`DenseKind`]; a `method = auto` run mixes two kinds).
//!
//! The polynomial is stored in `dopri5.f`'s `CONTD5` form: with `s = (t - t0)/h` and `s1 = 1 - s`,
//! `y(t) = r1 + s (r2 + s1 (r3 + s (r4 + s1 r5)))`, where `r1 = y0`, `r2 = y1 - y0`,
//! `r3 = h f0 - r2`, `r4 = r2 - h f1 - r3` (a cubic Hermite interpolant) and `r5 = h sum d_i k_i`
//! lifts it to order 4 (Shampine 1986; HNW I, Sec. II.6). Events are located on this polynomial,
//! never by re-integrating (as in scipy's `_ivp`).

use super::interpolant::{DenseKind, Interpolant};
use super::step::StepWork;
use super::tableau::Tableau;

/// Number of polynomial coefficient vectors per step.
pub const N_COEFFS: usize = 5;

/// The interpolant of one accepted step `[t0, t0 + h]`.
#[derive(Debug, Clone)]
pub struct DenseSegment {
    /// Start of the step.
    pub t0: f64,
    /// Signed step size.
    pub h: f64,
    /// Coefficients `r1..r5`, component-major blocks of length `n` each.
    pub r: Vec<f64>,
}

impl DenseSegment {
    /// An empty segment for dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            t0: 0.0,
            h: 0.0,
            r: vec![0.0; N_COEFFS * n],
        }
    }

    /// Dimension of the interpolated state.
    pub fn dim(&self) -> usize {
        self.r.len() / N_COEFFS
    }

    /// Fills the coefficients from an accepted step `y -> work.y_new` of size `h` from `t0`.
    pub fn build(&mut self, tab: &Tableau, t0: f64, h: f64, y: &[f64], work: &StepWork) {
        let n = y.len();
        self.t0 = t0;
        self.h = h;
        let (r1, rest) = self.r.split_at_mut(n);
        let (r2, rest) = rest.split_at_mut(n);
        let (r3, rest) = rest.split_at_mut(n);
        let (r4, r5) = rest.split_at_mut(n);
        let k = &work.k;
        for i in 0..n {
            let ydiff = work.y_new[i] - y[i];
            let bspl = h * k[0][i] - ydiff;
            r1[i] = y[i];
            r2[i] = ydiff;
            r3[i] = bspl;
            r4[i] = ydiff - h * k[6][i] - bspl;
            let mut acc = 0.0;
            for (j, kj) in k.iter().enumerate() {
                acc += tab.d[j] * kj[i];
            }
            r5[i] = h * acc;
        }
    }

    /// Evaluates the interpolant at the step fraction `s = (t - t0)/h` into `out`.
    #[inline]
    pub fn eval_theta(&self, s: f64, out: &mut [f64]) {
        contd5(&self.r, s, out);
    }

    /// Evaluates the interpolant at time `t` into `out`.
    #[inline]
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        self.eval_theta((t - self.t0) / self.h, out);
    }
}

impl Interpolant for DenseSegment {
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
        DenseKind::Dopri5
    }
    #[inline]
    fn coeffs(&self) -> &[f64] {
        &self.r
    }
    #[inline]
    fn eval_theta(&self, s: f64, out: &mut [f64]) {
        contd5(&self.r, s, out);
    }
}

/// The continuous solution of a whole run: the interpolants of all accepted steps, each valid on
/// `[t0, t_end]` of its step (shorter than the step where the run restarted at a switch).
#[derive(Debug, Clone, Default)]
pub struct DenseOutput {
    n: usize,
    /// Start of each segment, monotone in the direction of integration.
    t_start: Vec<f64>,
    /// End of validity of each segment.
    t_end: Vec<f64>,
    /// Step size of each segment.
    h: Vec<f64>,
    /// Coefficients of all segments, `kind.n_coeffs() * n` per segment.
    r: Vec<f64>,
    /// The continuous extension of each segment.
    kinds: Vec<DenseKind>,
    /// Where each segment's coefficients start in `r`.
    offsets: Vec<usize>,
}

impl DenseOutput {
    /// An empty interpolant for dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            ..Default::default()
        }
    }

    /// Appends a segment valid from its start to `t_end`.
    pub fn push<I: Interpolant + ?Sized>(&mut self, seg: &I, t_end: f64) {
        self.t_start.push(seg.t0());
        self.t_end.push(t_end);
        self.h.push(seg.h());
        self.kinds.push(seg.kind());
        self.offsets.push(self.r.len());
        self.r.extend_from_slice(seg.coeffs());
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.h.len()
    }

    /// Whether there are no segments.
    pub fn is_empty(&self) -> bool {
        self.h.is_empty()
    }

    /// Dimension of the state.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The interval covered, `(t_first, t_last)` in the direction of integration.
    pub fn span(&self) -> Option<(f64, f64)> {
        Some((*self.t_start.first()?, *self.t_end.last()?))
    }

    /// Whether `t` lies in the covered span (NaN never does).
    pub fn contains(&self, t: f64) -> bool {
        match self.span() {
            Some((a, b)) => a.min(b) <= t && t <= a.max(b),
            None => false,
        }
    }

    /// Evaluates the solution at `t` into `out`; `None` when `t` is outside the covered span.
    pub fn eval(&self, t: f64, out: &mut [f64]) -> Option<()> {
        if !self.contains(t) {
            return None;
        }
        let forward = self.h[0] > 0.0;
        // First segment whose end is at or beyond t, in the direction of integration.
        let idx = if forward {
            self.t_end.partition_point(|&e| e < t)
        } else {
            self.t_end.partition_point(|&e| e > t)
        }
        .min(self.len() - 1);
        let s = (t - self.t_start[idx]) / self.h[idx];
        let kind = self.kinds[idx];
        let start = self.offsets[idx];
        kind.eval(&self.r[start..start + kind.n_coeffs() * self.n], s, out);
        Some(())
    }

    /// Segment starts, ends, signed steps and flat coefficients, for serialisation (with
    /// [`DenseOutput::kinds`]).
    pub fn parts(&self) -> (&[f64], &[f64], &[f64], &[f64]) {
        (&self.t_start, &self.t_end, &self.h, &self.r)
    }

    /// The continuous extension of each segment.
    pub fn kinds(&self) -> &[DenseKind] {
        &self.kinds
    }

    /// Rebuilds an all-DOPRI5 interpolant from [`DenseOutput::parts`]; `None` if the lengths
    /// disagree.
    pub fn from_parts(
        n: usize,
        t_start: Vec<f64>,
        t_end: Vec<f64>,
        h: Vec<f64>,
        r: Vec<f64>,
    ) -> Option<Self> {
        let kinds = vec![DenseKind::Dopri5; h.len()];
        Self::from_parts_with_kinds(n, t_start, t_end, h, r, kinds)
    }

    /// Rebuilds an interpolant from [`DenseOutput::parts`] and [`DenseOutput::kinds`]; `None`
    /// if the lengths disagree.
    pub fn from_parts_with_kinds(
        n: usize,
        t_start: Vec<f64>,
        t_end: Vec<f64>,
        h: Vec<f64>,
        r: Vec<f64>,
        kinds: Vec<DenseKind>,
    ) -> Option<Self> {
        let m = h.len();
        if n == 0 || t_start.len() != m || t_end.len() != m || kinds.len() != m {
            return None;
        }
        let mut offsets = Vec::with_capacity(m);
        let mut total = 0usize;
        for kind in &kinds {
            offsets.push(total);
            total = total.checked_add(kind.n_coeffs().checked_mul(n)?)?;
        }
        if r.len() != total {
            return None;
        }
        Some(Self {
            n,
            t_start,
            t_end,
            h,
            r,
            kinds,
            offsets,
        })
    }
}

/// Evaluates one segment's polynomial (coefficients `r`, `N_COEFFS` blocks of `out.len()`) at the
/// step fraction `s`, in the nested form of `dopri5.f`'s `CONTD5`.
#[inline]
pub(crate) fn contd5(r: &[f64], s: f64, out: &mut [f64]) {
    let n = out.len();
    let s1 = 1.0 - s;
    for (i, o) in out.iter_mut().enumerate() {
        *o = r[i] + s * (r[n + i] + s1 * (r[2 * n + i] + s * (r[3 * n + i] + s1 * r[4 * n + i])));
    }
}

//! Hairer's stiffness test (HNW II, Sec. IV.2, "Automatic stiffness detection"; `dopri5.f` after
//! label 30, `dop853.f` after its label 64).
//!
//! On accepted steps the quantity `h_lambda = |h| |f(y_new) - f(y_stage)| / |y_new - y_stage|`
//! estimates `h` times the dominant eigenvalue of the Jacobian, since both points sit at `t + h`.
//! The boundary of DOPRI5's stability region on the negative axis is about 3.3; fifteen positive
//! tests in a row (6 negatives reset the run) mean the step is limited by stability, not accuracy.
//! For the paper's `tanh(v/eps)` friction this is exactly what happens in stick phases. DOP853's
//! stability region reaches to about 6.1 on the negative axis, its limit is that.

/// `h_lambda` above which a test counts as stiff (`dopri5.f`'s `3.25D0`).
pub const STABILITY_LIMIT: f64 = 3.25;
/// The same for DOP853 (`dop853.f`'s `6.1D0`).
pub const STABILITY_LIMIT_DOP853: f64 = 6.1;
/// Consecutive positive tests that declare the problem stiff (`IASTI.EQ.15`).
pub const STIFF_RUN: u32 = 15;
/// Consecutive negative tests that clear the suspicion (`NONSTI.EQ.6`).
pub const NONSTIFF_RUN: u32 = 6;

/// State of the stiffness test across accepted steps.
#[derive(Debug, Clone, Default)]
pub struct StiffnessDetector {
    interval: u64,
    limit: f64,
    positive: u32,
    negative: u32,
}

impl StiffnessDetector {
    /// Tests every `interval` accepted steps (and at every step while suspicious); `0` disables.
    pub fn new(interval: u64) -> Self {
        Self::with_limit(interval, STABILITY_LIMIT)
    }

    /// The same with the stability limit `limit` of another method.
    pub fn with_limit(interval: u64, limit: f64) -> Self {
        Self {
            interval,
            limit,
            positive: 0,
            negative: 0,
        }
    }

    /// The stability limit `|h lambda|` beyond which a step counts as stiff.
    pub fn limit(&self) -> f64 {
        self.limit
    }

    /// Whether the test should run after the `n_accepted`-th accepted step.
    pub fn due(&self, n_accepted: u64) -> bool {
        self.interval > 0 && (n_accepted % self.interval == 0 || self.positive > 0)
    }

    /// Runs the test; returns `true` when the problem has just been found stiff.
    ///
    /// `f_new = f(t+h, y_new)`, `f_stage = f(t+h, y_stage)`.
    pub fn test(
        &mut self,
        h: f64,
        y_new: &[f64],
        y_stage: &[f64],
        f_new: &[f64],
        f_stage: &[f64],
    ) -> bool {
        self.record(h_lambda(h, y_new, y_stage, f_new, f_stage))
    }

    /// Counts one test with the estimate `h_lambda` (from [`h_lambda`]); returns `true` when
    /// the problem has just been found stiff.
    pub fn record(&mut self, h_lambda: f64) -> bool {
        if h_lambda > self.limit {
            self.negative = 0;
            self.positive += 1;
            if self.positive == STIFF_RUN {
                // Start a fresh run so that a long stiff stretch is reported once per episode.
                self.positive = 0;
                return true;
            }
        } else {
            self.negative += 1;
            if self.negative == NONSTIFF_RUN {
                self.positive = 0;
            }
        }
        false
    }
}

/// Hairer's estimate `|h| |f_new - f_stage| / |y_new - y_stage|` of `|h lambda|` from two points
/// at the same time; 0 when the points coincide.
#[inline]
pub fn h_lambda(h: f64, y_new: &[f64], y_stage: &[f64], f_new: &[f64], f_stage: &[f64]) -> f64 {
    // Four partial sums each: the test runs after every accepted step (for the stiff spans), and
    // one running sum would be a chain of dependent additions; the order only rounds.
    let n = y_new.len();
    let (y_stage, f_new, f_stage) = (&y_stage[..n], &f_new[..n], &f_stage[..n]);
    let (num, den) = (
        squared_distance(f_new, f_stage),
        squared_distance(y_new, y_stage),
    );
    if den > 0.0 {
        h.abs() * (num / den).sqrt()
    } else {
        0.0
    }
}

/// `|a - b|^2` in four partial sums, partial sum `k` taking the components `i = k mod 4` in
/// increasing order (the lanes of one vector register), combined as `(s0 + s1) + (s2 + s3)`.
/// One function per distance: with both distances in one loop the compiler paired their
/// components in two-lane registers instead (180 instructions a call on the model's 16 states).
#[inline(always)]
fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len();
    let b = &b[..n];
    let full = n - n % 4;
    let mut sums = [0.0; 4];
    for (ca, cb) in a[..full].chunks_exact(4).zip(b[..full].chunks_exact(4)) {
        for k in 0..4 {
            let d = ca[k] - cb[k];
            sums[k] += d * d;
        }
    }
    for (k, i) in (full..n).enumerate() {
        let d = a[i] - b[i];
        sums[k] += d * d;
    }
    (sums[0] + sums[1]) + (sums[2] + sums[3])
}

/// Power iterations of [`tangent_h_lambda`].
const POWER_ITERATIONS: usize = 4;

/// The tangent form of Hairer's estimate: `|h| |J v| / |v|` with the exact Jacobian `jac`
/// (row-major `n x n`) after `POWER_ITERATIONS` power iterations from `v` (overwritten; `w` is
/// scratch of the same length). `v` should be a difference of two derivatives of the step (for
/// DOPRI5 `f(t + h, y_new) - f(t, y)`), rich in the stiff directions as Hairer's stage
/// difference is.
///
/// Hairer's quotient `|f(y_new) - f(y_stage)| / |y_new - y_stage|` is a secant slope (HNW II,
/// Sec. IV.2). Where the stiff term saturates between the two points, as `tanh(v / eps)` does once
/// the explicit method's chatter in a stick phase is wider than `eps`, the secant is far below the
/// tangent: on the paper's Fig. 11 case at `eps = 1e-8`, DOPRI5 runs at `h |lambda| = 18` by the
/// exact Jacobian while the secant estimate stays below 3.25, and at `eps = 1e-4`, `rtol = 1e-3`
/// half of its steps are beyond 3.25 while the secant test stays silent for 3.4 s. The tangent
/// sees the slope at the step's end. Returns `None` if `v` is zero or not finite.
pub fn tangent_h_lambda(h: f64, jac: &[f64], v: &mut [f64], w: &mut [f64]) -> Option<f64> {
    dominant_modulus(jac, v, w, POWER_ITERATIONS).map(|rho| h.abs() * rho)
}

/// `|J v| / |v|` after `iterations` power iterations with `jac` (row-major `n x n`) from `v`
/// (overwritten with the last iterate, `|J v_prev| / |v_prev|` long; `w` is scratch of the same
/// length): an estimate of the spectral radius of `J` from below, which converges as
/// `|lambda_2 / lambda_1|^k` where one eigenvalue dominates. `None` if `v` is zero or not finite.
pub fn dominant_modulus(
    jac: &[f64],
    v: &mut [f64],
    w: &mut [f64],
    iterations: usize,
) -> Option<f64> {
    let n = v.len();
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
    let mut rho = 0.0;
    for _ in 0..iterations {
        let nv = norm(v);
        if !(nv > 0.0 && nv.is_finite()) {
            return None;
        }
        for (wi, row) in w.iter_mut().zip(jac.chunks_exact(n)) {
            *wi = row.iter().zip(v.iter()).map(|(a, b)| a * b).sum::<f64>() / nv;
        }
        rho = norm(w);
        v.copy_from_slice(w);
    }
    rho.is_finite().then_some(rho)
}

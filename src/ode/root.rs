//! Scalar root finding on a bracket, used to locate events on the dense output.
//!
//! The Illinois variant of regula falsi (Dowell & Jarratt 1971, BIT 11, 168-174): superlinear
//! (order about 1.44), never leaves the bracket, and needs only function values, which on the
//! interpolant are cheap. It returns the final bracket so that callers can pick the side they
//! need (a restart after a switch must begin on the far side of the surface).

/// Iteration cap; each iteration at least halves the bracket's weight, so this is never reached
/// for a sensible tolerance, but it bounds the work on pathological input.
const MAX_ITER: usize = 200;

/// A bracket `[lo, hi]` with `f(lo)` and `f(hi)` of opposite signs (or `f(hi) == 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// Left end (the side where the function has its starting sign).
    pub lo: f64,
    /// Right end (the side where the sign has changed, or the function is zero).
    pub hi: f64,
    /// `f(lo)`.
    pub f_lo: f64,
    /// `f(hi)`.
    pub f_hi: f64,
}

impl Bracket {
    /// The best single estimate of the root: the end with the smaller `|f|`.
    pub fn root(&self) -> f64 {
        if self.f_hi.abs() <= self.f_lo.abs() {
            self.hi
        } else {
            self.lo
        }
    }
}

/// Shrinks `[lo, hi]` (with `lo < hi`, `f_lo != 0` and `f_hi` of the other sign or zero) until
/// its width is at most `xtol`, keeping the sign change inside.
pub fn illinois(
    mut f: impl FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    f_lo: f64,
    f_hi: f64,
    xtol: f64,
) -> Bracket {
    if f_hi == 0.0 {
        return Bracket {
            lo: hi,
            hi,
            f_lo: 0.0,
            f_hi: 0.0,
        };
    }
    let mut b = Bracket { lo, hi, f_lo, f_hi };
    // Secant weights: the true values, halved on an end retained twice in a row (Illinois).
    let (mut w_lo, mut w_hi) = (f_lo, f_hi);
    // Which end was retained in the previous iteration (-1 lo, +1 hi, 0 none).
    let mut side = 0i8;
    for _ in 0..MAX_ITER {
        if b.hi - b.lo <= xtol {
            break;
        }
        let mut x = (b.lo * w_hi - b.hi * w_lo) / (w_hi - w_lo);
        // Guard against rounding pushing the secant point onto or past an end.
        if !(x > b.lo && x < b.hi) {
            x = 0.5 * (b.lo + b.hi);
        }
        let fx = f(x);
        if fx == 0.0 {
            return Bracket {
                lo: x,
                hi: x,
                f_lo: 0.0,
                f_hi: 0.0,
            };
        }
        if (fx > 0.0) == (b.f_lo > 0.0) {
            b.lo = x;
            b.f_lo = fx;
            w_lo = fx;
            if side == -1 {
                w_hi *= 0.5;
            }
            side = -1;
        } else {
            b.hi = x;
            b.f_hi = fx;
            w_hi = fx;
            if side == 1 {
                w_lo *= 0.5;
            }
            side = 1;
        }
    }
    b
}

//! [`Real`], the scalar type the model's right-hand side is written for.
//!
//! Eq. (1)-(5) are evaluated once, generically, for any type implementing [`Real`]: `f64` for
//! integration and forward-mode dual numbers ([`crate::model::dual::Dual`]) for the exact
//! Jacobian (Griewank & Walther, *Evaluating Derivatives*, 2nd ed., SIAM 2008, Ch. 3). The generic
//! code is monomorphised, so the `f64` instance compiles to the same instructions as hand-written
//! `f64` code: every method of the `f64` implementation is the inherent `f64` method, and the
//! model writes each product with the state-dependent factor on the left (`x * k` instead of
//! `k * x`), which IEEE 754 guarantees to give the same bits because `+` and `*` are commutative
//! (not associative: the grouping of every sum and product is kept as in the `f64` formulas).
//!
//! Branches (the unit step `1(N)` of Eq. (2), the `kappa == 0` case of Eq. (5)) compare
//! [`Real::value`], so a dual number takes the branch its value takes and differentiates that
//! branch: at a kink the derivative returned is the one of the branch selected at the kink.

use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real scalar for the model equations: `f64`, or a number carrying derivatives with it.
///
/// Arithmetic between two `Real`s and with a plain `f64` (a parameter) on the right are both
/// required, so that parameters never have to be promoted to the generic type.
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// A constant (its derivatives are zero).
    fn constant(value: f64) -> Self;
    /// The value part (the number itself for `f64`); branches are decided on it.
    fn value(self) -> f64;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Sine and cosine together, `(sin, cos)`.
    fn sin_cos(self) -> (Self, Self);
    /// Hyperbolic tangent.
    fn tanh(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Integer power.
    fn powi(self, n: i32) -> Self;
    /// Real power `self^e` for a constant exponent.
    fn powf(self, e: f64) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn constant(value: f64) -> Self {
        value
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self
    }

    #[inline(always)]
    fn sin(self) -> Self {
        f64::sin(self)
    }

    #[inline(always)]
    fn cos(self) -> Self {
        f64::cos(self)
    }

    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        sin_cos_f64(self)
    }

    #[inline(always)]
    fn tanh(self) -> Self {
        f64::tanh(self)
    }

    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }

    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }

    #[inline(always)]
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }

    #[inline(always)]
    fn powf(self, e: f64) -> Self {
        f64::powf(self, e)
    }
}

/// `(sin x, cos x)` in one call of glibc's `sincos`, which shares the argument reduction.
///
/// `f64::sin_cos` is two calls that LLVM fuses into one `sincos` only when both land in the same
/// basic block after inlining, which changes with unrelated edits elsewhere in the crate: the
/// right-hand side then loses about 10% (two trigonometric pairs per evaluation). glibc's
/// `sincos` runs the algorithms of its `sin` and `cos`, so the values are those of the two
/// calls (`tests/model_system.rs` checks this through the switching functions).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[inline(always)]
fn sin_cos_f64(x: f64) -> (f64, f64) {
    extern "C" {
        fn sincos(x: f64, sin: *mut f64, cos: *mut f64);
    }
    let (mut s, mut c) = (0.0, 0.0);
    // SAFETY: glibc's sincos writes one f64 through each pointer, both valid and exclusive.
    unsafe { sincos(x, &mut s, &mut c) };
    (s, c)
}

/// `f64::sin_cos` where glibc's `sincos` is not known to be available.
#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
#[inline(always)]
fn sin_cos_f64(x: f64) -> (f64, f64) {
    x.sin_cos()
}

//! Events: scalar functions `g(t, y)` whose zeros are located on the dense output of each step.
//!
//! Each accepted step is cut into `event_scan` equal sub-intervals and `g` is sampled at their
//! ends, so that two crossings inside one step (which leave `g` with the same sign at both step
//! ends) are still seen; every sign change is then narrowed by [`illinois`] on the interpolant to
//! a bracket of relative width about 1e-12 in `t`. The same machinery serves user events and the
//! system's switching functions (HNW I, Sec. II.6; scipy `_ivp`'s `find_active_events` and
//! `solve_event_equation`, which also root-find on the interpolant).

use super::interpolant::Interpolant;
use super::root::{illinois, Bracket};
use super::system::System;

/// Which sign changes of `g` count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From negative to non-negative.
    Rising,
    /// From positive to non-positive.
    Falling,
    /// Either way.
    Either,
}

impl Direction {
    /// From scipy's convention: `+1`, `-1`, or `0` for both.
    pub fn from_sign(sign: i32) -> Self {
        match sign.signum() {
            1 => Self::Rising,
            -1 => Self::Falling,
            _ => Self::Either,
        }
    }

    /// The scipy-style sign of the direction (`+1`, `-1`, `0`).
    pub fn sign(self) -> i32 {
        match self {
            Self::Rising => 1,
            Self::Falling => -1,
            Self::Either => 0,
        }
    }

    /// Whether going from `a` to `b` is a crossing in this direction.
    #[inline]
    pub fn crosses(self, a: f64, b: f64) -> bool {
        let up = a < 0.0 && b >= 0.0;
        let down = a > 0.0 && b <= 0.0;
        match self {
            Self::Rising => up,
            Self::Falling => down,
            Self::Either => up || down,
        }
    }
}

/// The function of an event; `Send + Sync` so that a run can leave the Python interpreter lock.
pub type EventFn<'a> = dyn Fn(f64, &[f64]) -> f64 + Send + Sync + 'a;

/// A user event: the zeros of `g` in the given direction, optionally ending the run.
pub struct Event<'a> {
    /// The event function.
    pub g: Box<EventFn<'a>>,
    /// Which crossings count.
    pub direction: Direction,
    /// Whether the first crossing ends the integration.
    pub terminal: bool,
}

impl<'a> Event<'a> {
    /// An event on `g` crossing zero in `direction`.
    pub fn new(
        g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'a,
        direction: Direction,
        terminal: bool,
    ) -> Self {
        Self {
            g: Box::new(g),
            direction,
            terminal,
        }
    }
}

/// A family of surfaces scanned together: user events, or a system's switching functions.
pub trait Surfaces {
    /// Number of functions.
    fn len(&self) -> usize;
    /// Whether there are none.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// All values at `(t, y)` into `out`.
    fn eval_all(&self, t: f64, y: &[f64], out: &mut [f64]);
    /// The value of function `i`; `scratch` has length [`Surfaces::len`].
    fn eval_one(&self, i: usize, t: f64, y: &[f64], scratch: &mut [f64]) -> f64;
    /// The direction of function `i`.
    fn direction(&self, i: usize) -> Direction;
}

impl Surfaces for [Event<'_>] {
    fn len(&self) -> usize {
        <[Event]>::len(self)
    }
    fn eval_all(&self, t: f64, y: &[f64], out: &mut [f64]) {
        for (o, e) in out.iter_mut().zip(self) {
            *o = (e.g)(t, y);
        }
    }
    fn eval_one(&self, i: usize, t: f64, y: &[f64], _scratch: &mut [f64]) -> f64 {
        (self[i].g)(t, y)
    }
    fn direction(&self, i: usize) -> Direction {
        self[i].direction
    }
}

/// A system's switching functions seen as surfaces (both directions count).
pub struct Switches<'s, S: System + ?Sized>(pub &'s S);

impl<S: System + ?Sized> Surfaces for Switches<'_, S> {
    fn len(&self) -> usize {
        self.0.n_switches()
    }
    fn eval_all(&self, t: f64, y: &[f64], out: &mut [f64]) {
        self.0.switches(t, y, out)
    }
    fn eval_one(&self, i: usize, t: f64, y: &[f64], scratch: &mut [f64]) -> f64 {
        self.0.switches(t, y, scratch);
        scratch[i]
    }
    fn direction(&self, _i: usize) -> Direction {
        Direction::Either
    }
}

/// One located sign change inside a step, in step fractions `theta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Which function crossed.
    pub index: usize,
    /// Final bracket in `theta`; `hi` is on the far side of the surface.
    pub bracket: Bracket,
    /// `+1` rising, `-1` falling.
    pub sign: i32,
}

/// Reusable buffers of the scan, so that scanning allocates nothing after the first step.
#[derive(Debug, Clone)]
pub struct Scanner {
    y: Vec<f64>,
    y_root: Vec<f64>,
    /// Values at the start of the current sub-interval; after a scan, the values at its end.
    g_a: Vec<f64>,
    g_b: Vec<f64>,
    scratch: Vec<f64>,
    /// The crossings found by the last scan, sorted by position.
    pub crossings: Vec<Crossing>,
}

impl Scanner {
    /// Buffers for `m` functions of a state of dimension `n`.
    pub fn new(n: usize, m: usize) -> Self {
        Self {
            y: vec![0.0; n],
            y_root: vec![0.0; n],
            g_a: vec![0.0; m],
            g_b: vec![0.0; m],
            scratch: vec![0.0; m],
            crossings: Vec::with_capacity(4 * m.max(1)),
        }
    }

    /// The function values at the end of the last scanned interval.
    pub fn end_values(&self) -> &[f64] {
        &self.g_a
    }

    /// A scratch buffer of one value per function (overwritten by the next scan).
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.g_b
    }

    /// Finds every crossing of `surf` on `(0, theta_max]` of `seg`, given the values `g_start` at
    /// `theta = 0`. `y_max`, if given, is the exact state at `theta_max` (the step's `y_new`),
    /// used instead of the interpolant so that consecutive steps see identical boundary values.
    /// `theta_tol` is the bracket width to reach.
    #[allow(clippy::too_many_arguments)]
    pub fn scan<F: Surfaces + ?Sized, I: Interpolant + ?Sized>(
        &mut self,
        surf: &F,
        seg: &I,
        g_start: &[f64],
        theta_max: f64,
        y_max: Option<&[f64]>,
        n_scan: usize,
        theta_tol: f64,
    ) -> &[Crossing] {
        self.crossings.clear();
        let m = surf.len();
        if m == 0 {
            return &self.crossings;
        }
        self.g_a.copy_from_slice(g_start);
        let mut theta_a = 0.0;
        for j in 1..=n_scan {
            let theta_b = if j == n_scan {
                theta_max
            } else {
                theta_max * j as f64 / n_scan as f64
            };
            match (j == n_scan, y_max) {
                (true, Some(y)) => self.y.copy_from_slice(y),
                _ => seg.eval_theta(theta_b, &mut self.y),
            }
            surf.eval_all(seg.t0() + theta_b * seg.h(), &self.y, &mut self.g_b);
            for i in 0..m {
                let (a, b) = (self.g_a[i], self.g_b[i]);
                if !surf.direction(i).crosses(a, b) {
                    continue;
                }
                let (y_root, scratch) = (&mut self.y_root, &mut self.scratch);
                let g = |th: f64| {
                    seg.eval_theta(th, y_root);
                    surf.eval_one(i, seg.t0() + th * seg.h(), y_root, scratch)
                };
                let bracket = illinois(g, theta_a, theta_b, a, b, theta_tol);
                let sign = if b > a { 1 } else { -1 };
                self.crossings.push(Crossing {
                    index: i,
                    bracket,
                    sign,
                });
            }
            std::mem::swap(&mut self.g_a, &mut self.g_b);
            theta_a = theta_b;
        }
        // Crossings of different functions come out grouped by sub-interval; order them in time.
        self.crossings.sort_unstable_by(|p, q| {
            p.bracket
                .hi
                .total_cmp(&q.bracket.hi)
                .then(p.index.cmp(&q.index))
        });
        &self.crossings
    }
}

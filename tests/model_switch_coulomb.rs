//! The event-driven model against the analytic solution of the classic one-degree-of-freedom
//! dry-friction oscillator, to which the full model reduces exactly for suitable parameters.
//!
//! Reduction: with `k_ix = c_ix = 0` the blocks are connected only to each other (`P_ix = 0`),
//! so the pressing bodies obey a homogeneous linear equation, `B theta'' + (k_i + k_iy l_ix^2)
//! theta = 0` (with `c_i = c_iy = 0`); with `kp_i = cp_i = 0` and `kappa_i = 0` the bobs exert no
//! force on the blocks (`Q_i = 0`; they fall freely, harmlessly). Then `N_i = M g + k_iy l_ix
//! theta_i` and `M x1'' = k (x2 - x1) + Ffr1`, `M x2'' = -k (x2 - x1) + Ffr2`. The spring `k`
//! is invariant under a common translation, so in the belt frame `z_i = x_i - v_dr t` an
//! antisymmetric start `z2 = -z1` stays antisymmetric, and `z = z1` obeys the Coulomb
//! oscillator `z'' = -w^2 z - (mu N / M) sign(z')`, `w^2 = 2 k / M` (Den Hartog, *Mechanical
//! Vibrations*, 4th ed. 1956, Sec. 8.2; with `delta = 0`, `mu_k = mu_st`):
//!
//! * with constant `N = M g` and `d = mu g / w^2`, from rest at `z = -a` every half period
//!   `pi / w` ends at rest at `|z_n| = a - 2 n d` on alternating sides, and the block sticks at
//!   the first rest with `|z_n| < d` (the spring force within the static limit);
//! * a block sticking at `z0` while the pressing body swings, `theta = theta0 cos(W t)`, breaks
//!   away when the static limit `mu N(t)` drops to the spring force `2 k |z0|`.

mod switch_common;

use std::f64::consts::PI;

use stickslip::model::{BlockMode, Params, Transition, N_STATES};
use stickslip::ode::Output;
use stickslip::simulate::Friction;
use switch_common::{options, run_from, uniform};

use BlockMode::{SlipBackward, SlipForward, Stick};

const X1: usize = 0;
const THETA1: usize = 1;
const X2: usize = 4;
const THETA2: usize = 5;
const X1_DOT: usize = 8;
const X2_DOT: usize = 12;

/// The reduced model: blocks coupled by `k` only, inert pendulums, undamped pressing bodies,
/// `mu_k = mu_st = 0.4` (`delta = 0`), `w = 10 rad/s`.
fn coulomb(v_dr: f64) -> Params {
    let mut p = Params {
        k: 50.0,
        c: 0.0,
        k1x: 0.0,
        k2x: 0.0,
        c1x: 0.0,
        c2x: 0.0,
        c1y: 0.0,
        c2y: 0.0,
        c1: 0.0,
        c2: 0.0,
        kp1: 0.0,
        kp2: 0.0,
        cp1: 0.0,
        cp2: 0.0,
        kappa1: 0.0,
        kappa2: 0.0,
        delta1: 0.0,
        delta2: 0.0,
        v_dr,
        ..Params::default()
    };
    p.mu1_st = 0.4;
    p.mu2_st = 0.4;
    p
}

/// Start at the belt's speed with the blocks at `z1 = -a`, `z2 = a`, and the pressing bodies at
/// `theta0`.
fn antisymmetric_start(p: &Params, a: f64, theta0: f64) -> [f64; N_STATES] {
    let mut y = [0.0; N_STATES];
    y[X1] = -a;
    y[X2] = a;
    y[THETA1] = theta0;
    y[THETA2] = theta0;
    y[X1_DOT] = p.v_dr;
    y[X2_DOT] = p.v_dr;
    y
}

/// The analytic Coulomb oscillator from rest at `z = -a`: `z(t)` for block 1 in the belt frame,
/// the rest times and the number of half cycles before it sticks.
struct Coulomb {
    w: f64,
    d: f64,
    a: f64,
    halves: usize,
}

impl Coulomb {
    fn new(p: &Params, a: f64) -> Self {
        let w = (2.0 * p.k / p.M1).sqrt();
        let d = p.mu1_st * p.g / (w * w);
        let halves = (1..).find(|&n| a - 2.0 * n as f64 * d < d).unwrap();
        Self { w, d, a, halves }
    }

    /// Rest position after half cycle `n` (`n = 0` the start).
    fn rest(&self, n: usize) -> f64 {
        let sign = if n % 2 == 0 { -1.0 } else { 1.0 };
        sign * (self.a - 2.0 * n as f64 * self.d)
    }

    fn z(&self, t: f64) -> f64 {
        let half = PI / self.w;
        let n = ((t / half).floor() as usize).min(self.halves);
        if n == self.halves {
            return self.rest(n);
        }
        // Half cycle n + 1 oscillates about -+d (friction against the motion) from rest(n).
        let centre = if n % 2 == 0 { -self.d } else { self.d };
        centre + (self.rest(n) - centre) * (self.w * (t - n as f64 * half)).cos()
    }
}

fn check_coulomb(v_dr: f64) {
    let p = coulomb(v_dr);
    let a = 0.3;
    let exact = Coulomb::new(&p, a);
    assert_eq!(exact.halves, 4, "three reversals, then stick");
    let t_end = 2.0;
    let times = uniform(t_end, 201);
    let y0 = antisymmetric_start(&p, a, 0.0);
    let sol = run_from(
        &p,
        Friction::Switch,
        &y0,
        t_end,
        &options(1e-11, 1e-13),
        Output::Times(times.clone()),
    );

    // Trajectory: both blocks on the analytic solution, antisymmetric in the belt frame.
    for (i, &t) in times.iter().enumerate() {
        let y = sol.y_at(i);
        let z = exact.z(t);
        assert!((y[X1] - v_dr * t - z).abs() < 1e-8, "x1 at t = {t}");
        assert!((y[X2] - v_dr * t + z).abs() < 1e-8, "x2 at t = {t}");
    }

    // Transitions at the rests t_n = n pi / w: block 1 reverses (its v_rel passes zero outside
    // the static limit) three times, then sticks; block 2 mirrors it.
    let half = PI / exact.w;
    let tr = stickslip::model::transitions(&sol.modes);
    assert_eq!(tr.len(), 8, "{tr:?}");
    for n in 1..=4 {
        // Both blocks reverse at the same instant up to rounding, in either order.
        let mut pair = tr[2 * (n - 1)..2 * n].to_vec();
        pair.sort_by_key(|t| t.block);
        let to1 = match n {
            4 => Stick,
            _ if n % 2 == 1 => SlipForward,
            _ => SlipBackward,
        };
        let to2 = match to1 {
            SlipForward => SlipBackward,
            SlipBackward => SlipForward,
            m => m,
        };
        let (from1, from2) = match n % 2 {
            1 => (SlipBackward, SlipForward),
            _ => (SlipForward, SlipBackward),
        };
        let expect = [(1, from1, to1), (2, from2, to2)];
        for (got, (block, from, to)) in pair.iter().zip(expect) {
            let Transition { t, .. } = *got;
            assert!((t - n as f64 * half).abs() < 1e-9, "rest {n} at {t}");
            assert_eq!((got.block, got.from, got.to), (block, from, to), "rest {n}");
        }
    }
    // Stuck for good: at the belt's speed exactly, at the analytic rest position.
    let last = sol.y_last().unwrap();
    assert_eq!(last[X1_DOT], v_dr);
    assert_eq!(last[X2_DOT], v_dr);
    assert!((last[X1] - v_dr * t_end - exact.rest(4)).abs() < 1e-9);
}

#[test]
fn coulomb_oscillator_on_a_resting_belt() {
    check_coulomb(0.0);
}

#[test]
fn coulomb_oscillator_on_a_moving_belt() {
    check_coulomb(0.3);
}

#[test]
fn a_sticking_block_breaks_away_when_the_normal_force_dips() {
    let p = coulomb(0.2);
    // Sticking at z1 = -0.03 inside the static limit (d = 0.039), the pressing bodies swinging
    // with theta0 = 0.1: N(t) = M g + k_iy l_ix theta0 cos(W t), W^2 = (k_i + k_iy l_ix^2) / B.
    let (z0, theta0) = (0.03, 0.1);
    let y0 = antisymmetric_start(&p, z0, theta0);
    let big_w = ((p.k1 + p.k1y * p.l1x * p.l1x) / p.B1).sqrt();
    // mu (M g + k1y l1x theta0 cos(W t)) = 2 k z0 at the first dip below the spring force.
    let cos_star = (2.0 * p.k * z0 / p.mu1_st - p.M1 * p.g) / (p.k1y * p.l1x * theta0);
    assert!(cos_star.abs() < 1.0, "the dip must reach the spring force");
    let t_star = cos_star.acos() / big_w;
    let sol = run_from(
        &p,
        Friction::Switch,
        &y0,
        1.5 * t_star,
        &options(1e-11, 1e-13),
        Output::Steps,
    );
    let tr = stickslip::model::transitions(&sol.modes);
    assert_eq!(
        sol.modes[0].1,
        stickslip::model::Mode([Stick, Stick]).code()
    );
    assert!(tr.len() >= 2, "{tr:?}");
    // Block 1 is pulled forwards by the spring (F_req < 0): it slips ahead of the belt.
    assert_eq!(
        (tr[0].block, tr[0].from, tr[0].to),
        (1, Stick, SlipBackward)
    );
    assert_eq!((tr[1].block, tr[1].from, tr[1].to), (2, Stick, SlipForward));
    for got in &tr[..2] {
        assert!(
            (got.t - t_star).abs() < 1e-9,
            "break-away at {} vs {t_star}",
            got.t
        );
    }
    // Until then both blocks rode the belt exactly.
    for (i, &t) in sol.t.iter().enumerate().filter(|&(_, &t)| t < t_star) {
        let y = sol.y_at(i);
        assert_eq!((y[X1_DOT], y[X2_DOT]), (p.v_dr, p.v_dr), "t = {t}");
        assert!((y[X1] - (-z0 + p.v_dr * t)).abs() < 1e-12);
    }
}

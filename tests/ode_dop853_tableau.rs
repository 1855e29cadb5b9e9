//! DOP853's coefficients against the theory, independently of the stepper: Butcher's order
//! conditions on all 200 rooted trees with up to 8 nodes for the propagated solution, up to 5
//! for the order-5 estimator and up to 3 for the order-3 one, and the conditions of the
//! continuous extension up to order 7 at several points inside the step (HNW I, Sec. II.2, II.6,
//! II.10).

#[path = "common/butcher.rs"]
mod butcher;

use butcher::Forest;
use stickslip::ode::dop853::tableau::{DOP853, FSAL_STAGE, N_STAGES, N_STEP_STAGES};

/// Order conditions hold to rounding: the coefficients have 30 digits, the sums up to ~1e3 in
/// magnitude.
const TOL: f64 = 1e-12;

fn a_matrix(stages: usize) -> Vec<Vec<f64>> {
    (0..stages)
        .map(|i| DOP853.a[i][..stages].to_vec())
        .collect()
}

#[test]
fn the_tableau_is_structurally_consistent() {
    DOP853.validate(1e-13).expect("DOP853 tableau");
    let mut broken = DOP853.clone();
    broken.a[7][4] += 1e-9;
    let defect = broken.validate(1e-13).unwrap_err();
    assert!(defect.what.contains("row 7"), "{defect:?}");
}

#[test]
fn there_are_200_trees_up_to_order_8() {
    let f = Forest::up_to(8);
    let per_order: Vec<usize> = (1..=8)
        .map(|n| f.order.iter().filter(|&&o| o == n).count())
        .collect();
    assert_eq!(per_order, vec![1, 1, 2, 4, 9, 20, 48, 115]);
}

#[test]
fn the_solution_has_order_8_and_not_9() {
    let f = Forest::up_to(9);
    let g = f.stage_vectors(&a_matrix(N_STEP_STAGES));
    let (worst, t) = f.worst(&g, &DOP853.b, 1..=8, |t| 1.0 / f.gamma[t]);
    assert!(
        worst < TOL,
        "order condition of tree {t} (order {}) off by {worst:e}",
        f.order[t]
    );
    // Some order-9 condition fails: the order is exactly 8.
    let (worst9, _) = f.worst(&g, &DOP853.b, 9..=9, |t| 1.0 / f.gamma[t]);
    assert!(worst9 > 1e-6, "{worst9:e}");
}

#[test]
fn the_estimators_have_orders_5_and_3() {
    let f = Forest::up_to(6);
    let g = f.stage_vectors(&a_matrix(N_STEP_STAGES));
    // e5 = b - bhat5 with both of order 5: its elementary weights vanish up to order 5.
    let (w5, t5) = f.worst(&g, &DOP853.e5, 1..=5, |_| 0.0);
    assert!(w5 < TOL, "e5, tree {t5}: {w5:e}");
    let (w6, _) = f.worst(&g, &DOP853.e5, 6..=6, |_| 0.0);
    assert!(w6 > 1e-6, "e5 vanishes at order 6 too: {w6:e}");
    let (w3, t3) = f.worst(&g, &DOP853.bhat3, 1..=3, |t| 1.0 / f.gamma[t]);
    assert!(w3 < TOL, "bhat3, tree {t3}: {w3:e}");
    let (w4, _) = f.worst(&g, &DOP853.bhat3, 4..=4, |t| 1.0 / f.gamma[t]);
    assert!(w4 > 1e-6, "bhat3 has order 4: {w4:e}");
}

/// The weights `b_j(theta)` of the continuous extension over all 16 stages, from `CONTD8`'s form
/// `y0 + theta (r2 + s1 (r3 + theta (r4 + s1 (r5 + theta (r6 + s1 (r7 + theta r8))))))` with
/// `r2 = h sum b k`, `r3 = h k1 - r2`, `r4 = r2 - h k13 - r3`, `r5..r8 = h sum d k`.
fn dense_weights(theta: f64) -> Vec<f64> {
    let s1 = 1.0 - theta;
    let mut b = vec![0.0; N_STAGES];
    b[..N_STEP_STAGES].copy_from_slice(&DOP853.b);
    let unit = |j: usize| (0..N_STAGES).map(|i| f64::from(i == j)).collect::<Vec<_>>();
    let (e1, e13) = (unit(0), unit(FSAL_STAGE));
    let r2 = b.clone();
    let r3: Vec<f64> = (0..N_STAGES).map(|i| e1[i] - r2[i]).collect();
    let r4: Vec<f64> = (0..N_STAGES).map(|i| r2[i] - e13[i] - r3[i]).collect();
    let d = &DOP853.d;
    (0..N_STAGES)
        .map(|i| {
            let conpar = d[0][i] + theta * (d[1][i] + s1 * (d[2][i] + theta * d[3][i]));
            theta * (r2[i] + s1 * (r3[i] + theta * (r4[i] + s1 * conpar)))
        })
        .collect()
}

#[test]
fn the_dense_output_has_order_7_inside_the_step() {
    let f = Forest::up_to(8);
    let g = f.stage_vectors(&a_matrix(N_STAGES));
    for theta in [0.1, 0.25, 0.5, 0.7, 0.9] {
        let w = dense_weights(theta);
        let exact = |t: usize| theta.powi(f.order[t] as i32) / f.gamma[t];
        let (worst, t) = f.worst(&g, &w, 1..=7, exact);
        assert!(
            worst < TOL,
            "theta {theta}: tree {t} (order {}) off by {worst:e}",
            f.order[t]
        );
        let (w8, _) = f.worst(&g, &w, 8..=8, exact);
        assert!(w8 > 1e-9, "theta {theta}: order 8 inside the step? {w8:e}");
    }
    // At the step end it is the order-8 solution itself.
    let w1 = dense_weights(1.0);
    let mut b = vec![0.0; N_STAGES];
    b[..N_STEP_STAGES].copy_from_slice(&DOP853.b);
    let diff = w1
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-15, "{diff:e}");
}

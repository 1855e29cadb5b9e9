//! Rooted trees and Butcher's order conditions, to check Runge-Kutta coefficients independently
//! of the integrator (HNW I, Sec. II.2: a method has order `p` iff
//! `sum_i b_i Phi_i(t) = 1 / gamma(t)` for every rooted tree `t` with at most `p` nodes).
//!
//! Trees are generated as multisets of subtrees in canonical order, so each appears once; the
//! counts per order (1, 1, 2, 4, 9, 20, 48, 115, ...) are checked by the tests. Included with
//! `#[path = "common/butcher.rs"] mod butcher;`.

// Each test binary uses a different subset.
#![allow(dead_code)]

/// All rooted trees up to some order, each as the list of its root's subtrees (indices into the
/// list, non-increasing), with its order `|t|` and density `gamma(t)`.
pub struct Forest {
    pub children: Vec<Vec<usize>>,
    pub order: Vec<usize>,
    pub gamma: Vec<f64>,
}

impl Forest {
    /// Every rooted tree with at most `p` nodes.
    pub fn up_to(p: usize) -> Self {
        let mut f = Forest {
            children: Vec::new(),
            order: Vec::new(),
            gamma: Vec::new(),
        };
        for n in 1..=p {
            let known = f.children.len();
            let mut found = Vec::new();
            f.multisets(n - 1, known, &mut Vec::new(), &mut found);
            for kids in found {
                let gamma = n as f64 * kids.iter().map(|&k| f.gamma[k]).product::<f64>();
                f.children.push(kids);
                f.order.push(n);
                f.gamma.push(gamma);
            }
        }
        f
    }

    /// Multisets of trees `< below` (indices, non-increasing) whose orders sum to `remaining`.
    fn multisets(
        &self,
        remaining: usize,
        below: usize,
        cur: &mut Vec<usize>,
        out: &mut Vec<Vec<usize>>,
    ) {
        if remaining == 0 {
            out.push(cur.clone());
            return;
        }
        for k in (0..below).rev() {
            if self.order[k] <= remaining {
                cur.push(k);
                self.multisets(remaining - self.order[k], k + 1, cur, out);
                cur.pop();
            }
        }
    }

    /// Number of trees.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// The stage vectors `g(t)_i = prod_k (A g(t_k))_i` of every tree for the coupling matrix
    /// `a` (`g(single node) = 1`); `Phi(t) = b . g(t)`.
    pub fn stage_vectors(&self, a: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let s = a.len();
        let mut g: Vec<Vec<f64>> = Vec::with_capacity(self.len());
        for kids in &self.children {
            let mut v = vec![1.0; s];
            for &k in kids {
                for (i, vi) in v.iter_mut().enumerate() {
                    let ag: f64 = (0..s).map(|j| a[i][j] * g[k][j]).sum();
                    *vi *= ag;
                }
            }
            g.push(v);
        }
        g
    }

    /// The largest `|sum_i w_i g(t)_i - target(t)|` over trees of order `orders`, and the tree
    /// index where it occurs.
    pub fn worst(
        &self,
        g: &[Vec<f64>],
        w: &[f64],
        orders: std::ops::RangeInclusive<usize>,
        target: impl Fn(usize) -> f64,
    ) -> (f64, usize) {
        let mut worst = (0.0, 0);
        for (t, gt) in g.iter().enumerate() {
            if !orders.contains(&self.order[t]) {
                continue;
            }
            let phi: f64 = w.iter().zip(gt).map(|(wi, gi)| wi * gi).sum();
            let r = (phi - target(t)).abs();
            if r > worst.0 {
                worst = (r, t);
            }
        }
        worst
    }
}

//! The linear algebra of a Rosenbrock step: the LU decomposition with partial pivoting of
//! `W = I/(h gamma) - J` and the solves with it (`rodas.f`'s `DECOMR` and `SLVROD`, which call
//! LINPACK's `DEC` and `SOL`).
//!
//! `rodas.f` factors `W` once per attempted step and solves six systems with it. Two things make
//! that cheap here:
//!
//! * **Second-order structure** (`rodas.f`'s `M1 = M2` option, `IWORK(9)`, `IWORK(10)`): when
//!   the first half of the equations is `y_i' = y_{i+m}` (`m = n/2`; the paper's model: the
//!   positions' derivatives are the velocities), `J = [[0, I], [J21, J22]]` and `W` is solved by
//!   block elimination with the `m x m` matrix `E = fac I - J22 - J21 / fac`:
//!   `E x2 = b2 + J21 b1 / fac`, then `x1 = (b1 + x2) / fac` (`DECOMR`/`SLVROD` with
//!   `IJOB = 5`). An 8 x 8 factorisation instead of a 16 x 16 one is about 8 times fewer flops,
//!   a solve about 3 times fewer. The structure is read off the Jacobian (exact zeros and ones),
//!   so no system has to declare it; any other Jacobian takes the full path.
//! * **No overhead**: the factors live in one reused buffer (no allocation, no copy of a
//!   factorisation object per attempt), and for the model's dimension the compiler sees the size
//!   as a constant (`FIXED`, `FIXED / 2`), so the short loops are unrolled.
//!
//! The elimination itself is nalgebra's `LU` (which this file replaced) operation for operation,
//! so the full path is bitwise the same as before: right-looking Gaussian elimination by columns
//! (Golub & Van Loan, *Matrix Computations*, 4th ed., Alg. 3.4.1), pivot the first entry of
//! largest magnitude in the column, multipliers `a_ri * (1 / pivot)`, updates `a_rk - a_ik l_r`;
//! forward substitution by columns with the unit lower factor, back substitution by columns.

/// The dimension specialised at compile time: the paper's 16 states.
const FIXED: usize = 16;

/// An LU factorisation of `W = fac I - J`, reused for every solve of a step.
#[derive(Debug, Clone)]
pub struct WMatrix {
    n: usize,
    /// `L` (unit diagonal, not stored) and `U` of `W` (full path, `k = n`) or of `E` (second-order
    /// path, `k = n / 2`), column-major `k x k`: entry `(r, c)` at `c * k + r`.
    lu: Vec<f64>,
    /// Row interchanges: at elimination step `i`, row `i` was swapped with row `perm[i] >= i`.
    perm: Vec<usize>,
    /// Second-order path: `J21` (row-major `n/2 x n/2`) for the solves.
    j21: Vec<f64>,
    /// `fac` of the last factorisation.
    fac: f64,
    /// How the last [`WMatrix::factor`] went.
    state: Factored,
}

/// Which factorisation [`WMatrix`] holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Factored {
    /// None (not yet, or the matrix was singular).
    No,
    /// `W` itself.
    Full,
    /// `E` of the second-order structure.
    SecondOrder,
}

impl WMatrix {
    /// An unfactored matrix for dimension `n`.
    pub fn new(n: usize) -> Self {
        Self {
            n,
            lu: vec![0.0; n * n],
            perm: vec![0; n],
            j21: vec![0.0; (n / 2) * (n / 2)],
            fac: 0.0,
            state: Factored::No,
        }
    }

    /// Factors `fac I - J` for the row-major Jacobian `jac` (`n * n`); returns `false` if the
    /// matrix is singular (or not finite), in which case the step must be retried smaller.
    pub fn factor(&mut self, jac: &[f64], fac: f64) -> bool {
        self.state = Factored::No;
        // A zero `fac` (an infinite step) would divide by zero in the second-order path.
        if !fac.is_finite() || fac == 0.0 {
            return false;
        }
        let n = self.n;
        self.fac = fac;
        // The structure test compares with exact zeros and ones, so those rows are finite; the
        // second-order path checks the rest through `E`, which is not finite if they are not.
        let ok = if second_order(jac, n) {
            self.state = Factored::SecondOrder;
            let m = n / 2;
            if n == FIXED {
                factor_reduced(
                    &mut self.lu,
                    &mut self.perm,
                    &mut self.j21,
                    jac,
                    fac,
                    FIXED / 2,
                )
            } else {
                factor_reduced_dyn(&mut self.lu, &mut self.perm, &mut self.j21, jac, fac, m)
            }
        } else if jac.iter().any(|v| !v.is_finite()) {
            false
        } else {
            self.state = Factored::Full;
            if n == FIXED {
                factor_in_place(&mut self.lu, &mut self.perm, jac, fac, FIXED)
            } else {
                factor_dyn(&mut self.lu, &mut self.perm, jac, fac, n)
            }
        };
        if !ok {
            self.state = Factored::No;
        }
        ok
    }

    /// Overwrites `b` with the solution `x` of `W x = b`.
    ///
    /// # Panics
    ///
    /// If called before a successful [`WMatrix::factor`].
    pub fn solve(&self, b: &mut [f64]) {
        match (self.state, self.n == FIXED) {
            (Factored::No, _) => panic!("WMatrix::solve before a successful factor"),
            (Factored::Full, true) => solve_in_place(&self.lu, &self.perm, b, FIXED),
            (Factored::Full, false) => solve_dyn(&self.lu, &self.perm, b, self.n),
            (Factored::SecondOrder, true) => {
                solve_reduced(&self.lu, &self.perm, &self.j21, self.fac, b, FIXED / 2)
            }
            (Factored::SecondOrder, false) => {
                solve_reduced_dyn(&self.lu, &self.perm, &self.j21, self.fac, b, self.n / 2)
            }
        }
    }
}

/// Whether the row-major `n x n` Jacobian has the second-order structure `[[0, I], [J21, J22]]`
/// (exactly: a system whose first half of the equations is `y_i' = y_{i+n/2}`).
fn second_order(jac: &[f64], n: usize) -> bool {
    let m = n / 2;
    if n == 0 || n % 2 != 0 {
        return false;
    }
    jac[..m * n].chunks_exact(n).enumerate().all(|(i, row)| {
        row.iter()
            .enumerate()
            .all(|(j, &v)| v == if j == m + i { 1.0 } else { 0.0 })
    })
}

/// [`factor_reduced`] for a dimension known only at run time.
#[inline(never)]
fn factor_reduced_dyn(
    lu: &mut [f64],
    perm: &mut [usize],
    j21: &mut [f64],
    jac: &[f64],
    fac: f64,
    m: usize,
) -> bool {
    factor_reduced(lu, perm, j21, jac, fac, m)
}

/// [`solve_reduced`] for a dimension known only at run time.
#[inline(never)]
fn solve_reduced_dyn(lu: &[f64], perm: &[usize], j21: &[f64], fac: f64, b: &mut [f64], m: usize) {
    solve_reduced(lu, perm, j21, fac, b, m)
}

/// The second-order path of `DECOMR` (`IJOB = 5`, `M1 = M2 = m`): keeps `J21` and factors
/// `E = fac I - J22 - J21 / fac` (`m x m`) in place. `jac` is the row-major `2m x 2m` Jacobian.
#[inline(always)]
fn factor_reduced(
    lu: &mut [f64],
    perm: &mut [usize],
    j21: &mut [f64],
    jac: &[f64],
    fac: f64,
    m: usize,
) -> bool {
    let n = 2 * m;
    let jac = &jac[..n * n];
    let e = &mut lu[..m * m];
    let j21 = &mut j21[..m * m];
    for r in 0..m {
        let row = &jac[(m + r) * n..(m + r + 1) * n];
        j21[r * m..(r + 1) * m].copy_from_slice(&row[..m]);
        for c in 0..m {
            let diag = if r == c { fac } else { 0.0 };
            e[c * m + r] = (diag - row[m + c]) - row[c] / fac;
        }
    }
    // Any non-finite entry of `J21` or `J22` makes its entry of `E` non-finite.
    if e.iter().any(|v| !v.is_finite()) {
        return false;
    }
    eliminate(e, &mut perm[..m], m)
}

/// The second-order path of `SLVROD`: `x2 = E^-1 (b2 + J21 b1 / fac)`, `x1 = (b1 + x2) / fac`.
#[inline(always)]
fn solve_reduced(lu: &[f64], perm: &[usize], j21: &[f64], fac: f64, b: &mut [f64], m: usize) {
    let (b1, b2) = b[..2 * m].split_at_mut(m);
    let j21 = &j21[..m * m];
    let mut s = [0.0; FIXED / 2];
    if m <= FIXED / 2 {
        for (sj, bj) in s.iter_mut().zip(b1.iter()) {
            *sj = bj / fac;
        }
        for (bi, row) in b2.iter_mut().zip(j21.chunks_exact(m)) {
            let mut acc = *bi;
            for (a, sj) in row.iter().zip(&s[..m]) {
                acc += a * sj;
            }
            *bi = acc;
        }
    } else {
        // A large system: the quotients are formed on the fly (no scratch buffer to allocate).
        for (bi, row) in b2.iter_mut().zip(j21.chunks_exact(m)) {
            let mut acc = *bi;
            for (a, bj) in row.iter().zip(b1.iter()) {
                acc += a * (bj / fac);
            }
            *bi = acc;
        }
    }
    substitute(lu, perm, b2, m);
    for (x1, x2) in b1.iter_mut().zip(b2.iter()) {
        *x1 = (*x1 + x2) / fac;
    }
}

/// [`factor_in_place`] for a dimension known only at run time (kept out of line, so that the
/// inlined constant-size copy stays the only one in the hot path).
#[inline(never)]
fn factor_dyn(lu: &mut [f64], perm: &mut [usize], jac: &[f64], fac: f64, n: usize) -> bool {
    factor_in_place(lu, perm, jac, fac, n)
}

/// [`solve_in_place`] for a dimension known only at run time.
#[inline(never)]
fn solve_dyn(lu: &[f64], perm: &[usize], b: &mut [f64], n: usize) {
    solve_in_place(lu, perm, b, n)
}

/// Writes `fac I - J` (from the row-major `jac`) into `lu` column-major and factors it in place
/// with partial pivoting; returns `false` at a zero pivot (a singular matrix).
#[inline(always)]
fn factor_in_place(lu: &mut [f64], perm: &mut [usize], jac: &[f64], fac: f64, n: usize) -> bool {
    let lu = &mut lu[..n * n];
    let perm = &mut perm[..n];
    let jac = &jac[..n * n];
    for c in 0..n {
        let col = &mut lu[c * n..(c + 1) * n];
        // `0 - J` rather than `-J`, as nalgebra built it: the same signed zeros.
        for (r, v) in col.iter_mut().enumerate() {
            let diag = if r == c { fac } else { 0.0 };
            *v = diag - jac[r * n + c];
        }
    }
    eliminate(lu, perm, n)
}

/// Gaussian elimination with partial pivoting of the column-major `n x n` matrix `lu`, in place;
/// returns `false` at a zero pivot (a singular matrix).
#[inline(always)]
fn eliminate(lu: &mut [f64], perm: &mut [usize], n: usize) -> bool {
    let lu = &mut lu[..n * n];
    let perm = &mut perm[..n];
    for i in 0..n {
        // The first entry of largest magnitude on or below the diagonal.
        let mut piv = i;
        let mut best = lu[i * n + i].abs();
        for r in i + 1..n {
            let a = lu[i * n + r].abs();
            if a > best {
                best = a;
                piv = r;
            }
        }
        perm[i] = piv;
        let diag = lu[i * n + piv];
        if diag == 0.0 {
            // LINPACK's DEC reports the column (IER = k); RODAS only needs to know.
            return false;
        }
        if piv != i {
            for c in 0..n {
                lu.swap(c * n + i, c * n + piv);
            }
        }
        let (left, right) = lu.split_at_mut((i + 1) * n);
        let l = &mut left[i * n..];
        let inv = 1.0 / diag;
        for v in &mut l[i + 1..] {
            *v *= inv;
        }
        for col in right.chunks_exact_mut(n) {
            let u = col[i];
            for (a, lr) in col[i + 1..].iter_mut().zip(&l[i + 1..]) {
                *a -= u * lr;
            }
        }
    }
    true
}

/// Solves `L U x = P b` in place with the factors of [`factor_in_place`].
#[inline(always)]
fn solve_in_place(lu: &[f64], perm: &[usize], b: &mut [f64], n: usize) {
    substitute(lu, perm, b, n)
}

/// Forward and back substitution with the factors of [`eliminate`], in place.
#[inline(always)]
fn substitute(lu: &[f64], perm: &[usize], b: &mut [f64], n: usize) {
    let lu = &lu[..n * n];
    let b = &mut b[..n];
    for (i, &p) in perm[..n].iter().enumerate() {
        b.swap(i, p);
    }
    // Forward substitution with the unit lower factor, a column at a time.
    for i in 0..n {
        let (head, tail) = b.split_at_mut(i + 1);
        let c = head[i];
        for (x, l) in tail.iter_mut().zip(&lu[i * n + i + 1..(i + 1) * n]) {
            *x -= c * l;
        }
    }
    // Back substitution with the upper factor, a column at a time from the last.
    for i in (0..n).rev() {
        let (head, tail) = b.split_at_mut(i);
        let c = tail[0] / lu[i * n + i];
        tail[0] = c;
        for (x, u) in head.iter_mut().zip(&lu[i * n..i * n + i]) {
            *x -= c * u;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector, LU};

    /// A deterministic pseudo-random matrix with entries of mixed magnitudes, so that pivoting
    /// matters.
    fn matrix(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n * n)
            .map(|_| {
                s = s
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                let u = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                u * 10f64.powi(((s >> 3) % 7) as i32 - 3)
            })
            .collect()
    }

    #[test]
    fn bitwise_equal_to_nalgebra_lu() {
        for n in [1, 2, 3, 7, 16, 17] {
            for seed in 0..20 {
                let jac = matrix(n, seed);
                let fac = 0.3 + seed as f64;
                let mut w = WMatrix::new(n);
                assert!(w.factor(&jac, fac));
                let a = DMatrix::from_fn(n, n, |i, j| {
                    (if i == j { fac } else { 0.0 }) - jac[i * n + j]
                });
                let lu = LU::new(a);
                let b: Vec<f64> = matrix(n, seed + 100)[..n].to_vec();
                let mut x = b.clone();
                w.solve(&mut x);
                let mut y = DVector::from_vec(b);
                assert!(lu.solve_mut(&mut y));
                assert_eq!(x, y.as_slice(), "n = {n}, seed = {seed}");
            }
        }
    }

    #[test]
    fn second_order_structure_solves_w_to_rounding() {
        for n in [2, 6, 16] {
            let m = n / 2;
            for seed in 0..20 {
                let mut jac = matrix(n, seed);
                for i in 0..m {
                    for j in 0..n {
                        jac[i * n + j] = if j == m + i { 1.0 } else { 0.0 };
                    }
                }
                assert!(second_order(&jac, n));
                let fac = 0.3 + 7.0 * seed as f64;
                let mut w = WMatrix::new(n);
                assert!(w.factor(&jac, fac));
                assert_eq!(w.state, Factored::SecondOrder);
                let b: Vec<f64> = matrix(n, seed + 100)[..n].to_vec();
                let mut x = b.clone();
                w.solve(&mut x);
                // Residual of W x = b, relative to |W| |x| + |b| (backward error).
                for i in 0..n {
                    let (mut r, mut scale) = (b[i], b[i].abs());
                    for j in 0..n {
                        let wij = (if i == j { fac } else { 0.0 }) - jac[i * n + j];
                        r -= wij * x[j];
                        scale += (wij * x[j]).abs();
                    }
                    assert!(
                        r.abs() <= 1e-13 * scale,
                        "n = {n}, seed = {seed}, row {i}: {r:e}"
                    );
                }
            }
        }
        // One entry off the structure takes the full path.
        let mut jac = vec![0.0; 4];
        jac[1] = 1.0;
        assert!(second_order(&jac, 2));
        jac[0] = 1e-300;
        assert!(!second_order(&jac, 2));
    }

    #[test]
    fn singular_and_non_finite_matrices_are_refused() {
        let mut w = WMatrix::new(3);
        // fac I - J = [[1, 2, 0], [2, 4, 0], [0, 0, 1]].
        assert!(!w.factor(&[0.0, -2.0, 0.0, -2.0, -3.0, 0.0, 0.0, 0.0, 0.0], 1.0));
        // The second-order path: W = [[1, -1], [-1, 1]] is singular too.
        let mut w = WMatrix::new(2);
        assert!(!w.factor(&[0.0, 1.0, 1.0, 0.0], 1.0));
        assert!(!w.factor(&[0.0, 1.0, f64::INFINITY, 0.0], 1.0));
        assert!(!w.factor(&[0.0, 1.0, 0.0, f64::NAN], 1.0));
        // fac I - J = [[1, 2], [2, 4]].
        assert!(!w.factor(&[0.0, -2.0, -2.0, -3.0], 1.0));
        assert!(!w.factor(&[f64::NAN, 0.0, 0.0, 0.0], 1.0));
        assert!(!w.factor(&[0.0; 4], f64::INFINITY));
        assert!(w.factor(&[0.0; 4], 2.0));
        let mut b = [1.0, 3.0];
        w.solve(&mut b);
        assert_eq!(b, [0.5, 1.5]);
    }
}

//! QR re-orthonormalisation of tangent vectors by modified Gram-Schmidt, applied twice.
//!
//! Benettin's method (Benettin, Galgani, Giorgilli & Strelcyn, Meccanica 15, 1980; Shimada &
//! Nagashima, Prog. Theor. Phys. 61, 1979) replaces the evolved tangent vectors `V = Q R` by `Q`
//! at intervals and accumulates `ln R_jj`, the growth of the `j`-dimensional volumes. Classical
//! Gram-Schmidt loses orthogonality when the vectors are nearly parallel, which is the normal
//! state of evolved tangent vectors; one extra pass of modified Gram-Schmidt restores it to
//! working precision ("twice is enough", Giraud, Langou, Rozloznik & van den Eshof, Numer. Math.
//! 101, 2005), at the cost of `2 n k^2` flops and no allocation.

/// Orthonormalises the `k` vectors stored consecutively in `v` (each of length `n`, so
/// `v.len() == n * k`) in place, and writes `R_jj > 0` (the norm of vector `j` after removing
/// its components along vectors `0..j`) into `r_diag` (length `k`).
///
/// A vector that has become numerically dependent on the previous ones (`R_jj` zero) is left at
/// zero, and `r_diag[j] = 0` reports it; the caller decides what that means.
///
/// # Panics
///
/// If `v.len() != n * r_diag.len()`.
// Column j is orthogonalised against the columns before it, so an index loop over j reads best.
#[allow(clippy::needless_range_loop)]
pub fn orthonormalize(v: &mut [f64], n: usize, r_diag: &mut [f64]) {
    let k = r_diag.len();
    assert_eq!(
        v.len(),
        n * k,
        "orthonormalize: v must hold k vectors of length n"
    );
    for j in 0..k {
        let (done, rest) = v.split_at_mut(j * n);
        let vj = &mut rest[..n];
        let before = norm(vj);
        for _pass in 0..2 {
            for qi in done.chunks_exact(n) {
                let proj = dot(qi, vj);
                for (a, b) in vj.iter_mut().zip(qi) {
                    *a -= proj * b;
                }
            }
        }
        let r = norm(vj);
        // A residual at rounding level of the original length carries no direction any more.
        if r <= before * 1e-300 || r == 0.0 || !r.is_finite() {
            vj.fill(0.0);
            r_diag[j] = 0.0;
            continue;
        }
        for a in vj.iter_mut() {
            *a /= r;
        }
        r_diag[j] = r;
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    // Scaled so that vectors grown by large Lyapunov factors do not overflow the squares.
    let scale = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return scale;
    }
    scale * a.iter().map(|x| (x / scale).powi(2)).sum::<f64>().sqrt()
}

/// Replaces vector `j` of the `v.len() / n` vectors in `v` by the unit vector orthogonal to all
/// the others closest to `fresh` (which is overwritten), twice-orthogonalised as in
/// [`orthonormalize`]. Used when vector `j` collapsed: a singular flow (a constraint that
/// annihilates perturbations) leaves no direction to keep.
///
/// # Panics
///
/// If the lengths disagree.
pub fn reseed(v: &mut [f64], n: usize, j: usize, fresh: &mut [f64]) {
    assert_eq!(fresh.len(), n, "reseed: fresh must have length n");
    for _pass in 0..2 {
        for (i, qi) in v.chunks_exact(n).enumerate() {
            if i == j {
                continue;
            }
            let proj = dot(qi, fresh);
            for (a, b) in fresh.iter_mut().zip(qi) {
                *a -= proj * b;
            }
        }
    }
    let r = norm(fresh);
    let vj = &mut v[j * n..(j + 1) * n];
    for (a, b) in vj.iter_mut().zip(fresh.iter()) {
        *a = if r > 0.0 { b / r } else { 0.0 };
    }
}

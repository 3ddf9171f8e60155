//! Dense LU factorisation with partial pivoting, in place in a reusable buffer,
//! and the row-times-block product its triangular solves and the solver's
//! right-hand sides share.

/// An n × n matrix (row-major) and, after [`Lu::factor`], its LU factors.
#[derive(Clone, Debug, Default)]
pub(crate) struct Lu {
    n: usize,
    pub(crate) a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    /// Resizes to n × n (reusing the allocation) and zeroes the matrix.
    #[cfg(test)]
    pub(crate) fn reset(&mut self, n: usize) {
        self.matrix_mut(n).fill(0.0);
    }

    /// Resizes to n × n (reusing the allocation) and returns the matrix,
    /// row-major, for the caller to fill: every entry, as after a resize to the
    /// same size it holds the last matrix or factors.
    pub(crate) fn matrix_mut(&mut self, n: usize) -> &mut [f64] {
        self.n = n;
        self.a.resize(n * n, 0.0);
        self.piv.resize(n, 0);
        &mut self.a
    }

    #[cfg(test)]
    pub(crate) fn set(&mut self, i: usize, j: usize, v: f64) {
        self.a[i * self.n + j] = v;
    }

    /// Factorises in place; returns the offending column if a pivot vanishes.
    ///
    /// Right-looking elimination, two columns a pass: row i loses
    /// f_ik·(row k) and then f_i,k+1·(row k + 1) entry by entry, k = 0, 2, …,
    /// with each entry loaded and stored once for both and the rows borrowed
    /// apart, so that the update vectorises. Every entry gets the operations
    /// of the textbook triple loop ([`Lu::factor_reference`]) in the same
    /// order, so the same bits (checked in the tests): column k + 1 is brought
    /// up to date by step k first, so that its pivot is chosen on the same
    /// values, and swapping two rows before step k's update of their remaining
    /// columns changes nothing, as that update reads only the row itself, its
    /// multiplier (swapped with it) and row k.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.n;
        let a = &mut self.a[..n * n];
        let scale = max_abs(a);
        let mut k = 0;
        while k < n {
            pivot(a, n, k, scale, &mut self.piv)?;
            let k1 = k + 1;
            if k1 == n {
                break;
            }
            // Step k's multipliers, and its update of column k + 1 only.
            let (d, a_kk1) = (a[k * n + k], a[k * n + k1]);
            for row in a[k1 * n..].chunks_exact_mut(n) {
                let f = row[k] / d;
                row[k] = f;
                if f != 0.0 {
                    row[k1] -= f * a_kk1;
                }
            }
            pivot(a, n, k1, scale, &mut self.piv)?;
            let (top, lower) = a.split_at_mut((k1 + 1) * n);
            let (row_k, row_k1) = top[k * n..].split_at_mut(n);
            // The new pivot row: the rest of step k's update.
            let f = row_k1[k];
            if f != 0.0 {
                for (x, y) in row_k1[k1 + 1..].iter_mut().zip(&row_k[k1 + 1..]) {
                    *x -= f * y;
                }
            }
            let d1 = row_k1[k1];
            let (p0, p1) = (&row_k[k1 + 1..], &row_k1[k1 + 1..]);
            for row in lower.chunks_exact_mut(n) {
                let f = row[k];
                let g = row[k1] / d1;
                row[k1] = g;
                let rest = &mut row[k1 + 1..];
                if f != 0.0 && g != 0.0 {
                    two_steps(rest, p0, p1, f, g);
                } else {
                    one_or_no_step(rest, p0, p1, f, g);
                }
            }
            k += 2;
        }
        Ok(())
    }

    /// The textbook elimination [`Lu::factor`] is checked against, bit for bit.
    #[cfg(test)]
    fn factor_reference(&mut self) -> Result<(), usize> {
        let n = self.n;
        let scale = self.a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for k in 0..n {
            let (mut p, mut best) = (k, self.a[k * n + k].abs());
            for i in k + 1..n {
                let v = self.a[i * n + k].abs();
                if v > best {
                    (p, best) = (i, v);
                }
            }
            if best.is_nan() || best <= 1e-14 * scale {
                return Err(k);
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    self.a.swap(k * n + j, p * n + j);
                }
            }
            let d = self.a[k * n + k];
            for i in k + 1..n {
                let f = self.a[i * n + k] / d;
                self.a[i * n + k] = f;
                if f != 0.0 {
                    for j in k + 1..n {
                        self.a[i * n + j] -= f * self.a[k * n + j];
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves A x = b in place (after `factor`): the reference
    /// [`Lu::solve_block`] is checked against.
    #[cfg(test)]
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 0..n {
            let s: f64 = (0..i).map(|j| self.a[i * n + j] * b[j]).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| self.a[i * n + j] * b[j]).sum();
            b[i] = (b[i] - s) / self.a[i * n + i];
        }
    }
}

/// x_j = (x_j − f·y_j) − g·z_j over the row, four entries a chunk, each
/// chunk's entries read before any is written, so that the chunks are
/// packed operations with no run-time test that the rows do not overlap
/// (they are disjoint borrows, which the loop vectoriser does not see); the
/// tail of up to three entries one by one.
#[inline(always)]
fn two_steps(x: &mut [f64], y: &[f64], z: &[f64], f: f64, g: f64) {
    let (y, z) = (&y[..x.len()], &z[..x.len()]);
    let mut xs = x.chunks_exact_mut(4);
    let (mut ys, mut zs) = (y.chunks_exact(4), z.chunks_exact(4));
    for ((x, y), z) in (&mut xs).zip(&mut ys).zip(&mut zs) {
        let v: [f64; 4] = std::array::from_fn(|l| (x[l] - f * y[l]) - g * z[l]);
        x.copy_from_slice(&v);
    }
    let tail = xs.into_remainder().iter_mut().zip(ys.remainder());
    for ((x, y), z) in tail.zip(zs.remainder()) {
        *x = (*x - f * y) - g * z;
    }
}

/// The update of a row whose multiplier of step k or k + 1 is zero (the
/// textbook loop skips that step's update of the row): rare on a body's
/// dense doublet matrix, kept out of the common path.
#[cold]
#[inline(never)]
fn one_or_no_step(x: &mut [f64], y: &[f64], z: &[f64], f: f64, g: f64) {
    if f != 0.0 {
        for (x, y) in x.iter_mut().zip(y) {
            *x -= f * y;
        }
    } else if g != 0.0 {
        for (x, z) in x.iter_mut().zip(z) {
            *x -= g * z;
        }
    }
}

/// Step k's pivot: the row at or below k with the largest |a_ik| (the first
/// of equals), checked against `scale`, recorded and swapped into row k.
fn pivot(a: &mut [f64], n: usize, k: usize, scale: f64, piv: &mut [usize]) -> Result<(), usize> {
    let (mut p, mut best) = (k, a[k * n + k].abs());
    for i in k + 1..n {
        let v = a[i * n + k].abs();
        if v > best {
            (p, best) = (i, v);
        }
    }
    if best.is_nan() || best <= 1e-14 * scale {
        return Err(k);
    }
    piv[k] = p;
    if p != k {
        let (top, bottom) = a.split_at_mut(p * n);
        top[k * n..(k + 1) * n].swap_with_slice(&mut bottom[..n]);
    }
    Ok(())
}

/// The largest |a_k| (NaN entries ignored, as by `f64::max`, which for the
/// non-negative |a_k| and a maximum that is never NaN is `if v > m { v } else
/// { m }`, a form that vectorises), over four lanes: a maximum does not
/// round, so any grouping gives the same value.
fn max_abs(a: &[f64]) -> f64 {
    let larger = |m: f64, v: f64| if v > m { v } else { m };
    let mut m = [0.0_f64; 4];
    let chunks = a.chunks_exact(4);
    let tail = chunks
        .remainder()
        .iter()
        .fold(0.0, |m, v| larger(m, v.abs()));
    for c in chunks {
        for l in 0..4 {
            m[l] = larger(m[l], c[l].abs());
        }
    }
    m[0].max(m[1]).max(m[2].max(m[3])).max(tail)
}

impl Lu {
    /// Solves A X = B in place for the `cols` right-hand sides of `b`, an
    /// n × cols row-major block (after `factor`), with `acc` as scratch. Each
    /// column gets exactly the operations, in the same order, of
    /// [`Lu::solve`] on it alone (so the same bits); the columns run in the
    /// inner loop ([`row_times_block`]).
    pub(crate) fn solve_block(&self, b: &mut [f64], cols: usize, acc: &mut Vec<f64>) {
        let n = self.n;
        debug_assert_eq!(b.len(), n * cols);
        let b = &mut b[..n * cols];
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                let (top, bottom) = b.split_at_mut(p * cols);
                top[k * cols..(k + 1) * cols].swap_with_slice(&mut bottom[..cols]);
            }
        }
        acc.resize(cols, 0.0);
        let a = &self.a[..n * n];
        for i in 0..n {
            let (done, rest) = b.split_at_mut(i * cols);
            row_times_block(&a[i * n..i * n + i], done, cols, acc);
            for (v, s) in rest[..cols].iter_mut().zip(acc.iter()) {
                *v -= s;
            }
        }
        for i in (0..n).rev() {
            let (head, done) = b.split_at_mut((i + 1) * cols);
            row_times_block(&a[i * n + i + 1..(i + 1) * n], done, cols, acc);
            let d = a[i * n + i];
            for (v, s) in head[i * cols..].iter_mut().zip(acc.iter()) {
                *v = (*v - s) / d;
            }
        }
    }
}

/// out_c = Σ_j l_j b_jc for the `cols` columns of the row-major block `b`
/// (its first `l.len()` rows), each sum from −0.0 (as `Iterator::sum` of f64
/// starts) over j in order: the bits of one `Iterator::sum` per column.
#[inline]
pub(crate) fn row_times_block(l: &[f64], b: &[f64], cols: usize, out: &mut [f64]) {
    debug_assert!(b.len() >= l.len() * cols);
    let b = &b[..l.len() * cols];
    blocked_sums(l.iter().copied(), b, cols, out, |l, v| l * v);
}

/// out_c = Σ_j term(c_j, b_jc) for the `cols` columns of the row-major block
/// `b`, one coefficient c_j a row (the rows beyond the coefficients are not
/// read), each sum from −0.0 over j in order, as one `Iterator::sum` a
/// column. Up to [`ONE_BLOCK`] columns go in one register block, so that a
/// row of `b` is read in one pass with all its partial sums in registers;
/// wider blocks in register blocks of 16 and one of the 1 … 15 left.
#[inline(always)]
pub(crate) fn blocked_sums<T, I, F>(coef: I, b: &[f64], cols: usize, out: &mut [f64], term: F)
where
    I: Iterator<Item = T> + Clone,
    F: Fn(T, f64) -> f64 + Copy,
    T: Copy,
{
    debug_assert_eq!(out.len(), cols);
    // One block of width `$w` from column `$c0`, for the widths listed.
    macro_rules! block_of {
        ($width:expr, $c0:expr; $($w:literal)*) => {
            match $width {
                $($w => columns::<$w, _, _, _>(coef, b, cols, $c0, out, term),)*
                _ => {}
            }
        };
    }
    if cols <= ONE_BLOCK {
        block_of!(cols, 0; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24);
        return;
    }
    let mut c0 = 0;
    while c0 + 16 <= cols {
        columns::<16, _, _, _>(coef.clone(), b, cols, c0, out, term);
        c0 += 16;
    }
    block_of!(cols - c0, c0; 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15);
}

/// The widest block [`blocked_sums`] runs in one pass: 12 SSE2 registers of
/// partial sums, with the coefficient's and a product's room left of 16.
/// A solve's right-hand sides (nQ + 2 = 21 on the vehicle, whose φ_X and
/// φ_Y are Kirchhoff columns; nQ + 1 in the S product) and the added mass's
/// nQ = 19 columns fit, where 16 and the rest took two passes over the rows,
/// the second with too few sums to hide the additions' latency.
const ONE_BLOCK: usize = 24;

/// [`blocked_sums`] for the W columns from c0.
#[inline(always)]
fn columns<const W: usize, T, I, F>(
    coef: I,
    b: &[f64],
    cols: usize,
    c0: usize,
    out: &mut [f64],
    term: F,
) where
    I: Iterator<Item = T>,
    F: Fn(T, f64) -> f64 + Copy,
    T: Copy,
{
    let mut acc = [-0.0; W];
    for (cj, row) in coef.zip(b.chunks_exact(cols)) {
        let row = &row[c0..c0 + W];
        for c in 0..W {
            acc[c] += term(cj, row[c]);
        }
    }
    out[c0..c0 + W].copy_from_slice(&acc);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        let m = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]];
        let mut lu = Lu::default();
        lu.reset(3);
        for (i, row) in m.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                lu.set(i, j, *v);
            }
        }
        lu.factor().unwrap();
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = m
            .iter()
            .map(|r| r.iter().zip(&x).map(|(a, b)| a * b).sum())
            .collect();
        let mut block: Vec<f64> = b.iter().flat_map(|v| [*v, 2.0 * v]).collect();
        lu.solve(&mut b);
        for (u, v) in b.iter().zip(&x) {
            assert!((u - v).abs() < 1e-14);
        }
        // The block solve gives each column the single solve's bits.
        lu.solve_block(&mut block, 2, &mut Vec::new());
        for (i, v) in b.iter().enumerate() {
            assert_eq!(block[2 * i], *v);
            assert_eq!(block[2 * i + 1].to_bits(), (2.0 * v).to_bits());
        }
    }

    /// A deterministic stream in (−1, 1) (an LCG's top bits).
    fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The two-column factorisation and the register-blocked block solve give
    /// the textbook loops' bits: on 40 × 40 matrices that need pivoting (a weak
    /// diagonal, exact zeros so that the f = 0 skips are taken, a −0.0),
    /// every factor entry and pivot, and every column of blocks of 1 … 41
    /// columns against the single solve.
    #[test]
    fn blocked_loops_give_the_textbook_bits() {
        let n = 40;
        let mut r = stream(7);
        for trial in 0..6 {
            let mut m: Vec<f64> = (0..n * n).map(|_| r()).collect();
            // Every 7th, 9th, … entry zero (steps prime to n, so that no
            // column is all zero).
            for k in (0..n * n).step_by([7, 9, 11, 13, 17, 19][trial]) {
                m[k] = 0.0;
            }
            if trial >= 4 {
                // Sparse, so that zero multipliers recur at every step
                // (each of the update's four cases is taken).
                // The diagonal is kept in [0.1, 1) (the rest in (−1, 1)), so
                // that the matrix stays regular and still needs pivoting.
                for (k, v) in m.iter_mut().enumerate() {
                    if k % (n + 1) == 0 {
                        *v = 0.1 + 0.9 * r().abs();
                    } else if r() < 0.6 {
                        *v = 0.0;
                    }
                }
            }
            m[3] = -0.0;
            let (mut fast, mut slow) = (Lu::default(), Lu::default());
            fast.matrix_mut(n).copy_from_slice(&m);
            slow.reset(n);
            slow.a.copy_from_slice(&m);
            fast.factor().unwrap();
            slow.factor_reference().unwrap();
            assert_eq!(fast.piv, slow.piv);
            if trial >= 4 {
                let zero_multipliers = (1..n)
                    .flat_map(|i| (0..i).map(move |k| i * n + k))
                    .filter(|&e| slow.a[e] == 0.0)
                    .count();
                assert!(zero_multipliers > n, "{zero_multipliers}");
            }
            assert!(fast.piv.iter().enumerate().any(|(k, p)| *p != k));
            for (x, y) in fast.a.iter().zip(&slow.a) {
                assert_eq!(x.to_bits(), y.to_bits());
            }
            for cols in [1, 2, 3, 7, 22, 31, 41] {
                let b: Vec<f64> = (0..n * cols).map(|_| r()).collect();
                let mut block = b.clone();
                fast.solve_block(&mut block, cols, &mut Vec::new());
                for c in 0..cols {
                    let mut x: Vec<f64> = (0..n).map(|i| b[i * cols + c]).collect();
                    slow.solve(&mut x);
                    for i in 0..n {
                        assert_eq!(
                            block[i * cols + c].to_bits(),
                            x[i].to_bits(),
                            "{cols} {c} {i}"
                        );
                    }
                }
            }
        }
        // A singular matrix is refused at the same column by both.
        let mut fast = Lu::default();
        let m = fast.matrix_mut(3);
        m.copy_from_slice(&[1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0]);
        let mut slow = fast.clone();
        let refused = fast.factor();
        assert_eq!(refused, Err(2));
        assert_eq!(refused, slow.factor_reference());
    }
}

//! Dense LU factorisation with partial pivoting, in place in a reusable buffer.

/// An n × n matrix (row-major) and, after [`Lu::factor`], its LU factors.
#[derive(Clone, Debug, Default)]
pub(crate) struct Lu {
    n: usize,
    pub(crate) a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    /// Resizes to n × n (reusing the allocation) and zeroes the matrix.
    pub(crate) fn reset(&mut self, n: usize) {
        self.n = n;
        self.a.clear();
        self.a.resize(n * n, 0.0);
        self.piv.clear();
        self.piv.resize(n, 0);
    }

    #[inline]
    pub(crate) fn set(&mut self, i: usize, j: usize, v: f64) {
        self.a[i * self.n + j] = v;
    }

    /// Factorises in place; returns the offending column if a pivot vanishes.
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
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

impl Lu {
    /// Solves A X = B in place for the `cols` right-hand sides of `b`, an
    /// n × cols row-major block (after `factor`), with `acc` as scratch. Each
    /// column gets exactly the operations, in the same order, of
    /// [`Lu::solve`] on it alone (so the same bits); the columns run in the
    /// inner loop.
    pub(crate) fn solve_block(&self, b: &mut [f64], cols: usize, acc: &mut Vec<f64>) {
        let n = self.n;
        debug_assert_eq!(b.len(), n * cols);
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                for c in 0..cols {
                    b.swap(k * cols + c, p * cols + c);
                }
            }
        }
        // `Iterator::sum` of f64 starts from −0.0; so does `acc`.
        for i in 0..n {
            acc.clear();
            acc.resize(cols, -0.0);
            for j in 0..i {
                let l = self.a[i * n + j];
                let row = &b[j * cols..(j + 1) * cols];
                for (s, v) in acc.iter_mut().zip(row) {
                    *s += l * v;
                }
            }
            for (v, s) in b[i * cols..(i + 1) * cols].iter_mut().zip(acc.iter()) {
                *v -= s;
            }
        }
        for i in (0..n).rev() {
            acc.clear();
            acc.resize(cols, -0.0);
            for j in i + 1..n {
                let u = self.a[i * n + j];
                let row = &b[j * cols..(j + 1) * cols];
                for (s, v) in acc.iter_mut().zip(row) {
                    *s += u * v;
                }
            }
            let d = self.a[i * n + i];
            for (v, s) in b[i * cols..(i + 1) * cols].iter_mut().zip(acc.iter()) {
                *v = (*v - s) / d;
            }
        }
    }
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
}

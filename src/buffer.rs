//! Vectors and matrices kept between the steps of a time loop: sized on
//! first use and reallocated only when the size asked for changes, so that
//! a steady step allocates nothing (`tests/step_allocations.rs`).

use nalgebra::{DMatrix, DVector};

/// `v` n long: reallocated as zeros when its length differs, otherwise
/// left as it is (for a caller that writes every entry).
pub(crate) fn sized(v: &mut DVector<f64>, n: usize) {
    if v.len() != n {
        *v = DVector::zeros(n);
    }
}

/// `v` set to n zeros, reallocated only when its length differs.
pub(crate) fn zeroed(v: &mut DVector<f64>, n: usize) {
    if v.len() == n {
        v.fill(0.0);
    } else {
        *v = DVector::zeros(n);
    }
}

/// `m` rows × cols: reallocated as zeros when its shape differs, otherwise
/// left as it is (for a caller that writes every entry).
pub(crate) fn sized_matrix(m: &mut DMatrix<f64>, rows: usize, cols: usize) {
    if m.shape() != (rows, cols) {
        *m = DMatrix::zeros(rows, cols);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_buffer_is_reallocated_only_for_a_new_size() {
        let mut v = DVector::from_element(3, 7.0);
        sized(&mut v, 3);
        assert_eq!(v.as_slice(), &[7.0; 3], "the right length is left as it is");
        zeroed(&mut v, 3);
        assert_eq!(v.as_slice(), &[0.0; 3]);
        v.fill(2.0);
        sized(&mut v, 5);
        assert_eq!(v.as_slice(), &[0.0; 5], "a new length is fresh zeros");
        v.fill(2.0);
        zeroed(&mut v, 2);
        assert_eq!(v.as_slice(), &[0.0; 2]);
        let mut m = DMatrix::from_element(2, 3, 4.0);
        sized_matrix(&mut m, 2, 3);
        assert_eq!(m, DMatrix::from_element(2, 3, 4.0));
        sized_matrix(&mut m, 3, 2);
        assert_eq!(m, DMatrix::zeros(3, 2));
    }
}

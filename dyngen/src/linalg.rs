//! Small fixed-size linear algebra for generated code: no allocation, no panics.

use nalgebra::{RealField, SMatrix, SVector};

/// M was not (numerically) positive definite: pivot `index` of its LDLᵀ
/// factorisation was `pivot` ≤ 0 (or not finite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotPositiveDefinite {
    /// The (0-based) row at which the factorisation failed.
    pub index: usize,
    /// The offending pivot d_index.
    pub pivot: f64,
}

impl core::fmt::Display for NotPositiveDefinite {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "the mass matrix is not positive definite: LDLᵀ pivot {} is {}",
            self.index + 1,
            self.pivot
        )
    }
}

impl core::error::Error for NotPositiveDefinite {}

/// Solves M x = b for symmetric positive-definite M by LDLᵀ (M = L D Lᵀ, L unit lower
/// triangular), in place on copies of fixed size: d_j = M_jj − Σ_{k<j} L_jk² d_k,
/// L_ij = (M_ij − Σ_{k<j} L_ik L_jk d_k) / d_j, then forward and back substitution.
pub fn solve_ldlt<T: RealField + Copy, const N: usize>(
    m: &SMatrix<T, N, N>,
    b: &SVector<T, N>,
) -> Result<SVector<T, N>, NotPositiveDefinite> {
    let mut l = *m;
    let mut d = SVector::<T, N>::zeros();
    for j in 0..N {
        let mut dj = l[(j, j)];
        for k in 0..j {
            dj -= l[(j, k)] * l[(j, k)] * d[k];
        }
        // `!(dj > 0)` also catches NaN, which a `<=` test would let through.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(dj > T::zero()) {
            let pivot = nalgebra::try_convert::<T, f64>(dj).unwrap_or(f64::NAN);
            return Err(NotPositiveDefinite { index: j, pivot });
        }
        d[j] = dj;
        for i in j + 1..N {
            let mut lij = l[(i, j)];
            for k in 0..j {
                lij -= l[(i, k)] * l[(j, k)] * d[k];
            }
            l[(i, j)] = lij / dj;
        }
    }
    let mut x = *b;
    for i in 0..N {
        for k in 0..i {
            let v = l[(i, k)] * x[k];
            x[i] -= v;
        }
    }
    for i in 0..N {
        x[i] /= d[i];
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            let v = l[(k, i)] * x[k];
            x[i] -= v;
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_rejects() {
        let m = nalgebra::Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0);
        let b = nalgebra::Vector3::new(1.0, -2.0, 0.5);
        let x = solve_ldlt(&m, &b).unwrap();
        assert!((m * x - b).norm() < 1e-14);
        let bad = nalgebra::Matrix2::new(1.0, 2.0, 2.0, 1.0);
        let e = solve_ldlt(&bad, &nalgebra::Vector2::new(1.0, 1.0)).unwrap_err();
        assert_eq!(e.index, 1);
        assert!(e.pivot < 0.0);
        let nan = nalgebra::Matrix2::new(f64::NAN, 0.0, 0.0, 1.0);
        assert!(solve_ldlt(&nan, &nalgebra::Vector2::new(1.0, 1.0)).is_err());
    }
}

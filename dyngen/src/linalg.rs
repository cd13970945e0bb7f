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

/// Solves M x = b for symmetric positive-definite M by LDLᵀ ([`Ldlt`]).
pub fn solve_ldlt<T: RealField + Copy, const N: usize>(
    m: &SMatrix<T, N, N>,
    b: &SVector<T, N>,
) -> Result<SVector<T, N>, NotPositiveDefinite> {
    Ok(Ldlt::new(m)?.solve(b))
}

/// The factorisation M = L D Lᵀ of a symmetric positive-definite matrix (L unit lower
/// triangular, D diagonal), of fixed size: d_j = M_jj − Σ_{k<j} L_jk² d_k,
/// L_ij = (M_ij − Σ_{k<j} L_ik L_jk d_k) / d_j. Factor once, solve many right-hand
/// sides; one division per pivot (the solves multiply by 1/d_j).
#[derive(Clone, Copy, Debug)]
pub struct Ldlt<T, const N: usize> {
    /// L below the diagonal (the rest is M's).
    l: SMatrix<T, N, N>,
    /// The reciprocal pivots 1/d_j.
    inv_d: SVector<T, N>,
}

impl<T: RealField + Copy, const N: usize> Ldlt<T, N> {
    /// Factors `m` (only its lower triangle is read); an error at the first pivot
    /// that is not positive (or not finite).
    pub fn new(m: &SMatrix<T, N, N>) -> Result<Self, NotPositiveDefinite> {
        let mut l = *m;
        let mut d = SVector::<T, N>::zeros();
        let mut inv_d = SVector::<T, N>::zeros();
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
            inv_d[j] = T::one() / dj;
            for i in j + 1..N {
                let mut lij = l[(i, j)];
                for k in 0..j {
                    lij -= l[(i, k)] * l[(j, k)] * d[k];
                }
                l[(i, j)] = lij * inv_d[j];
            }
        }
        Ok(Ldlt { l, inv_d })
    }

    /// The factorisation from its parts: L's entries strictly below the diagonal (the
    /// rest of `l` is not read) and the reciprocal pivots 1/d_j, which must be positive
    /// (as a factorisation that [`Ldlt::new`] or a generated `forward_dynamics_factored`
    /// made has them).
    pub fn from_factors(l: SMatrix<T, N, N>, inv_pivots: SVector<T, N>) -> Self {
        Ldlt {
            l,
            inv_d: inv_pivots,
        }
    }

    /// L: the unit lower triangular factor's entries strictly below the diagonal (the
    /// entries on and above it are not L's).
    pub fn factor(&self) -> &SMatrix<T, N, N> {
        &self.l
    }

    /// The reciprocal pivots 1/d_j of D.
    pub fn inv_pivots(&self) -> &SVector<T, N> {
        &self.inv_d
    }

    /// x = M⁻¹ b: forward substitution with L, the pivots, back substitution with Lᵀ.
    pub fn solve(&self, b: &SVector<T, N>) -> SVector<T, N> {
        self.solve_matrix(b)
    }

    /// X = M⁻¹ B, column by column.
    pub fn solve_matrix<const C: usize>(&self, b: &SMatrix<T, N, C>) -> SMatrix<T, N, C> {
        let mut x = *b;
        for c in 0..C {
            for i in 0..N {
                for k in 0..i {
                    let v = self.l[(i, k)] * x[(k, c)];
                    x[(i, c)] -= v;
                }
            }
            for i in 0..N {
                x[(i, c)] *= self.inv_d[i];
            }
            for i in (0..N).rev() {
                for k in i + 1..N {
                    let v = self.l[(k, i)] * x[(k, c)];
                    x[(i, c)] -= v;
                }
            }
        }
        x
    }

    /// M⁻¹ = L⁻ᵀ D⁻¹ L⁻¹, symmetric: X = L⁻¹ (unit lower triangular, column by column
    /// from its zeros on), then (M⁻¹)_ij = Σ_{k ≥ max(i, j)} X_ki X_kj / d_k on the
    /// upper triangle, mirrored. About N³/3 multiply–adds, against N³ for N solves.
    pub fn inverse(&self) -> SMatrix<T, N, N> {
        let mut x = SMatrix::<T, N, N>::identity();
        for c in 0..N {
            for i in c + 1..N {
                let mut s = -self.l[(i, c)];
                for k in c + 1..i {
                    s -= self.l[(i, k)] * x[(k, c)];
                }
                x[(i, c)] = s;
            }
        }
        let mut inv = SMatrix::<T, N, N>::zeros();
        for i in 0..N {
            for j in i..N {
                let mut s = T::zero();
                for k in j..N {
                    s += x[(k, i)] * self.inv_d[k] * x[(k, j)];
                }
                inv[(i, j)] = s;
                inv[(j, i)] = s;
            }
        }
        inv
    }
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

    #[test]
    fn factors_once_for_many_right_hand_sides() {
        let m = nalgebra::Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0);
        let f = Ldlt::new(&m).unwrap();
        let inv = f.inverse();
        assert!((m * inv - nalgebra::Matrix3::identity()).norm() < 1e-14);
        assert!((inv - inv.transpose()).norm() < 1e-15);
        let b = nalgebra::Matrix3x2::new(1.0, 0.0, -2.0, 1.0, 0.5, 3.0);
        assert!((m * f.solve_matrix(&b) - b).norm() < 1e-14);
        // The lower triangle alone is read: an upper one that disagrees changes nothing.
        let mut lower = m;
        lower[(0, 2)] = 99.0;
        assert_eq!(Ldlt::new(&lower).unwrap().inverse(), inv);
        // The parts: L D Lᵀ = M, and a factorisation rebuilt from them solves alike.
        let l = nalgebra::Matrix3::from_fn(|i, j| match i.cmp(&j) {
            core::cmp::Ordering::Greater => f.factor()[(i, j)],
            core::cmp::Ordering::Equal => 1.0,
            core::cmp::Ordering::Less => 0.0,
        });
        let d = nalgebra::Matrix3::from_diagonal(&f.inv_pivots().map(|x| 1.0 / x));
        assert!((l * d * l.transpose() - m).norm() < 1e-14);
        let mut upper_junk = *f.factor();
        upper_junk[(0, 1)] = 7.0;
        let g = Ldlt::from_factors(upper_junk, *f.inv_pivots());
        assert_eq!(g.solve_matrix(&b), f.solve_matrix(&b));
    }
}

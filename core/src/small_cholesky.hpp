#pragma once
// In-place Cholesky factorisation and solve for the small dense SPD mass
// matrices of floatarm (nv <= 22). Plain loops beat Eigen's general LLT and
// triangular solvers at these sizes, which matters in forward dynamics: it
// runs four times per integration step.

#include <cmath>

#include "floatarm/core/types.hpp"

namespace floatarm::core::detail {

// Overwrites the lower triangle of A (n x n, SPD) with L, A = L Lᵀ, then solves
// A x = b in place. Returns false if A is not positive definite (numerically).
inline bool cholesky_solve_in_place(MatX& A, VecX& b) {
  const Eigen::Index n = A.rows();
  double* a = A.data();  // column-major: a[i + j n] = A(i, j)
  for (Eigen::Index j = 0; j < n; ++j) {
    double diagonal = a[j + j * n];
    for (Eigen::Index k = 0; k < j; ++k) diagonal -= a[j + k * n] * a[j + k * n];
    if (!(diagonal > 0.0)) return false;
    const double l_jj = std::sqrt(diagonal);
    a[j + j * n] = l_jj;
    const double inverse = 1.0 / l_jj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double sum = a[i + j * n];
      for (Eigen::Index k = 0; k < j; ++k) sum -= a[i + k * n] * a[j + k * n];
      a[i + j * n] = sum * inverse;
    }
  }
  double* x = b.data();
  for (Eigen::Index i = 0; i < n; ++i) {  // L y = b
    double sum = x[i];
    for (Eigen::Index k = 0; k < i; ++k) sum -= a[i + k * n] * x[k];
    x[i] = sum / a[i + i * n];
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ x = y
    double sum = x[i];
    for (Eigen::Index k = i + 1; k < n; ++k) sum -= a[k + i * n] * x[k];
    x[i] = sum / a[i + i * n];
  }
  return true;
}

// The same for a fixed size N (the base block of the articulated-body algorithm:
// 3 planar, 6 spatial): loops with constant bounds, fully unrolled by the
// compiler. A is read from its lower triangle and overwritten with L; b with x.
template <int N>
inline bool cholesky_solve_in_place(Eigen::Matrix<double, N, N>& A,
                                    Eigen::Matrix<double, N, 1>& b) {
  for (int j = 0; j < N; ++j) {
    double diagonal = A(j, j);
    for (int k = 0; k < j; ++k) diagonal -= A(j, k) * A(j, k);
    if (!(diagonal > 0.0)) return false;
    const double l_jj = std::sqrt(diagonal);
    A(j, j) = l_jj;
    const double inverse = 1.0 / l_jj;
    for (int i = j + 1; i < N; ++i) {
      double sum = A(i, j);
      for (int k = 0; k < j; ++k) sum -= A(i, k) * A(j, k);
      A(i, j) = sum * inverse;
    }
  }
  for (int i = 0; i < N; ++i) {  // L y = b
    double sum = b(i);
    for (int k = 0; k < i; ++k) sum -= A(i, k) * b(k);
    b(i) = sum / A(i, i);
  }
  for (int i = N - 1; i >= 0; --i) {  // Lᵀ x = y
    double sum = b(i);
    for (int k = i + 1; k < N; ++k) sum -= A(k, i) * b(k);
    b(i) = sum / A(i, i);
  }
  return true;
}

// Solves A x = b for a fixed size N by LDLᵀ, reading the lower triangle of A
// (b becomes x). No square roots and one reciprocal per pivot: the
// substitutions only multiply, which keeps the chain of long-latency divisions
// at N (Cholesky has N square roots, N reciprocals and 2N divisions in a row).
// Returns false if a pivot is not positive (A not positive definite).
template <int N>
inline bool ldlt_solve(const Eigen::Matrix<double, N, N>& A, Eigen::Matrix<double, N, 1>& b) {
  double L[N][N];  // unit lower triangle, below the diagonal
  double inverse_d[N];
  double d[N];
  bool ok = true;
  for (int j = 0; j < N; ++j) {
    double LD[N];  // L(j, k) d(k)
    double diagonal = A(j, j);
    for (int k = 0; k < j; ++k) {
      LD[k] = L[j][k] * d[k];
      diagonal -= LD[k] * L[j][k];
    }
    ok &= diagonal > 0.0;
    d[j] = diagonal;
    inverse_d[j] = 1.0 / diagonal;
    for (int i = j + 1; i < N; ++i) {
      double sum = A(i, j);
      for (int k = 0; k < j; ++k) sum -= L[i][k] * LD[k];
      L[i][j] = sum * inverse_d[j];
    }
  }
  for (int i = 0; i < N; ++i) {  // L y = b
    double sum = b(i);
    for (int k = 0; k < i; ++k) sum -= L[i][k] * b(k);
    b(i) = sum;
  }
  for (int i = N - 1; i >= 0; --i) {  // D Lᵀ x = y
    double sum = b(i) * inverse_d[i];
    for (int k = i + 1; k < N; ++k) sum -= L[k][i] * b(k);
    b(i) = sum;
  }
  return ok;
}

}  // namespace floatarm::core::detail

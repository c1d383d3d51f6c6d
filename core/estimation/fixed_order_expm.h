// The matrix exponential of the ZOH discretization (equations.md §8) with an
// order of floating-point operations that does not depend on the SIMD width.
//
// Eigen's e^M (unsupported/MatrixFunctions, Higham's scaling and squaring:
// Padé approximant r_m(M) = (−U + V)⁻¹ (U + V), then r squared s times) is
// built on its GEMM and triangular-solve kernels, whose blocking follows the
// packet size: the partial-pivoting solve works in panels of max(mr, nr)
// rows, mr = 2 packets (4 doubles with SSE2, 8 with AVX), and the rows of
// one panel are summed before they are subtracted. A build with AVX
// (USVTUNE_NATIVE) therefore rounded A_d of a 6-state observer differently
// from the generic x86-64 build, 1 ulp in Φ1(0, 4) (benchmarks/RESULTS.md,
// "native build", h1-native). Here every sum is a plain loop whose order is
// written out, and that order is the one of Eigen's generic x86-64 (SSE2,
// 2 doubles a packet) kernels, so that a generic build computes the same
// bits as before and any other build the same bits as a generic one
// (tests/fixed_order_expm_test.cc compares with Eigen where the packet is
// 2 doubles wide). Nothing here is vectorized by hand: these are n ≤ 20
// matrices, computed once per design.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace usvtune {
namespace fixed_order {

template <typename S>
using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using RowVec = Eigen::Matrix<S, 1, Eigen::Dynamic>;

// C += alpha A B with each coefficient's sum in the order of Eigen's gebp
// kernel for SSE2 doubles (mr = 4 rows, nr = 4 columns, depth peeled by 8):
// acc starts at 0 and adds a_ik b_kj for k = 0, 1, …, except in the 2-row
// band below the last multiple of 4 rows, where, for columns in groups of 4,
// the first 8⌊K/8⌋ terms go to two accumulators (even k, odd k) added
// together before the rest; then c + alpha acc.
template <typename S>
void GemmAccumulate(const Mat<S>& a, const Mat<S>& b, S alpha, Mat<S>* c) {
  const int m = static_cast<int>(a.rows());
  const int depth = static_cast<int>(a.cols());
  const int n = static_cast<int>(b.cols());
  const int rows4 = (m / 4) * 4;
  const int rows2 = rows4 + ((m - rows4) / 2) * 2;
  const int cols4 = (n / 4) * 4;
  const int peeled = depth & ~7;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) {
      S acc(0);
      int k = 0;
      if (i >= rows4 && i < rows2 && j < cols4) {
        S odd(0);
        for (; k < peeled; k += 2) {
          acc = a(i, k) * b(k, j) + acc;
          odd = a(i, k + 1) * b(k + 1, j) + odd;
        }
        acc = acc + odd;
      }
      for (; k < depth; ++k) acc = a(i, k) * b(k, j) + acc;
      (*c)(i, j) = acc * alpha + (*c)(i, j);
    }
  }
}

// A B as Eigen's operator* evaluates it for dynamic sizes: by GEMM into
// zeros, or, when rows(B) + rows(A) + cols(B) < 20
// (EIGEN_GEMM_TO_COEFFBASED_THRESHOLD), coefficient by coefficient, k = 0,
// 1, … in turn. There the assignment goes by packets of 2 rows from a
// 16-byte-aligned column start; with an odd row count the column starts
// alternate, and the one row left over in each column (the last in even
// columns, the first in odd ones) is a scalar sum that starts at its first
// term, not at +0 (the two differ only in the sign of a zero sum).
template <typename S>
Mat<S> Product(const Mat<S>& a, const Mat<S>& b) {
  const int m = static_cast<int>(a.rows());
  const int depth = static_cast<int>(a.cols());
  const int n = static_cast<int>(b.cols());
  Mat<S> c = Mat<S>::Zero(m, n);
  if (depth + m + n >= 20 || depth == 0) {
    GemmAccumulate<S>(a, b, S(1), &c);
    return c;
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) {
      const bool scalar = m % 2 == 1 && i == (j % 2 == 0 ? m - 1 : 0);
      S acc = scalar ? a(i, 0) * b(0, j) : a(i, 0) * b(0, j) + S(0);
      for (int k = 1; k < depth; ++k)
        acc = scalar ? acc + a(i, k) * b(k, j) : a(i, k) * b(k, j) + acc;
      c(i, j) = acc;
    }
  return c;
}

// (A s) B as Eigen evaluates it: the scalar factor is taken out of the
// operand, s (A B), for the coefficient-based product as for GEMM (alpha).
template <typename S>
Mat<S> ScaledProduct(const Mat<S>& a, S s, const Mat<S>& b) {
  if (a.cols() + a.rows() + b.cols() < 20 && a.cols() > 0) return Mat<S>(Product<S>(a, b) * s);
  Mat<S> c = Mat<S>::Zero(a.rows(), b.cols());
  GemmAccumulate<S>(a, b, s, &c);
  return c;
}

// In-place LU with partial pivoting, P M = L U (unit L below the diagonal),
// as Eigen's unblocked kernel: first largest |pivot|, whole rows swapped,
// the column below divided by the pivot, then the rank-1 update.
template <typename S>
void UnblockedLu(Mat<S>* lu, int row0, int col0, int rows, int cols, std::vector<int>* perm) {
  Mat<S>& m = *lu;
  const int size = std::min(rows, cols);
  for (int k = 0; k < size; ++k) {
    int piv = k;
    S biggest = std::abs(m(row0 + k, col0 + k));
    for (int i = k + 1; i < rows; ++i) {
      const S v = std::abs(m(row0 + i, col0 + k));
      if (v > biggest) {
        biggest = v;
        piv = i;
      }
    }
    (*perm)[k] = piv;
    if (biggest != S(0)) {
      if (piv != k)
        for (int j = 0; j < cols; ++j) std::swap(m(row0 + k, col0 + j), m(row0 + piv, col0 + j));
      const S pivot = m(row0 + k, col0 + k);
      for (int i = k + 1; i < rows; ++i) m(row0 + i, col0 + k) = m(row0 + i, col0 + k) / pivot;
    }
    for (int j = k + 1; j < cols; ++j)
      for (int i = k + 1; i < rows; ++i)
        m(row0 + i, col0 + j) =
            m(row0 + i, col0 + j) - m(row0 + i, col0 + k) * m(row0 + k, col0 + j);
  }
}

// Solves L X = R in place, L the unit lower triangle of lu's block
// (row0.., col0..) of size n, as Eigen's triangular_solve_matrix: panels of
// 4 rows solved row by row, each panel then subtracted from the rows below
// as one GEMM sum (acc from 0, k increasing).
template <typename S>
void SolveUnitLower(const Mat<S>& lu, int row0, int col0, int n, Mat<S>* x, int xrow0, int xcol0,
                    int xcols) {
  constexpr int kPanel = 4;  // max(mr, nr) of SSE2 doubles
  for (int j = xcol0; j < xcol0 + xcols; ++j) {
    for (int k1 = 0; k1 < n; k1 += kPanel) {
      const int w = std::min(n - k1, kPanel);
      for (int k = 0; k < w; ++k) {
        const int i = k1 + k;
        const S b = (*x)(xrow0 + i, j);
        for (int i3 = i + 1; i3 < k1 + w; ++i3)
          (*x)(xrow0 + i3, j) = (*x)(xrow0 + i3, j) - b * lu(row0 + i3, col0 + i);
      }
      for (int r = k1 + w; r < n; ++r) {
        S acc(0);
        for (int kk = k1; kk < k1 + w; ++kk)
          acc = lu(row0 + r, col0 + kk) * (*x)(xrow0 + kk, j) + acc;
        (*x)(xrow0 + r, j) = acc * S(-1) + (*x)(xrow0 + r, j);
      }
    }
  }
}

// Solves U X = R in place, U the upper triangle of lu (n × n), as Eigen's
// triangular_solve_matrix: panels of 4 rows from the bottom, each row
// multiplied by 1/u_ii, each panel then subtracted from the rows above.
template <typename S>
void SolveUpper(const Mat<S>& lu, int n, Mat<S>* x) {
  constexpr int kPanel = 4;
  for (int j = 0; j < x->cols(); ++j) {
    for (int k1 = 0; k1 < n; k1 += kPanel) {
      const int w = std::min(n - k1, kPanel);
      for (int k = 0; k < w; ++k) {
        const int i = n - k1 - k - 1;
        const int rs = w - k - 1;
        const int s = i - rs;
        const S a = S(1) / lu(i, i);
        (*x)(i, j) = (*x)(i, j) * a;
        const S b = (*x)(i, j);
        for (int i3 = 0; i3 < rs; ++i3) (*x)(s + i3, j) = (*x)(s + i3, j) - b * lu(s + i3, i);
      }
      const int above = n - k1 - w;
      for (int r = 0; r < above; ++r) {
        S acc(0);
        for (int kk = above; kk < above + w; ++kk) acc = lu(r, kk) * (*x)(kk, j) + acc;
        (*x)(r, j) = acc * S(-1) + (*x)(r, j);
      }
    }
  }
}

// LU with partial pivoting of a square matrix, as Eigen's PartialPivLU:
// unblocked up to 16 rows, else in blocks of 8 columns (the panel factored
// unblocked, the rows to its right solved by L11, the trailing block
// updated by GEMM). perm[k] is the row swapped with row k at step k.
template <typename S>
void PartialPivLu(Mat<S>* lu, std::vector<int>* perm) {
  const int size = static_cast<int>(lu->rows());
  perm->assign(size, 0);
  if (size <= 16) {
    UnblockedLu<S>(lu, 0, 0, size, size, perm);
    return;
  }
  const int block = std::max(size / 8 / 16 * 16, 8);  // std::min(…, 256) cannot bind below 2048
  for (int k = 0; k < size; k += block) {
    const int bs = std::min(size - k, block);
    const int trailing = size - k - bs;
    std::vector<int> panel_perm(bs);
    UnblockedLu<S>(lu, k, k, size - k, bs, &panel_perm);
    for (int i = 0; i < bs; ++i) {
      const int piv = panel_perm[i] + k;
      (*perm)[k + i] = piv;
      if (piv == k + i) continue;
      for (int j = 0; j < k; ++j) std::swap((*lu)(k + i, j), (*lu)(piv, j));
      for (int j = k + bs; j < size; ++j) std::swap((*lu)(k + i, j), (*lu)(piv, j));
    }
    if (trailing > 0) {
      SolveUnitLower<S>(*lu, k, k, bs, lu, k, k + bs, trailing);
      const Mat<S> a21 = lu->block(k + bs, k, trailing, bs);
      const Mat<S> a12 = lu->block(k, k + bs, bs, trailing);
      Mat<S> a22 = lu->block(k + bs, k + bs, trailing, trailing);
      GemmAccumulate<S>(a21, a12, S(-1), &a22);
      lu->block(k + bs, k + bs, trailing, trailing) = a22;
    }
  }
}

// X = M⁻¹ R by the factorization above, as PartialPivLU::solve: rows of R
// permuted, then L, then U.
template <typename S>
Mat<S> PartialPivSolve(const Mat<S>& m, const Mat<S>& r) {
  Mat<S> lu = m;
  std::vector<int> perm;
  PartialPivLu<S>(&lu, &perm);
  const int n = static_cast<int>(m.rows());
  // P = the transpositions applied in turn to the identity.
  std::vector<int> rows(n);
  for (int i = 0; i < n; ++i) rows[i] = i;
  for (int k = 0; k < n; ++k) std::swap(rows[k], rows[perm[k]]);
  Mat<S> x(n, r.cols());
  for (int i = 0; i < n; ++i) x.row(i) = r.row(rows[i]);
  SolveUnitLower<S>(lu, 0, 0, n, &x, 0, 0, static_cast<int>(x.cols()));
  SolveUpper<S>(lu, n, &x);
  return x;
}

// y = alpha M x (y from zero), as Eigen's column-major GEMV: each y_i sums
// m_ij x_j for j = 0, 1, … from 0, then alpha acc + 0.
template <typename S>
Vec<S> MatVec(const Mat<S>& m, const Vec<S>& x, S alpha = S(1)) {
  Vec<S> y = Vec<S>::Zero(m.rows());
  for (int i = 0; i < m.rows(); ++i) {
    S acc(0);
    for (int j = 0; j < m.cols(); ++j) acc = m(i, j) * x[j] + acc;
    y[i] = acc * alpha + y[i];
  }
  return y;
}

// r M for a row r, as Eigen's row-major GEMV on Mᵀ with SSE2 packets: each
// dot product in two lanes (even and odd k, from 0), the lanes added, then
// the last term if the length is odd.
template <typename S>
RowVec<S> RowVecMat(const RowVec<S>& r, const Mat<S>& m) {
  const int n = static_cast<int>(m.rows());
  RowVec<S> y = RowVec<S>::Zero(m.cols());
  for (int j = 0; j < m.cols(); ++j) {
    S even(0), odd(0);
    int k = 0;
    for (; k + 2 <= n; k += 2) {
      even = m(k, j) * r[k] + even;
      odd = m(k + 1, j) * r[k + 1] + odd;
    }
    S acc = even + odd;
    for (; k < n; ++k) acc = acc + m(k, j) * r[k];
    y[j] = y[j] + S(1) * acc;
  }
  return y;
}

// Solves L x = b in place (L unit lower, the first n rows and columns of
// lu), as Eigen's triangular_solve_vector: panels of 8
// (EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH), a zero x_i skipped, each panel
// subtracted from the rows below by the GEMV above with alpha = −1.
template <typename S>
void SolveUnitLowerVec(const Mat<S>& lu, int n, Vec<S>* x) {
  constexpr int kPanel = 8;
  Vec<S>& b = *x;
  for (int pi = 0; pi < n; pi += kPanel) {
    const int w = std::min(n - pi, kPanel);
    for (int k = 0; k < w; ++k) {
      const int i = pi + k;
      if (b[i] == S(0)) continue;
      for (int s = i + 1; s < pi + w; ++s) b[s] = b[s] - b[i] * lu(s, i);
    }
    for (int r = pi + w; r < n; ++r) {
      S acc(0);
      for (int j = pi; j < pi + w; ++j) acc = lu(r, j) * b[j] + acc;
      b[r] = b[r] + S(-1) * acc;
    }
  }
}

// Solves U x = b in place (U upper, the first n rows and columns of lu), as
// Eigen's triangular_solve_vector: panels of 8 from the bottom, x_i divided
// by u_ii, each panel subtracted from the rows above.
template <typename S>
void SolveUpperVec(const Mat<S>& lu, int n, Vec<S>* x) {
  constexpr int kPanel = 8;
  Vec<S>& b = *x;
  for (int pi = n; pi > 0; pi -= kPanel) {
    const int w = std::min(pi, kPanel);
    const int start = pi - w;
    for (int k = 0; k < w; ++k) {
      const int i = pi - k - 1;
      if (b[i] == S(0)) continue;
      b[i] = b[i] / lu(i, i);
      for (int s = start; s < i; ++s) b[s] = b[s] - b[i] * lu(s, i);
    }
    for (int r = 0; r < start; ++r) {
      S acc(0);
      for (int j = start; j < pi; ++j) acc = lu(r, j) * b[j] + acc;
      b[r] = b[r] + S(-1) * acc;
    }
  }
}

// x = M⁻¹ b for a vector b, as PartialPivLU::solve.
template <typename S>
Vec<S> PartialPivSolve(const Mat<S>& m, const Vec<S>& b) {
  Mat<S> lu = m;
  std::vector<int> perm;
  PartialPivLu<S>(&lu, &perm);
  const int n = static_cast<int>(m.rows());
  Vec<S> x = b;
  for (int k = 0; k < n; ++k) std::swap(x[k], x[perm[k]]);
  SolveUnitLowerVec<S>(lu, n, &x);
  SolveUpperVec<S>(lu, n, &x);
  return x;
}

// x = M⁻¹ b for a square M by LU with complete pivoting, as FullPivLU:
// the pivot is the first largest |m_ij| in column-major order; pivots at
// or below max|pivot| ε n count as zero (FullPivLU::rank), and the
// unknowns behind them are set to 0.
template <typename S>
Vec<S> FullPivSolve(const Mat<S>& m, const Vec<S>& b) {
  const int n = static_cast<int>(m.rows());
  Mat<S> lu = m;
  std::vector<int> row_t(n), col_t(n);
  int nonzero = n;
  S max_pivot(0);
  for (int k = 0; k < n; ++k) {
    int pr = k, pc = k;
    S biggest = std::abs(lu(k, k));
    for (int j = k; j < n; ++j)
      for (int i = k; i < n; ++i) {
        const S v = std::abs(lu(i, j));
        if (v > biggest) {
          biggest = v;
          pr = i;
          pc = j;
        }
      }
    if (biggest == S(0)) {
      nonzero = k;
      for (int i = k; i < n; ++i) row_t[i] = col_t[i] = i;
      break;
    }
    max_pivot = std::max(max_pivot, biggest);
    row_t[k] = pr;
    col_t[k] = pc;
    if (pr != k)
      for (int j = 0; j < n; ++j) std::swap(lu(k, j), lu(pr, j));
    if (pc != k)
      for (int i = 0; i < n; ++i) std::swap(lu(i, k), lu(i, pc));
    const S pivot = lu(k, k);
    for (int i = k + 1; i < n; ++i) lu(i, k) = lu(i, k) / pivot;
    for (int j = k + 1; j < n; ++j)
      for (int i = k + 1; i < n; ++i) lu(i, j) = lu(i, j) - lu(i, k) * lu(k, j);
  }
  const S threshold = std::abs(max_pivot) * (Eigen::NumTraits<S>::epsilon() * S(n));
  int rank = 0;
  for (int i = 0; i < nonzero; ++i) rank += std::abs(lu(i, i)) > threshold ? 1 : 0;
  Vec<S> x = Vec<S>::Zero(n);
  if (rank == 0) return x;
  // P: the row transpositions applied from the last to the first, as
  // FullPivLU builds m_p; Q: the column ones from the first to the last.
  std::vector<int> p(n), q(n);
  for (int i = 0; i < n; ++i) p[i] = q[i] = i;
  for (int k = n - 1; k >= 0; --k) std::swap(p[k], p[row_t[k]]);
  for (int k = 0; k < n; ++k) std::swap(q[k], q[col_t[k]]);
  Vec<S> c(n);
  for (int i = 0; i < n; ++i) c[p[i]] = b[i];
  SolveUnitLowerVec<S>(lu, n, &c);
  Vec<S> top = c.head(rank);
  SolveUpperVec<S>(lu, rank, &top);
  for (int i = 0; i < rank; ++i) x[q[i]] = top[i];
  return x;
}

// Padé numerator/denominator parts of degree 3, 5, 7, 9 and 13 (Higham
// 2005), written as Eigen's matrix_exp_padeN: the same products and the
// same left-to-right elementwise sums.
template <typename S>
void PadeUV(const Mat<S>& a, int degree, Mat<S>* u, Mat<S>* v) {
  const int n = static_cast<int>(a.rows());
  const Mat<S> id = Mat<S>::Identity(n, n);
  const Mat<S> a2 = Product<S>(a, a);
  if (degree == 3) {
    const S b[] = {120.L, 60.L, 12.L, 1.L};
    *u = Product<S>(a, Mat<S>(b[3] * a2 + b[1] * id));
    *v = b[2] * a2 + b[0] * id;
    return;
  }
  const Mat<S> a4 = Product<S>(a2, a2);
  if (degree == 5) {
    const S b[] = {30240.L, 15120.L, 3360.L, 420.L, 30.L, 1.L};
    *u = Product<S>(a, Mat<S>(b[5] * a4 + b[3] * a2 + b[1] * id));
    *v = b[4] * a4 + b[2] * a2 + b[0] * id;
    return;
  }
  const Mat<S> a6 = Product<S>(a4, a2);
  if (degree == 7) {
    const S b[] = {17297280.L, 8648640.L, 1995840.L, 277200.L, 25200.L, 1512.L, 56.L, 1.L};
    *u = Product<S>(a, Mat<S>(b[7] * a6 + b[5] * a4 + b[3] * a2 + b[1] * id));
    *v = b[6] * a6 + b[4] * a4 + b[2] * a2 + b[0] * id;
    return;
  }
  if (degree == 9) {
    const S b[] = {17643225600.L, 8821612800.L, 2075673600.L, 302702400.L, 30270240.L,
                   2162160.L,     110880.L,     3960.L,       90.L,        1.L};
    const Mat<S> a8 = Product<S>(a6, a2);
    *u = Product<S>(a, Mat<S>(b[9] * a8 + b[7] * a6 + b[5] * a4 + b[3] * a2 + b[1] * id));
    *v = b[8] * a8 + b[6] * a6 + b[4] * a4 + b[2] * a2 + b[0] * id;
    return;
  }
  const S b[] = {64764752532480000.L,
                 32382376266240000.L,
                 7771770303897600.L,
                 1187353796428800.L,
                 129060195264000.L,
                 10559470521600.L,
                 670442572800.L,
                 33522128640.L,
                 1323241920.L,
                 40840800.L,
                 960960.L,
                 16380.L,
                 182.L,
                 1.L};
  Mat<S> tmp = Product<S>(a6, Mat<S>(b[13] * a6 + b[11] * a4 + b[9] * a2));
  tmp += b[7] * a6 + b[5] * a4 + b[3] * a2 + b[1] * id;
  *u = Product<S>(a, tmp);
  tmp = b[12] * a6 + b[10] * a4 + b[8] * a2;
  *v = Product<S>(a6, tmp);
  *v += b[6] * a6 + b[4] * a4 + b[2] * a2 + b[0] * id;
}

// e^M for double M, the degree and the squarings chosen from ‖M‖₁ as in
// Eigen's matrix_exp_computeUV<double> (Higham's θ_m for double).
inline Mat<double> MatrixExp(const Mat<double>& m) {
  const int n = static_cast<int>(m.rows());
  double l1norm = 0.0;
  for (int j = 0; j < n; ++j) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) s += std::abs(m(i, j));
    l1norm = std::max(l1norm, s);
  }
  int squarings = 0;
  Mat<double> u, v;
  if (l1norm < 1.495585217958292e-002) {
    PadeUV<double>(m, 3, &u, &v);
  } else if (l1norm < 2.539398330063230e-001) {
    PadeUV<double>(m, 5, &u, &v);
  } else if (l1norm < 9.504178996162932e-001) {
    PadeUV<double>(m, 7, &u, &v);
  } else if (l1norm < 2.097847961257068e+000) {
    PadeUV<double>(m, 9, &u, &v);
  } else {
    const double maxnorm = 5.371920351148152;
    std::frexp(l1norm / maxnorm, &squarings);
    if (squarings < 0) squarings = 0;
    Mat<double> scaled(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) scaled(i, j) = std::ldexp(m(i, j), -squarings);
    PadeUV<double>(scaled, 13, &u, &v);
  }
  const Mat<double> numer = u + v;
  const Mat<double> denom = -u + v;
  Mat<double> result = PartialPivSolve<double>(denom, numer);
  for (int i = 0; i < squarings; ++i) result = Product<double>(result, result);
  return result;
}

}  // namespace fixed_order
}  // namespace usvtune

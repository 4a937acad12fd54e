#include "plant/integrator/block_diagonal_solver.h"

#include <cmath>
#include <memory>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

#include "plant/integrator/block_diagonal_matrix.h"

namespace farm::plant {

namespace {

struct Content {
  sunindextype size = 0;
  sunindextype block_size = 0;
  std::vector<sunindextype> pivots;  // per block, b row indices local to the block
  sunindextype last_flag = 0;
};

Content& content(SUNLinearSolver S) {
  return *static_cast<Content*>(S->content);
}

// Factors the b x b column-major block a in place, P a = L U, with SUNDlsMat_bandGBTRF's
// arithmetic. B > 0 fixes the size at compile time (the loops unroll); B = 0 takes it from b.
// Returns 0, or 1 + the column of the first zero pivot.
template <int B>
sunindextype factor_block(realtype* a, sunindextype b_runtime, sunindextype* p) {
  const sunindextype b = B > 0 ? B : b_runtime;
  for (sunindextype k = 0; k < b - 1; ++k) {
    realtype* col_k = a + k * b;
    sunindextype l = k;  // pivot row: the first of the largest |a(i, k)|, i >= k
    realtype max = std::abs(col_k[k]);
    for (sunindextype i = k + 1; i < b; ++i) {
      if (std::abs(col_k[i]) > max) {
        l = i;
        max = std::abs(col_k[i]);
      }
    }
    p[k] = l;
    if (col_k[l] == 0.0) return k + 1;
    const bool swap = l != k;
    if (swap) std::swap(col_k[l], col_k[k]);
    // Multipliers -a(i, k) / a(k, k), stored below the diagonal.
    const realtype mult = -1.0 / col_k[k];
    for (sunindextype i = k + 1; i < b; ++i) col_k[i] *= mult;
    // row_i += multiplier_i * row_k, one column at a time (rows swapped first).
    for (sunindextype j = k + 1; j < b; ++j) {
      realtype* col_j = a + j * b;
      const realtype a_kj = col_j[l];
      if (swap) {
        col_j[l] = col_j[k];
        col_j[k] = a_kj;
      }
      if (a_kj != 0.0) {
        for (sunindextype i = k + 1; i < b; ++i) col_j[i] += a_kj * col_k[i];
      }
    }
  }
  p[b - 1] = b - 1;
  if (a[(b - 1) * b + (b - 1)] == 0.0) return b;
  return 0;
}

// Solves with the factors of factor_block, x overwritten (SUNDlsMat_bandGBTRS's arithmetic).
template <int B>
void solve_block(const realtype* a, sunindextype b_runtime, const sunindextype* p, realtype* x) {
  const sunindextype b = B > 0 ? B : b_runtime;
  for (sunindextype k = 0; k < b - 1; ++k) {  // L y = P x
    const sunindextype l = p[k];
    const realtype mult = x[l];
    if (l != k) {
      x[l] = x[k];
      x[k] = mult;
    }
    const realtype* col_k = a + k * b;
    for (sunindextype i = k + 1; i < b; ++i) x[i] += mult * col_k[i];
  }
  for (sunindextype k = b - 1; k >= 0; --k) {  // U x = y
    const realtype* col_k = a + k * b;
    x[k] /= col_k[k];
    const realtype mult = -x[k];
    for (sunindextype i = 0; i < k; ++i) x[i] += mult * col_k[i];
  }
}

template <int B>
sunindextype factor_all(SUNMatrix A, Content& c) {
  const sunindextype b = c.block_size;
  for (sunindextype k = 0; k < c.size / b; ++k) {
    const sunindextype flag = factor_block<B>(block_diagonal_block(A, k), b, &c.pivots[k * b]);
    if (flag > 0) return k * b + flag;  // the global column, as the band solver reports it
  }
  return 0;
}

template <int B>
void solve_all(SUNMatrix A, const Content& c, realtype* x) {
  const sunindextype b = c.block_size;
  for (sunindextype k = 0; k < c.size / b; ++k) {
    solve_block<B>(block_diagonal_block(A, k), b, &c.pivots[k * b], x + k * b);
  }
}

// A farm has 6 states per turbine: that size gets the unrolled loops.
constexpr int kUnrolledBlockSize = 6;

SUNLinearSolver_Type get_type(SUNLinearSolver) {
  return SUNLINEARSOLVER_DIRECT;
}

SUNLinearSolver_ID get_id(SUNLinearSolver) {
  return SUNLINEARSOLVER_CUSTOM;
}

int initialize(SUNLinearSolver S) {
  content(S).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

bool matches(SUNMatrix A, const Content& c) {
  return is_block_diagonal_matrix(A) && block_diagonal_size(A) == c.size &&
         block_diagonal_block_size(A) == c.block_size;
}

int setup(SUNLinearSolver S, SUNMatrix A) {
  Content& c = content(S);
  if (!matches(A, c)) {
    c.last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  c.last_flag = c.block_size == kUnrolledBlockSize ? factor_all<kUnrolledBlockSize>(A, c)
                                                   : factor_all<0>(A, c);
  return c.last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype /*tol*/) {
  Content& c = content(S);
  if (!matches(A, c) || N_VGetLength(x) != c.size || N_VGetLength(b) != c.size) {
    c.last_flag = SUNLS_ILL_INPUT;
    return SUNLS_ILL_INPUT;
  }
  if (x != b) N_VScale(1.0, b, x);
  realtype* xd = N_VGetArrayPointer(x);
  if (!xd) {
    c.last_flag = SUNLS_MEM_FAIL;
    return SUNLS_MEM_FAIL;
  }
  if (c.block_size == kUnrolledBlockSize) {
    solve_all<kUnrolledBlockSize>(A, c, xd);
  } else {
    solve_all<0>(A, c, xd);
  }
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

sunindextype last_flag(SUNLinearSolver S) {
  return content(S).last_flag;
}

int space(SUNLinearSolver S, long int* lenrw, long int* leniw) {
  *lenrw = 0;
  *leniw = static_cast<long int>(content(S).pivots.size()) + 3;
  return SUNLS_SUCCESS;
}

int free_solver(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<Content*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver make_block_diagonal_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  if (!is_block_diagonal_matrix(A)) {
    throw std::invalid_argument("block-diagonal solver: the matrix is not block-diagonal");
  }
  if (N_VGetLength(y) != block_diagonal_size(A)) {
    throw std::invalid_argument("block-diagonal solver: matrix and vector sizes differ");
  }
  auto c = std::make_unique<Content>();
  c->size = block_diagonal_size(A);
  c->block_size = block_diagonal_block_size(A);
  c->pivots.assign(static_cast<std::size_t>(c->size), 0);
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) throw std::bad_alloc();
  S->content = c.release();
  S->ops->gettype = get_type;
  S->ops->getid = get_id;
  S->ops->initialize = initialize;
  S->ops->setup = setup;
  S->ops->solve = solve;
  S->ops->lastflag = last_flag;
  S->ops->space = space;
  S->ops->free = free_solver;
  return S;
}

}  // namespace farm::plant

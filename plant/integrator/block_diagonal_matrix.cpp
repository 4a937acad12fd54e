#include "plant/integrator/block_diagonal_matrix.h"

#include <sundials/sundials_nvector.h>

#include <algorithm>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace farm::plant {

namespace {

struct Content {
  sunindextype size = 0;
  sunindextype block_size = 0;
  std::vector<realtype> data;  // size * block_size entries, zero-initialised
};

Content& content(SUNMatrix A) {
  return *static_cast<Content*>(A->content);
}

SUNMatrix_ID get_id(SUNMatrix) {
  return SUNMATRIX_CUSTOM;
}

SUNMatrix clone(SUNMatrix A);
void destroy(SUNMatrix A);

// Same shape, and made here (a custom matrix of some other kind has other content).
bool compatible(SUNMatrix A, SUNMatrix B) {
  return is_block_diagonal_matrix(A) && is_block_diagonal_matrix(B) &&
         content(A).size == content(B).size && content(A).block_size == content(B).block_size;
}

int zero(SUNMatrix A) {
  auto& d = content(A).data;
  std::fill(d.begin(), d.end(), 0.0);
  return SUNMAT_SUCCESS;
}

// B = A
int copy(SUNMatrix A, SUNMatrix B) {
  if (!compatible(A, B)) return SUNMAT_ILL_INPUT;
  content(B).data = content(A).data;  // same size: no allocation
  return SUNMAT_SUCCESS;
}

// A = c A + B
int scale_add(realtype c, SUNMatrix A, SUNMatrix B) {
  if (!compatible(A, B)) return SUNMAT_ILL_INPUT;
  auto& a = content(A).data;
  const auto& b = content(B).data;
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = c * a[i] + b[i];
  return SUNMAT_SUCCESS;
}

// A = c A + I (scaled first, then the one added, as the band matrix does)
int scale_add_identity(realtype c, SUNMatrix A) {
  Content& m = content(A);
  const sunindextype b = m.block_size;
  for (auto& v : m.data) v *= c;
  const sunindextype blocks = m.size / b;
  for (sunindextype k = 0; k < blocks; ++k) {
    realtype* block = m.data.data() + k * b * b;
    for (sunindextype j = 0; j < b; ++j) block[j * b + j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

// y = A x
int matvec(SUNMatrix A, N_Vector x, N_Vector y) {
  const Content& m = content(A);
  if (N_VGetLength(x) != m.size || N_VGetLength(y) != m.size) return SUNMAT_ILL_INPUT;
  const realtype* xd = N_VGetArrayPointer(x);
  realtype* yd = N_VGetArrayPointer(y);
  if (!xd || !yd || xd == yd) return SUNMAT_MEM_FAIL;
  const sunindextype b = m.block_size;
  for (sunindextype k = 0; k < m.size / b; ++k) {
    const realtype* block = m.data.data() + k * b * b;
    const realtype* xk = xd + k * b;
    realtype* yk = yd + k * b;
    for (sunindextype i = 0; i < b; ++i) yk[i] = 0.0;
    for (sunindextype j = 0; j < b; ++j) {
      for (sunindextype i = 0; i < b; ++i) yk[i] += block[j * b + i] * xk[j];
    }
  }
  return SUNMAT_SUCCESS;
}

int space(SUNMatrix A, long int* lenrw, long int* leniw) {
  *lenrw = static_cast<long int>(content(A).data.size());
  *leniw = 2;
  return SUNMAT_SUCCESS;
}

// Builds the matrix; returns nullptr if memory runs out (no exception crosses into SUNDIALS).
SUNMatrix create(sunindextype size, sunindextype block_size, SUNContext ctx) noexcept {
  SUNMatrix A = SUNMatNewEmpty(ctx);
  if (!A) return nullptr;
  try {
    auto c = std::make_unique<Content>();
    c->size = size;
    c->block_size = block_size;
    c->data.assign(static_cast<std::size_t>(size * block_size), 0.0);
    A->content = c.release();
  } catch (const std::bad_alloc&) {
    SUNMatFreeEmpty(A);
    return nullptr;
  }
  A->ops->getid = get_id;
  A->ops->clone = clone;
  A->ops->destroy = destroy;
  A->ops->zero = zero;
  A->ops->copy = copy;
  A->ops->scaleadd = scale_add;
  A->ops->scaleaddi = scale_add_identity;
  A->ops->matvec = matvec;
  A->ops->space = space;
  return A;
}

SUNMatrix clone(SUNMatrix A) {
  return create(content(A).size, content(A).block_size, A->sunctx);
}

void destroy(SUNMatrix A) {
  if (!A) return;
  delete static_cast<Content*>(A->content);
  A->content = nullptr;
  SUNMatFreeEmpty(A);
}

}  // namespace

SUNMatrix make_block_diagonal_matrix(sunindextype size, sunindextype block_size, SUNContext ctx) {
  if (block_size < 1 || size < 1 || size % block_size != 0) {
    throw std::invalid_argument("block-diagonal matrix: block size " + std::to_string(block_size) +
                                " does not divide the size " + std::to_string(size));
  }
  SUNMatrix A = create(size, block_size, ctx);
  if (!A) throw std::bad_alloc();
  return A;
}

bool is_block_diagonal_matrix(SUNMatrix A) {
  return A && A->ops && A->ops->clone == clone && A->content;
}

sunindextype block_diagonal_size(SUNMatrix A) {
  return content(A).size;
}

sunindextype block_diagonal_block_size(SUNMatrix A) {
  return content(A).block_size;
}

sunindextype block_diagonal_block_count(SUNMatrix A) {
  return content(A).size / content(A).block_size;
}

realtype* block_diagonal_block(SUNMatrix A, sunindextype k) {
  Content& m = content(A);
  return m.data.data() + k * m.block_size * m.block_size;
}

}  // namespace farm::plant

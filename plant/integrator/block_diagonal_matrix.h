#pragma once
// A SUNDIALS SUNMatrix that stores only the diagonal blocks of a block-diagonal matrix.
//
// What: an n x n matrix made of n / b dense b x b blocks on the diagonal and zeros elsewhere.
// The blocks sit one after the other in one contiguous array, each column-major (entry (i, j)
// of block k at data[k b^2 + j b + i]). It implements the SUNMatrix operations CVODE's linear
// solver interface (CVLS) uses: getid (SUNMATRIX_CUSTOM), clone, destroy, zero, copy, scaleadd,
// scaleaddi, matvec and space.
//
// Why: the Jacobian of a farm is block-diagonal with one 6 x 6 block per turbine (the turbines
// are uncoupled within a control step; the wind is an input). SUNDIALS' band matrix for it
// (half-width b - 1, plus b - 1 extra upper diagonals for the pivoting fill of band LU) stores
// 3 b - 2 entries per column (16 for b = 6), and its operations work on 2 b - 1 to 3 b - 2 of
// them, across turbine boundaries; this stores and touches b.
//
// Cost: n b doubles; every operation is O(n b).
//
// Requires: the matrix really is block-diagonal. Entries outside the blocks are not stored; a
// Jacobian with any coupling between blocks would be silently truncated.
#include <sundials/sundials_context.h>
#include <sundials/sundials_matrix.h>

namespace farm::plant {

// Throws std::invalid_argument unless block_size >= 1 and size is a positive multiple of it.
// The entries start at zero. Free it with SUNMatDestroy.
SUNMatrix make_block_diagonal_matrix(sunindextype size, sunindextype block_size, SUNContext ctx);

// True if A was made by make_block_diagonal_matrix (or cloned from one).
bool is_block_diagonal_matrix(SUNMatrix A);

// Only for a matrix for which is_block_diagonal_matrix holds.
sunindextype block_diagonal_size(SUNMatrix A);
sunindextype block_diagonal_block_size(SUNMatrix A);
sunindextype block_diagonal_block_count(SUNMatrix A);
// Block k, b x b column-major.
realtype* block_diagonal_block(SUNMatrix A, sunindextype k);

}  // namespace farm::plant

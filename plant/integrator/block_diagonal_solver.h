#pragma once
// A SUNDIALS direct SUNLinearSolver for block-diagonal matrices (block_diagonal_matrix.h).
//
// What: solves A x = b, A block-diagonal with n / b dense b x b blocks, by an LU factorisation
// with partial pivoting of every block (setup, in place in A, the way CVODE's band solver
// factors its matrix in place) and a forward and back substitution per block (solve). Type
// SUNLINEARSOLVER_DIRECT, so CVODE's linear solver interface treats it like its dense and band
// solvers: it keeps a saved J, forms I - gamma J in A and calls setup only when CVODE decides
// to update its Newton matrix.
//
// Why: CVODE's Newton matrix for a farm is I - gamma J with J block-diagonal, one 6 x 6 block per
// turbine (the turbines are uncoupled within a control step; the wind is an input). The band
// solver (half-width 5, 10 upper diagonals for the pivoting fill) works on 16 entries per
// column and across turbine boundaries; a block works on at most 6, and never leaves its block.
//
// Cost: a solve does b - 1 multiply-adds per unknown (the band solve 3 (b - 1): b - 1 below the
// diagonal, 2 (b - 1) above for the pivoting fill); a setup (b - 1)(2 b - 1) / 6 per unknown (55
// per 6 x 6 block); no work or storage outside the blocks. Both O(n), no allocation after
// construction.
//
// Numerics: the same arithmetic, in the same order, as SUNDIALS' band LU (SUNDlsMat_bandGBTRF /
// bandGBTRS) restricted to one block: pivot on the first largest |entry|, multipliers scaled by
// -1 / pivot, and the row update skipped where the pivot row holds an exact zero. On an exactly
// block-diagonal matrix the band solver only adds exact zeros besides that, so both give the
// same numbers (up to the sign of a zero); so does SUNDIALS' dense LU for a single block.
//
// Requires: A exactly block-diagonal (the turbines uncoupled within a step). Whatever coupling
// lies outside the blocks is not in the matrix and so not in the solve.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace farm::plant {

// A solver for systems with matrix A (made by make_block_diagonal_matrix) and vectors like y.
// Throws std::invalid_argument if A is not block-diagonal or its size differs from y's length.
// Free it with SUNLinSolFree.
SUNLinearSolver make_block_diagonal_solver(N_Vector y, SUNMatrix A, SUNContext ctx);

}  // namespace farm::plant

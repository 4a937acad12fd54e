#pragma once
// Difference-quotient Jacobian of a block-diagonal system, one column of every block at once.
//
// What: fills a block-diagonal matrix (block_diagonal_matrix.h) with J = df/dy at (t, y) by
// forward differences. Column c of every block is perturbed in the same call of f, because in a
// block-diagonal system y_{k b + c} moves only the rows of block k: b calls of f give the whole
// matrix, whatever the number of blocks.
//
// Why: CVODE's own difference-quotient Jacobians work only on its dense and band matrices. This
// is its band routine (cvLsBandDQJac) with the column groups taken as "column c of every block"
// instead of "every (2 m + 1)-th column": b calls of f instead of 2 b - 1 for a band of
// half-width b - 1 (6 against 11 for a farm's 6-state turbines).
//
// Numerics: the increment rule and arithmetic of cvLsDenseDQJac / cvLsBandDQJac (SUNDIALS 6):
//   inc_j = max(sqrt(uround) |y_j|, min_inc / ewt_j),
//   min_inc = 1000 |h| uround n ||f(t, y)||_wrms(ewt)   (1 if that norm is 0),
//   J_ij = (f_i(y + inc_j e_j) - f_i(y)) / inc_j, computed as (1 / inc_j) (f_i(..) - f_i(y)),
// with n the full system size. On an exactly block-diagonal f it gives the same numbers as the
// band routine. Inequality constraints (CVodeSetConstraints) are not handled.
//
// Cost: b calls of f and O(n b) arithmetic per Jacobian.
//
// Requires: f exactly block-diagonal (the turbines uncoupled within a step); a coupling between
// blocks would be lost, and worse, smeared into the wrong blocks' columns.
#include <cvode/cvode.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace farm::plant {

struct DqJacobianWork {
  N_Vector ytemp;  // work vectors shaped like y
  N_Vector ftemp;
};

// J: a block-diagonal matrix; fy = f(t, y); ewt: CVODE's current error weights; h: its current
// step. Returns f's flag if a call of f fails (nonzero), else 0.
int block_diagonal_dq_jacobian(CVRhsFn f, void* f_data, realtype t, N_Vector y, N_Vector fy,
                               N_Vector ewt, realtype h, SUNMatrix J, DqJacobianWork work);

}  // namespace farm::plant

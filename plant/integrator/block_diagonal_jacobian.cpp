#include "plant/integrator/block_diagonal_jacobian.h"

#include <cmath>

#include "plant/integrator/block_diagonal_matrix.h"

namespace farm::plant {

namespace {
constexpr realtype kMinIncMult = 1000.0;  // MIN_INC_MULT in cvode_ls.c
}  // namespace

int block_diagonal_dq_jacobian(CVRhsFn f, void* f_data, realtype t, N_Vector y, N_Vector fy,
                               N_Vector ewt, realtype h, SUNMatrix J, DqJacobianWork work) {
  const sunindextype n = block_diagonal_size(J);
  const sunindextype b = block_diagonal_block_size(J);
  const sunindextype blocks = block_diagonal_block_count(J);
  const realtype* y_data = N_VGetArrayPointer(y);
  const realtype* fy_data = N_VGetArrayPointer(fy);
  const realtype* ewt_data = N_VGetArrayPointer(ewt);
  const realtype* ftemp_data = N_VGetArrayPointer(work.ftemp);
  realtype* ytemp_data = N_VGetArrayPointer(work.ytemp);

  const realtype uround = SUN_UNIT_ROUNDOFF;
  const realtype srur = std::sqrt(uround);
  const realtype fnorm = N_VWrmsNorm(fy, ewt);
  const realtype min_inc =
      fnorm != 0.0 ? kMinIncMult * std::abs(h) * uround * static_cast<realtype>(n) * fnorm : 1.0;
  const auto increment = [&](sunindextype j) {  // SUNMAX(srur |y_j|, min_inc / ewt_j)
    const realtype relative = srur * std::abs(y_data[j]);
    const realtype floor = min_inc / ewt_data[j];
    return relative > floor ? relative : floor;
  };

  N_VScale(1.0, y, work.ytemp);
  for (sunindextype c = 0; c < b; ++c) {
    for (sunindextype k = 0; k < blocks; ++k) ytemp_data[k * b + c] += increment(k * b + c);
    const int flag = f(t, work.ytemp, work.ftemp, f_data);
    if (flag != 0) return flag;
    for (sunindextype k = 0; k < blocks; ++k) {
      const sunindextype j = k * b + c;
      ytemp_data[j] = y_data[j];
      const realtype inc_inv = 1.0 / increment(j);
      realtype* column = block_diagonal_block(J, k) + c * b;
      const sunindextype row0 = k * b;
      for (sunindextype i = 0; i < b; ++i) {
        column[i] = inc_inv * (ftemp_data[row0 + i] - fy_data[row0 + i]);
      }
    }
  }
  return 0;
}

}  // namespace farm::plant

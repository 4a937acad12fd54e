#pragma once
// Sampling primitives shared by the single-turbine and the farm turbulence generators, so that
// one turbine of a farm gets exactly the single-turbine series (tested bit for bit).
//
//  * sample count K + 1, K = ceil(duration / dt), forgiving the rounding of ratios like 600 / 0.1;
//  * uniform [0, 1) from the top 53 bits of std::mt19937_64 (the same on every platform);
//  * a uniform phase as a uniform point in the unit disk (rejection): cos = cx / norm,
//    sin = sy / norm, without libm trigonometry.
#include <fftw3.h>

#include <cstddef>
#include <random>

namespace farm::plant {

inline constexpr std::size_t kMaxTurbulenceSamples = std::size_t{1} << 24;

// Throws std::invalid_argument "<parameters>.duration_s: ..." for too many samples.
std::size_t turbulence_sample_count(double duration_s, double dt_s, const char* parameters);

inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

struct PhasePoint {
  double cx, sy, norm;
};

PhasePoint draw_phase(std::mt19937_64& rng);

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};

}  // namespace farm::plant

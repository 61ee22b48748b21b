// Seeded unit Gaussian noise for tests and benchmarks (std::mt19937_64, N(0, 1)).
//   std::vector<double> x = testing::GaussianNoise(4096, 7);
#pragma once

#include <cstddef>
#include <random>
#include <vector>

namespace rcbench::testing {

inline std::vector<double> GaussianNoise(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d;
  std::vector<double> x(n);
  for (double& v : x) v = d(rng);
  return x;
}

}  // namespace rcbench::testing

// The seeded random streams of the faults in the loop (fault_model.hpp).
#include "lcform/core/fault_model.hpp"

#include <cmath>

namespace lcform {

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

void FaultRng::normal_pair(double* a, double* b) {
  // 1 - u is in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * kPi * u2;
  *a = r * std::cos(phi);
  *b = r * std::sin(phi);
}

std::uint64_t fault_stream_seed(std::uint64_t seed, std::uint64_t purpose, std::uint64_t robot) {
  return splitmix64(splitmix64(splitmix64(seed) ^ purpose) ^ robot);
}

}  // namespace lcform

#pragma once
// Sobol' low-discrepancy sequence in up to 21 dimensions, with an optional random digital shift.
//
// Construction: Bratley & Fox (ACM TOMS 14, 1988, Algorithm 659) with the Gray-code ordering of
// Antonov & Saleev; direction numbers from S. Joe and F. Y. Kuo, "Constructing Sobol sequences
// with better two-dimensional projections", SIAM J. Sci. Comput. 30 (2008) 2635-2654, file
// new-joe-kuo-6.21201 (https://web.maths.unsw.edu.au/~fkuo/sobol/), dimensions 2-21.
//
// The digital shift XORs every coordinate with a seeded random 32-bit word: each 1-D projection
// stays stratified and every (t, m, s)-net stays a net, but the point set no longer starts at
// the corner 0 and differs from seed to seed.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace simtune::optimizer_support {

class SobolSequence {
 public:
  static constexpr std::size_t kMaxDimensions = 21;
  static constexpr int kBits = 32;

  // Throws std::invalid_argument when dimensions is 0 or above kMaxDimensions.
  explicit SobolSequence(std::size_t dimensions);
  SobolSequence(std::size_t dimensions, std::uint64_t shift_seed);  // digitally shifted

  [[nodiscard]] std::size_t dimensions() const { return dims_; }
  [[nodiscard]] std::uint64_t index() const { return index_; }  // points generated so far
  // Writes the next point (in [0, 1)^d) into `out` (size d). No allocation.
  void next(double* out);
  std::vector<double> next();

 private:
  std::size_t dims_;
  std::uint64_t index_ = 0;
  std::vector<std::array<std::uint32_t, kBits>> directions_;  // V[j][k] for bit k (0-based)
  std::vector<std::uint32_t> state_;                          // current Gray-code integer
  std::vector<std::uint32_t> shift_;
};

}  // namespace simtune::optimizer_support

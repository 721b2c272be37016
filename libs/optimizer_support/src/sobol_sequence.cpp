#include "sobol_sequence.hpp"

#include <bit>
#include <random>
#include <stdexcept>
#include <string>

namespace simtune::optimizer_support {
namespace {

// One row of new-joe-kuo-6.21201: degree s of the primitive polynomial, its interior coefficients
// a (bit k-1 of a is the coefficient of x^(s-k)), and the initial direction integers m_1..m_s.
struct JoeKuoRow {
  unsigned degree;
  unsigned coefficients;
  std::array<std::uint32_t, 7> m;
};

// Dimensions 2..21 (dimension 1 is van der Corput and needs no row).
constexpr std::array<JoeKuoRow, 20> kJoeKuo{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
}};

constexpr int kBits = SobolSequence::kBits;

std::array<std::uint32_t, kBits> directions_for(std::size_t dim) {
  std::array<std::uint32_t, kBits> v{};
  if (dim == 0) {
    for (int k = 0; k < kBits; ++k) v[k] = std::uint32_t{1} << (kBits - 1 - k);
    return v;
  }
  const JoeKuoRow& row = kJoeKuo[dim - 1];
  const int s = static_cast<int>(row.degree);
  for (int k = 0; k < s && k < kBits; ++k) v[k] = row.m[k] << (kBits - 1 - k);
  // Recurrence (Bratley & Fox eq. 2 in shifted form):
  // v_k = v_{k-s} ^ (v_{k-s} >> s) ^ sum_{i=1}^{s-1} a_i v_{k-i}.
  for (int k = s; k < kBits; ++k) {
    std::uint32_t value = v[k - s] ^ (v[k - s] >> s);
    for (int i = 1; i < s; ++i)
      if ((row.coefficients >> (s - 1 - i)) & 1u) value ^= v[k - i];
    v[k] = value;
  }
  return v;
}

}  // namespace

SobolSequence::SobolSequence(std::size_t dimensions) : dims_(dimensions) {
  if (dimensions == 0 || dimensions > kMaxDimensions)
    throw std::invalid_argument("Sobol sequence supports 1.." + std::to_string(kMaxDimensions) +
                                " dimensions, asked for " + std::to_string(dimensions));
  directions_.reserve(dims_);
  for (std::size_t j = 0; j < dims_; ++j) directions_.push_back(directions_for(j));
  state_.assign(dims_, 0);
  shift_.assign(dims_, 0);
}

SobolSequence::SobolSequence(std::size_t dimensions, std::uint64_t shift_seed)
    : SobolSequence(dimensions) {
  std::mt19937_64 rng(shift_seed);
  for (auto& s : shift_) s = static_cast<std::uint32_t>(rng() >> 32);
}

void SobolSequence::next(double* out) {
  if (index_ > 0) {
    // Gray-code step: flip the direction number of the lowest zero bit of (index - 1).
    const auto bit = static_cast<std::size_t>(std::countr_one(index_ - 1));
    if (bit >= static_cast<std::size_t>(kBits))
      throw std::length_error("Sobol sequence exhausted (2^32 points)");
    for (std::size_t j = 0; j < dims_; ++j) state_[j] ^= directions_[j][bit];
  }
  constexpr double kScale = 1.0 / 4294967296.0;  // 2^-32
  for (std::size_t j = 0; j < dims_; ++j)
    out[j] = static_cast<double>(state_[j] ^ shift_[j]) * kScale;
  ++index_;
}

std::vector<double> SobolSequence::next() {
  std::vector<double> out(dims_);
  next(out.data());
  return out;
}

}  // namespace simtune::optimizer_support

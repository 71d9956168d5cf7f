#include "optim/sobol.h"

#include <array>
#include <random>
#include <stdexcept>
#include <string>

namespace pistonopt {
namespace {

constexpr int kBits = 32;

// new-joe-kuo-6.21201, dimensions 2 to 21: degree s of the primitive
// polynomial, its coefficients a, initial direction numbers m_1 .. m_s.
struct DirectionEntry {
  unsigned s;
  unsigned a;
  std::array<std::uint32_t, 7> m;
};
constexpr std::array<DirectionEntry, kSobolMaxDimension - 1> kJoeKuo = {{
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

// Direction numbers V_1 .. V_32 (index 0 .. 31), left-aligned in 32 bits.
std::array<std::uint32_t, kBits> direction_numbers(std::size_t dimension_index) {
  std::array<std::uint32_t, kBits> v{};
  if (dimension_index == 0) {
    for (int k = 0; k < kBits; ++k) v[k] = std::uint32_t{1} << (kBits - 1 - k);
    return v;
  }
  const DirectionEntry& e = kJoeKuo[dimension_index - 1];
  const unsigned s = e.s;
  for (unsigned k = 0; k < s; ++k) v[k] = e.m[k] << (kBits - 1 - k);
  for (unsigned k = s; k < kBits; ++k) {
    v[k] = v[k - s] ^ (v[k - s] >> s);
    for (unsigned l = 1; l < s; ++l) {
      if ((e.a >> (s - 1 - l)) & 1u) v[k] ^= v[k - l];
    }
  }
  return v;
}

// Uniform in [0, 1) from the top 53 bits.
double unit_double(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<std::vector<double>> sobol_points(std::size_t count, std::size_t dimension,
                                              std::uint64_t seed) {
  if (dimension < 1 || dimension > kSobolMaxDimension) {
    throw std::invalid_argument("sobol_points: dimension = " + std::to_string(dimension) +
                                " (allowed 1 to " + std::to_string(kSobolMaxDimension) + ")");
  }
  if (count > (std::size_t{1} << kBits)) {
    throw std::invalid_argument("sobol_points: count = " + std::to_string(count) +
                                " (at most 2^32)");
  }
  std::mt19937_64 rng(seed);
  std::vector<std::array<std::uint32_t, kBits>> v(dimension);
  std::vector<std::uint32_t> shift(dimension);
  for (std::size_t j = 0; j < dimension; ++j) {
    v[j] = direction_numbers(j);
    shift[j] = static_cast<std::uint32_t>(rng() >> 32);
  }
  std::vector<std::vector<double>> points(count, std::vector<double>(dimension));
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = 0; j < dimension; ++j) {
      std::uint32_t bits = shift[j];
      for (int k = 0; k < kBits; ++k) {
        if ((i >> k) & 1u) bits ^= v[j][k];
      }
      points[i][j] = (static_cast<double>(bits) + 0.5) * 0x1.0p-32;
    }
  }
  return points;
}

std::vector<std::vector<double>> latin_hypercube_points(std::size_t count, std::size_t dimension,
                                                        std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::vector<double>> points(count, std::vector<double>(dimension));
  std::vector<std::size_t> strata(count);
  for (std::size_t j = 0; j < dimension; ++j) {
    for (std::size_t i = 0; i < count; ++i) strata[i] = i;
    for (std::size_t i = count; i > 1; --i) {
      const std::size_t r = static_cast<std::size_t>(rng() % i);
      std::swap(strata[i - 1], strata[r]);
    }
    for (std::size_t i = 0; i < count; ++i) {
      points[i][j] =
          (static_cast<double>(strata[i]) + unit_double(rng)) / static_cast<double>(count);
    }
  }
  return points;
}

std::vector<std::vector<double>> space_filling_points(std::size_t count, std::size_t dimension,
                                                      std::uint64_t seed) {
  if (dimension <= kSobolMaxDimension) return sobol_points(count, dimension, seed);
  return latin_hypercube_points(count, dimension, seed);
}

}  // namespace pistonopt

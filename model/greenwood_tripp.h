// Greenwood & Tripp (1970/71) asperity contact of two nominally flat rough
// surfaces with Gaussian summit heights:
//   p_c(h) = K E' F_{5/2}(h / sigma),  K = (16 sqrt(2) / 15) pi (sigma eta beta)^2 sqrt(sigma /
//   beta) F_n(x) = (1 / sqrt(2 pi)) int_x^inf (s - x)^n exp(-s^2 / 2) ds
// F_{5/2} is tabulated by quadrature (compiled in): ln F_{5/2} is interpolated by cubic
// Hermite splines using the exact derivative dF_n/dx = -n F_{n-1}, and the
// exponential of the interpolant is taken relative to the tabulated value at the
// interval's start (a short Taylor series, no call); it accepts any real
// argument (negative h: interpenetration). The popular power-law fit
// 4.4086e-5 (4 - x)^6.804 is not used: it is 74 % low at x = 3.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pistonopt {

// F_n(x) by adaptive quadrature (slow; reference values and table construction).
double greenwood_tripp_integral(double n, double x);

// Fast F_{5/2}(x) and its derivative, from a precomputed table.
struct GtValue {
  double value = 0.0;       // F_{5/2}(x)
  double derivative = 0.0;  // dF_{5/2}/dx (= -(5/2) F_{3/2}(x))
};
GtValue greenwood_tripp_f52(double x);

namespace gt_detail {

// The table: F_{5/2} at x_i = kTableMin + i kTableStep and, per interval, the
// cubic Hermite interpolant of r(u) = ln F_{5/2}(x_i + u kTableStep) - ln F_{5/2}(x_i)
// on u in [0, 1]: r = u (c1 + u (c2 + u c3)).
constexpr double kTableMin = -12.0;
constexpr double kTableMax = 12.0;
constexpr double kTableStep = 0.01;
constexpr double kInverseStep = 100.0;    // 1 / kTableStep
constexpr std::size_t kTableSize = 2401;  // (kTableMax - kTableMin) / kTableStep + 1
struct Interval {
  double value = 0.0;  // F_{5/2}(x_i)
  double c1 = 0.0, c2 = 0.0, c3 = 0.0;
};
// kTableSize - 1 intervals: constant data compiled from
// model/greenwood_tripp_table.cc, which holds build_f52_table()'s values bit for
// bit (tests/greenwood_tripp_test.cc checks it and writes the file anew when
// the quadrature or the grid changes).
const Interval* f52_table();
// The table computed by quadrature (about 25 ms).
std::vector<Interval> build_f52_table();

// F_{5/2}(x) and dF_{5/2}/dx for x in [kTableMin, kTableMax]: F = F(x_i) exp(r) with
// |r| <= kTableStep max|d ln F / dx| < 0.125, exp(r) by its Taylor series to r^8
// (remainder < 0.125^9 / 9! = 2e-14 relative).
inline GtValue f52_in_table(const Interval* table, double x) {
  const double s = (x - kTableMin) * kInverseStep;
  const auto i = std::min(static_cast<std::size_t>(s), kTableSize - 2);
  const double u = s - static_cast<double>(i);
  const Interval& t = table[i];
  const double r = u * (t.c1 + u * (t.c2 + u * t.c3));
  const double dr_du = t.c1 + u * (2.0 * t.c2 + 3.0 * u * t.c3);
  double e = 1.0 / 40320.0;
  e = e * r + 1.0 / 5040.0;
  e = e * r + 1.0 / 720.0;
  e = e * r + 1.0 / 120.0;
  e = e * r + 1.0 / 24.0;
  e = e * r + 1.0 / 6.0;
  e = e * r + 0.5;
  e = e * r + 1.0;
  e = e * r + 1.0;
  const double value = t.value * e;
  return {value, value * dr_du * kInverseStep};
}

}  // namespace gt_detail

struct AsperityOptions {
  double sigma_m = 0.36e-6;              // combined rms roughness sigma [m]
  double sigma_eta_beta = 0.04;          // roughness parameter sigma*eta*beta [-]
  double sigma_over_beta = 1e-3;         // sigma / beta [-]
  double composite_modulus_Pa = 2.2e11;  // E' [Pa]

  // Throws std::invalid_argument naming the offending field.
  void validate() const;
};

class AsperityContact {
 public:
  // Gap beyond which the contact pressure is taken as zero [sigma]: F_5/2(8) < 3e-16.
  static constexpr double kNoContactGap = 8.0;

  explicit AsperityContact(const AsperityOptions& options);

  // Contact pressure p_c [Pa] at gap h [m] (any sign) and dp_c/dh [Pa/m].
  struct Value {
    double pressure_Pa = 0.0;
    double derivative_Pa_per_m = 0.0;
  };
  // Inline, without calls in the contact range of the table: most nodes of a
  // lubricated piston are beyond kNoContactGap or in that range.
  Value evaluate(double gap_m) const {
    const double x = gap_m * inverse_sigma_;
    // Beyond h = 8 sigma, F_5/2 < 3e-16 and p_c < 2e-8 Pa for any realistic K E':
    // treated as no contact (saves the table lookup on every well-lubricated node).
    if (x > kNoContactGap) return {};
    if (!(x >= gt_detail::kTableMin)) return deep_overlap(x);  // and NaN: throws
    const GtValue f = gt_detail::f52_in_table(table_, x);
    return {k_e_ * f.value, k_e_ * inverse_sigma_ * f.derivative};
  }

  double coefficient_Pa() const { return k_e_; }  // K E' [Pa]
  double sigma_m() const { return sigma_; }

 private:
  Value deep_overlap(double x) const;  // p_c at gap x = h / sigma < kTableMin (or NaN)

  double k_e_ = 0.0;
  double sigma_ = 0.0, inverse_sigma_ = 0.0;  // [m], [1/m]
  const gt_detail::Interval* table_ = nullptr;
};

}  // namespace pistonopt

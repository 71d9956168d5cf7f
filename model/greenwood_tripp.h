// Greenwood & Tripp (1970/71) asperity contact of two nominally flat rough
// surfaces with Gaussian summit heights:
//   p_c(h) = K E' F_{5/2}(h / sigma),  K = (16 sqrt(2) / 15) pi (sigma eta beta)^2 sqrt(sigma /
//   beta) F_n(x) = (1 / sqrt(2 pi)) int_x^inf (s - x)^n exp(-s^2 / 2) ds
// F_{5/2} is tabulated once by quadrature and interpolated by cubic Hermite
// splines using the exact derivative dF_n/dx = -n F_{n-1}; it accepts any real
// argument (negative h: interpenetration). The popular power-law fit
// 4.4086e-5 (4 - x)^6.804 is not used: it is 74 % low at x = 3.
#pragma once

namespace pistonopt {

// F_n(x) by adaptive quadrature (slow; reference values and table construction).
double greenwood_tripp_integral(double n, double x);

// Fast F_{5/2}(x) and its derivative, from a table built on first use.
struct GtValue {
  double value = 0.0;       // F_{5/2}(x)
  double derivative = 0.0;  // dF_{5/2}/dx (= -(5/2) F_{3/2}(x))
};
GtValue greenwood_tripp_f52(double x);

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
  // Inline: most nodes of a lubricated piston are beyond kNoContactGap, and the
  // test alone then costs no call.
  Value evaluate(double gap_m) const {
    const double x = gap_m / sigma_;
    // Beyond h = 8 sigma, F_5/2 < 3e-16 and p_c < 2e-8 Pa for any realistic K E':
    // treated as no contact (saves the table lookup on every well-lubricated node).
    if (x > kNoContactGap) return {};
    return in_contact(x);
  }

  double coefficient_Pa() const { return k_e_; }  // K E' [Pa]
  double sigma_m() const { return sigma_; }

 private:
  Value in_contact(double x) const;  // p_c at gap x = h / sigma <= kNoContactGap

  double k_e_ = 0.0;
  double sigma_ = 0.0;
};

}  // namespace pistonopt

#pragma once
/// \file controller_power.hpp
/// The fixed power x^(-q) of the adaptive integrator's step-size controller (integrator.hpp),
/// computed by table look-ups instead of std::pow.

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace cliffhop::dynamics::detail {

/// x^(-q) for a fixed exponent q, |q| <= 1/8, and x in [1e-300, 1e300], to within 2e-9
/// (relative), by three table look-ups and a cubic, without division: for the step-size
/// controller, whose result the next step waits for (a chain about half as long as 2^(-q log2 x)
/// by polynomial approximations of log2 and exp2, which it replaced). With x = 2^e m, m in [1, 2),
/// e + 1024 = 32 a + b and c_j the middle of the part j of [1, 2) cut in 32 that holds m:
/// x^(-q) = 2^(-q (32 a - 1024)) 2^(-q b) c_j^(-q) (1 + t)^(-q), t = m / c_j - 1, |t| <= 1/64,
/// the first three from tables made for q, the last its binomial series to t^3.
class ControllerPower {
 public:
  ControllerPower() = default;
  explicit ControllerPower(double q) {
    for (std::size_t a = 0; a < kHi; ++a) {
      hi_[a] = std::exp2(-q * 32.0 * (static_cast<double>(a) - 32.0));
    }
    for (std::size_t b = 0; b < kLo; ++b) lo_[b] = std::exp2(-q * static_cast<double>(b));
    for (std::size_t j = 0; j < kMid; ++j) {
      inv_[j] = 1.0 / (1.0 + (static_cast<double>(j) + 0.5) / 32.0);
      mid_[j] = std::pow(inv_[j], q);  // c_j^(-q) for c_j = 1 / inv_[j] as rounded
    }
    c1_ = -q;
    c2_ = q * (q + 1.0) / 2.0;
    c3_ = -q * (q + 1.0) * (q + 2.0) / 6.0;
  }

  /// x^(-q) for x in [1e-300, 1e300]. Always inlined: a call would lengthen the chain.
  [[nodiscard, gnu::always_inline]] inline double operator()(double x) const noexcept {
    const auto ix = std::bit_cast<std::uint64_t>(x);
    const auto e1024 = static_cast<std::size_t>(ix >> 52) + 1;  // e + 1024, x > 0
    const auto j = static_cast<std::size_t>(ix >> 47) & (kMid - 1);
    const double m = std::bit_cast<double>((ix & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
    const double t = m * inv_[j] - 1.0;
    const double t2 = t * t;
    const double p = (1.0 + c1_ * t) + t2 * (c2_ + c3_ * t);
    return (hi_[e1024 >> 5] * lo_[e1024 & (kLo - 1)]) * (mid_[j] * p);
  }

 private:
  static constexpr std::size_t kHi = 64;
  static constexpr std::size_t kLo = 32;
  static constexpr std::size_t kMid = 32;
  double hi_[kHi]{};
  double lo_[kLo]{};
  double inv_[kMid]{};
  double mid_[kMid]{};
  double c1_{0.0};
  double c2_{0.0};
  double c3_{0.0};
};

/// The ControllerPower of exponent \p q, made once per q for the whole program (its tables
/// cost some 100 calls of std::exp2 and std::pow; an integrator is often made for one short
/// solve) and never freed. Thread-safe. Never inlined (once per integrator; see
/// Dopri5::integrate() on GCC's inlining budgets).
[[nodiscard, gnu::noinline]] inline const ControllerPower* sharedControllerPower(double q) {
  static std::mutex mutex;
  static std::vector<std::pair<double, std::unique_ptr<const ControllerPower>>> made;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [made_q, power] : made) {
    if (made_q == q) return power.get();
  }
  made.emplace_back(q, std::make_unique<const ControllerPower>(q));
  return made.back().second.get();
}

}  // namespace cliffhop::dynamics::detail

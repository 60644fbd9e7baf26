#pragma once
// Random numbers that are the same on every machine for a given seed.
// std::mt19937_64 is specified bit for bit by the standard, but the
// standard distributions are not (libstdc++ and libc++ differ), so the
// distributions gmaw needs are written here on top of it.

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace gmaw {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  // Uniform on [0, 1) with 53 random bits.
  double Uniform() {
    return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
  }
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Standard normal by the Marsaglia polar method: +, *, sqrt (exact in
  // IEEE 754) and log (glibc's is correctly rounded in practice), so the
  // same seed gives the same numbers wherever the project builds.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * factor;
    has_spare_ = true;
    return u * factor;
  }
  double Normal(double mean, double standard_deviation) {
    return mean + standard_deviation * Normal();
  }

  // Log-normal with the given mean and standard deviation of the variable
  // itself (not of its logarithm): sigma^2 = ln(1 + (sd/mean)^2),
  // mu = ln(mean) - sigma^2/2.
  double LogNormal(double mean, double standard_deviation) {
    const double sigma2 =
        std::log1p((standard_deviation / mean) * (standard_deviation / mean));
    const double mu = std::log(mean) - 0.5 * sigma2;
    return std::exp(mu + std::sqrt(sigma2) * Normal());
  }

  // The engine, for code that needs raw bits.
  std::mt19937_64& engine() { return engine_; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Standard normal draws by the ziggurat method (Marsaglia and Tsang 2000,
// in Doornik's 2005 form with 128 layers) on gmaw::Random's engine, for the
// acquisition noise (two draws per logged sample). One engine draw and a
// table look-up serve 98.8 % of the draws; the polar method of
// Random::Normal needs a logarithm and a square root per pair, which alone
// would hold the simulator under 20 million samples per second. Like
// Random, it uses only +, *, comparisons and (in the rare wedge and tail)
// exp and log, so the same seed gives the same numbers wherever the
// project builds.
class ZigguratNormal {
 public:
  ZigguratNormal() {
    double f = std::exp(-0.5 * kR * kR);
    x_[0] = kV / f;  // the bottom layer: the base strip and the tail
    x_[1] = kR;
    x_[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
      x_[i] = std::sqrt(-2.0 * std::log(kV / x_[i - 1] + f));
      f = std::exp(-0.5 * x_[i] * x_[i]);
    }
    for (int i = 0; i < kLayers; ++i) ratio_[i] = x_[i + 1] / x_[i];
  }

  double operator()(Random& random) const {
    for (;;) {
      const std::uint64_t bits = random.engine()();
      // The top 53 bits give u in [-1, 1), the low 7 the layer.
      const double u =
          2.0 * (static_cast<double>(bits >> 11) * 0x1.0p-53) - 1.0;
      const auto i = static_cast<int>(bits & 0x7F);
      if (std::abs(u) < ratio_[i]) return u * x_[i];
      if (i == 0) return Tail(random, u < 0);
      const double x = u * x_[i];
      const double f0 = std::exp(-0.5 * (x_[i] * x_[i] - x * x));
      const double f1 = std::exp(-0.5 * (x_[i + 1] * x_[i + 1] - x * x));
      if (f1 + random.Uniform() * (f0 - f1) < 1.0) return x;
    }
  }

 private:
  static constexpr int kLayers = 128;
  static constexpr double kR = 3.442619855899;       // where the tail begins
  static constexpr double kV = 9.91256303526217e-3;  // each layer's area

  // Marsaglia's tail beyond kR.
  static double Tail(Random& random, bool negative) {
    double x, y;
    do {
      x = std::log(1.0 - random.Uniform()) / kR;  // 1 - U lies in (0, 1]
      y = std::log(1.0 - random.Uniform());
    } while (-2.0 * y < x * x);
    return negative ? x - kR : kR - x;
  }

  std::array<double, kLayers + 1> x_{};
  std::array<double, kLayers> ratio_{};
};

}  // namespace gmaw

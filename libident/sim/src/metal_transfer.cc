#include "gmaw/sim/metal_transfer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gmaw {

namespace {

[[noreturn]] void Invalid(std::string_view name, const std::string& detail) {
  throw std::invalid_argument("metal transfer: " + std::string(name) + ": " +
                              detail);
}

std::string Values(std::initializer_list<std::pair<const char*, double>> v) {
  std::ostringstream out;
  const char* separator = "";
  for (const auto& [key, value] : v) {
    out << separator << key << " = " << value;
    separator = ", ";
  }
  return out.str();
}

bool Finite(double x) { return std::isfinite(x); }

// The nearest instant after t0 when rounding put a crossing at t0 itself.
double After(double t0, double t) {
  return t > t0 ? t : std::nextafter(t0, std::numeric_limits<double>::infinity());
}

}  // namespace

void LogNormalLaw::Validate(std::string_view name) const {
  if (!(Finite(mean) && mean > 0 && Finite(sd) && sd >= 0)) {
    Invalid(name, Values({{"mean", mean}, {"sd", sd}}) +
                      ": needs mean > 0 and sd >= 0");
  }
}

double LogNormalLaw::Draw(Random& random) const {
  return sd == 0 ? mean : random.LogNormal(mean, sd);
}

void DurationLaw::Validate(std::string_view name) const {
  if (!(Finite(mean_s) && mean_s > 0 && Finite(sd_s) && sd_s >= 0 &&
        Finite(min_s) && Finite(max_s) && min_s >= 0 && min_s < max_s)) {
    Invalid(name, Values({{"mean_s", mean_s},
                          {"sd_s", sd_s},
                          {"min_s", min_s},
                          {"max_s", max_s}}) +
                      ": needs mean_s > 0, sd_s >= 0, 0 <= min_s < max_s");
  }
}

double DurationLaw::Draw(Random& random) const {
  const double t = sd_s == 0 ? mean_s : random.LogNormal(mean_s, sd_s);
  return std::clamp(t, min_s, max_s);
}

void RenewalTransferOptions::Validate() const {
  arc.Validate("renewal arc duration");
  short_circuit.Validate("renewal short-circuit duration");
}

void CoupledTransferOptions::Validate() const {
  if (!(Finite(wire_feed_m_per_s) && wire_feed_m_per_s > 0 &&
        Finite(melting_m_per_A_s) && melting_m_per_A_s >= 0)) {
    Invalid("coupled wire", Values({{"wire_feed_m_per_s", wire_feed_m_per_s},
                                    {"melting_m_per_A_s", melting_m_per_A_s}}) +
                                ": needs v_feed > 0 and k_melt >= 0");
  }
  pinch_threshold_A2_s.Validate("coupled pinch threshold");
  gap_m.Validate("coupled gap");
  const auto check_limits = [](const char* name, double lo, double hi) {
    if (!(Finite(lo) && Finite(hi) && lo >= 0 && lo < hi)) {
      Invalid(name, Values({{"min_s", lo}, {"max_s", hi}}) +
                        ": needs 0 <= min_s < max_s");
    }
  };
  check_limits("coupled short-circuit limits", min_short_circuit_s,
               max_short_circuit_s);
  check_limits("coupled arc limits", min_arc_s, max_arc_s);
}

const char* TransferModelName(TransferModel model) {
  return model == TransferModel::kRenewal ? "renewal" : "coupled";
}

void MetalTransferOptions::Validate() const {
  if (model == TransferModel::kRenewal) {
    renewal.Validate();
  } else {
    coupled.Validate();
  }
}

void MetalTransfer::Begin(Phase phase, double t_s, double current_A) {
  if (!Finite(t_s) || !Finite(current_A)) {
    throw std::invalid_argument("metal transfer: BeginPhase(" +
                                std::to_string(t_s) + " s, " +
                                std::to_string(current_A) + " A): not finite");
  }
  phase_ = phase;
  phase_start_s_ = t_s;
  last_t_s_ = t_s;
  last_current_A_ = current_A;
  active_ = true;
}

void MetalTransfer::CheckAdvance(double t_s) const {
  if (!active_) {
    throw std::logic_error(
        "metal transfer: Advance without a phase begun (call BeginPhase after "
        "a phase ends)");
  }
  if (!(t_s >= last_t_s_)) {
    throw std::logic_error("metal transfer: Advance to t = " +
                           std::to_string(t_s) + " s before the last t = " +
                           std::to_string(last_t_s_) + " s");
  }
}

// ---------------------------------------------------------------- renewal

RenewalTransfer::RenewalTransfer(const RenewalTransferOptions& options,
                                 std::uint64_t seed)
    : options_((options.Validate(), options)), random_(seed) {}

void RenewalTransfer::BeginPhase(Phase phase, double t_s, double current_A) {
  Begin(phase, t_s, current_A);
  const DurationLaw& law =
      phase == Phase::kArc ? options_.arc : options_.short_circuit;
  phase_end_s_ = t_s + law.Draw(random_);
}

std::optional<double> RenewalTransfer::Advance(double t_s, double current_A) {
  CheckAdvance(t_s);
  const double t0 = last_t_s_;
  last_t_s_ = t_s;
  last_current_A_ = current_A;
  if (phase_end_s_ > t_s) return std::nullopt;
  active_ = false;
  return After(t0, phase_end_s_);
}

// ---------------------------------------------------------------- coupled

CoupledTransfer::CoupledTransfer(const CoupledTransferOptions& options,
                                 std::uint64_t seed)
    : options_((options.Validate(), options)), random_(seed) {}

void CoupledTransfer::BeginPhase(Phase phase, double t_s, double current_A) {
  Begin(phase, t_s, current_A);
  threshold_ = phase == Phase::kShortCircuit
                   ? options_.pinch_threshold_A2_s.Draw(random_)
                   : options_.gap_m.Draw(random_);
  integral_ = 0.0;
}

double CoupledTransfer::IntegralOverStep(double i0, double i1,
                                         double h) const {
  if (phase_ == Phase::kShortCircuit) {
    return h * (i0 * i0 + i0 * i1 + i1 * i1) / 3.0;
  }
  return h * (options_.wire_feed_m_per_s -
              options_.melting_m_per_A_s * 0.5 * (i0 + i1));
}

namespace {

// Smallest u in (0, h] with a u + b u^2 / 2 = delta (delta > 0), if any:
// the gap integral along a linear current is a quadratic in time.
std::optional<double> FirstQuadraticCrossing(double a, double b, double delta,
                                             double h) {
  double best = std::numeric_limits<double>::infinity();
  if (b == 0) {
    if (a > 0) best = delta / a;
  } else {
    const double A = 0.5 * b;
    const double discriminant = a * a + 2.0 * b * delta;
    if (discriminant < 0) return std::nullopt;
    const double q = -0.5 * (a + std::copysign(std::sqrt(discriminant), a));
    for (const double root : {q / A, q != 0 ? -delta / q : -1.0}) {
      if (root > 0 && root < best) best = root;
    }
  }
  if (best <= h) return best;
  return std::nullopt;
}

// The u in (0, h] where i0^2 u + i0 s u^2 + s^2 u^3 / 3 = delta: the pinch
// integral along a linear current is monotone, so Newton's method kept
// inside a shrinking bracket converges from any start.
double PinchCrossing(double i0, double s, double delta, double h) {
  const auto f = [&](double u) {
    return u * (i0 * i0 + u * (i0 * s + u * s * s / 3.0)) - delta;
  };
  double lo = 0.0, hi = h;
  double u = h * 0.5;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double value = f(u);
    if (value > 0) hi = u; else lo = u;
    const double current = i0 + s * u;
    const double slope = current * current;
    double next = slope > 0 ? u - value / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) <= 1e-15 * h || hi - lo <= 1e-15 * h) return next;
    u = next;
  }
  return u;
}

}  // namespace

std::optional<double> CoupledTransfer::Crossing(double t0, double i0,
                                                double t1, double i1) const {
  const double h = t1 - t0;
  if (h <= 0) return std::nullopt;
  const double s = (i1 - i0) / h;
  const double delta = threshold_ - integral_;
  if (phase_ == Phase::kShortCircuit) {
    if (integral_ + IntegralOverStep(i0, i1, h) < threshold_) return std::nullopt;
    return t0 + PinchCrossing(i0, s, delta, h);
  }
  const double k = options_.melting_m_per_A_s;
  const auto u = FirstQuadraticCrossing(options_.wire_feed_m_per_s - k * i0,
                                        -k * s, delta, h);
  if (!u) return std::nullopt;
  return t0 + *u;
}

std::optional<double> CoupledTransfer::Advance(double t_s, double current_A) {
  CheckAdvance(t_s);
  const bool sc = phase_ == Phase::kShortCircuit;
  const double t_min =
      phase_start_s_ + (sc ? options_.min_short_circuit_s : options_.min_arc_s);
  const double t_max =
      phase_start_s_ + (sc ? options_.max_short_circuit_s : options_.max_arc_s);
  double t0 = last_t_s_;
  double i0 = last_current_A_;
  // The common step, well inside the phase's limits, where the integral
  // is monotone over the step (always for the pinch; for the gap when
  // v_feed - k_melt i keeps its sign): its end value decides.
  if (t0 >= t_min && t_s < t_max) {
    const double step = IntegralOverStep(i0, current_A, t_s - t0);
    const double k = options_.melting_m_per_A_s;
    const bool monotone =
        sc || ((options_.wire_feed_m_per_s - k * i0 >= 0) ==
               (options_.wire_feed_m_per_s - k * current_A >= 0));
    if (monotone && integral_ + step < threshold_) {
      integral_ += step;
      last_t_s_ = t_s;
      last_current_A_ = current_A;
      return std::nullopt;
    }
  }
  const double t_first = t0;
  const auto current_at = [&](double t) {
    return t_s == last_t_s_ ? current_A
                            : last_current_A_ + (current_A - last_current_A_) *
                                                    (t - last_t_s_) /
                                                    (t_s - last_t_s_);
  };
  const auto end_at = [&](double t) -> std::optional<double> {
    active_ = false;
    return After(t_first, t);
  };
  // Before the minimum duration the integral only accumulates.
  if (t0 < t_min) {
    const double t = std::min(t_min, t_s);
    const double i = current_at(t);
    integral_ += IntegralOverStep(i0, i, t - t0);
    t0 = t;
    i0 = i;
    if (t0 == t_min && integral_ >= threshold_) return end_at(t_min);
  }
  const double t_end = std::min(t_s, t_max);
  const double i_end = current_at(t_end);
  if (const auto t_cross = Crossing(t0, i0, t_end, i_end)) {
    return end_at(*t_cross);
  }
  integral_ += IntegralOverStep(i0, i_end, t_end - t0);
  if (t_max <= t_s) return end_at(t_max);
  last_t_s_ = t_s;
  last_current_A_ = current_A;
  return std::nullopt;
}

std::unique_ptr<MetalTransfer> MakeMetalTransfer(
    const MetalTransferOptions& options, std::uint64_t seed) {
  if (options.model == TransferModel::kRenewal) {
    return std::make_unique<RenewalTransfer>(options.renewal, seed);
  }
  return std::make_unique<CoupledTransfer>(options.coupled, seed);
}

}  // namespace gmaw

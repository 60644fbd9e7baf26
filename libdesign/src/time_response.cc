#include "gmaw/design/time_response.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>

namespace gmaw {
namespace {

// x_{k+1} = Phi x_k + Gamma u,  y_k = c x_k + d u, for a constant input u
// over one step.
struct SteppedSystem {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gamma;
  Eigen::RowVectorXd c;
  double d = 0;
  double step_s = 0;

  // x <- Phi x + Gamma, through `next` (no allocation per step).
  void Step(Eigen::VectorXd* x, Eigen::VectorXd* next) const {
    next->noalias() = Phi * *x;
    *next += Gamma;
    x->swap(*next);
  }

  // The same system over two steps.
  SteppedSystem Doubled() const {
    SteppedSystem twice = *this;
    twice.Gamma = Phi * Gamma + Gamma;
    twice.Phi = Phi * Phi;
    twice.step_s = 2 * step_s;
    return twice;
  }
};

using Complex = std::complex<double>;

// A continuous- or discrete-time state-space system in one input and one
// output.
struct StateSpace {
  Eigen::MatrixXd A;
  Eigen::VectorXd B;
  Eigen::RowVectorXd C;
  double D = 0;
};

// first, then second: x = [x1; x2].
StateSpace Cascade(const StateSpace& first, const StateSpace& second) {
  const Eigen::Index n1 = first.A.rows(), n2 = second.A.rows();
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  s.A.topLeftCorner(n1, n1) = first.A;
  s.A.bottomRightCorner(n2, n2) = second.A;
  s.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  s.B.resize(n1 + n2);
  s.B << first.B, second.B * first.D;
  s.C.resize(n1 + n2);
  s.C << second.D * first.C, second.C;
  s.D = second.D * first.D;
  return s;
}

// N(x) / D(x) for one or two poles (D monic, deg N <= deg D), in a form
// whose entries are of the size of the poles: first order x' = p x + u;
// a complex pair sigma +/- j omega in the rotation form
// [[sigma, omega], [-omega, sigma]]; two real poles in the triangular form
// [[p1, 0], [1, p2]] (exact for a double pole).
StateSpace Section(const std::vector<Complex>& poles, const Polynomial& num) {
  const Polynomial den = Polynomial::FromRoots(poles);
  StateSpace s;
  const int n = den.degree();
  s.D = num.coefficient(n);
  const Polynomial rest = num - den * s.D;  // degree < n
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::VectorXd::Zero(n);
  s.C = Eigen::RowVectorXd::Zero(n);
  const double r0 = rest.coefficient(0), r1 = rest.coefficient(1);
  if (n == 1) {
    s.A(0, 0) = poles[0].real();
    s.B(0) = 1;
    s.C(0) = r0;
  } else if (poles[0].imag() != 0) {
    // (s I - A)^-1 B = [omega; x - sigma] / den with B = [0; 1].
    const double sigma = poles[0].real(), omega = std::abs(poles[0].imag());
    s.A << sigma, omega, -omega, sigma;
    s.B << 0, 1;
    s.C << (r0 + r1 * sigma) / omega, r1;
  } else {
    // (s I - A)^-1 B = [1/(x - p1); 1/((x - p1)(x - p2))] with B = [1; 0].
    const double p1 = poles[0].real(), p2 = poles[1].real();
    s.A << p1, 0, 1, p2;
    s.B << 1, 0;
    s.C << r1, r0 + r1 * p2;
  }
  return s;
}

// Takes the zero nearest to `pole` from `zeros` (real ones only if
// `real`), or returns false.
bool TakeNearest(Complex pole, bool real, std::vector<Complex>* zeros, Complex* taken) {
  std::size_t best = zeros->size();
  for (std::size_t k = 0; k < zeros->size(); ++k) {
    const Complex z = (*zeros)[k];
    if (real != (z.imag() == 0)) continue;
    if (!real && z.imag() < 0) continue;  // the upper one of a pair
    if (best == zeros->size() || std::abs(z - pole) < std::abs((*zeros)[best] - pole)) best = k;
  }
  if (best == zeros->size()) return false;
  *taken = (*zeros)[best];
  zeros->erase(zeros->begin() + static_cast<std::ptrdiff_t>(best));
  if (!real) {  // and its conjugate
    for (std::size_t k = 0; k < zeros->size(); ++k) {
      if ((*zeros)[k] == std::conj(*taken)) {
        zeros->erase(zeros->begin() + static_cast<std::ptrdiff_t>(k));
        break;
      }
    }
  }
  return true;
}

// The roots of a real polynomial as exact conjugate pairs and exact reals.
// A double real root comes out of the eigen-solver as a pair split by
// about sqrt(epsilon): within 1e-7 of its size it is taken as real (a
// relative change of the dynamics far below anything the settling sees).
std::vector<Complex> RealPolynomialRoots(const Polynomial& p) {
  constexpr double kSplitDoubleRoot = 1e-7;
  std::vector<Complex> roots = p.Roots();
  for (Complex& r : roots) {
    if (std::abs(r.imag()) <= kSplitDoubleRoot * std::abs(r)) r = {r.real(), 0.0};
  }
  std::vector<Complex> upper, clean;
  for (const Complex& r : roots) {
    if (r.imag() == 0) clean.push_back(r);
    if (r.imag() > 0) upper.push_back(r);
  }
  for (const Complex& r : upper) {
    clean.push_back(r);
    clean.push_back(std::conj(r));
  }
  return clean;
}

// G = N/D as a cascade of first- and second-order sections, each pole
// (pair) with its nearest zeros: unlike a companion form, its entries
// stay of the size of the poles however clustered they are (a short
// circuit's slow pole next to its plant zero, the delay's poles at z = 0),
// so its powers can be formed by repeated squaring. A section without
// zeros is scaled to unit gain at the origin (z = 1), the scales put back
// in the output.
StateSpace Realisation(const TransferFunction& g) {
  const Polynomial& num = g.numerator;
  const Polynomial& den = g.denominator;
  const int n = den.degree();
  if (n < 0 || num.degree() > n) {
    std::ostringstream message;
    message << "time response: the transfer function must be proper "
            << "(numerator degree " << num.degree() << ", denominator degree "
            << n << ")";
    throw std::invalid_argument(message.str());
  }
  StateSpace total;
  total.A = Eigen::MatrixXd::Zero(0, 0);
  total.B = Eigen::VectorXd::Zero(0);
  total.C = Eigen::RowVectorXd::Zero(0);
  total.D = 1.0;
  if (num.is_zero()) {
    total.D = 0.0;
    return total;
  }
  double gain = num.leading() / den.leading();
  std::vector<Complex> zeros = num.degree() > 0 ? RealPolynomialRoots(num) : std::vector<Complex>{};
  std::vector<Complex> poles = n > 0 ? RealPolynomialRoots(den) : std::vector<Complex>{};
  const double origin = g.is_discrete() ? 1.0 : 0.0;
  // Slowest first, so that the nearly cancelling pairs are matched.
  std::stable_sort(poles.begin(), poles.end(), [&](Complex a, Complex b) {
    return std::abs(a - origin) < std::abs(b - origin);
  });
  std::vector<std::vector<Complex>> section_poles, section_zeros;
  std::vector<Complex> lonely;  // real poles that found no real zero
  for (const Complex& p : poles) {
    if (p.imag() < 0) continue;
    if (p.imag() > 0) {
      std::vector<Complex> z;
      Complex taken;
      if (TakeNearest(p, false, &zeros, &taken)) {
        z = {taken, std::conj(taken)};
      } else {
        for (int k = 0; k < 2 && TakeNearest(p, true, &zeros, &taken); ++k) z.push_back(taken);
      }
      section_poles.push_back({p, std::conj(p)});
      section_zeros.push_back(z);
      continue;
    }
    Complex taken;
    if (TakeNearest(p, true, &zeros, &taken)) {
      section_poles.push_back({p});
      section_zeros.push_back({taken});
    } else {
      lonely.push_back(p);
    }
  }
  // Complex zero pairs left over go with two lonely real poles.
  Complex taken;
  while (lonely.size() >= 2 && TakeNearest(lonely[0], false, &zeros, &taken)) {
    section_poles.push_back({lonely[0], lonely[1]});
    section_zeros.push_back({taken, std::conj(taken)});
    lonely.erase(lonely.begin(), lonely.begin() + 2);
  }
  for (const Complex& p : lonely) {
    section_poles.push_back({p});
    section_zeros.push_back({});
  }
  for (std::size_t k = 0; k < section_poles.size(); ++k) {
    Polynomial section_num = Polynomial::FromRoots(section_zeros[k]);
    if (section_zeros[k].empty()) {
      const double at_origin =
          std::abs(Polynomial::FromRoots(section_poles[k])(origin));
      if (at_origin > 0) {
        section_num = Polynomial::Constant(at_origin);
        gain /= at_origin;
      }
    }
    total = Cascade(total, Section(section_poles[k], section_num));
  }
  total.C *= gain;
  total.D *= gain;
  return total;
}

// The realisation stepped: in z it is the stepped system itself (one
// sample); in s its exact zero-order-hold discretisation over step_s.
SteppedSystem Realise(const TransferFunction& g, double step_s) {
  const StateSpace s = Realisation(g);
  SteppedSystem sys;
  sys.c = s.C;
  sys.d = s.D;
  if (g.is_discrete()) {
    sys.Phi = s.A;
    sys.Gamma = s.B;
    sys.step_s = g.sample_time_s;
    return sys;
  }
  const Eigen::Index n = s.A.rows();
  sys.step_s = step_s;
  if (n == 0) {
    sys.Phi = s.A;
    sys.Gamma = s.B;
    return sys;
  }
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = s.A * step_s;
  M.topRightCorner(n, 1) = s.B * step_s;
  const Eigen::MatrixXd E = M.exp();
  sys.Phi = E.topLeftCorner(n, n);
  sys.Gamma = E.topRightCorner(n, 1);
  return sys;
}

bool IsStable(const TransferFunction& g) {
  for (const auto& p : g.Poles()) {
    if (g.is_discrete() ? std::abs(p) >= 1.0 : p.real() >= 0.0) return false;
  }
  return true;
}

TimeResponse UniformStepResponse(const TransferFunction& g, double duration_s,
                                 int points, double amplitude) {
  if (!(duration_s > 0) || !std::isfinite(duration_s) || points < 1) {
    std::ostringstream message;
    message << "StepResponse: duration_s = " << duration_s
            << ", points = " << points << " (need > 0 and >= 1)";
    throw std::invalid_argument(message.str());
  }
  const double h = g.is_discrete() ? g.sample_time_s : duration_s / points;
  const auto steps = static_cast<std::size_t>(std::floor(duration_s / h + 1e-9));
  const SteppedSystem sys = Realise(g, h);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.Phi.rows());
  Eigen::VectorXd next(x.size());
  TimeResponse response;
  response.time_s.reserve(steps + 1);
  response.output.reserve(steps + 1);
  for (std::size_t k = 0; k <= steps; ++k) {
    response.time_s.push_back(static_cast<double>(k) * h);
    response.output.push_back(amplitude * (sys.c.dot(x) + sys.d));
    sys.Step(&x, &next);
  }
  return response;
}

}  // namespace

TimeResponse StepResponse(const TransferFunction& closed_loop,
                          double duration_s, int points) {
  TimeResponse response = UniformStepResponse(closed_loop, duration_s, points, 1.0);
  response.reference.assign(response.time_s.size(), 1.0);
  return response;
}

TimeResponse RampResponse(const TransferFunction& closed_loop, double slope,
                          double duration_s, int points) {
  // r = slope t is the step through 1/s, or through T/(z - 1) in z
  // (r_k = slope k T).
  const double T = closed_loop.sample_time_s;
  const TransferFunction integrator =
      closed_loop.is_discrete()
          ? TransferFunction{Polynomial::Constant(T), Polynomial({1.0, -1.0}), T}
          : TransferFunction{Polynomial::Constant(1.0), Polynomial({1.0, 0.0}), 0.0};
  TimeResponse response = UniformStepResponse(Series(closed_loop, integrator),
                                              duration_s, points, slope);
  for (double t : response.time_s) response.reference.push_back(slope * t);
  return response;
}

// The fine grid's steps at most: the window is followed sample by sample
// up to here, then with doubling strides, so that the work is bounded by
// 2^12 + 32 log2(horizon / resolution) steps whatever the options (at
// 100 kHz the fine grid covers 41 ms, four times the longest settling
// time a short circuit may ask for).
constexpr std::size_t kMaxFineSteps = std::size_t{1} << 12;

double SettlingTime_s(const TransferFunction& closed_loop,
                      const SettlingOptions& options) {
  const bool discrete = closed_loop.is_discrete();
  const double resolution =
      discrete ? closed_loop.sample_time_s : options.resolution_s;
  if (!(options.band > 0 && options.band < 1) || !(options.scale >= 0) ||
      !(resolution > 0) ||
      !(options.window_s >= resolution) ||
      !(options.horizon_s >= options.window_s) ||
      !std::isfinite(options.horizon_s)) {
    std::ostringstream message;
    message << "SettlingTime_s: band = " << options.band
            << ", scale = " << options.scale << ", resolution_s = " << resolution
            << ", window_s = " << options.window_s
            << ", horizon_s = " << options.horizon_s
            << " (need 0 < band < 1, scale >= 0 and 0 < resolution <= window <= horizon)";
    throw std::invalid_argument(message.str());
  }
  const double infinity = std::numeric_limits<double>::infinity();
  if (!IsStable(closed_loop)) return infinity;
  const double final_value = closed_loop.StaticGain();
  const double tolerance =
      options.band * (options.scale > 0 ? options.scale : std::abs(final_value));
  SteppedSystem sys = Realise(closed_loop, resolution);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.Phi.rows());
  Eigen::VectorXd next(x.size());
  double t = 0;
  double previous_deviation = sys.d - final_value;
  // The instant from which the output has stayed inside so far.
  double settled_from = std::abs(previous_deviation) <= tolerance ? 0.0 : infinity;
  int steps_at_this_stride = 0;
  std::size_t fine_steps = 0;
  while (t < options.horizon_s) {
    const bool coarse = t >= options.window_s || fine_steps >= kMaxFineSteps;
    ++fine_steps;
    if (coarse && ++steps_at_this_stride > 32) {
      sys = sys.Doubled();
      steps_at_this_stride = 1;
    }
    sys.Step(&x, &next);
    const double t_next = t + sys.step_s;
    const double deviation = sys.c.dot(x) + sys.d - final_value;
    const bool inside = std::abs(deviation) <= tolerance;
    if (!inside) {
      settled_from = infinity;
    } else if (!std::isfinite(settled_from)) {
      if (discrete && !options.interpolate_discrete) {
        settled_from = t_next;
      } else {
        // The band is crossed between t and t_next: interpolate.
        const double outside = std::abs(previous_deviation) - tolerance;
        const double inside_by = tolerance - std::abs(deviation);
        settled_from = t + sys.step_s * outside / (outside + inside_by);
      }
    }
    previous_deviation = deviation;
    t = t_next;
  }
  return settled_from;
}

StepCharacteristics CharacteristicsOf(const TimeResponse& step, double band) {
  StepCharacteristics c;
  if (step.output.empty()) throw std::invalid_argument("CharacteristicsOf: an empty response");
  const double final_value = step.output.back();
  if (!(std::isfinite(final_value) && final_value > 0)) {
    c.rise_time_s = c.settling_time_s = std::numeric_limits<double>::infinity();
    c.overshoot = std::numeric_limits<double>::quiet_NaN();
    return c;
  }
  double t10 = -1, t90 = -1, peak = -std::numeric_limits<double>::infinity();
  c.settling_time_s = 0;
  for (std::size_t k = 0; k < step.output.size(); ++k) {
    const double y = step.output[k];
    if (t10 < 0 && y >= 0.1 * final_value) t10 = step.time_s[k];
    if (t90 < 0 && y >= 0.9 * final_value) t90 = step.time_s[k];
    peak = std::max(peak, y);
    if (std::fabs(y - final_value) > band * final_value) {
      c.settling_time_s = k + 1 < step.time_s.size() ? step.time_s[k + 1]
                                                      : std::numeric_limits<double>::infinity();
    }
  }
  c.rise_time_s = t90 >= 0 ? t90 - t10 : std::numeric_limits<double>::infinity();
  c.overshoot = std::max(0.0, (peak - final_value) / final_value);
  return c;
}

}  // namespace gmaw

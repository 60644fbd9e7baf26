#include "gmaw/design/vrft.h"

#include <algorithm>
#include <complex>
#include <numeric>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "gmaw/design/loop_analysis.h"
#include "gmaw/design/pid_transfer_function.h"
#include "gmaw/design/time_response.h"

namespace gmaw {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A polynomial in q = z^-1, lowest power first.
using QPolynomial = std::vector<double>;
using Signal = std::vector<double>;

QPolynomial Multiply(const QPolynomial& a, const QPolynomial& b) {
  QPolynomial c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}

// (1 - q)^n
QPolynomial Difference(int n) {
  QPolynomial p = {1.0};
  for (int k = 0; k < n; ++k) p = Multiply(p, {1.0, -1.0});
  return p;
}

// q^n
QPolynomial Delay(int n) {
  QPolynomial p(static_cast<std::size_t>(n) + 1, 0.0);
  p.back() = 1.0;
  return p;
}

// y = (numerator / denominator) x from rest, denominator[0] = 1.
Signal Filter(const QPolynomial& numerator, const QPolynomial& denominator, const Signal& x) {
  Signal y(x.size(), 0.0);
  const std::size_t nb = numerator.size(), na = denominator.size();
  const std::size_t warm = std::min(x.size(), std::max(nb, na));
  for (std::size_t k = 0; k < warm; ++k) {
    double v = 0;
    for (std::size_t i = 0; i < nb && i <= k; ++i) v += numerator[i] * x[k - i];
    for (std::size_t i = 1; i < na && i <= k; ++i) v -= denominator[i] * y[k - i];
    y[k] = v;
  }
  // Past the first samples every lag lies in the signal: the same sums
  // without the bounds.
  const double* b = numerator.data();
  const double* a = denominator.data();
  // Two partial sums each: the recursion's latency, not its arithmetic,
  // sets the speed.
  for (std::size_t k = warm; k < x.size(); ++k) {
    const double* xk = x.data() + k;
    const double* yk = y.data() + k;
    double v0 = 0, v1 = 0, w0 = 0, w1 = 0;
    std::size_t i = 0;
    for (; i + 1 < nb; i += 2) {
      v0 += b[i] * xk[-static_cast<std::ptrdiff_t>(i)];
      v1 += b[i + 1] * xk[-static_cast<std::ptrdiff_t>(i + 1)];
    }
    if (i < nb) v0 += b[i] * xk[-static_cast<std::ptrdiff_t>(i)];
    std::size_t j = 1;
    for (; j + 1 < na; j += 2) {
      w0 += a[j] * yk[-static_cast<std::ptrdiff_t>(j)];
      w1 += a[j + 1] * yk[-static_cast<std::ptrdiff_t>(j + 1)];
    }
    if (j < na) w0 += a[j] * yk[-static_cast<std::ptrdiff_t>(j)];
    y[k] = (v0 + v1) - (w0 + w1);
  }
  return y;
}

// D(q) = 1 - q + b0 q^(d+1).
QPolynomial ReferenceDenominator(double b0, int d) {
  QPolynomial D(static_cast<std::size_t>(d) + 2, 0.0);
  D[0] = 1.0;
  D[1] -= 1.0;
  D[static_cast<std::size_t>(d) + 1] += b0;
  return D;
}

// The largest root modulus of z^n p(1/z) (the filter's poles).
double PoleRadius(const QPolynomial& p) {
  if (p.size() < 2) return 0.0;
  Polynomial in_z(p);  // highest power of z first = lowest power of q first
  double radius = 0;
  for (const auto& root : in_z.Roots()) radius = std::max(radius, std::abs(root));
  return radius;
}

// The first sample from which y stays within band x scale of final (the
// signal's length + 1: not settled).
std::size_t SettledFrom(const Signal& y, double final_value, double band_abs) {
  std::size_t settled = 0;
  for (std::size_t k = 0; k < y.size(); ++k)
    if (std::abs(y[k] - final_value) > band_abs) settled = k + 1;
  return settled >= y.size() ? y.size() + 1 : settled;
}

// The step response of T_d, and the first sample from which it stays
// within `band` of 1 up to `horizon` samples (at most horizon; horizon + 1:
// unstable).
int ReferenceSettlingSamples(double b0, int d, double band, int horizon) {
  const QPolynomial D = ReferenceDenominator(b0, d);
  if (PoleRadius(D) >= 1.0) return horizon + 1;
  Signal unit(static_cast<std::size_t>(horizon), 1.0);
  const Signal y = Filter(Multiply({b0}, Delay(d + 1)), D, unit);
  return static_cast<int>(std::min(SettledFrom(y, 1.0, band), static_cast<std::size_t>(horizon)));
}

// The samples a filter whose slowest (double) pole has radius rho needs
// for its free response to fall to `tolerance`.
int DecaySamples(double rho, double tolerance) {
  if (rho <= 0.0) return 0;
  if (rho >= 1.0) return std::numeric_limits<int>::max() / 4;
  int n = 0;
  while ((n + 1) * std::pow(rho, n) > tolerance && n < 1000000) ++n;
  return n;
}

// Least squares with columns scaled to unit norm (the regressors differ
// by orders of magnitude).
Eigen::VectorXd SolveScaled(const Eigen::MatrixXd& instruments, const Eigen::MatrixXd& regressors,
                            const Eigen::VectorXd& target) {
  const Eigen::Index p = regressors.cols();
  Eigen::VectorXd scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double norm = regressors.col(j).norm();
    scale(j) = norm > 0 ? 1.0 / norm : 1.0;
  }
  Eigen::VectorXd instrument_scale(p);
  for (Eigen::Index j = 0; j < p; ++j) {
    const double norm = instruments.col(j).norm();
    instrument_scale(j) = norm > 0 ? 1.0 / norm : 1.0;
  }
  const Eigen::MatrixXd A =
      instrument_scale.asDiagonal() * (instruments.transpose() * regressors) * scale.asDiagonal();
  const Eigen::VectorXd b = instrument_scale.asDiagonal() * (instruments.transpose() * target);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < p) throw std::invalid_argument("singular system");
  return scale.asDiagonal() * lu.solve(b);
}

struct PhaseData {
  std::vector<Signal> u;   // E_W relative to the segment's first sample
  std::vector<Signal> y;   // the current relative to its first sample
  std::vector<double> u0, y0;  // those first samples
};

// The auxiliary model's poles may lie this far out (see FitAuxiliaryModel).
constexpr double kAuxiliaryPoleRadiusMax = 1.02;
// A derivative is taken when it brings the predicted loop this much nearer
// T_d than the PI (or a smaller a_d): it costs noise gain and phase under
// lags the data do not show.
constexpr double kDerivativeGain = 0.8;
// A pole whose real part is below minus this is no dynamics of the
// sampled circuit (the zero-order hold of its slow RL and RC modes gives
// poles near z = 1; one near z = -1 would ring at the Nyquist frequency)
// but the noise fitted: a model with one is refused.
constexpr double kAuxiliaryNegativePoleMax = 0.3;
bool HasNegativePole(const std::vector<double>& a) {
  for (const auto& root : Polynomial(a).Roots())
    if (root.real() < -kAuxiliaryNegativePoleMax) return true;
  return false;
}
// A model with a longer E_W delay is taken when its simulation error is
// below this fraction of the best shorter one's.
constexpr double kAuxiliaryDelayGain = 0.95;
// Between passes, the model's poles are kept within this radius.
constexpr double kAuxiliaryStabilisedRadius = 0.9999;
// Without the data's onset (VrftOptions::onset), the predicted step of a
// slow-pole reference's loop must settle within this fraction of the
// spec's time, the rest being the room the response after a phase change
// takes: on the paper's arc the switched loop settled after a switch in
// 1.65 to 1.7 times its step's settling time for a zero far from the
// pole (260 us and 430 us; 330 us and 560 us), 1.2 times for one near it.
constexpr double kAfterSwitchRoom = 0.6;
// The refined instrumental-variables estimate is taken when no gain
// differs from the basic estimate by more than this many of the basic
// estimate's standard errors. For a controller in the class the
// difference has a standard deviation below one standard error (the
// refined estimate varies less), so 3.5 refuses a consistent refinement
// less than once in 2000 designs; a larger difference says the two
// estimates have different limits.
constexpr double kRefinedAgreement = 3.5;
// Two slow-pole references whose peak sensitivities differ by less than
// this are alike: the one of less gain is taken.
constexpr double kPeakTie = 1e-3;

// The refusal of a phase whose E_W the logs do not excite.
std::invalid_argument NotExcited() {
  return std::invalid_argument(
      "E_W does not vary enough in this phase's segments: VRFT needs an excited log "
      "(gmaw-sim --excitation prbs, or the firmware's excitation build)");
}

// The AR whitening polynomial A_u of E_W, each segment taken relative to
// its mean.
QPolynomial WhiteningFilter(const PhaseData& data, int order) {
  if (order <= 0) return {1.0};
  // The normal equations, accumulated row by row.
  const Eigen::Index n = order;
  Eigen::MatrixXd XtX = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd Xtt = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd row(n);
  double tt = 0;
  std::size_t rows = 0;
  for (const Signal& u : data.u) {
    if (u.size() <= static_cast<std::size_t>(order) + 2) continue;
    const double mean = std::accumulate(u.begin(), u.end(), 0.0) / static_cast<double>(u.size());
    for (std::size_t k = static_cast<std::size_t>(order); k < u.size(); ++k) {
      for (int i = 0; i < order; ++i) row(i) = -(u[k - 1 - static_cast<std::size_t>(i)] - mean);
      const double target = u[k] - mean;
      XtX.selfadjointView<Eigen::Lower>().rankUpdate(row);
      Xtt += row * target;
      tt += target * target;
      ++rows;
    }
  }
  if (rows < static_cast<std::size_t>(4 * order))
    throw std::invalid_argument("too few samples to whiten E_W");
  XtX = XtX.selfadjointView<Eigen::Lower>();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(XtX);
  lu.setThreshold(1e-10);
  if (lu.rank() < order || !(tt > 0)) throw NotExcited();
  const Eigen::VectorXd a = lu.solve(Xtt);
  QPolynomial A(static_cast<std::size_t>(order) + 1);
  A[0] = 1.0;
  for (int i = 0; i < order; ++i) A[static_cast<std::size_t>(i) + 1] = a(i);
  return A;
}

// A with every root outside radius r_max brought inside (reflected to
// 1 / conj(root), at most r_max): the same magnitude response, a model
// whose forced response stays bounded over a segment.
QPolynomial Stabilised(const QPolynomial& A, double r_max) {
  Polynomial in_z(A);
  std::vector<std::complex<double>> roots = in_z.Roots();
  bool changed = false;
  for (auto& root : roots) {
    if (std::abs(root) > r_max) {
      root = 1.0 / std::conj(root);
      if (std::abs(root) > r_max) root *= r_max / std::abs(root);
      changed = true;
    }
  }
  if (!changed) return A;
  const Polynomial rebuilt = Polynomial::FromRoots(roots, 1.0);
  QPolynomial out = rebuilt.coefficients();
  out.resize(A.size(), 0.0);
  return out;
}

// Homogeneous solutions of A(q) w = 0 over `length` samples, one per
// initial unit state.
std::vector<Signal> FreeResponses(const QPolynomial& A, std::size_t length) {
  const std::size_t n = A.size() - 1;
  std::vector<Signal> basis;
  for (std::size_t m = 0; m < n; ++m) {
    Signal w(length, 0.0);
    for (std::size_t k = 0; k < length; ++k) {
      if (k < n) {
        w[k] = k == m ? 1.0 : 0.0;
        continue;
      }
      double v = 0;
      for (std::size_t i = 1; i <= n; ++i) v -= A[i] * w[k - i];
      w[k] = v;
    }
    basis.push_back(std::move(w));
  }
  return basis;
}

// The forced response x = (B / A) u from rest.
Signal Forced(const VrftAuxiliaryModel& model, const Signal& u) {
  return Filter(model.b, model.a, u);
}

// The simulation error of an auxiliary model with each segment's initial
// state and operating point fitted (the free responses of A and a
// constant projected out): rms over every sample.
double SimulationRms(const PhaseData& data, const VrftAuxiliaryModel& model) {
  const std::size_t N = static_cast<std::size_t>(model.order);
  double squared = 0;
  std::size_t counted = 0;
  for (std::size_t s = 0; s < data.y.size(); ++s) {
    const Signal& y = data.y[s];
    if (y.size() <= 2 * N + 2) continue;
    const Signal x = Filter(model.b, model.a, data.u[s]);
    Eigen::VectorXd r(static_cast<Eigen::Index>(y.size()));
    for (std::size_t k = 0; k < y.size(); ++k) r(static_cast<Eigen::Index>(k)) = y[k] - x[k];
    const std::vector<Signal> basis = FreeResponses(model.a, y.size());
    Eigen::MatrixXd B(static_cast<Eigen::Index>(y.size()), static_cast<Eigen::Index>(N) + 1);
    for (std::size_t k = 0; k < y.size(); ++k) {
      for (std::size_t m = 0; m < N; ++m)
        B(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(m)) = basis[m][k];
      B(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(N)) = 1.0;
    }
    const Eigen::VectorXd c = B.colPivHouseholderQr().solve(r);
    squared += (r - B * c).squaredNorm();
    counted += y.size();
  }
  return counted > 0 ? std::sqrt(squared / static_cast<double>(counted)) : kInfinity;
}

// Gauss-Newton stops when a step lowers V by less than this fraction. One
// standard error away from the minimum V is some 1 / rows higher (4e-6 on
// a 2 s log's arc): 1e-8 leaves each parameter within some 0.05 of its
// standard error.
constexpr double kOutputErrorTolerance = 1e-8;

// Output-error refinement of an auxiliary model (prediction-error
// minimisation with the simulation predictor, as gmaw-ident fits the
// circuit): minimise
//
//   V(a, b) = sum over segments s, samples k  ( y_s(k) - x_s(k) )^2
//   A(q) x_s = B(q) u_s + c_s,   x_s(o), ..., x_s(o + n - 1) free
//
// (o = the E_W delay - 1, so every lag of u lies in the segment), with
// each segment's initial state and constant c_s eliminated by least
// squares for the (a, b) at hand (variable projection), by Gauss-Newton
// with Levenberg damping on the reduced (Schur-complement) normal
// equations. For current noise independent of E_W it is consistent (white
// or not), and for white noise it is the maximum-likelihood estimate: the
// instruments' refined-IV model is its start.
struct OutputErrorPass {
  double cost = 0;             // V at the model given
  Eigen::MatrixXd H;           // reduced Gauss-Newton matrix (2n x 2n)
  Eigen::VectorXd g;           // reduced gradient J^T r
  Eigen::MatrixXd S;           // sum over segments of score score^T (score = J_s^T r_s)
  std::size_t rows = 0;
  // Each fitted segment's index and constant c_s (in its relative levels).
  std::vector<std::size_t> segments;
  std::vector<double> constants;
};

OutputErrorPass OutputErrorEvaluate(const PhaseData& data, const VrftAuxiliaryModel& model,
                                    bool with_derivatives) {
  const std::size_t n = static_cast<std::size_t>(model.order);
  const std::size_t K = static_cast<std::size_t>(model.delay_samples);
  const std::size_t o = K - 1;
  const std::size_t G = 2 * n, Lc = n + 1;
  OutputErrorPass out;
  out.H = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(G), static_cast<Eigen::Index>(G));
  out.g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(G));
  out.S = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(G), static_cast<Eigen::Index>(G));
  const auto& a = model.a;
  const auto& b = model.b;
  for (std::size_t s = 0; s < data.y.size(); ++s) {
    const Signal& y = data.y[s];
    const Signal& u = data.u[s];
    if (y.size() <= o + 2 * n + 2) continue;
    const std::size_t N = y.size() - o;  // rows k = o .. size - 1
    // The local columns: each initial value's free response and the
    // constant's response, and the forced response from zero state.
    Eigen::MatrixXd Jl = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(Lc));
    Eigen::VectorXd forced = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
    for (std::size_t r = 0; r < N; ++r) {
      const std::size_t k = r + o;
      const Eigen::Index R = static_cast<Eigen::Index>(r);
      if (r < n) {
        Jl(R, static_cast<Eigen::Index>(r)) = 1.0;
        continue;
      }
      double f = 0;
      for (std::size_t j = K; j < K + n; ++j) f += b[j] * u[k - j];
      for (std::size_t i = 1; i <= n; ++i) {
        const Eigen::Index Ri = static_cast<Eigen::Index>(r - i);
        f -= a[i] * forced(Ri);
        for (std::size_t m = 0; m < Lc; ++m)
          Jl(R, static_cast<Eigen::Index>(m)) -= a[i] * Jl(Ri, static_cast<Eigen::Index>(m));
      }
      Jl(R, static_cast<Eigen::Index>(n)) += 1.0;
      forced(R) = f;
    }
    Eigen::VectorXd target(static_cast<Eigen::Index>(N));
    for (std::size_t r = 0; r < N; ++r) target(static_cast<Eigen::Index>(r)) = y[r + o] - forced(static_cast<Eigen::Index>(r));
    const Eigen::MatrixXd Hll = Jl.transpose() * Jl;
    const Eigen::LDLT<Eigen::MatrixXd> ll(Hll);
    const Eigen::VectorXd local = ll.solve(Jl.transpose() * target);
    const Eigen::VectorXd residual = target - Jl * local;
    out.cost += residual.squaredNorm();
    out.rows += N;
    out.segments.push_back(s);
    out.constants.push_back(local(static_cast<Eigen::Index>(n)));
    if (!with_derivatives) continue;
    const Eigen::VectorXd x = forced + Jl * local;
    // The global sensitivities dx/da_i = -x(k - i) / A, dx/db_j = u(k - j) / A
    // (zero over the initial values).
    Eigen::MatrixXd Jg = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(G));
    for (std::size_t r = n; r < N; ++r) {
      const std::size_t k = r + o;
      const Eigen::Index R = static_cast<Eigen::Index>(r);
      for (std::size_t i = 1; i <= n; ++i) Jg(R, static_cast<Eigen::Index>(i - 1)) = -x(static_cast<Eigen::Index>(r - i));
      for (std::size_t j = 0; j < n; ++j) Jg(R, static_cast<Eigen::Index>(n + j)) = u[k - K - j];
      for (std::size_t i = 1; i <= n; ++i)
        Jg.row(R) -= a[i] * Jg.row(static_cast<Eigen::Index>(r - i));
    }
    const Eigen::MatrixXd Hgl = Jg.transpose() * Jl;
    out.H += Jg.transpose() * Jg - Hgl * ll.solve(Hgl.transpose());
    // The residual is orthogonal to Jl already: the reduced score is J_g^T r.
    const Eigen::VectorXd score = Jg.transpose() * residual;
    out.g += score;
    out.S += score * score.transpose();
  }
  return out;
}

// The output-error model from `start` (OutputErrorEvaluate), or `start`
// itself when no step lowers V; its poles kept within
// kAuxiliaryPoleRadiusMax and off the negative real axis.
VrftAuxiliaryModel RefineOutputError(const PhaseData& data, const VrftAuxiliaryModel& start,
                                     int iterations) {
  // A stable model: the refined IV's may lie a little outside the unit
  // circle, where an output-error fit would model each segment's own
  // drift (a necking bridge, an arc that lengthens) as a growing mode.
  VrftAuxiliaryModel model = start;
  model.a = Stabilised(model.a, kAuxiliaryStabilisedRadius);
  const std::size_t n = static_cast<std::size_t>(model.order);
  const std::size_t K = static_cast<std::size_t>(model.delay_samples);
  OutputErrorPass pass = OutputErrorEvaluate(data, model, true);
  if (pass.rows == 0) return start;
  double lambda = 1e-4;
  for (int it = 0; it < iterations && lambda < 1e8;) {
    Eigen::MatrixXd H = pass.H;
    H.diagonal() *= 1.0 + lambda;
    const Eigen::VectorXd step = H.ldlt().solve(pass.g);
    if (!step.allFinite()) break;
    VrftAuxiliaryModel trial = model;
    for (std::size_t i = 0; i < n; ++i) {
      trial.a[i + 1] += step(static_cast<Eigen::Index>(i));
      trial.b[K + i] += step(static_cast<Eigen::Index>(n + i));
    }
    if (PoleRadius(trial.a) > kAuxiliaryStabilisedRadius || HasNegativePole(trial.a)) {
      lambda *= 10;
      continue;
    }
    const double cost = OutputErrorEvaluate(data, trial, false).cost;
    if (!(cost < pass.cost)) {
      lambda *= 10;
      continue;
    }
    const double decrease = (pass.cost - cost) / pass.cost;
    model = trial;
    pass = OutputErrorEvaluate(data, model, true);
    lambda = std::max(lambda / 10, 1e-9);
    ++it;
    if (decrease < kOutputErrorTolerance) break;
  }
  model.simulation_rms_A = SimulationRms(data, model);
  return model;
}

// The covariance of (a_1 .. a_n, b_k .. b_k+n-1): the sandwich
// H^-1 S H^-1 of the reduced Gauss-Newton matrix H and the segments'
// scores S (the noise correlated within a segment, independent between
// them), from a pass with derivatives at the model.
Eigen::MatrixXd OutputErrorCovariance(const OutputErrorPass& pass) {
  const Eigen::MatrixXd H_inv = pass.H.inverse();
  return H_inv * pass.S * H_inv;
}

// A(1), A'(1) = sum j a_j, B(1) and B'(1) = sum j b_j of an auxiliary
// model: its gains at rest and on a ramp.
struct ValuesAtOne {
  double A = 0, dA = 0, B = 0, dB = 0;
};
ValuesAtOne AtOne(const VrftAuxiliaryModel& model) {
  ValuesAtOne v;
  for (std::size_t j = 0; j < model.a.size(); ++j) {
    v.A += model.a[j];
    v.dA += static_cast<double>(j) * model.a[j];
  }
  for (std::size_t j = 0; j < model.b.size(); ++j) {
    v.B += model.b[j];
    v.dB += static_cast<double>(j) * model.b[j];
  }
  return v;
}

// Refined instrumental variables for the ARX model A(q) i = B(q) E_W + c
// of order n (delay one sample), in levels with a constant per segment
// (the arc's E_ac, the short circuit's operating point) eliminated by
// taking every column relative to its segment's mean: basic IV (delayed
// inputs) first, then instruments from the model's own forced response.
// In levels the current's variation from the excitation stands as high
// as its noise; differenced, 17 dB under it.
std::optional<VrftAuxiliaryModel> FitAuxiliaryModel(const PhaseData& data, int n, int delay,
                                                     int iterations) {
  VrftAuxiliaryModel model;
  model.order = n;
  model.delay_samples = delay;
  std::optional<VrftAuxiliaryModel> best;
  const std::size_t N = static_cast<std::size_t>(n);
  const std::size_t K = static_cast<std::size_t>(delay);  // E_W's first lag
  const std::size_t P = 2 * N;
  for (int pass = 0; pass <= iterations; ++pass) {
    const std::size_t first = std::max(N, K - 1 + (pass == 0 ? 2 * N : N));
    // The normal equations of the instruments, accumulated segment by
    // segment with each segment's mean taken out:
    //   sum (z - z_bar)(phi - phi_bar)^T = sum z phi^T - n z_bar phi_bar^T.
    const Eigen::Index PP = static_cast<Eigen::Index>(P);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(PP, PP);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(PP);
    Eigen::VectorXd phi(PP), z(PP);
    std::size_t rows = 0;
    for (std::size_t s = 0; s < data.y.size(); ++s) {
      const Signal& y = data.y[s];
      const Signal& u = data.u[s];
      if (y.size() <= first + 2) continue;
      const Signal x = pass > 0 ? Filter(model.b, model.a, u) : Signal();
      Eigen::MatrixXd S_zphi = Eigen::MatrixXd::Zero(PP, PP);
      Eigen::VectorXd S_zt = Eigen::VectorXd::Zero(PP), S_z = Eigen::VectorXd::Zero(PP),
                      S_phi = Eigen::VectorXd::Zero(PP);
      double S_t = 0;
      for (std::size_t k = first; k < y.size(); ++k) {
        for (std::size_t i = 1; i <= N; ++i) {
          phi(static_cast<Eigen::Index>(i - 1)) = -y[k - i];
          phi(static_cast<Eigen::Index>(N + i - 1)) = u[k - K - i + 1];
        }
        if (pass == 0) {
          for (std::size_t i = 1; i <= 2 * N; ++i)
            z(static_cast<Eigen::Index>(i - 1)) = u[k - K - i + 1];
        } else {
          for (std::size_t i = 1; i <= N; ++i) {
            z(static_cast<Eigen::Index>(i - 1)) = -x[k - i];
            z(static_cast<Eigen::Index>(N + i - 1)) = u[k - K - i + 1];
          }
        }
        for (Eigen::Index c = 0; c < PP; ++c)
          for (Eigen::Index r = 0; r < PP; ++r) S_zphi(r, c) += z(r) * phi(c);
        S_zt += z * y[k];
        S_z += z;
        S_phi += phi;
        S_t += y[k];
      }
      const double n_rows = static_cast<double>(y.size() - first);
      A += S_zphi - S_z * S_phi.transpose() / n_rows;
      rhs += S_zt - S_z * (S_t / n_rows);
      rows += y.size() - first;
    }
    if (rows < 8 * P) return best;
    Eigen::VectorXd scale(PP);
    for (Eigen::Index j = 0; j < PP; ++j) {
      const double m = A.col(j).cwiseAbs().maxCoeff();
      scale(j) = m > 0 ? 1.0 / m : 1.0;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(A * scale.asDiagonal());
    if (lu.rank() < PP) return best;
    // Square instruments in every pass: the first pass's 2n delayed
    // inputs are as many as the parameters.
    const Eigen::VectorXd theta = scale.asDiagonal() * lu.solve(rhs);
    model.a.assign(N + 1, 0.0);
    model.b.assign(N + K, 0.0);
    model.a[0] = 1.0;
    for (std::size_t i = 0; i < N; ++i) {
      model.a[i + 1] = theta(static_cast<Eigen::Index>(i));
      model.b[K + i] = theta(static_cast<Eigen::Index>(N + i));
    }
    // A pole the noise has pushed a little past the unit circle (the
    // plant's own lie near it: the arc's at 0.994 at 100 kHz) still makes
    // instruments over a segment of some hundred samples; a model far
    // outside does not.
    // Every pass's model is a candidate: the refinement can also drift
    // away on short, noisy segments (a near-integrating short circuit).
    // One with a pole farther out is taken with its poles brought inside
    // (Stabilised): a heavy converter or sensor lag behind a short E_W
    // delay can leave every pass's fit there, and the output-error fit
    // that follows starts from it.
    VrftAuxiliaryModel candidate = model;
    if (!(PoleRadius(candidate.a) < kAuxiliaryPoleRadiusMax))
      candidate.a = Stabilised(candidate.a, kAuxiliaryStabilisedRadius);
    if (!HasNegativePole(candidate.a)) {
      candidate.simulation_rms_A = SimulationRms(data, candidate);
      if (!best || candidate.simulation_rms_A < best->simulation_rms_A) best = candidate;
    }
    if (pass < iterations) model.a = Stabilised(model.a, kAuxiliaryStabilisedRadius);
  }
  return best;
}

VrftAuxiliaryModel AuxiliaryModel(const PhaseData& data, const VrftOptions& options) {
  std::optional<VrftAuxiliaryModel> best;
  // Orders and E_W's delay (the plant's relative degree: one sample of
  // the zero-order hold, more with a converter or sensor lag) in order of
  // complexity; each step up must lower the simulation error by 1 %.
  // A longer delay must lower it by kAuxiliaryDelayGain: the noise alone
  // makes a spurious delay fit a little better.
  for (int delay = 1; delay <= options.max_auxiliary_delay; ++delay) {
    for (int n = 1; n <= options.max_auxiliary_order; ++n) {
      auto model = FitAuxiliaryModel(data, n, delay, options.auxiliary_iterations);
      if (!model) continue;
      if (options.auxiliary_output_error_iterations > 0)
        model = RefineOutputError(data, *model, options.auxiliary_output_error_iterations);
      const double gain =
          best && model->delay_samples > best->delay_samples ? kAuxiliaryDelayGain : 0.99;
      if (!best || model->simulation_rms_A < gain * best->simulation_rms_A) best = std::move(model);
    }
  }
  if (!best)
    throw std::invalid_argument(
        "no stable auxiliary model of E_W -> current fits this phase's segments: every fit of "
        "orders 1 to " + std::to_string(options.max_auxiliary_order) + " with E_W delayed by 1 to " +
        std::to_string(options.max_auxiliary_delay) +
        " samples had a pole outside radius 1.02 or near z = -1, or the segments were too short "
        "(a source or sensor lag beyond the delays allowed: try a longer --vrft-max-delay; or "
        "E_W is not excited)");
  const OutputErrorPass pass = OutputErrorEvaluate(data, *best, true);
  best->covariance = OutputErrorCovariance(pass);
  // The constant in the log's levels: A y = B u + c_s with y = i - i_0 and
  // u = E_W - u_0 gives c = c_s - B(1) u_0 + A(1) i_0.
  const ValuesAtOne at_one = AtOne(*best);
  std::vector<double> constants;
  for (std::size_t j = 0; j < pass.segments.size(); ++j) {
    const std::size_t s = pass.segments[j];
    if (s < data.u0.size())
      constants.push_back(pass.constants[j] - at_one.B * data.u0[s] + at_one.A * data.y0[s]);
  }
  if (!constants.empty()) {
    std::nth_element(constants.begin(),
                     constants.begin() + static_cast<std::ptrdiff_t>(constants.size() / 2),
                     constants.end());
    best->constant = constants[constants.size() / 2];
  }
  return *best;
}

struct Regression {
  Eigen::MatrixXd Phi;
  Eigen::MatrixXd Z;
  Eigen::VectorXd t;
  std::vector<Eigen::Index> segment_end;  // exclusive row index per used segment
  int transient_rows = 0;
  int segments = 0;
};

// (1 - q)^-1 p for a p with a root at q = 1 (synthetic division).
QPolynomial DivideByDifference(const QPolynomial& p) {
  QPolynomial out(p.size() - 1, 0.0);
  double carry = 0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    carry += p[i];
    out[i] = carry;
  }
  return out;
}

// The regressors that do not depend on a_d, per segment: phi_P, phi_I,
// their instruments and t, from rest.
struct ReferenceSignals {
  std::vector<Signal> fP, fI, zP, zI, ft;
  // numerator_D / D^2 of the current and of x, the derivative's regressor
  // before its pole 1 / (1 - a_d q) (with_derivative only).
  std::vector<Signal> fD, zD;
  QPolynomial numerator_P, numerator_I, numerator_D, denominator_D2;
  int transient_base = 0;  // the filters' numerator length
  double radius = 0;       // the reference's slowest pole
};

ReferenceSignals FilterForReference(const PhaseData& data, const std::vector<Signal>& x,
                                    const QPolynomial& A_u, const VrftReference& reference,
                                    int d, bool with_derivative) {
  // phi = A_u q^d S_d^2 beta / D^2 with S_d = 1 - T_d = sensitivity / D,
  // t = A_u T_d S_d = A_u numerator sensitivity / D^2.
  ReferenceSignals r;
  const QPolynomial D2 = Multiply(reference.denominator, reference.denominator);
  const QPolynomial S2 = Multiply(reference.sensitivity, reference.sensitivity);
  const QPolynomial common_num = Multiply(A_u, Delay(d));  // A_u q^d
  const QPolynomial numerator_P = Multiply(common_num, S2);
  const QPolynomial numerator_I = Multiply(common_num, DivideByDifference(S2));
  r.numerator_P = numerator_P;
  r.numerator_I = numerator_I;
  r.numerator_D = Multiply(numerator_P, Difference(1));
  r.denominator_D2 = D2;
  const QPolynomial numerator_t =
      Multiply(A_u, Multiply(reference.numerator, reference.sensitivity));
  r.transient_base = static_cast<int>(std::max(r.numerator_D.size(), numerator_t.size()));
  r.radius = PoleRadius(reference.denominator);
  for (std::size_t s = 0; s < data.y.size(); ++s) {
    r.fP.push_back(Filter(numerator_P, D2, data.y[s]));
    r.fI.push_back(Filter(numerator_I, D2, data.y[s]));
    r.zP.push_back(Filter(numerator_P, D2, x[s]));
    r.zI.push_back(Filter(numerator_I, D2, x[s]));
    r.ft.push_back(Filter(numerator_t, D2, data.u[s]));
    if (with_derivative) {
      r.fD.push_back(Filter(r.numerator_D, D2, data.y[s]));
      r.zD.push_back(Filter(r.numerator_D, D2, x[s]));
    }
  }
  return r;
}

Regression BuildRegression(const PhaseData& data, const ReferenceSignals& f, double a_d,
                           double tolerance) {
  const bool pi = a_d == 0.0;
  const Eigen::Index p = pi ? 2 : 3;
  const double rho = std::max(f.radius, a_d);
  const int transient = f.transient_base + DecaySamples(rho, tolerance);

  Regression reg;
  reg.transient_rows = transient;
  Eigen::Index rows = 0;
  for (const Signal& y : data.y)
    if (y.size() > static_cast<std::size_t>(transient) + 2)
      rows += static_cast<Eigen::Index>(y.size()) - transient;
  reg.Phi.resize(rows, p);
  reg.Z.resize(rows, p);
  reg.t.resize(rows);
  Eigen::Index row = 0;
  for (std::size_t s = 0; s < data.y.size(); ++s) {
    const Signal& y = data.y[s];
    if (y.size() <= static_cast<std::size_t>(transient) + 2) continue;
    Signal fD, zD;
    if (!pi) {
      // numerator_D / (D^2 (1 - a_d q)): the pole a_d after the common
      // filter (the same product of the two).
      fD = Filter({1.0}, {1.0, -a_d}, f.fD[s]);
      zD = Filter({1.0}, {1.0, -a_d}, f.zD[s]);
    }
    for (std::size_t k = static_cast<std::size_t>(transient); k < y.size(); ++k, ++row) {
      reg.Phi(row, 0) = f.fP[s][k];
      reg.Phi(row, 1) = f.fI[s][k];
      reg.Z(row, 0) = f.zP[s][k];
      reg.Z(row, 1) = f.zI[s][k];
      if (!pi) {
        reg.Phi(row, 2) = fD[k];
        reg.Z(row, 2) = zD[k];
      }
      reg.t(row) = f.ft[s][k];
    }
    reg.segment_end.push_back(row);
    ++reg.segments;
  }
  return reg;
}

// The sandwich covariance with the scores summed per segment.
Eigen::MatrixXd Covariance(const Regression& reg, const Eigen::MatrixXd& instruments,
                           const Eigen::VectorXd& residual) {
  const Eigen::Index p = reg.Phi.cols();
  const Eigen::MatrixXd M = (instruments.transpose() * reg.Phi).inverse();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(p, p);
  Eigen::Index begin = 0;
  for (Eigen::Index end : reg.segment_end) {
    const Eigen::VectorXd score = instruments.middleRows(begin, end - begin).transpose() *
                                  residual.segment(begin, end - begin);
    S += score * score.transpose();
    begin = end;
  }
  return M * S * M.transpose();
}

// The output-error estimate's covariance, from the auxiliary model's
// (delta method): theta_OE is a smooth function of G_aux's parameters g,
// so Cov(theta) = J Cov(g) J^T with J = d theta / d g by forward
// differences of a thousandth of each parameter's standard error.
Eigen::MatrixXd OutputErrorThetaCovariance(const PhaseData& data, const VrftAuxiliaryModel& model,
                                           const ReferenceSignals& filtered, double a_d,
                                           double tolerance) {
  const std::size_t n = static_cast<std::size_t>(model.order);
  const std::size_t K = static_cast<std::size_t>(model.delay_samples);
  // Only the simulated current's regressors change with G_aux.
  const auto theta_of = [&](const VrftAuxiliaryModel& m) {
    ReferenceSignals f = filtered;
    for (std::size_t s = 0; s < data.u.size(); ++s) {
      const Signal x = Forced(m, data.u[s]);
      f.zP[s] = Filter(f.numerator_P, f.denominator_D2, x);
      f.zI[s] = Filter(f.numerator_I, f.denominator_D2, x);
      if (a_d != 0.0) f.zD[s] = Filter(f.numerator_D, f.denominator_D2, x);
    }
    const Regression reg = BuildRegression(data, f, a_d, tolerance);
    return SolveScaled(reg.Z, reg.Z, reg.t);
  };
  const Eigen::VectorXd theta = theta_of(model);
  const Eigen::Index G = model.covariance.rows();
  Eigen::MatrixXd J(theta.size(), G);
  for (Eigen::Index j = 0; j < G; ++j) {
    VrftAuxiliaryModel shifted = model;
    const double sd = std::sqrt(std::max(model.covariance(j, j), 0.0));
    const std::size_t i = static_cast<std::size_t>(j) % n;
    double& parameter =
        static_cast<std::size_t>(j) < n ? shifted.a[i + 1] : shifted.b[K + i];
    const double h = sd > 0 ? 1e-3 * sd : 1e-8 * std::max(std::abs(parameter), 1.0);
    parameter += h;
    J.col(j) = (theta_of(shifted) - theta) / h;
  }
  return J * model.covariance * J.transpose();
}

// The rows sum_m g[m] s[k - m] for k = first .. s.size() - 1 (an FIR
// filter over the segment's own samples: no transient).
Signal FirRows(const QPolynomial& g, const Signal& s, std::size_t first) {
  Signal out(s.size() - first, 0.0);
  for (std::size_t k = first; k < s.size(); ++k) {
    double v = 0;
    for (std::size_t m = 0; m < g.size(); ++m) v += g[m] * s[k - m];
    out[k - first] = v;
  }
  return out;
}

// The optimal instrumental-variables estimate of theta (Soderstrom and
// Stoica, Instrumental Variable Methods for System Identification, 1983,
// ch. 6; docs/vrft.md). The VRFT equation, multiplied through by
// (1 - T_d) D / (1 - q) and by the derivative's (1 - a_d q), is a
// finite-impulse-response equation in the samples themselves:
//
//   theta^T gamma(q) S'(q) i = D_a(q) N'(q) E_W + const + c(q) S'(q) v
//   gamma = ((1 - q) D_a, D_a, (1 - q)^2),  c = theta^T gamma,
//   S' = sensitivity / (1 - q),  N' = q^-d numerator,  D_a = 1 - a_d q
//
// (for a controller in the class it holds exactly at every sample whose
// lags lie in the segment: no filter transient, no row dropped). Its
// equation error c S' v is the current's noise v coloured by the
// controller and the reference; the estimate of least variance for a
// white v prefilters every column by F = 1 / (c S') at the current
// estimate of c (the error is then white) and takes the instruments
// gamma S' x, prefiltered alike, with x the auxiliary model's forced
// response. Each segment's constant (E_ac, the operating point) is
// partialled out as F's step response. The iteration starts from the
// basic estimate.
struct RefinedInstrumental {
  Eigen::VectorXd theta;
  Regression reg;
  Eigen::MatrixXd covariance;
};

// The AR polynomial A_h (A_h[0] = 1) of `order` fitted to the rows of
// every segment taken relative to its mean (empty: too few rows).
QPolynomial ResidualAr(const std::vector<Signal>& residuals, int order) {
  if (order <= 0) return {1.0};
  const Eigen::Index n = order;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd row(n);
  for (const Signal& e : residuals) {
    if (e.size() <= static_cast<std::size_t>(4 * order)) continue;
    const double mean = std::accumulate(e.begin(), e.end(), 0.0) / static_cast<double>(e.size());
    for (std::size_t k = static_cast<std::size_t>(order); k < e.size(); ++k) {
      for (Eigen::Index i = 0; i < n; ++i)
        row(i) = -(e[k - 1 - static_cast<std::size_t>(i)] - mean);
      normal.noalias() += row * row.transpose();
      rhs += row * (e[k] - mean);
    }
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !(normal.trace() > 0)) return {1.0};
  const Eigen::VectorXd a = ldlt.solve(rhs);
  QPolynomial A(static_cast<std::size_t>(order) + 1, 0.0);
  A[0] = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) A[static_cast<std::size_t>(i) + 1] = a(i);
  // Minimum phase (its inverse, the noise model, stable).
  return Stabilised(A, kAuxiliaryStabilisedRadius);
}

std::optional<RefinedInstrumental> RefineInstrumental(const PhaseData& data,
                                                      const std::vector<Signal>& x,
                                                      const VrftReference& reference, int d,
                                                      double a_d, Eigen::VectorXd theta,
                                                      int iterations, int noise_order) {
  const bool pi = a_d == 0.0;
  const Eigen::Index p = pi ? 2 : 3;
  const QPolynomial S_prime = DivideByDifference(reference.sensitivity);
  if (reference.numerator.size() <= static_cast<std::size_t>(d)) return std::nullopt;
  const QPolynomial N_prime(reference.numerator.begin() + d, reference.numerator.end());
  const QPolynomial D_a = pi ? QPolynomial{1.0} : QPolynomial{1.0, -a_d};
  std::vector<QPolynomial> parts = {Multiply(Difference(1), D_a), D_a};
  if (!pi) parts.push_back(Difference(2));
  std::vector<QPolynomial> g;
  std::size_t lag = 0;
  for (const QPolynomial& part : parts) {
    g.push_back(Multiply(part, S_prime));
    lag = std::max(lag, g.back().size() - 1);
  }
  const QPolynomial h = Multiply(D_a, N_prime);
  lag = std::max(lag, h.size() - 1);
  // The unfiltered rows, per segment.
  struct SegmentRows {
    std::vector<Signal> phi, z;
    Signal w;
  };
  std::vector<SegmentRows> segment_rows;
  Eigen::Index rows = 0;
  for (std::size_t s = 0; s < data.y.size(); ++s) {
    if (data.y[s].size() <= lag + 4 * static_cast<std::size_t>(p)) continue;
    SegmentRows r;
    for (const QPolynomial& gj : g) {
      r.phi.push_back(FirRows(gj, data.y[s], lag));
      r.z.push_back(FirRows(gj, x[s], lag));
    }
    r.w = FirRows(h, data.u[s], lag);
    rows += static_cast<Eigen::Index>(r.w.size());
    segment_rows.push_back(std::move(r));
  }
  if (rows < 10 * p) return std::nullopt;
  std::optional<RefinedInstrumental> out;
  QPolynomial A_h = {1.0};  // the noise model's inverse: white at first
  for (int it = 0; it < iterations; ++it) {
    QPolynomial c(1, 0.0);
    for (std::size_t j = 0; j < parts.size(); ++j) {
      if (c.size() < parts[j].size()) c.resize(parts[j].size(), 0.0);
      for (std::size_t m = 0; m < parts[j].size(); ++m)
        c[m] += theta(static_cast<Eigen::Index>(j)) * parts[j][m];
    }
    QPolynomial F_den = Multiply(c, S_prime);
    if (!(std::abs(F_den[0]) > 0)) return out;
    const double lead = F_den[0];
    for (double& v : F_den) v /= lead;
    // A controller zero outside the unit circle (reflected: the same
    // magnitude, so the same weighting) would make F grow without bound.
    F_den = Stabilised(F_den, kAuxiliaryStabilisedRadius);
    const QPolynomial F_num = A_h;
    RefinedInstrumental r;
    r.reg.Phi.resize(rows, p);
    r.reg.Z.resize(rows, p);
    r.reg.t.resize(rows);
    Eigen::Index row = 0;
    for (const SegmentRows& sr : segment_rows) {
      const std::size_t n = sr.w.size();
      const Signal nuisance = Filter(F_num, F_den, Signal(n, 1.0));
      const double nn = std::inner_product(nuisance.begin(), nuisance.end(), nuisance.begin(), 0.0);
      const auto filtered = [&](const Signal& column) {
        Signal f = Filter(F_num, F_den, column);
        const double a = std::inner_product(nuisance.begin(), nuisance.end(), f.begin(), 0.0) / nn;
        for (std::size_t k = 0; k < n; ++k) f[k] -= a * nuisance[k];
        return f;
      };
      for (Eigen::Index j = 0; j < p; ++j) {
        const Signal fphi = filtered(sr.phi[static_cast<std::size_t>(j)]);
        const Signal fz = filtered(sr.z[static_cast<std::size_t>(j)]);
        for (std::size_t k = 0; k < n; ++k) {
          r.reg.Phi(row + static_cast<Eigen::Index>(k), j) = fphi[k];
          r.reg.Z(row + static_cast<Eigen::Index>(k), j) = fz[k];
        }
      }
      const Signal fw = filtered(sr.w);
      for (std::size_t k = 0; k < n; ++k) r.reg.t(row + static_cast<Eigen::Index>(k)) = fw[k];
      row += static_cast<Eigen::Index>(n);
      r.reg.segment_end.push_back(row);
      ++r.reg.segments;
    }
    r.reg.transient_rows = static_cast<int>(lag);
    try {
      r.theta = SolveScaled(r.reg.Z, r.reg.Phi, r.reg.t);
      r.covariance = Covariance(r.reg, r.reg.Z, r.reg.t - r.reg.Phi * r.theta);
    } catch (const std::invalid_argument&) {
      return out;
    }
    if (!(r.theta(0) > 0 && r.theta(1) > 0) || !r.theta.allFinite()) return out;
    theta = r.theta;
    out = std::move(r);
    if (noise_order > 0 && it + 1 < iterations) {
      // The equation error's colour, for the next pass: its rows through
      // 1 / (c S') alone, relative to each segment's mean.
      std::vector<Signal> residuals;
      for (const SegmentRows& sr : segment_rows) {
        Signal e = sr.w;
        for (Eigen::Index j = 0; j < p; ++j)
          for (std::size_t k = 0; k < e.size(); ++k)
            e[k] -= theta(j) * sr.phi[static_cast<std::size_t>(j)][k];
        const double mean = std::accumulate(e.begin(), e.end(), 0.0) / static_cast<double>(e.size());
        for (double& v : e) v -= mean;
        residuals.push_back(Filter({1.0}, F_den, e));
      }
      A_h = ResidualAr(residuals, noise_order);
    }
  }
  return out;
}

// Step response of a discrete closed loop over `samples`.
Signal DiscreteStep(const TransferFunction& tf, int samples) {
  return StepResponse(tf, samples * tf.sample_time_s).output;
}

struct Prediction {
  bool stable = false;
  double model_reference_error = kInfinity;
  double settling_time_s = kInfinity;
};

Prediction Predict(const TransferFunction& closed_loop, const TransferFunction& reference,
                   double band, int horizon) {
  Prediction p;
  for (const auto& pole : closed_loop.Poles())
    if (!(std::abs(pole) < 1.0)) return p;
  p.stable = true;
  const Signal s = DiscreteStep(closed_loop, horizon);
  const Signal s_d = DiscreteStep(reference, horizon);
  double difference = 0, energy = 0;
  for (std::size_t k = 0; k < s.size() && k < s_d.size(); ++k) {
    const double h = s[k] - (k > 0 ? s[k - 1] : 0.0);
    const double h_d = s_d[k] - (k > 0 ? s_d[k - 1] : 0.0);
    difference += (h - h_d) * (h - h_d);
    energy += h_d * h_d;
  }
  p.model_reference_error = std::sqrt(difference / energy);
  const std::size_t settled = SettledFrom(s, 1.0, band);
  p.settling_time_s = settled > s.size() ? kInfinity : settled * closed_loop.sample_time_s;
  return p;
}

}  // namespace

const char* VrftEstimatorName(VrftEstimator estimator) {
  switch (estimator) {
    case VrftEstimator::kOutputError:
      return "output-error";
    case VrftEstimator::kInstrumentalVariables:
      return "instrumental-variables";
    case VrftEstimator::kLeastSquares:
      return "least-squares";
  }
  return "?";
}

void VrftOptions::Validate() const {
  std::ostringstream problem;
  if (reference_kind != "auto" && reference_kind != "integrator" && reference_kind != "slow pole")
    problem << "reference_kind = \"" << reference_kind
            << "\" must be \"auto\", \"integrator\" or \"slow pole\"; ";
  if (!(reference_settling_fraction > 0.05 && reference_settling_fraction <= 1.0))
    problem << "reference_settling_fraction = " << reference_settling_fraction
            << " must lie in (0.05, 1]; ";
  if (!std::isnan(reference_b0) && !(reference_b0 > 0.0 && reference_b0 < 1.0))
    problem << "reference_b0 = " << reference_b0 << " must lie in (0, 1); ";
  if (derivative_poles.empty()) problem << "derivative_poles is empty; ";
  for (double a : derivative_poles)
    if (!(a >= 0.0 && a < 1.0)) problem << "derivative pole " << a << " outside [0, 1); ";
  if (!(transient_tolerance > 0 && transient_tolerance < 0.1))
    problem << "transient_tolerance = " << transient_tolerance << " must lie in (0, 0.1); ";
  if (input_whitening_order < 0 || input_whitening_order > 16)
    problem << "input_whitening_order = " << input_whitening_order << " must lie in [0, 16]; ";
  if (max_auxiliary_delay < 1 || max_auxiliary_delay > 8)
    problem << "max_auxiliary_delay = " << max_auxiliary_delay << " must lie in [1, 8]; ";
  if (max_auxiliary_order < 1 || max_auxiliary_order > 6)
    problem << "max_auxiliary_order = " << max_auxiliary_order << " must lie in [1, 6]; ";
  if (noise_model_order < 0 || noise_model_order > 16)
    problem << "noise_model_order = " << noise_model_order << " must lie in [0, 16]; ";
  if (instrumental_refinement_iterations < 0 || instrumental_refinement_iterations > 20)
    problem << "instrumental_refinement_iterations = " << instrumental_refinement_iterations
            << " must lie in [0, 20]; ";
  if (auxiliary_iterations < 0 || auxiliary_iterations > 20)
    problem << "auxiliary_iterations = " << auxiliary_iterations << " must lie in [0, 20]; ";
  if (!(determined_relative_error > 0)) problem << "determined_relative_error must be > 0; ";
  if (!(least_squares_bias_max > 0)) problem << "least_squares_bias_max must be > 0; ";
  const std::string text = problem.str();
  if (!text.empty()) throw std::invalid_argument("VRFT options: " + text.substr(0, text.size() - 2));
}

namespace {

// q-polynomials a / b as a function of z (both times z^n).
TransferFunction InZ(const QPolynomial& a, const QPolynomial& b, double T) {
  const std::size_t n = std::max(a.size(), b.size());
  QPolynomial num = a, den = b;
  num.resize(n, 0.0);
  den.resize(n, 0.0);
  TransferFunction tf;
  tf.numerator = Polynomial(num);
  tf.denominator = Polynomial(den);
  tf.sample_time_s = T;
  return tf;
}

// The settling samples of a reference's step and of its disturbance
// response q sensitivity / denominator (within band of its peak), over
// `horizon` samples (horizon + 1: not settled, or unstable).
std::pair<std::size_t, std::size_t> ReferenceSettling(const VrftReference& r, double band,
                                                      int horizon) {
  const std::size_t never = static_cast<std::size_t>(horizon) + 1;
  if (!(PoleRadius(r.denominator) < 1.0)) return {never, never};
  const Signal unit(static_cast<std::size_t>(horizon), 1.0);
  const Signal step = Filter(r.numerator, r.denominator, unit);
  const Signal disturbance = Filter(Multiply(r.sensitivity, Delay(1)), r.denominator, unit);
  double peak = 0;
  for (double v : disturbance) peak = std::max(peak, std::abs(v));
  return {SettledFrom(step, 1.0, band), SettledFrom(disturbance, 0.0, band * peak)};
}

// The peak over frequency of |1 - T_d| = |sensitivity / denominator| at
// q = e^(-j w): the peak sensitivity Ms of the loop T_d is the closed loop
// of (the ideal controller's loop).
double ReferencePeakSensitivity(const VrftReference& r) {
  constexpr int kFrequencies = 256;
  double peak = 0;
  for (int k = 0; k <= kFrequencies; ++k) {
    const std::complex<double> q = std::polar(1.0, -M_PI * k / kFrequencies);
    std::complex<double> num = 0, den = 0, power = 1;
    for (std::size_t i = 0; i < std::max(r.sensitivity.size(), r.denominator.size()); ++i) {
      if (i < r.sensitivity.size()) num += r.sensitivity[i] * power;
      if (i < r.denominator.size()) den += r.denominator[i] * power;
      power *= q;
    }
    peak = std::max(peak, std::abs(num / den));
  }
  return peak;
}

}  // namespace

TransferFunction VrftReference::InZ(double T) const { return gmaw::InZ(numerator, denominator, T); }

// B(q) / A(q): its numerator's leading zeros (E_W's delay) drop out.
TransferFunction VrftAuxiliaryModel::InZ(double T) const { return gmaw::InZ(b, a, T); }

VrftReference VrftIntegratorReference(double b0, int d) {
  VrftReference r;
  r.kind = "integrator";
  r.b0 = b0;
  r.numerator = Multiply({b0}, Delay(d + 1));
  r.sensitivity = Difference(1);
  r.denominator = ReferenceDenominator(b0, d);
  return r;
}

VrftReference VrftSlowPoleReference(double p, double n0, double zero, int d) {
  VrftReference r;
  r.kind = "slow pole";
  r.slow_pole = p;
  r.n0 = n0;
  r.zero = zero;
  r.numerator = Multiply({n0, -n0 * zero}, Delay(d + 1));
  r.sensitivity = Multiply(Difference(1), {1.0, -p});
  r.denominator = r.sensitivity;
  r.denominator.resize(std::max(r.denominator.size(), r.numerator.size()), 0.0);
  for (std::size_t i = 0; i < r.numerator.size(); ++i) r.denominator[i] += r.numerator[i];
  return r;
}

std::optional<VrftReference> VrftSlowPoleReferenceFor(double p, double settling_time_s,
                                                      double band, double T, int d,
                                                      double max_pole_radius) {
  const int target = static_cast<int>(std::floor(settling_time_s / T + 1e-9));
  const int horizon = std::max(4 * target, target + 200);
  std::optional<VrftReference> best;
  double best_peak = kInfinity;
  std::size_t best_worst = std::numeric_limits<std::size_t>::max();
  std::optional<VrftReference> fastest;
  constexpr int kZeros = 40, kGains = 160;
  for (int iz = 0; iz <= kZeros; ++iz) {
    // The PI's zero from 0 up to the pole itself (excluded: that cancels it).
    const double zero = p * iz / (kZeros + 1.0);
    for (int ig = 0; ig <= kGains; ++ig) {
      const double n0 = std::pow(10.0, -4.0 + 4.3 * ig / kGains);
      VrftReference r = VrftSlowPoleReference(p, n0, zero, d);
      if (!(PoleRadius(r.denominator) <= max_pole_radius)) continue;
      const auto [step, disturbance] = ReferenceSettling(r, band, horizon);
      const std::size_t worst = std::max(step, disturbance);
      if (worst < best_worst) {
        best_worst = worst;
        fastest = r;
      }
      if (worst > static_cast<std::size_t>(target)) continue;
      // Of those that settle in time, the least peak sensitivity: the
      // most room for what the data do not show (a converter or sensor
      // lag), and then the least gain.
      const double peak = ReferencePeakSensitivity(r);
      if (!best || peak < best_peak - kPeakTie || (peak < best_peak + kPeakTie && n0 < best->n0)) {
        best = r;
        best_peak = std::min(best_peak, peak);
      }
    }
  }
  if (!fastest) return std::nullopt;
  VrftReference chosen = best ? *best : *fastest;
  const auto [step, disturbance] = ReferenceSettling(chosen, band, horizon);
  chosen.settling_time_s = step > static_cast<std::size_t>(horizon) ? kInfinity : step * T;
  chosen.disturbance_settling_time_s =
      disturbance > static_cast<std::size_t>(horizon) ? kInfinity : disturbance * T;
  return chosen;
}

TransferFunction VrftReferenceModel(double b0, double sample_time_s, int d) {
  return VrftIntegratorReference(b0, d).InZ(sample_time_s);
}

double VrftReferenceB0(double settling_time_s, double band, double sample_time_s, int d) {
  const int target = static_cast<int>(std::floor(settling_time_s / sample_time_s + 1e-9));
  const int horizon = std::max(4 * target, target + 200);
  auto meets = [&](double b0) {
    return ReferenceSettlingSamples(b0, d, band, horizon) <= target;
  };
  // The fastest b0 on a logarithmic grid, then the least b0 under it that
  // meets the target (bisection between grid points).
  std::vector<double> grid;
  for (int i = 0; i <= 400; ++i) grid.push_back(std::pow(10.0, -5.0 + 5.0 * i / 400.0));
  int fastest = 0;
  int fastest_samples = std::numeric_limits<int>::max();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const int samples = ReferenceSettlingSamples(grid[i], d, band, horizon);
    if (samples < fastest_samples) {
      fastest_samples = samples;
      fastest = static_cast<int>(i);
    }
  }
  if (fastest_samples > target) return grid[static_cast<std::size_t>(fastest)];
  int first = fastest;
  while (first > 0 && meets(grid[static_cast<std::size_t>(first) - 1])) --first;
  if (first == 0) return grid[0];
  double lo = grid[static_cast<std::size_t>(first) - 1], hi = grid[static_cast<std::size_t>(first)];
  for (int it = 0; it < 40; ++it) {
    const double mid = std::sqrt(lo * hi);
    (meets(mid) ? hi : lo) = mid;
  }
  return hi;
}

std::optional<PidGains> VrftGains(const Eigen::VectorXd& theta, double a_d, double T) {
  if (theta.size() < 2) return std::nullopt;
  const double Kp = theta(0), b_i = theta(1);
  const double b_d = theta.size() > 2 ? theta(2) : 0.0;
  if (!(Kp > 0 && b_i > 0 && b_d >= 0) || !std::isfinite(Kp + b_i + b_d)) return std::nullopt;
  PidGains g;
  g.Kp = Kp;
  g.Ti_s = Kp * T / b_i;
  if (a_d > 0 && b_d > 0) {
    g.N = b_d / (Kp * a_d);
    g.Td_s = a_d * g.N * T / (1.0 - a_d);
  } else {
    g.Td_s = 0;
    g.N = 10;
  }
  const PidGainsRanges& r = kPidGainsRanges;
  if (g.Kp < r.Kp_min_V_per_A || g.Kp > r.Kp_max_V_per_A || g.Ti_s < r.Ti_min_s ||
      g.Ti_s > r.Ti_max_s || g.Td_s > r.Td_max_s || g.N < r.N_min || g.N > r.N_max)
    return std::nullopt;
  return g;
}

DisturbanceResponse StepDisturbanceResponse(const TransferFunction& plant_z, const PidGains& gains,
                                            int d, double band) {
  DisturbanceResponse result;
  result.settling_time_s = kInfinity;
  const double T = plant_z.sample_time_s;
  const TransferFunction controller =
      Series(DiscretePidTransferFunction(gains, T), SampleDelay(d, T));
  // P / (1 + C P) = N_P D_C / (D_P D_C + N_P N_C), without the plant's
  // poles left uncancelled in a product.
  TransferFunction response;
  response.numerator = plant_z.numerator * controller.denominator;
  response.denominator =
      plant_z.denominator * controller.denominator + plant_z.numerator * controller.numerator;
  response.sample_time_s = T;
  for (const auto& pole : response.Poles())
    if (!(std::abs(pole) < 1.0)) return result;
  const int samples = static_cast<int>(std::ceil(50e-3 / T));
  const Signal s = DiscreteStep(response, samples);
  for (double v : s) result.peak_A = std::max(result.peak_A, std::abs(v));
  const std::size_t settled = SettledFrom(s, 0.0, band * result.peak_A);
  if (settled <= s.size()) result.settling_time_s = settled * T;
  return result;
}

namespace {

// Each segment relative to its first sample.
PhaseData PhaseDataOf(const std::vector<VrftSegment>& segments) {
  PhaseData data;
  for (const VrftSegment& s : segments) {
    if (s.e_w_V.size() != s.i_A.size())
      throw std::invalid_argument("a segment's E_W and current differ in length");
    if (s.e_w_V.empty()) continue;
    Signal u(s.e_w_V.size()), y(s.i_A.size());
    for (std::size_t k = 0; k < u.size(); ++k) {
      u[k] = s.e_w_V[k] - s.e_w_V[0];
      y[k] = s.i_A[k] - s.i_A[0];
    }
    data.u.push_back(std::move(u));
    data.y.push_back(std::move(y));
    data.u0.push_back(s.e_w_V[0]);
    data.y0.push_back(s.i_A[0]);
  }
  return data;
}

}  // namespace

VrftAuxiliaryModel FitVrftAuxiliaryModel(const std::vector<VrftSegment>& segments,
                                         const VrftOptions& options) {
  options.Validate();
  const PhaseData data = PhaseDataOf(segments);
  if (data.u.empty()) throw std::invalid_argument("no segment to fit an auxiliary model to");
  // E_W constant in every segment (each taken relative to its first
  // sample): no model to fit, and the whitening would refuse it too.
  if (std::all_of(data.u.begin(), data.u.end(), [](const Signal& u) {
        return std::all_of(u.begin(), u.end(), [](double v) { return v == 0.0; });
      }))
    throw NotExcited();
  return AuxiliaryModel(data, options);
}

double VrftEquilibriumEw(const VrftAuxiliaryModel& model, double i_A) {
  const ValuesAtOne v = AtOne(model);
  if (!std::isfinite(model.constant) || v.B == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (v.A * i_A - model.constant) / v.B;
}

double VrftRampEw(const VrftAuxiliaryModel& model, double i_A, double ramp_A_per_s,
                  double sample_time_s) {
  const ValuesAtOne v = AtOne(model);
  const double r = ramp_A_per_s * sample_time_s;
  const double s = v.B != 0.0 ? r * v.A / v.B : std::numeric_limits<double>::quiet_NaN();
  return VrftEquilibriumEw(model, i_A) + (s * v.dB - r * v.dA) / v.B;
}

std::optional<PhaseOnset> VrftPhaseOnset(Phase phase, const VrftAuxiliaryModel& short_circuit,
                                         const VrftAuxiliaryModel& arc, const ControlSpec& spec,
                                         double short_circuit_s) {
  PhaseOnset onset;
  onset.floor_current_A = spec.floor_current_A;
  double carried = 0;
  if (phase == Phase::kShortCircuit) {
    onset.current_A = spec.floor_current_A;
    carried = VrftEquilibriumEw(arc, onset.current_A);
    onset.e_w_offset_V = carried - VrftEquilibriumEw(short_circuit, onset.current_A);
  } else {
    onset.current_A =
        spec.floor_current_A + spec.short_circuit.ramp_A_per_s * short_circuit_s;
    carried = VrftRampEw(short_circuit, onset.current_A, spec.short_circuit.ramp_A_per_s,
                         spec.sample_time_s());
    onset.e_w_offset_V = carried - VrftEquilibriumEw(arc, onset.current_A);
  }
  if (!std::isfinite(onset.e_w_offset_V) || !std::isfinite(onset.current_A)) return std::nullopt;
  return onset;
}

VrftPhaseResult DesignPhaseVrft(Phase phase, const std::vector<VrftSegment>& segments,
                                const ControlSpec& spec, const VrftOptions& options) {
  options.Validate();
  const PhaseSpec& phase_spec = spec.phase(phase);
  const double T = spec.sample_time_s();
  const int d = spec.computation_delay_samples;

  VrftPhaseResult result;
  result.phase = phase;
  result.sample_time_s = T;
  result.computation_delay_samples = d;
  result.estimator = options.estimator;

  const PhaseData data = PhaseDataOf(segments);
  if (data.u.empty())
    throw std::invalid_argument(std::string("no ") + PhaseName(phase) + " segment in the logs");
  // The median segment's length, in samples.
  const std::size_t median_segment_samples = [&] {
    std::vector<std::size_t> lengths;
    for (const Signal& y : data.y) lengths.push_back(y.size());
    std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2),
                     lengths.end());
    return lengths[lengths.size() / 2];
  }();

  const QPolynomial A_u = WhiteningFilter(data, options.input_whitening_order);
  result.auxiliary = options.auxiliary ? *options.auxiliary : AuxiliaryModel(data, options);
  std::vector<Signal> x;
  for (const Signal& u : data.u) x.push_back(Forced(result.auxiliary, u));
  const TransferFunction g_aux = result.auxiliary.InZ(T);
  const int horizon = std::max(static_cast<int>(std::ceil(8 * phase_spec.settling_time_s / T)), 400);

  // The reference model (see VrftReference), with the loop's delays: the
  // computation's d and the plant's relative degree as the data show it
  // (the auxiliary model's E_W delay), d_ref + 1 = d + delay in all.
  const int d_ref = d + result.auxiliary.delay_samples - 1;
  const double target_s = options.reference_settling_fraction * phase_spec.settling_time_s;
  result.reference_b0 = std::isnan(options.reference_b0)
                            ? VrftReferenceB0(target_s, phase_spec.settling_band, T, d_ref)
                            : options.reference_b0;
  double slow_pole = 0;
  for (const auto& pole : Polynomial(result.auxiliary.a).Roots()) {
    const double settled_fraction = std::pow(std::abs(pole), phase_spec.settling_time_s / T);
    if (std::abs(pole.imag()) <= 1e-9 && pole.real() > 0 && pole.real() < 1 &&
        settled_fraction > phase_spec.settling_band)
      slow_pole = std::max(slow_pole, pole.real());
  }
  // The ideal loop's disturbance response G_aux (1 - T_d), settled within
  // the band of its peak.
  const auto ideal_disturbance_s = [&](const VrftReference& r) {
    const TransferFunction response = Series(g_aux, InZ(r.sensitivity, r.denominator, T));
    for (const auto& pole : response.Poles())
      if (!(std::abs(pole) < 1.0 + 1e-9) && std::abs(pole) > kAuxiliaryPoleRadiusMax) return kInfinity;
    const Signal step = DiscreteStep(response, static_cast<int>(std::ceil(50e-3 / T)));
    double peak = 0;
    for (double v : step) peak = std::max(peak, std::abs(v));
    const std::size_t settled = SettledFrom(step, 0.0, phase_spec.settling_band * peak);
    return settled > step.size() ? kInfinity : settled * T;
  };
  VrftReference integrator = VrftIntegratorReference(result.reference_b0, d_ref);
  {
    const int h = static_cast<int>(std::ceil(8 * phase_spec.settling_time_s / T)) + 200;
    const auto [step, disturbance] = ReferenceSettling(integrator, phase_spec.settling_band, h);
    integrator.settling_time_s = step > static_cast<std::size_t>(h) ? kInfinity : step * T;
    integrator.disturbance_settling_time_s = ideal_disturbance_s(integrator);
  }
  const bool want_slow_pole = options.reference_kind == "slow pole";
  if (want_slow_pole && !(slow_pole > 0))
    throw std::invalid_argument(std::string(PhaseName(phase)) +
                                ": the slow-pole reference was asked for, and the data's "
                                "auxiliary model has no slow real pole");
  // The references in the order they are tried (each made when its turn
  // comes): the integrator's, then slow-pole references from the slowest
  // (1 of the settling target) down to 0.6 of it. The slowest that the
  // predicted loop meets the spec with is taken: a faster T_d than needed
  // asks for more integral and less phase margin behind a converter lag.
  std::vector<double> slow_pole_fractions;
  double max_radius = 0.0;
  if (slow_pole > 0 && options.reference_kind != "integrator") {
    slow_pole_fractions = {1.0, 0.9, 0.8, 0.7, 0.6};
    // Its poles must let the filters' transient die out within a third of
    // the median segment, or too few rows are left.
    const double transient_max = static_cast<double>(median_segment_samples) / 3.0;
    for (double rho = 0.5; rho < 0.9999; rho += 0.0005)
      if (DecaySamples(rho, options.transient_tolerance) <= transient_max) max_radius = rho;
  }
  const std::size_t tries = (want_slow_pole ? 0 : 1) + slow_pole_fractions.size();
  const auto reference_at = [&](std::size_t i) -> std::optional<VrftReference> {
    if (!want_slow_pole && i == 0) return integrator;
    const double fraction = slow_pole_fractions[i - (want_slow_pole ? 0 : 1)];
    std::optional<VrftReference> found = VrftSlowPoleReferenceFor(
        slow_pole, fraction * target_s, phase_spec.settling_band, T, d_ref, std::sqrt(max_radius));
    if (found) found->disturbance_settling_time_s = ideal_disturbance_s(*found);
    return found;
  };
  struct Candidate {
    VrftReference reference;
    double a_d = 0;
    Regression reg;
    // The reference's filtered signals the regression was built from (the
    // output-error covariance shifts G_aux in them).
    std::shared_ptr<const ReferenceSignals> filtered;
    Eigen::VectorXd theta_oe, theta_iv, theta_ls;
    PidGains gains;
    Prediction prediction;
    DisturbanceResponse disturbance;
    double after_switch_s = std::numeric_limits<double>::quiet_NaN();
    bool b_i_fixed = false;
  };
  // The predicted loop's settling after a phase change (the model-based
  // path's analysis, AnalyseLoop, with G_aux for the plant).
  const auto settling_after_switch = [&](const PidGains& gains) {
    if (!options.onset) return std::numeric_limits<double>::quiet_NaN();
    LoopAnalysisOptions analysis;
    analysis.peak_sensitivity_only = true;
    const PhaseLoop loop{Series(DiscretePidTransferFunction(gains, T), SampleDelay(d, T)), g_aux};
    return AnalyseLoop(loop, phase_spec, *options.onset, analysis).settling_time_after_switch_s;
  };
  // The median phase's duration (for a b_i the data leave undetermined).
  const double median_phase_s = static_cast<double>(median_segment_samples) * T;
  std::string last_problem = "no derivative pole gave valid gains";
  // The best controller for one reference model over the derivative poles.
  const auto design_for = [&](const VrftReference& reference,
                              const std::vector<double>& derivative_poles) {
    const TransferFunction reference_tf = reference.InZ(T);
    const bool with_derivative =
        std::any_of(derivative_poles.begin(), derivative_poles.end(), [](double a) { return a != 0.0; });
    const auto filtered = std::make_shared<const ReferenceSignals>(
        FilterForReference(data, x, A_u, reference, d, with_derivative));
    std::optional<Candidate> best;
    for (double a_d : derivative_poles) {
      Candidate c;
      c.reference = reference;
      c.a_d = a_d;
      c.filtered = filtered;
      c.reg = BuildRegression(data, *filtered, a_d, options.transient_tolerance);
      if (c.reg.t.size() < 10 * c.reg.Phi.cols()) {
        last_problem = "the segments are shorter than the filters' transient (" +
                       std::to_string(c.reg.transient_rows) + " samples)";
        continue;
      }
      try {
        c.theta_ls = SolveScaled(c.reg.Phi, c.reg.Phi, c.reg.t);
        c.theta_iv = SolveScaled(c.reg.Z, c.reg.Phi, c.reg.t);
        c.theta_oe = SolveScaled(c.reg.Z, c.reg.Z, c.reg.t);
      } catch (const std::invalid_argument&) {
        last_problem = "the regressors are singular";
        continue;
      }
      Eigen::VectorXd& theta = options.estimator == VrftEstimator::kLeastSquares ? c.theta_ls
                               : options.estimator == VrftEstimator::kInstrumentalVariables
                                   ? c.theta_iv
                                   : c.theta_oe;
      // b_i that the data leave undetermined can come out <= 0 (the short
      // circuit's ideal Ti, some 5 ms, is longer than its phases): it is
      // then fixed at Ti = the median phase, the integral acting over one
      // phase, and Kp (and b_d) estimated again with it.
      if (theta(0) > 0 && !(theta(1) > 0)) {
        const double b_i = theta(0) * T / median_phase_s;
        const Eigen::MatrixXd& instruments =
            options.estimator == VrftEstimator::kLeastSquares ? c.reg.Phi : c.reg.Z;
        const Eigen::MatrixXd& regressors =
            options.estimator == VrftEstimator::kOutputError ? c.reg.Z : c.reg.Phi;
        std::vector<Eigen::Index> free = {0};
        if (theta.size() > 2) free.push_back(2);
        Eigen::MatrixXd Phi_free(c.reg.Phi.rows(), static_cast<Eigen::Index>(free.size()));
        Eigen::MatrixXd Z_free(c.reg.Phi.rows(), static_cast<Eigen::Index>(free.size()));
        for (std::size_t j = 0; j < free.size(); ++j) {
          Phi_free.col(static_cast<Eigen::Index>(j)) = regressors.col(free[j]);
          Z_free.col(static_cast<Eigen::Index>(j)) = instruments.col(free[j]);
        }
        try {
          const Eigen::VectorXd reduced =
              SolveScaled(Z_free, Phi_free, c.reg.t - b_i * regressors.col(1));
          theta(0) = reduced(0);
          theta(1) = theta(0) > 0 ? theta(0) * T / median_phase_s : b_i;
          if (theta.size() > 2) theta(2) = reduced(1);
          c.b_i_fixed = true;
        } catch (const std::invalid_argument&) {
        }
      }
      const auto gains = VrftGains(theta, a_d, T);
      if (!gains) {
        last_problem = "theta = (" + std::to_string(theta(0)) + ", " + std::to_string(theta(1)) +
                       (theta.size() > 2 ? ", " + std::to_string(theta(2)) : std::string()) +
                       ") gives no valid PID";
        continue;
      }
      c.gains = *gains;
      const TransferFunction open_loop = Series(
          Series(DiscretePidTransferFunction(c.gains, T), SampleDelay(d, T)), g_aux);
      c.prediction =
          Predict(ClosedLoop(open_loop), reference_tf, phase_spec.settling_band, horizon);
      // A stable predicted loop before any unstable one; then a derivative
      // must bring the loop 1 % nearer T_d than a simpler controller.
      const bool better =
          !best || (c.prediction.stable && !best->prediction.stable) ||
          (c.prediction.stable == best->prediction.stable &&
           c.prediction.model_reference_error < kDerivativeGain * best->prediction.model_reference_error);
      if (better) best = std::move(c);
    }
    if (best) {
      best->disturbance =
          StepDisturbanceResponse(g_aux, best->gains, d, phase_spec.settling_band);
      best->after_switch_s = settling_after_switch(best->gains);
    }
    return best;
  };
  // Of the references, the first whose predicted loop settles in time
  // after a step of the reference and after a step of E_W; else the first
  // that settles after the reference's step; else the one that settles
  // soonest.
  std::optional<Candidate> best;
  const auto rank = [&](const Candidate& c) {
    if (!c.prediction.stable) return 3;
    const bool step = c.prediction.settling_time_s <= phase_spec.settling_time_s;
    // The response after a phase change (an offset state, not only a
    // step) must settle in time: predicted from both phases' data when the
    // onset is known; else the slow-pole references' step must leave room
    // for it.
    const bool room =
        options.onset ? c.after_switch_s <= phase_spec.settling_time_s
                      : c.reference.kind != "slow pole" ||
                            c.prediction.settling_time_s <= kAfterSwitchRoom * phase_spec.settling_time_s;
    if (step && !room) return 1;
    const bool disturbance = c.disturbance.settling_time_s <= phase_spec.settling_time_s;
    return step && disturbance ? 0 : step ? 1 : 2;
  };
  bool any_slow_pole = false;
  std::vector<VrftReference> tried;
  bool best_full = false;  // designed over every derivative pole
  for (std::size_t i = 0; i < tries; ++i) {
    const std::optional<VrftReference> reference = reference_at(i);
    if (!reference) continue;
    // Two settling targets can give the same reference (the grid's least
    // gain): it is designed once.
    if (std::find_if(tried.begin(), tried.end(), [&](const VrftReference& r) {
          return r.numerator == reference->numerator && r.denominator == reference->denominator;
        }) != tried.end())
      continue;
    tried.push_back(*reference);
    any_slow_pole = any_slow_pole || reference->kind == "slow pole";
    // A reference that another may follow is first judged with the PI
    // alone (the derivative poles cost most of the design); only the one
    // taken is designed over them all.
    const bool more_follow = i + 1 < tries;
    const bool pi_only = options.derivative_poles.size() > 1 && more_follow;
    std::optional<Candidate> c =
        design_for(*reference, pi_only ? std::vector<double>{options.derivative_poles.front()}
                                       : options.derivative_poles);
    bool full_design = !pi_only;
    if (c && pi_only && rank(*c) == 0) {
      std::optional<Candidate> full = design_for(*reference, options.derivative_poles);
      if (full && rank(*full) == 0) c = std::move(full);
      full_design = true;
    }
    if (!c) continue;
    if (!best || rank(*c) < rank(*best) ||
        (rank(*c) == 2 && rank(*best) == 2 &&
         c->prediction.settling_time_s < best->prediction.settling_time_s)) {
      best = std::move(c);
      best_full = full_design;
    }
    if (rank(*best) == 0) break;
  }
  if (best && !best_full) {
    std::optional<Candidate> full = design_for(best->reference, options.derivative_poles);
    if (full && rank(*full) <= rank(*best)) best = std::move(full);
  }
  if (want_slow_pole && !any_slow_pole)
    throw std::invalid_argument(std::string(PhaseName(phase)) +
                                ": no slow-pole reference settles with its transient within "
                                "these segments");
  if (!best) throw std::invalid_argument(std::string(PhaseName(phase)) + ": " + last_problem);
  result.reference = best->reference;
  result.reference_model = result.reference.InZ(T);
  result.reference_settling_time_s = result.reference.settling_time_s;
  const bool use_slow_pole = result.reference.kind == "slow pole";

  Candidate& c = *best;
  // The optimal instrumental variables (RefineInstrumental), from the
  // basic estimate, for the reference and a_d chosen. They are taken when
  // they agree with the basic estimate within kRefinedAgreement of its
  // standard errors: for a controller in the class both are consistent
  // and the refined one varies less; a disagreement says the ideal
  // controller is not in the class, where the basic estimate's limit is
  // J_VR's minimiser (the model-reference criterion's approximation) and
  // the refined one's is not.
  result.theta_basic_instrumental = c.theta_iv;
  std::optional<Eigen::MatrixXd> refined_covariance;
  const bool output_error = options.estimator == VrftEstimator::kOutputError;
  if (options.estimator == VrftEstimator::kInstrumentalVariables &&
      options.instrumental_refinement_iterations > 0) {
    if (c.b_i_fixed) {
      result.instrumental_refinement = "basic: b_i is fixed";
    } else {
      const Eigen::MatrixXd basic_covariance =
          Covariance(c.reg, c.reg.Z, c.reg.t - c.reg.Phi * c.theta_iv);
      std::optional<RefinedInstrumental> refined =
          RefineInstrumental(data, x, c.reference, d, c.a_d, c.theta_iv,
                             options.instrumental_refinement_iterations,
                             options.noise_model_order);
      std::optional<PidGains> refined_gains;
      if (refined) refined_gains = VrftGains(refined->theta, c.a_d, T);
      if (!refined || !refined_gains) {
        result.instrumental_refinement = "basic: the refinement gave no valid PID";
      } else {
        double worst = 0;
        for (Eigen::Index j = 0; j < refined->theta.size(); ++j) {
          const double sd = std::sqrt(basic_covariance(j, j));
          if (sd > 0) worst = std::max(worst, std::abs(refined->theta(j) - c.theta_iv(j)) / sd);
        }
        result.instrumental_refinement_disagreement = worst;
        if (worst > kRefinedAgreement) {
          result.instrumental_refinement =
              "basic: the refined estimate differs from it by " + std::to_string(worst) +
              " standard errors (the ideal controller is not in the class)";
        } else {
          result.instrumental_refinement = "refined";
          c.theta_iv = refined->theta;
          c.gains = *refined_gains;
          const TransferFunction open_loop = Series(
              Series(DiscretePidTransferFunction(c.gains, T), SampleDelay(d, T)), g_aux);
          c.prediction = Predict(ClosedLoop(open_loop), c.reference.InZ(T),
                                 phase_spec.settling_band, horizon);
          c.disturbance = StepDisturbanceResponse(g_aux, c.gains, d, phase_spec.settling_band);
          c.after_switch_s = settling_after_switch(c.gains);
          refined_covariance = refined->covariance;
        }
      }
    }
  }
  result.a_d = c.a_d;
  result.theta_instrumental = c.theta_iv;
  result.theta_least_squares = c.theta_ls;
  result.theta_output_error = c.theta_oe;
  result.theta = options.estimator == VrftEstimator::kLeastSquares ? c.theta_ls
                 : output_error                                    ? c.theta_oe
                                                                   : c.theta_iv;
  // Against the consistent estimate of the estimator asked for (the
  // output-error one when least squares is).
  result.least_squares_Kp_bias =
      c.theta_ls(0) /
          (options.estimator == VrftEstimator::kInstrumentalVariables ? c.theta_iv : c.theta_oe)(0) -
      1.0;
  result.gains = c.gains;
  result.gains_valid = true;
  result.segments = c.reg.segments;
  result.rows = static_cast<int>(c.reg.t.size());
  result.transient_rows_per_segment = c.reg.transient_rows;
  const Eigen::VectorXd residual =
      c.reg.t - (output_error ? c.reg.Z : c.reg.Phi) * result.theta;
  result.vrft_cost = residual.squaredNorm() / static_cast<double>(residual.size());
  if (refined_covariance) {
    result.covariance = *refined_covariance;
  } else if (output_error) {
    result.covariance = OutputErrorThetaCovariance(data, result.auxiliary, *c.filtered, c.a_d,
                                                   options.transient_tolerance);
  } else {
    result.covariance = Covariance(
        c.reg, options.estimator == VrftEstimator::kLeastSquares ? c.reg.Phi : c.reg.Z, residual);
  }
  result.Kp_relative_error = std::sqrt(result.covariance(0, 0)) / std::abs(result.theta(0));
  result.b_i_relative_error = std::sqrt(result.covariance(1, 1)) / std::abs(result.theta(1));
  result.b_i_determined =
      !c.b_i_fixed && result.b_i_relative_error <= options.determined_relative_error;
  result.b_i_fixed = c.b_i_fixed;
  result.predicted_stable = c.prediction.stable;
  result.predicted_model_reference_error = c.prediction.model_reference_error;
  result.predicted_settling_time_s = c.prediction.settling_time_s;
  result.predicted_disturbance_peak_A = c.disturbance.peak_A;
  result.predicted_disturbance_settling_s = c.disturbance.settling_time_s;
  result.predicted_settling_after_switch_s = c.after_switch_s;

  std::ostringstream m;
  m << PhaseName(phase) << ": VRFT (" << VrftEstimatorName(options.estimator) << ") "
    << (c.a_d == 0 ? std::string("PI") : "PID with a_d = " + std::to_string(c.a_d))
    << " from " << result.segments << " segments, " << result.rows << " rows ("
    << result.transient_rows_per_segment << " transient rows dropped per segment); T_d ("
    << result.reference.kind
    << (use_slow_pole ? " " + std::to_string(slow_pole) : std::string()) << ") settles in "
    << result.reference_settling_time_s * 1e6 << " us; predicted loop settles in "
    << result.predicted_settling_time_s * 1e6 << " us";
  if (options.onset)
    m << " (after a phase change: " << result.predicted_settling_after_switch_s * 1e6 << " us)";
  m << ", model-reference error " << result.predicted_model_reference_error;
  if (c.b_i_fixed)
    m << "; b_i is not determined by these logs (its estimate was not positive): fixed at "
         "Ti = the median phase, "
      << median_phase_s * 1e6 << " us";
  else if (!result.b_i_determined)
    m << "; b_i is not well determined by these logs (relative standard error "
      << result.b_i_relative_error << ")";
  if (options.estimator == VrftEstimator::kLeastSquares &&
      std::abs(result.least_squares_Kp_bias) > options.least_squares_bias_max)
    m << "; least squares is biased by the current's noise: its Kp is "
      << result.least_squares_Kp_bias * 100 << " % off the instrumental-variables estimate";
  result.message = m.str();
  return result;
}

}  // namespace gmaw

#include "ident_start.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>
#include <limits>

#include <Eigen/Dense>
#include <nlopt.hpp>

namespace gmaw::ident_internal {
namespace {

// Runs shorter than this carry too little curvature for the regression.
constexpr std::size_t kMinRunSamples = 8;
// Half-width of the moving average that takes the pointwise noise out of
// the current where it multiplies tau (an errors-in-variables regressor).
constexpr std::size_t kSmoothingHalfWidth = 2;
constexpr std::size_t kMaxGlobalSegments = 24;
constexpr unsigned kGlobalSeed = 20240601;

// The features of the equation-error regressions at one sample, the
// integrals running from the first sample of a run of used samples.
// Short circuit:
//   0: L i~ + R_L int i - int E_W    (i~: the current smoothed)
//   1: int i      2: iint i      3: iint E_W - R_L iint i - L int i
//   4: -iiint i   5: int E_W - L i - R_L int i      6: t - t_a
// Arc: 0: int i   1: int E_W - L i - R_L int i      2: t - t_a
inline constexpr int kShortCircuitFeatures = 7;
inline constexpr int kArcFeatures = 3;

// Cross products of the features over all runs, with each run's own
// nuisance columns projected out: [1] (P1, an unknown initial current) and
// [1, t - t_a] (P2, and an unknown capacitor voltage). Streaming: the sums
// of a run give its projection in closed form, so no run is stored.
template <int k>
struct RegressionSums {
  using Matrix = Eigen::Matrix<double, k, k>;
  Matrix P1 = Matrix::Zero();
  Matrix P2 = Matrix::Zero();
  std::size_t runs = 0;
  double duration_s = 0;  // summed over runs
};

template <int k>
class RunAccumulator {
 public:
  using Vector = Eigen::Matrix<double, k, 1>;
  using Matrix = Eigen::Matrix<double, k, k>;
  // f(k - 1) is t - t_a.
  void Add(const Vector& f) {
    AddOuterUpper<k>(M_, f);
    s_ += f;
    st_ += f * f(k - 1);
    ++n_;
  }
  void Flush(RegressionSums<k>* sums) {
    if (n_ >= kMinRunSamples) {
      const double n = static_cast<double>(n_);
      const Matrix M = M_.template selfadjointView<Eigen::Upper>();
      const Matrix P1 = M - s_ * s_.transpose() / n;
      const Vector c = st_ - s_ * (s_(k - 1) / n);  // sum f (t - mean t)
      const double ctt = c(k - 1);
      sums->P1 += P1;
      sums->P2 += ctt > 0 ? Matrix(P1 - c * c.transpose() / ctt) : P1;
      ++sums->runs;
    }
    M_.setZero();
    s_.setZero();
    st_.setZero();
    n_ = 0;
  }
  std::size_t size() const { return n_; }

 private:
  Matrix M_ = Matrix::Zero();
  Vector s_ = Vector::Zero();
  Vector st_ = Vector::Zero();
  std::size_t n_ = 0;
};

// The integrals of one run, advanced sample by sample.
struct RunIntegrals {
  double t = 0, Ii = 0, IIi = 0, IIIi = 0, IE = 0, IIE = 0;
  void Step(double h, double i_before, double i_now, double e_w_before) {
    const double Ii_before = Ii, IIi_before = IIi, IE_before = IE;
    t += h;
    Ii += 0.5 * (i_before + i_now) * h;
    IIi += 0.5 * (Ii_before + Ii) * h;
    IIIi += 0.5 * (IIi_before + IIi) * h;
    // E_W is held over each step: its integral is exact.
    IE += e_w_before * h;
    IIE += 0.5 * (IE_before + IE) * h;
  }
};

// Calls features(segment, k, integrals) for every sample of every run of
// used samples and adds the result to the run's accumulator.
template <int k, typename FeatureFunction>
RegressionSums<k> AccumulateRegression(const IdentificationData& data,
                                       FeatureFunction&& features) {
  RegressionSums<k> sums;
  RunAccumulator<k> run;
  for (const IdentificationSegment& segment : data.segments) {
    std::size_t n = 0;
    while (n < segment.size()) {
      if (!(segment.use[n] & kUseCurrent)) {
        ++n;
        continue;
      }
      std::size_t end = n;
      while (end < segment.size() && (segment.use[end] & kUseCurrent)) ++end;
      RunIntegrals integrals;
      for (std::size_t m = n; m < end; ++m) {
        if (m > n) {
          integrals.Step(data.steps_s[segment.StepIndex(m - 1)],
                         segment.i_w_A[m - 1], segment.i_w_A[m],
                         segment.e_w_V[m - 1]);
        }
        run.Add(features(segment, n, end, m, integrals));
      }
      if (run.size() >= kMinRunSamples) sums.duration_s += integrals.t;
      run.Flush(&sums);
      n = end;
    }
  }
  return sums;
}

// Least squares of feature `y` on the features `x` in the projected cross
// products P, the columns scaled to unit norm (they differ by orders of
// magnitude); empty when singular.
template <int k, int f>
std::optional<Eigen::Matrix<double, k, 1>> Regress(const Eigen::Matrix<double, f, f>& P,
                                                   const std::array<int, k>& x,
                                                   int y) {
  Eigen::Matrix<double, k, k> A;
  Eigen::Matrix<double, k, 1> b, d;
  for (int a = 0; a < k; ++a) {
    d(a) = P(x[a], x[a]) > 0 ? 1.0 / std::sqrt(P(x[a], x[a])) : 0.0;
    if (d(a) == 0) return std::nullopt;
  }
  for (int a = 0; a < k; ++a) {
    b(a) = d(a) * P(x[a], y);
    for (int c = 0; c < k; ++c) A(a, c) = d(a) * d(c) * P(x[a], x[c]);
  }
  const Eigen::LDLT<Eigen::Matrix<double, k, k>> ldlt(A);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::nullopt;
  Eigen::Matrix<double, k, 1> beta = d.asDiagonal() * ldlt.solve(b);
  if (!beta.allFinite()) return std::nullopt;
  return beta;
}

std::array<double, kMaxPhaseParameters> Clamp(
    Phase phase, std::array<double, kMaxPhaseParameters> theta) {
  const ParameterBounds bounds = LocalBounds(phase);
  for (int j = 0; j < PhaseParameterCount(phase); ++j) {
    theta[j] = std::clamp(theta[j], bounds.lower[j], bounds.upper[j]);
  }
  return theta;
}

// Arc: int E_W - L i - R_L int i = R_arc int i + E_ac (t - t_a) + alpha_k.
std::array<double, kMaxPhaseParameters> ArcStart(const IdentificationData& data,
                                                 const SourceParameters& known) {
  const double L = known.L_H, RL = known.RL_ohm;
  const auto sums = AccumulateRegression<kArcFeatures>(
      data, [&](const IdentificationSegment& segment, std::size_t, std::size_t,
                std::size_t m, const RunIntegrals& in) {
        return Eigen::Vector3d(in.Ii, in.IE - L * segment.i_w_A[m] - RL * in.Ii, in.t);
      });
  if (const auto beta = Regress<2>(sums.P1, {0, 2}, 1);
      beta && (*beta)(0) > 0 && (*beta)(1) > 0) {
    return Clamp(Phase::kArc, {(*beta)(0), (*beta)(1), 0.0});
  }
  // The logged joint voltage is E_ac + R_arc i itself.
  double n = 0, si = 0, su = 0, sii = 0, siu = 0;
  for (const IdentificationSegment& segment : data.segments) {
    for (std::size_t k = 0; k < segment.size(); ++k) {
      if ((segment.use[k] & (kUseCurrent | kUseVoltage)) != (kUseCurrent | kUseVoltage)) continue;
      const double i = segment.i_w_A[k], u = segment.u_arc_V[k];
      n += 1;
      si += i;
      su += u;
      sii += i * i;
      siu += i * u;
    }
  }
  const double var = sii - si * si / n;
  if (n > 2 && var > 0) {
    const double slope = (siu - si * su / n) / var;
    const double offset = (su - slope * si) / n;
    if (slope > 0 && offset > 0) return Clamp(Phase::kArc, {slope, offset, 0.0});
  }
  const ArcParameters paper;
  return {paper.R_arc_ohm, paper.E_ac_V, 0.0};
}

// Two equation-error estimates of the short circuit. The exact one, from
// the twice-integrated second-order equation (phase_identification.h),
// has the noisy current in a regressor and loses tau to attenuation when
// R2 C is long. The truncated one expands the capacitor's response for a
// short circuit short beside R2 C: with K = 1/C and G2 = 1/R2,
//   v_c = K int i - K G2 int v_c  ~  K int i - K^2 G2 iint i,
// so that L i' = E_W - (R_L + R_1) i - v_c integrated once is linear:
//   int E_W - L i - R_L int i = R_1 int i + K iint i - K^2 G2 iiint i + alpha_k.
std::vector<std::array<double, kMaxPhaseParameters>> ShortCircuitCandidates(
    const IdentificationData& data, const SourceParameters& known) {
  const double L = known.L_H, RL = known.RL_ohm;
  using Features = Eigen::Matrix<double, kShortCircuitFeatures, 1>;
  const auto sums = AccumulateRegression<kShortCircuitFeatures>(
      data, [&](const IdentificationSegment& segment, std::size_t begin,
                std::size_t end, std::size_t m, const RunIntegrals& in) {
        const std::span<const float> i = segment.i_w_A;
        const std::size_t lo = std::max(begin, m >= kSmoothingHalfWidth ? m - kSmoothingHalfWidth : 0);
        const std::size_t hi = std::min(end - 1, m + kSmoothingHalfWidth);
        double smooth = 0;
        for (std::size_t q = lo; q <= hi; ++q) smooth += i[q];
        smooth /= static_cast<double>(hi - lo + 1);
        Features f;
        f << L * smooth + RL * in.Ii - in.IE, in.Ii, in.IIi,
            in.IIE - RL * in.IIi - L * in.Ii, -in.IIIi,
            in.IE - L * i[m] - RL * in.Ii, in.t;
        return f;
      });
  const auto exact = Regress<3>(sums.P2, {0, 1, 2}, 3);
  const auto truncated = Regress<3>(sums.P1, {1, 2, 4}, 5);
  const auto without_capacitor = Regress<1>(sums.P1, {1}, 5);
  std::vector<std::array<double, kMaxPhaseParameters>> candidates;
  const double duration_s =
      sums.runs ? sums.duration_s / static_cast<double>(sums.runs) : 2.5e-3;
  if (const auto& beta = exact) {
    const double tau = (*beta)(0);
    const double R1 = tau > 0 ? (*beta)(1) / tau : -1.0;
    const double R2 = (*beta)(2) - R1;
    if (tau > 0 && R1 > 0 && R2 > 0) {
      candidates.push_back(Clamp(Phase::kShortCircuit, {R1, R2, tau / R2}));
    }
  }
  if (const auto& beta = truncated; beta && (*beta)(0) > 0 && (*beta)(1) > 0) {
    const double R1 = (*beta)(0), K = (*beta)(1), M = (*beta)(2);
    // No sign of R2 in the data: start where it hardly acts, R2 C a
    // hundred short circuits.
    const double R2 = M > 0 ? K * K / M : 100.0 * duration_s * K;
    candidates.push_back(Clamp(Phase::kShortCircuit, {R1, R2, 1.0 / K}));
  }
  if (candidates.empty()) {
    const ShortCircuitParameters paper;
    double R1 = paper.R1_ohm;
    if (const auto& beta = without_capacitor; beta && (*beta)(0) > 0) {
      R1 = (*beta)(0);
    }
    for (const double multiple : {1.0, 10.0, 100.0}) {
      candidates.push_back(
          Clamp(Phase::kShortCircuit, {R1, R1, multiple * duration_s / R1}));
    }
  }
  return candidates;
}

}  // namespace

ParameterBounds LocalBounds(Phase phase) {
  if (phase == Phase::kShortCircuit) return {{1e-6, 1e-6, 1e-7}, {10.0, 10.0, 1e4}};
  return {{1e-6, 1e-3, 0.0}, {10.0, 200.0, 0.0}};
}

ParameterBounds GlobalBounds(Phase phase) {
  if (phase == Phase::kShortCircuit) return {{1e-4, 1e-4, 1e-4}, {1.0, 1.0, 100.0}};
  return {{1e-4, 1.0, 0.0}, {1.0, 60.0, 0.0}};
}

std::vector<std::array<double, kMaxPhaseParameters>> EquationErrorCandidates(
    const IdentificationData& data, const SourceParameters& known) {
  if (data.phase == Phase::kArc) return {ArcStart(data, known)};
  return ShortCircuitCandidates(data, known);
}

StartPoint ChooseStart(PhaseModel& model,
                       const std::vector<std::array<double, kMaxPhaseParameters>>& candidates,
                       const ResidualWeights& weights) {
  const auto& segments = model.data().segments;
  StartPoint best{candidates.front(), {}};
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> initial_currents_A(segments.size());
  for (const auto& candidate : candidates) {
    model.SetParameters(candidate);
    double cost = 0;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const InitialCurrentFit fit = FitInitialCurrent(model, segments[k], weights);
      initial_currents_A[k] = fit.i0_A;
      cost += fit.sum_squares;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best.theta = candidate;
      best.initial_currents_A = initial_currents_A;
    }
  }
  if (best.initial_currents_A.empty()) {  // no candidate's cost was finite
    model.SetParameters(best.theta);
    for (const IdentificationSegment& segment : segments) {
      best.initial_currents_A.push_back(FitInitialCurrent(model, segment, weights).i0_A);
    }
  }
  return best;
}

std::array<double, kMaxPhaseParameters> GlobalSearch(
    PhaseModel& model, const std::array<double, kMaxPhaseParameters>& start,
    const ResidualWeights& weights, int max_evaluations) {
  const int p = model.parameter_count();
  const std::size_t count = model.data().segments.size();
  std::vector<std::size_t> subset;
  const std::size_t take = std::min(count, kMaxGlobalSegments);
  for (std::size_t k = 0; k < take; ++k) subset.push_back(k * count / take);

  struct Context {
    PhaseModel* model;
    const ResidualWeights* weights;
    const std::vector<std::size_t>* subset;
  } context{&model, &weights, &subset};
  const auto objective = [](unsigned, const double* x, double*, void* data) {
    auto* c = static_cast<Context*>(data);
    c->model->SetLogParameters(x);
    return ProjectedSumOfSquares(*c->model, *c->weights, *c->subset);
  };

  const ParameterBounds bounds = GlobalBounds(model.phase());
  std::vector<double> lower(p), upper(p), x(p);
  for (int j = 0; j < p; ++j) {
    lower[j] = std::log(bounds.lower[j]);
    upper[j] = std::log(bounds.upper[j]);
    x[j] = std::clamp(std::log(start[j]), lower[j], upper[j]);
  }
  nlopt::srand(kGlobalSeed);
  nlopt::opt optimizer(nlopt::GN_CRS2_LM, static_cast<unsigned>(p));
  optimizer.set_lower_bounds(lower);
  optimizer.set_upper_bounds(upper);
  optimizer.set_min_objective(objective, &context);
  optimizer.set_maxeval(max_evaluations);
  optimizer.set_ftol_rel(1e-9);
  double found = 0;
  try {
    optimizer.optimize(x, found);
  } catch (const std::exception&) {
    // NLopt throws for a roundoff-limited stop; x then holds its best.
  }
  std::array<double, kMaxPhaseParameters> global = start;
  for (int j = 0; j < p; ++j) global[j] = std::exp(x[j]);
  model.SetParameters(start);
  const double start_cost = ProjectedSumOfSquares(model, weights, subset);
  model.SetParameters(global);
  const double global_cost = ProjectedSumOfSquares(model, weights, subset);
  return global_cost < start_cost ? global : start;
}

}  // namespace gmaw::ident_internal

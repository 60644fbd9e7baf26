#include "ident_problem.h"

#include <algorithm>
#include <cmath>

#include "ident_segment_recursion.h"

namespace gmaw::ident_internal {

PhaseModel::PhaseModel(const IdentificationData& data,
                       const SourceParameters& known)
    : data_(&data), parameter_count_(PhaseParameterCount(data.phase)),
      grams_(data.segments.size()) {
  model_.known = known;
}

void PhaseModel::SetLogParameters(const double* log_theta) {
  bool same = valid_;
  for (int j = 0; j < parameter_count_; ++j) same = same && log_theta[j] == log_theta_[j];
  if (same) return;
  std::array<double, kMaxPhaseParameters> theta = PhaseParameters(model_, phase());
  for (int j = 0; j < parameter_count_; ++j) {
    log_theta_[j] = log_theta[j];
    theta[j] = std::exp(log_theta[j]);
  }
  SetPhaseParameters(phase(), theta, &model_);
  steps_ = DiscretiseSteps(model_, phase(), data_->steps_s);
  valid_ = true;
}

void PhaseModel::SetParameters(const std::array<double, kMaxPhaseParameters>& theta) {
  std::array<double, kMaxPhaseParameters> log_theta{};
  for (int j = 0; j < parameter_count_; ++j) log_theta[j] = std::log(theta[j]);
  SetLogParameters(log_theta.data());
}

std::array<double, kMaxPhaseParameters> PhaseModel::theta() const {
  return PhaseParameters(model_, phase());
}

PhaseModel::GramKey PhaseModel::KeyOf(double i0_A, const ResidualWeights& weights,
                                      double huber_delta, bool robust_rows) const {
  // Without a robust loss the rows are the same either way.
  return {log_theta_, i0_A, weights, huber_delta, robust_rows && huber_delta > 0};
}

const SegmentGram* PhaseModel::RememberedGram(std::size_t k, double i0_A,
                                              const ResidualWeights& weights,
                                              double huber_delta, bool robust_rows) const {
  const GramKey key = KeyOf(i0_A, weights, huber_delta, robust_rows);
  for (const GramMemo& remembered : grams_[k].memos) {
    if (remembered.valid && remembered.key == key) return &remembered.gram;
  }
  return nullptr;
}

const SegmentGram& PhaseModel::Gram(std::size_t k, double i0_A, const ResidualWeights& weights,
                                    double huber_delta, bool robust_rows) const {
  if (const SegmentGram* gram = RememberedGram(k, i0_A, weights, huber_delta, robust_rows)) {
    return *gram;
  }
  SegmentMemos& memos = grams_[k];
  GramMemo& remembered = memos.memos[memos.oldest];
  memos.oldest = 1 - memos.oldest;
  AccumulateSegmentGram(*this, data_->segments[k], i0_A, weights, huber_delta, robust_rows,
                        &remembered.gram);
  remembered.key = KeyOf(i0_A, weights, huber_delta, robust_rows);
  remembered.valid = true;
  return remembered.gram;
}

std::size_t RowCount(const IdentificationSegment& segment,
                     const ResidualWeights& weights) {
  std::size_t rows = 0;
  for (const std::uint8_t use : segment.use) {
    rows += (weights.current > 0 && (use & kUseCurrent)) ? 1 : 0;
    rows += (weights.voltage > 0 && (use & kUseVoltage)) ? 1 : 0;
  }
  return rows;
}

namespace {

// The one walk over a segment's residual rows: calls
// visit(weight, residual, d_theta, d_i0) for each row, in row order (sample
// n's current before its voltage), where the sample is used and its weight
// is positive. The residual is the prediction minus the measurement,
// unweighted; d_theta and d_i0 are the prediction's derivatives, set as far
// as kDerivatives carries them.
template <Derivatives kDerivatives, typename Visit>
void ForEachResidual(const PhaseModel& model, const IdentificationSegment& segment,
                     double i0_A, const ResidualWeights& weights, Visit&& visit) {
  const bool use_current = weights.current > 0;
  const bool use_voltage = weights.voltage > 0;
  const auto sink = [&](std::size_t n, const SamplePrediction& s) {
    const std::uint8_t use = segment.use[n];
    if (use_current && (use & kUseCurrent)) {
      visit(weights.current, s.current_A - segment.i_w_A[n], s.current_d_theta,
            s.current_d_i0);
    }
    if (use_voltage && (use & kUseVoltage)) {
      visit(weights.voltage, s.voltage_V - segment.u_arc_V[n], s.voltage_d_theta,
            s.voltage_d_i0);
    }
  };
  RunSegmentRecursion<kDerivatives>(model.model(), model.phase(), model.steps().data(),
                                    segment, i0_A, sink);
}

template <bool kWithDerivatives>
void Evaluate(const PhaseModel& model, const IdentificationSegment& segment,
              double i0_A, const ResidualWeights& weights, double* residuals,
              double* jac_theta, double* jac_i0) {
  const int p = model.parameter_count();
  std::size_t row = 0;
  constexpr Derivatives kDerivatives =
      kWithDerivatives ? Derivatives::kAll : Derivatives::kNone;
  ForEachResidual<kDerivatives>(
      model, segment, i0_A, weights,
      [&](double weight, double residual, const double* d_theta, double d_i0) {
        residuals[row] = weight * residual;
        if constexpr (kWithDerivatives) {
          if (jac_theta != nullptr) {
            for (int j = 0; j < p; ++j) jac_theta[row * p + j] = weight * d_theta[j];
          }
          if (jac_i0 != nullptr) jac_i0[row] = weight * d_i0;
        }
        ++row;
      });
}

}  // namespace

void EvaluateSegment(const PhaseModel& model,
                     const IdentificationSegment& segment, double i0_A,
                     const ResidualWeights& weights, double* residuals,
                     double* jac_theta, double* jac_i0) {
  if (jac_theta != nullptr || jac_i0 != nullptr) {
    Evaluate<true>(model, segment, i0_A, weights, residuals, jac_theta, jac_i0);
  } else {
    Evaluate<false>(model, segment, i0_A, weights, residuals, nullptr, nullptr);
  }
}

namespace {

template <int p>
void AccumulateGram(const PhaseModel& model, const IdentificationSegment& segment,
                    double i0_A, const ResidualWeights& weights,
                    double huber_delta, bool robust_rows, SegmentGram* gram) {
  constexpr int n = p + 2;
  Eigen::Matrix<double, n, n> G = Eigen::Matrix<double, n, n>::Zero();
  Eigen::Matrix<double, n, 1> row;
  const auto add = [&](double weight, double residual, const double* d_theta,
                       double d_i0) {
    double scale = 1.0;
    double r = weight * residual;
    if (huber_delta > 0) {
      const bool inner = std::abs(r) <= huber_delta;
      const double psi = inner ? r : std::copysign(huber_delta, r);
      gram->psi_sum2 += psi * psi;
      gram->dpsi_sum += inner ? 1.0 : 0.0;
      if (robust_rows) HuberRow(r, huber_delta, &r, &scale);
    }
    const double w = weight * scale;
    for (int j = 0; j < p; ++j) row(j) = w * d_theta[j];
    row(p) = w * d_i0;
    row(p + 1) = r;
    AddOuterUpper<n>(G, row);
    ++gram->rows;
  };
  ForEachResidual<Derivatives::kAll>(model, segment, i0_A, weights, add);
  gram->G.setZero();
  gram->G.template topLeftCorner<n, n>() =
      G.template selfadjointView<Eigen::Upper>();
}

}  // namespace

void AccumulateSegmentGram(const PhaseModel& model,
                           const IdentificationSegment& segment, double i0_A,
                           const ResidualWeights& weights, double huber_delta,
                           bool robust_rows, SegmentGram* gram) {
  gram->rows = 0;
  gram->psi_sum2 = 0;
  gram->dpsi_sum = 0;
  if (model.parameter_count() == 3) {
    AccumulateGram<3>(model, segment, i0_A, weights, huber_delta, robust_rows, gram);
  } else {
    AccumulateGram<2>(model, segment, i0_A, weights, huber_delta, robust_rows, gram);
  }
}

double SegmentCost(const PhaseModel& model, const IdentificationSegment& segment,
                   double i0_A, const ResidualWeights& weights,
                   double huber_delta) {
  double sum = 0;
  const auto add = [&](double r) {
    double transformed, scale;
    HuberRow(r, huber_delta, &transformed, &scale);
    sum += transformed * transformed;
  };
  ForEachResidual<Derivatives::kNone>(
      model, segment, i0_A, weights,
      [&](double weight, double residual, const double*, double) { add(weight * residual); });
  return sum;
}

InitialCurrentFit FitInitialCurrent(const PhaseModel& model,
                                    const IdentificationSegment& segment,
                                    const ResidualWeights& weights) {
  // r(i0) = r(a) + (i0 - a) g exactly, g = dr/di0, from one simulation at
  // a = the first logged current: near the optimum, so that the sum of
  // squares below loses no digits to cancellation.
  const double a = segment.i_w_A.front();
  double rr = 0, gr = 0, gg = 0;
  const auto add = [&](double weight, double residual, double d_i0) {
    const double r = weight * residual;
    const double g = weight * d_i0;
    rr += r * r;
    gr += g * r;
    gg += g * g;
  };
  ForEachResidual<Derivatives::kInitialCurrent>(
      model, segment, a, weights,
      [&](double weight, double residual, const double*, double d_i0) {
        add(weight, residual, d_i0);
      });
  if (!(gg > 0)) return {a, rr};
  return {a - gr / gg, std::max(0.0, rr - gr * gr / gg)};
}

double OptimalInitialCurrent(const PhaseModel& model,
                             const IdentificationSegment& segment,
                             const ResidualWeights& weights) {
  return FitInitialCurrent(model, segment, weights).i0_A;
}

double ProjectedSumOfSquares(const PhaseModel& model,
                             const ResidualWeights& weights,
                             const std::vector<std::size_t>& segments) {
  const auto& all = model.data().segments;
  double sum = 0;
  const std::size_t count = segments.empty() ? all.size() : segments.size();
  for (std::size_t k = 0; k < count; ++k) {
    sum += FitInitialCurrent(model, all[segments.empty() ? k : segments[k]], weights)
               .sum_squares;
  }
  return sum;
}

}  // namespace gmaw::ident_internal

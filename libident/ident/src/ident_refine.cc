#include "ident_refine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include "ident_start.h"

namespace gmaw::ident_internal {
namespace {

// Ceres moves y: y_j = ln(theta_j), except for the short circuit's R2,
// moved as its conductance G2 = 1/R2. The current through R2 is G2 v_c,
// linear in G2, while ln(R2) has to travel orders of magnitude whenever
// R2 C is long beside the short circuits; in ln(R2) Levenberg-Marquardt
// crawls along that valley for dozens of iterations.
bool MovedAsConductance(Phase phase, int j) {
  return phase == Phase::kShortCircuit && j == 1;
}

// ln(theta) of y; false if y is outside the conductance's domain or theta
// outside its physical box.
bool LogTheta(Phase phase, int p, const double* y, double* log_theta) {
  const ParameterBounds bounds = LocalBounds(phase);
  for (int j = 0; j < p; ++j) {
    if (!MovedAsConductance(phase, j)) {
      log_theta[j] = y[j];
    } else if (y[j] > 0) {
      log_theta[j] = -std::log(y[j]);
    } else {
      return false;
    }
    // A rounding's worth of slack, so that a parameter Ceres holds on its
    // bound still evaluates.
    constexpr double kSlack = 1e-9;
    if (!(log_theta[j] >= std::log(bounds.lower[j]) - kSlack &&
          log_theta[j] <= std::log(bounds.upper[j]) + kSlack)) {
      return false;
    }
  }
  return true;
}

// Upper-triangular R with R^T R = G for a positive semi-definite G of
// size n, by Cholesky on G scaled to a unit diagonal; a pivot at rounding
// level (a column the others make up) leaves its row of R zero.
Eigen::Matrix<double, kMaxGramSize, kMaxGramSize>
GramFactor(const Eigen::Matrix<double, kMaxGramSize,
                               kMaxGramSize>& G, int n) {
  constexpr double kPivotFloor = 1e-13;
  Eigen::Matrix<double, kMaxGramSize, 1> d;
  for (int a = 0; a < n; ++a) d(a) = G(a, a) > 0 ? std::sqrt(G(a, a)) : 1.0;
  Eigen::Matrix<double, kMaxGramSize, kMaxGramSize> R;
  R.setZero();
  for (int j = 0; j < n; ++j) {
    double pivot = G(j, j) / (d(j) * d(j));
    for (int k = 0; k < j; ++k) pivot -= R(k, j) * R(k, j);
    if (!(pivot > kPivotFloor)) continue;
    R(j, j) = std::sqrt(pivot);
    for (int m = j + 1; m < n; ++m) {
      double value = G(j, m) / (d(j) * d(m));
      for (int k = 0; k < j; ++k) value -= R(k, j) * R(k, m);
      R(j, m) = value / R(j, j);
    }
  }
  for (int m = 0; m < n; ++m) R.col(m) *= d(m);
  return R;
}

// One segment's residual block, compressed. The segment's rows r (a few
// hundred to a few thousand) enter Levenberg-Marquardt only through
// J^T J, J^T r and r^T r, so the block hands Ceres the p + 2 rows
//   [J' r'] = R,   R^T R = [J r]^T [J r]   (R upper triangular)
// which give exactly the same step, gradient and cost; for a cost-only
// evaluation, r' = (0, ..., 0, |r|). Ceres then stores and eliminates a
// few numbers per segment instead of every sample's derivatives.
// All blocks share the PhaseModel, which discretises once per parameter
// value: Ceres evaluates every block at the same parameters in turn
// (num_threads = 1).
class SegmentBlock final : public ceres::CostFunction {
 public:
  SegmentBlock(PhaseModel* model, std::size_t segment, ResidualWeights weights,
               double huber_delta)
      : model_(model), segment_(segment), weights_(weights),
        huber_delta_(huber_delta) {
    set_num_residuals(model->parameter_count() + 2);
    mutable_parameter_block_sizes()->push_back(model->parameter_count());
    mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int p = model_->parameter_count();
    const int n = p + 2;
    const Phase phase = model_->phase();
    double log_theta[kMaxPhaseParameters] = {0, 0, 0};
    if (!LogTheta(phase, p, parameters[0], log_theta)) return false;
    model_->SetLogParameters(log_theta);
    const double i0 = parameters[1][0];
    if (jacobians == nullptr) {
      // A remembered Gram's last diagonal entry is the same sum of the same
      // squares in the same order as SegmentCost's.
      const SegmentGram* remembered =
          model_->RememberedGram(segment_, i0, weights_, huber_delta_, true);
      const double cost =
          remembered != nullptr
              ? remembered->G(n - 1, n - 1)
              : SegmentCost(*model_, model_->data().segments[segment_], i0, weights_,
                            huber_delta_);
      for (int k = 0; k + 1 < n; ++k) residuals[k] = 0.0;
      residuals[n - 1] = std::sqrt(cost);
      return std::isfinite(cost);
    }
    const SegmentGram& gram = model_->Gram(segment_, i0, weights_, huber_delta_, true);
    if (!gram.G.topLeftCorner(n, n).allFinite()) return false;
    const auto R = GramFactor(gram.G, n);
    for (int k = 0; k < n; ++k) residuals[k] = R(k, p + 1);
    if (jacobians[0] != nullptr) {
      for (int j = 0; j < p; ++j) {
        // d ln(R2) / d G2 = -1 / G2 for the conductance coordinate.
        const double chain = MovedAsConductance(phase, j) ? -1.0 / parameters[0][j] : 1.0;
        for (int k = 0; k < n; ++k) jacobians[0][k * p + j] = chain * R(k, j);
      }
    }
    if (jacobians[1] != nullptr) {
      for (int k = 0; k < n; ++k) jacobians[1][k] = R(k, p);
    }
    return true;
  }

 private:
  PhaseModel* model_;
  std::size_t segment_;  // index into the model's data
  ResidualWeights weights_;
  double huber_delta_;
};

// Watches the iterations: progress lines, and a parameter that an accepted
// step has put on a bound of its box. Ceres projects each step onto the
// box, and with one coordinate pinned the projected steps zig-zag along
// the others (30 and more iterations where 5 would do) or shrink to
// nothing; the solve is then stopped and restarted with that coordinate
// held.
class IterationWatch final : public ceres::IterationCallback {
 public:
  IterationWatch(const IdentificationOptions& options, Phase phase, const double* y,
                 const std::vector<std::pair<double, double>>& box,
                 const std::vector<bool>& held)
      : options_(options), phase_(phase), y_(y), box_(box), held_(held) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (options_.progress) {
      char line[160];
      std::snprintf(line, sizeof line, "%s: iteration %d, cost %.6g, step %s",
                    PhaseName(phase_), s.iteration, s.cost,
                    s.step_is_successful ? "accepted" : "rejected");
      options_.progress(line);
    }
    if (!s.step_is_successful || s.iteration == 0) return ceres::SOLVER_CONTINUE;
    for (std::size_t j = 0; j < box_.size(); ++j) {
      if (!held_[j] && (y_[j] <= box_[j].first || y_[j] >= box_[j].second)) {
        return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      }
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const IdentificationOptions& options_;
  Phase phase_;
  const double* y_;
  const std::vector<std::pair<double, double>>& box_;
  const std::vector<bool>& held_;
};

// The box of y (the short circuit only: the arc's two parameters are well
// posed whenever its current varies, and a step out of its box is merely
// refused by SegmentBlock, which costs nothing; bounds would cost a
// projected line search per step).
std::vector<std::pair<double, double>> Box(Phase phase, int p) {
  std::vector<std::pair<double, double>> box;
  if (phase != Phase::kShortCircuit) return box;
  const ParameterBounds bounds = LocalBounds(phase);
  for (int j = 0; j < p; ++j) {
    box.push_back(MovedAsConductance(phase, j)
                      ? std::make_pair(1.0 / bounds.upper[j], 1.0 / bounds.lower[j])
                      : std::make_pair(std::log(bounds.lower[j]), std::log(bounds.upper[j])));
  }
  return box;
}

// d cost / d y_j at the present point, the initial currents at their
// optimum (so their own gradient is zero).
double Gradient(const PhaseModel& model, const FitPoint& point, int j, double y_j) {
  double gradient = 0;
  for (std::size_t k = 0; k < model.data().segments.size(); ++k) {
    const SegmentGram& gram = model.Gram(k, point.initial_currents_A[k], point.weights,
                                         point.huber_delta, true);
    gradient += gram.G(j, model.parameter_count() + 1);
  }
  return MovedAsConductance(model.phase(), j) ? -gradient / y_j : gradient;
}

ceres::Solver::Summary Solve(PhaseModel& model, FitPoint& point,
                             const IdentificationOptions& options,
                             std::array<double, kMaxPhaseParameters>& y,
                             const std::vector<std::pair<double, double>>& box,
                             const std::vector<bool>& held, int max_iterations) {
  const int p = model.parameter_count();
  const auto& segments = model.data().segments;
  ceres::Problem problem;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    problem.AddResidualBlock(
        new SegmentBlock(&model, k, point.weights, point.huber_delta),
        nullptr, y.data(), &point.initial_currents_A[k]);
    if (!point.initial_currents_free) {
      problem.SetParameterBlockConstant(&point.initial_currents_A[k]);
    }
  }
  std::vector<int> constant;
  for (std::size_t j = 0; j < box.size(); ++j) {
    if (held[j]) {
      constant.push_back(static_cast<int>(j));
      continue;
    }
    problem.SetParameterLowerBound(y.data(), static_cast<int>(j), box[j].first);
    problem.SetParameterUpperBound(y.data(), static_cast<int>(j), box[j].second);
  }
  if (!constant.empty()) problem.SetManifold(y.data(), new ceres::SubsetManifold(p, constant));

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.num_threads = 1;
  solver.max_num_iterations = max_iterations;
  std::size_t rows = 0;
  for (const IdentificationSegment& segment : segments) rows += RowCount(segment, point.weights);
  solver.function_tolerance =
      options.converged_cost_change / static_cast<double>(std::max<std::size_t>(rows, 1));
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.gradient_tolerance = 0.0;  // the cost's scale is the data's
  solver.logging_type = ceres::SILENT;
  solver.update_state_every_iteration = true;  // the watch reads y
  if (point.initial_currents_free) {
    solver.linear_solver_type = ceres::DENSE_SCHUR;
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (double& i0 : point.initial_currents_A) ordering->AddElementToGroup(&i0, 0);
    ordering->AddElementToGroup(y.data(), 1);
    solver.linear_solver_ordering = ordering;
  } else {
    solver.linear_solver_type = ceres::DENSE_QR;
  }
  IterationWatch watch(options, model.phase(), y.data(), box, held);
  solver.callbacks.push_back(&watch);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  std::array<double, kMaxPhaseParameters> log_theta{};
  LogTheta(model.phase(), p, y.data(), log_theta.data());
  model.SetLogParameters(log_theta.data());
  return summary;
}

}  // namespace

RefineResult Refine(PhaseModel& model, FitPoint& point,
                    const IdentificationOptions& options) {
  const int p = model.parameter_count();
  const Phase phase = model.phase();
  std::array<double, kMaxPhaseParameters> y{};
  const auto theta = model.theta();
  for (int j = 0; j < p; ++j) {
    y[j] = MovedAsConductance(phase, j) ? 1.0 / theta[j] : std::log(theta[j]);
  }
  const std::vector<std::pair<double, double>> box = Box(phase, p);
  std::vector<bool> held(box.size(), false);
  RefineResult result;
  // Each round either holds the coordinates a solve left on a bound, or
  // releases a held one whose gradient points back into the box (the
  // Karush-Kuhn-Tucker condition of a minimum on the bound fails); 2 p + 1
  // rounds cover every change.
  for (int round = 0; round <= 2 * p; ++round) {
    const int budget = std::max(1, options.max_iterations - result.iterations);
    result.summary = Solve(model, point, options, y, box, held, budget);
    if (round == 0) result.initial_cost = result.summary.initial_cost;
    result.iterations += static_cast<int>(result.summary.iterations.size());
    if (result.summary.termination_type != ceres::CONVERGENCE &&
        result.summary.termination_type != ceres::USER_SUCCESS) {
      break;
    }
    bool changed = false;
    for (std::size_t j = 0; j < held.size(); ++j) {
      if (!held[j] && (y[j] <= box[j].first || y[j] >= box[j].second)) {
        held[j] = true;
        changed = true;
      }
    }
    if (changed) continue;
    for (std::size_t j = 0; j < held.size(); ++j) {
      if (!held[j]) continue;
      const double g = Gradient(model, point, static_cast<int>(j), y[j]);
      const bool at_lower = y[j] <= box[j].first;
      if ((at_lower && g < 0) || (!at_lower && g > 0)) {
        held[j] = false;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return result;
}

}  // namespace gmaw::ident_internal

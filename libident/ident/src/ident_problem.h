#pragma once
// The residuals of one phase's output-error problem, shared by the Ceres
// fit, the start values, the global search and the covariance.
//
// Rows of a segment, per sample n in time order: w_I (i_hat[n] - i[n]) if
// its current is used and w_I > 0, then w_U (u_hat[n] - u_arc[n]) if its
// voltage is used and w_U > 0.

#include <array>
#include <cstddef>
#include <vector>
#include <cmath>

#include <Eigen/Core>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "gmaw/ident/identification_segment.h"

namespace gmaw::ident_internal {

struct ResidualWeights {
  double current = 1.0;  // 1 / sigma_I (or 1 for the paper's criterion)
  double voltage = 0.0;  // 1 / sigma_U, 0: voltage not in the criterion
  bool operator==(const ResidualWeights&) const = default;
};

// The augmented Gram matrix of a segment's residual rows,
//   G = [J_theta  j_i0  r]^T [J_theta  j_i0  r]     ((p+2) x (p+2)),
// everything the Gauss-Newton step, the gradient, the cost and the
// covariance need, accumulated sample by sample with no row stored. With
// huber_delta > 0 each row is first mapped to Huber's least-squares form
// (phase_identification.cc) when `robust_rows`; psi_sum2 and dpsi_sum are
// Huber's sums over the raw residuals for the sandwich covariance.
inline constexpr int kMaxGramSize = kMaxPhaseParameters + 2;
struct SegmentGram {
  Eigen::Matrix<double, kMaxGramSize, kMaxGramSize> G;
  std::size_t rows = 0;
  double psi_sum2 = 0;
  double dpsi_sum = 0;
};

// The phase's model discretised for every step of its data at one theta.
class PhaseModel {
 public:
  PhaseModel(const IdentificationData& data, const SourceParameters& known);

  // Discretises at theta = exp(log_theta) unless that is the present one.
  void SetLogParameters(const double* log_theta);
  void SetParameters(const std::array<double, kMaxPhaseParameters>& theta);

  Phase phase() const { return data_->phase; }
  int parameter_count() const { return parameter_count_; }
  const IdentificationData& data() const { return *data_; }
  const CircuitModel& model() const { return model_; }
  const std::vector<DiscretePhaseSensitivity>& steps() const { return steps_; }
  std::array<double, kMaxPhaseParameters> theta() const;

  // AccumulateSegmentGram of segment k (an index into data().segments) at
  // the present theta, the last two remembered per segment: Ceres
  // evaluates the point of an accepted step up to three times (the
  // projected line search with its gradient, the cost, then the Jacobian)
  // and the covariance once more at the optimum, which is the point before
  // the last candidate, and every time after the first costs nothing.
  const SegmentGram& Gram(std::size_t k, double i0_A, const ResidualWeights& weights,
                          double huber_delta, bool robust_rows) const;
  // The remembered one only: null if segment k's last Gram was at another
  // point.
  const SegmentGram* RememberedGram(std::size_t k, double i0_A,
                                    const ResidualWeights& weights, double huber_delta,
                                    bool robust_rows) const;

 private:
  // What a remembered Gram was accumulated at.
  struct GramKey {
    std::array<double, kMaxPhaseParameters> log_theta{};
    double i0_A = 0;
    ResidualWeights weights;
    double huber_delta = 0;
    bool robust_rows = false;
    bool operator==(const GramKey&) const = default;
  };
  GramKey KeyOf(double i0_A, const ResidualWeights& weights, double huber_delta,
                bool robust_rows) const;
  struct GramMemo {
    bool valid = false;
    GramKey key;
    SegmentGram gram;
  };
  struct SegmentMemos {
    std::array<GramMemo, 2> memos;
    int oldest = 0;  // the one the next Gram replaces
  };

  const IdentificationData* data_;
  int parameter_count_;
  CircuitModel model_;
  std::array<double, kMaxPhaseParameters> log_theta_{};
  bool valid_ = false;
  std::vector<DiscretePhaseSensitivity> steps_;
  mutable std::vector<SegmentMemos> grams_;
};

std::size_t RowCount(const IdentificationSegment& segment,
                     const ResidualWeights& weights);

// Residuals of a segment at the model's theta and initial current i0_A;
// when jac_theta is not null, also the Jacobian rows with respect to
// ln(theta) (row-major, rows x p) and, when jac_i0 is not null, to i0_A.
void EvaluateSegment(const PhaseModel& model,
                     const IdentificationSegment& segment, double i0_A,
                     const ResidualWeights& weights, double* residuals,
                     double* jac_theta, double* jac_i0);

void AccumulateSegmentGram(const PhaseModel& model,
                           const IdentificationSegment& segment, double i0_A,
                           const ResidualWeights& weights, double huber_delta,
                           bool robust_rows, SegmentGram* gram);

// M += v v^T on the upper triangle, unrolled for a fixed size (Eigen's
// rankUpdate is a general kernel, several times slower at these sizes).
// The callers fill v an entry at a time, just before: a vector load of two
// entries cannot take them from the stores still in flight and waits for
// both to reach the cache, every sample; so the entries are read one by
// one and paired in registers. The same products and sums either way.
template <int n>
inline void AddOuterUpper(Eigen::Matrix<double, n, n>& M,
                          const Eigen::Matrix<double, n, 1>& v) {
#if defined(__SSE2__)
  for (int b = 0; b < n; ++b) {
    const __m128d vb = _mm_set1_pd(v(b));
    int a = 0;
    for (; a + 1 <= b; a += 2) {
      const __m128d va = _mm_unpacklo_pd(_mm_load_sd(&v(a)), _mm_load_sd(&v(a + 1)));
      double* m = &M(a, b);
      _mm_storeu_pd(m, _mm_add_pd(_mm_loadu_pd(m), _mm_mul_pd(va, vb)));
    }
    if (a == b) M(b, b) += v(b) * v(b);
  }
#else
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) M(a, b) += v(a) * v(b);
  }
#endif
}

// sum rho(r) over a segment's rows (rho(r) = r^2 without a robust loss).
double SegmentCost(const PhaseModel& model, const IdentificationSegment& segment,
                   double i0_A, const ResidualWeights& weights,
                   double huber_delta);

// Huber's least-squares form of one residual: r~ with r~^2 = rho(r), and
// the factor d r~ / d r that scales its Jacobian row.
inline void HuberRow(double r, double delta, double* transformed, double* scale) {
  if (delta <= 0 || std::abs(r) <= delta) {
    *transformed = r;
    *scale = 1.0;
    return;
  }
  const double root = std::sqrt(2.0 * delta * std::abs(r) - delta * delta);
  *transformed = std::copysign(root, r);
  *scale = delta / root;
}

// The initial current minimising the segment's sum of squared residuals
// at the model's theta (the prediction is affine in it), and that sum.
struct InitialCurrentFit {
  double i0_A = 0;
  double sum_squares = 0;
};
InitialCurrentFit FitInitialCurrent(const PhaseModel& model,
                                    const IdentificationSegment& segment,
                                    const ResidualWeights& weights);
double OptimalInitialCurrent(const PhaseModel& model,
                             const IdentificationSegment& segment,
                             const ResidualWeights& weights);

// sum r^2 over `segments` (indices into the data) with each initial
// current optimal; all segments when `segments` is empty.
double ProjectedSumOfSquares(const PhaseModel& model,
                             const ResidualWeights& weights,
                             const std::vector<std::size_t>& segments = {});

}  // namespace gmaw::ident_internal

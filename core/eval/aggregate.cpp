#include "core/eval/aggregate.hpp"

#include <algorithm>
#include <cmath>

#include "core/engine/metrics.hpp"

namespace haptoscope::eval {
namespace {

// Continued fraction of the regularised incomplete beta function (Lentz; Numerical Recipes 6.4).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 500; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEps) break;
  }
  return h;
}

// I_x(a, b).
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

// P(T <= t) for t >= 0, Student t with v degrees of freedom.
double student_t_cdf(double t, double v) {
  return 1.0 - 0.5 * incomplete_beta(v / 2.0, 0.5, v / (v + t * t));
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

}  // namespace

double student_t_975(int dof) {
  const double v = std::max(dof, 1);
  double lo = 0.0, hi = 20.0;  // t_{0.975, 1} = 12.706
  for (int i = 0; i < 200 && hi - lo > 1e-13; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, v) < 0.975 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double ci95_half_width(const std::vector<double>& values) {
  const std::size_t n = values.size();
  if (n < 2) return 0.0;
  const double mean = mean_of(values);
  double ss = 0.0;
  for (double x : values) ss += (x - mean) * (x - mean);
  const double s = std::sqrt(ss / static_cast<double>(n - 1));
  return student_t_975(static_cast<int>(n) - 1) * s / std::sqrt(static_cast<double>(n));
}

std::vector<StepAggregate> aggregate_runs(const std::vector<RunRecord>& runs) {
  std::size_t steps = 0;
  for (const RunRecord& r : runs) steps = std::max(steps, r.steps.size());
  std::vector<StepAggregate> out;
  for (std::size_t t = 0; t < steps; ++t) {
    StepAggregate a;
    a.step = static_cast<int>(t);
    std::vector<double> pose, position, orientation, symmetric, part_pose;
    double time_sum = 0.0;
    for (const RunRecord& r : runs) {
      if (t >= r.steps.size()) continue;  // a shorter session: no value at this step
      const RunStep& s = r.steps[t];
      ++a.runs;
      time_sum += s.time_ms;
      if (s.part) {
        ++a.part_runs;
        a.part_id_runs += s.part->id_correct ? 1 : 0;
        if (s.part->correct) {
          ++a.part_correct_runs;
          part_pose.push_back(s.part->pose_error_m);
        }
      }
      if (!s.correct) continue;
      ++a.correct_runs;
      pose.push_back(s.pose_error_m);
      position.push_back(s.position_error_m);
      orientation.push_back(s.orientation_error_rad);
      symmetric.push_back(s.symmetric_pose_error_m);
    }
    a.recognition_rate = a.runs > 0 ? static_cast<double>(a.correct_runs) / a.runs : 0.0;
    a.time_ms = a.runs > 0 ? time_sum / a.runs : 0.0;
    if (a.part_runs > 0) {
      a.part_recognition_rate = static_cast<double>(a.part_correct_runs) / a.part_runs;
      a.part_id_rate = static_cast<double>(a.part_id_runs) / a.part_runs;
      if (!part_pose.empty()) a.part_pose_error_m = mean_of(part_pose);
    }
    if (a.correct_runs > 0) {
      a.pose_error_m = mean_of(pose);
      a.pose_error_ci95_m = ci95_half_width(pose);
      a.position_error_m = mean_of(position);
      a.orientation_error_rad = mean_of(orientation);
      a.symmetric_pose_error_m = mean_of(symmetric);
      a.symmetric_pose_error_ci95_m = ci95_half_width(symmetric);
    } else {  // METHOD.md §11: bounded at 4 cm when no run is correct (Appendix A: 4 cm, 1 rad)
      a.pose_error_m = engine::kPoseErrorBound;
      a.position_error_m = engine::kPositionErrorBound;
      a.orientation_error_rad = engine::kOrientationErrorBound;
      a.symmetric_pose_error_m = engine::kPoseErrorBound;
    }
    out.push_back(a);
  }
  return out;
}

}  // namespace haptoscope::eval

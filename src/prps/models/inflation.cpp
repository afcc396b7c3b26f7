#include "prps/models/inflation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace prps::models {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("inflation: " + what);
}

// Ramp f_a → f_peak with shape τⁿ over `duration` (> 0), `elapsed` in [0, duration).
InflationSample ramp(double elapsed, double duration, double f_a, double f_peak, double n,
                     InflationStage stage) {
  const double tau = elapsed / duration;
  const double shape = std::pow(tau, n);
  const double shape_rate = n * std::pow(tau, n - 1.0) / duration;
  return {f_a + (f_peak - f_a) * shape, (f_peak - f_a) * shape_rate, stage};
}

// Hold at f_target, relaxing linearly from f_peak over `relax` seconds after the ramp end.
InflationSample hold(double elapsed, double relax, double f_peak, double f_target,
                     InflationStage stage) {
  if (elapsed < relax) {
    return {f_peak + (f_target - f_peak) * (elapsed / relax), (f_target - f_peak) / relax, stage};
  }
  return {f_target, 0.0, stage};
}

}  // namespace

InflationParams fully_open_inflation() {
  InflationParams p;
  p.line_stretch_time_s = 0.0;
  p.inflation_duration_s = 0.0;
  p.reef_cut_time_s = 0.0;
  p.disreef_duration_s = 0.0;
  p.reef_ratio = 1.0;
  return p;
}

void validate(const InflationParams& p) {
  require(std::isfinite(p.line_stretch_time_s) && p.line_stretch_time_s >= 0.0,
          "line_stretch_time_s must be finite and >= 0");
  require(std::isfinite(p.inflation_duration_s) && p.inflation_duration_s >= 0.0,
          "inflation_duration_s must be finite and >= 0");
  require(std::isfinite(p.disreef_duration_s) && p.disreef_duration_s >= 0.0,
          "disreef_duration_s must be finite and >= 0");
  require(std::isfinite(p.reef_cut_time_s) && p.reef_cut_time_s >= p.inflation_duration_s,
          "reef_cut_time_s must be finite and >= inflation_duration_s (the reef is cut after the "
          "reefed inflation ends; both are counted from line stretch)");
  require(p.reef_ratio > 0.0 && p.reef_ratio <= 1.0, "reef_ratio must be in (0, 1]");
  require(std::isfinite(p.exponent) && p.exponent >= 1.0,
          "exponent must be finite and >= 1 (n < 1 gives an infinite opening rate at line "
          "stretch)");
  require(std::isfinite(p.overinflation_factor) && p.overinflation_factor >= 1.0,
          "overinflation_factor must be finite and >= 1");
  require(std::isfinite(p.overinflation_relax_ratio) && p.overinflation_relax_ratio > 0.0,
          "overinflation_relax_ratio must be finite and > 0");
  if (p.overinflation_factor > 1.0) {
    require(p.inflation_duration_s * (1.0 + p.overinflation_relax_ratio) <= p.reef_cut_time_s,
            "with overinflation_factor > 1 the reefed over-inflation must relax before the reef "
            "cut: inflation_duration_s * (1 + overinflation_relax_ratio) <= reef_cut_time_s");
  }
}

InflationSchedule::InflationSchedule(const InflationParams& params) : params_(params) {
  validate(params_);
  // Over-inflation only follows a ramp of finite duration.
  const double ck = params_.overinflation_factor;
  const double relax_reef =
      ck > 1.0 ? params_.overinflation_relax_ratio * params_.inflation_duration_s : 0.0;
  const double relax_full =
      ck > 1.0 ? params_.overinflation_relax_ratio * params_.disreef_duration_s : 0.0;
  const double t0 = params_.line_stretch_time_s;
  boundaries_.line_stretch_s = t0;
  boundaries_.reefed_s = t0 + params_.inflation_duration_s;
  boundaries_.reefed_relaxed_s = boundaries_.reefed_s + relax_reef;
  boundaries_.reef_cut_s = t0 + params_.reef_cut_time_s;
  boundaries_.full_open_s = boundaries_.reef_cut_s + params_.disreef_duration_s;
  boundaries_.full_open_relaxed_s = boundaries_.full_open_s + relax_full;
}

InflationSample InflationSchedule::evaluate(double t_s) const {
  const InflationBoundaries& b = boundaries_;
  const double ck = params_.overinflation_factor;
  const double n = params_.exponent;
  const double f_reef = params_.reef_ratio;

  // Eq. 33, case 1: closed before line stretch.
  if (t_s < b.line_stretch_s) return {0.0, 0.0, InflationStage::kBeforeStretch};
  // Eq. 33, case 2: 0 → f_reef.
  if (t_s < b.reefed_s) {
    return ramp(t_s - b.line_stretch_s, params_.inflation_duration_s, 0.0, ck * f_reef, n,
                InflationStage::kReefedInflation);
  }
  // Eq. 33, case 3: reefed.
  if (t_s < b.reef_cut_s) {
    return hold(t_s - b.reefed_s, b.reefed_relaxed_s - b.reefed_s, ck * f_reef, f_reef,
                InflationStage::kReefed);
  }
  // Eq. 33, case 4: f_reef → 1.
  if (t_s < b.full_open_s) {
    return ramp(t_s - b.reef_cut_s, params_.disreef_duration_s, f_reef, ck, n,
                InflationStage::kDisreefInflation);
  }
  // Eq. 33, case 5: fully open.
  return hold(t_s - b.full_open_s, b.full_open_relaxed_s - b.full_open_s, ck, 1.0,
              InflationStage::kFullOpen);
}

const char* to_string(InflationStage stage) {
  switch (stage) {
    case InflationStage::kBeforeStretch:
      return "before_stretch";
    case InflationStage::kReefedInflation:
      return "reefed_inflation";
    case InflationStage::kReefed:
      return "reefed";
    case InflationStage::kDisreefInflation:
      return "disreef_inflation";
    case InflationStage::kFullOpen:
      return "full_open";
  }
  return "unknown";
}

}  // namespace prps::models

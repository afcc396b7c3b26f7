#pragma once
// Parachute inflation (force) factor f_inf(t) of Eq. 33 as a sequence of stages, with its rate
// (the dynamics need ḟ_inf for ṁ3A and İ3, MODEL.md section 2).
//
// Times are absolute simulation times; the durations and the reef-cut time are counted from line
// stretch (MODEL.md section 4). Each ramp from f_a to f_b has the shape f_a + (f_peak − f_a)·τⁿ,
// τ = (t − t_start)/duration, f_peak = C_k·f_b. With C_k > 1 the factor then relaxes linearly from
// f_peak back to f_b over relax_ratio·duration (inside the following hold stage). With n = 1 and
// C_k = 1 this is exactly Eq. 33 (linear interpolation).
namespace prps::models {

/// Stage of the opening sequence (Eq. 33, one case each).
enum class InflationStage {
  kBeforeStretch,
  kReefedInflation,
  kReefed,
  kDisreefInflation,
  kFullOpen
};

/// Eq. 33 inputs. Defaults: the paper's end-to-end case (MODEL.md section 5).
struct InflationParams {
  double line_stretch_time_s = 1.28;       // t_stretch, absolute
  double inflation_duration_s = 0.63;      // t_inflation, from line stretch to reefed shape
  double reef_cut_time_s = 7.0;            // t_reefcut, from line stretch
  double disreef_duration_s = 1.4;         // t_disreef, from reef cut to full shape
  double reef_ratio = 0.45;                // f_reef, in (0, 1]
  double exponent = 1.0;                   // n >= 1: ramp shape τⁿ (default, unsourced)
  double overinflation_factor = 1.0;       // C_k >= 1: peak C_k·f_target at a ramp end (unsourced)
  double overinflation_relax_ratio = 0.5;  // relaxation time / ramp time (unsourced)
};

/// Fully open from t = 0 (f_inf = 1 always): the SRB validation case.
InflationParams fully_open_inflation();

/// Throws std::invalid_argument naming the field if times are negative or not finite, the reef cut
/// comes before the end of the reefed inflation (and its over-inflation relaxation), f_reef is
/// outside (0, 1], n < 1 (the rate would be infinite at line stretch), C_k < 1 or the relaxation
/// ratio is not > 0.
void validate(const InflationParams& params);

/// Absolute stage boundary times [s], for event location.
struct InflationBoundaries {
  double line_stretch_s = 0.0;    // start of kReefedInflation
  double reefed_s = 0.0;          // start of kReefed
  double reefed_relaxed_s = 0.0;  // end of the over-inflation relaxation (= reefed_s if C_k = 1)
  double reef_cut_s = 0.0;        // start of kDisreefInflation
  double full_open_s = 0.0;       // start of kFullOpen
  double full_open_relaxed_s =
      0.0;  // end of the over-inflation relaxation (= full_open_s if C_k = 1)
};

/// f_inf, its time rate (one-sided, from the right at a boundary) and the stage.
struct InflationSample {
  double factor = 0.0;
  double rate_per_s = 0.0;
  InflationStage stage = InflationStage::kBeforeStretch;
};

/// Validated, precomputed schedule; evaluate() is branch-and-arithmetic only.
class InflationSchedule {
 public:
  /// Validates (std::invalid_argument) and precomputes the boundaries.
  explicit InflationSchedule(const InflationParams& params);

  /// f_inf and ḟ_inf at absolute time `t_s`.
  InflationSample evaluate(double t_s) const;

  const InflationBoundaries& boundaries() const { return boundaries_; }
  const InflationParams& params() const { return params_; }
  /// Largest f_inf reached (C_k with over-inflation, else 1): size checks of the canopy use it.
  double max_factor() const { return params_.overinflation_factor; }

 private:
  InflationParams params_;
  InflationBoundaries boundaries_;
};

/// Name of a stage, e.g. "reefed_inflation".
const char* to_string(InflationStage stage);

}  // namespace prps::models

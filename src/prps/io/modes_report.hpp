#pragma once
// `prps modes`: the steady descent and the small-motion modes about it (sim/modes.hpp), as a
// table for the console and as JSON.
#include <string>

#include <nlohmann/json.hpp>

#include "prps/sim/modes.hpp"
#include "prps/system/prps_model.hpp"

namespace prps::io {

/// trim (t, q, u by name in SI, residual, iterations) and modes (eigenvalue [re, im] in 1/s,
/// frequency_hz, period_s or null, damping_ratio, shape: [{name, amplitude, phase_deg}]).
nlohmann::json modes_json(const system::PrpsModel& model, const sim::ModeAnalysis& analysis);

/// The same as lines of text: the trim, then one line per mode.
std::string modes_table(const system::PrpsModel& model, const sim::ModeAnalysis& analysis);

}  // namespace prps::io

#pragma once
// Output files of `prps compare`: both histories (the columns of `prps run`), the per-column
// differences, the Newton-Euler joint reactions and a JSON summary.
#include <string>

#include <nlohmann/json.hpp>

#include "prps/io/scenario.hpp"
#include "prps/sim/compare.hpp"

namespace prps::io {

/// Per-column largest |Newton-Euler - Kane| as CSV: column (output name), max_abs_diff and
/// t_at_max_s, in the output units of history.csv (degrees for angles).
std::string difference_csv(const sim::Comparison& c);

/// Summary: scenario, both runs' status and statistics, rows compared, the largest differences of
/// the pitch angles (rad) and of every column, and the peak joint reactions.
nlohmann::json comparison_summary(const Scenario& scenario, const sim::Comparison& c);

/// Writes history_kane.csv, history_newton_euler.csv, difference.csv, joint_reactions.csv and
/// compare.json into `out_dir` (created if missing).
void write_comparison(const std::string& out_dir, const Scenario& scenario,
                      const sim::Comparison& c);

}  // namespace prps::io

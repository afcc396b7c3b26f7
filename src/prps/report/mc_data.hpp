#pragma once
// What the page of a Monte Carlo folder needs: the run table, the statistics and, because a
// static page cannot simulate, the worst runs of each statistic replayed here through the same
// path as `prps mc --only K` with their thinned histories.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "prps/report/run_data.hpp"

namespace prps::report {

struct McReportOptions {
  std::string campaign_file;  // empty: statistics.json's campaign_file
  std::size_t worst_per_statistic = 5;
  ThinningLimits limits;  // of each replayed run
};

/// A folder `prps mc` wrote: runs.csv and statistics.json.
bool is_mc_folder(const std::string& dir);

/// Reads DIR/runs.csv and DIR/statistics.json, loads the campaign and replays the worst runs.
/// Throws ReportInputError (a missing or unreadable file, a campaign that does not reproduce
/// the table's rows).
nlohmann::json mc_page_data(const std::string& dir, const McReportOptions& options);

/// The limits for the replays embedded in a Monte Carlo page: coarser than a single run's, and
/// only the key columns plotted, so tens of runs fit in a few megabytes.
ThinningLimits mc_replay_limits();

}  // namespace prps::report

#pragma once
// `prps report`: one self-contained HTML page of a run folder or a Monte Carlo folder
// (docs/report.md).
#include <string>

namespace prps::cli {

struct ReportArgs {
  std::string dir;       // a `prps run` folder or a `prps mc` folder
  std::string output;    // empty: DIR/report.html
  std::string campaign;  // Monte Carlo: the campaign file, when statistics.json's is not found
  int worst = 5;         // Monte Carlo: runs replayed per statistic
};

/// Writes the page atomically; returns the exit code (docs/cli.md): 2 for input it cannot read.
int report_command(const ReportArgs& args);

}  // namespace prps::cli

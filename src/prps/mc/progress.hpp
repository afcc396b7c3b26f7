#pragma once
// A progress line redrawn in place on a terminal: a campaign's finished/total, rate and ETA, or
// any text (the run's progress in `prps run`).
#include <chrono>
#include <cstdio>
#include <string>

namespace prps::mc {

class ProgressLine {
 public:
  /// Draws on `out` only when it is a terminal (isatty), so logs and pipes stay clean.
  explicit ProgressLine(std::FILE* out);
  /// Redraws at most every 0.2 s, and always for the last run.
  void update(long finished, long total);
  /// True when a redraw is due: on a terminal, 0.2 s after the last one.
  bool due() const;
  /// Draws `text` now (nothing when not on a terminal).
  void draw(const std::string& text);
  /// Wall time since the line was made [s].
  double elapsed_s() const;
  /// Ends the line (a newline after the last redraw).
  void finish();
  /// Erases the line instead (for a progress that the command's own report replaces).
  void clear();
  bool enabled() const { return enabled_; }

  /// The text of one update, e.g. "mc 120/1000 runs  31.2 runs/s  ETA 28 s".
  static std::string format(long finished, long total, double elapsed_s);

 private:
  std::FILE* out_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace prps::mc

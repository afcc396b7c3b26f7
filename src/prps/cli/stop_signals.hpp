#pragma once
// SIGINT (Ctrl-C) and SIGTERM (what a batch scheduler sends) as a request to stop: the run or
// campaign in flight ends early and writes what it computed. A second signal of either kind
// ends the process at once, as it would without the handlers.
#include <atomic>

namespace prps::cli {

class StopSignals {
 public:
  /// Installs the handlers (a process holds one StopSignals at a time).
  StopSignals();
  /// Restores the default actions.
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Set by the first signal.
  static const std::atomic<bool>& requested();
  /// The exit code for the signal received: 128 + its number (130 SIGINT, 143 SIGTERM).
  static int exit_code();
  /// "SIGINT" or "SIGTERM" (empty when none arrived).
  static const char* name();
};

}  // namespace prps::cli

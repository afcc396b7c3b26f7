#include "stop_signals.hpp"

#include <csignal>

namespace prps::cli {

namespace {

// Globals, because a signal handler can reach nothing else; lock-free atomics only.
std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};

extern "C" void on_stop_signal(int sig) {
  if (g_requested.exchange(true)) {
    // The second signal: the user insists. Default action, as without the handler.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_signal.store(sig);
}

}  // namespace

StopSignals::StopSignals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

const std::atomic<bool>& StopSignals::requested() {
  return g_requested;
}

int StopSignals::exit_code() {
  const int sig = g_signal.load();
  return sig ? 128 + sig : 0;
}

const char* StopSignals::name() {
  switch (g_signal.load()) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "";
  }
}

}  // namespace prps::cli

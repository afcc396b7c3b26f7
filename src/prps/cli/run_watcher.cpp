#include "run_watcher.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include "stop_signals.hpp"

namespace prps::cli {

CliRunWatcher::CliRunWatcher(io::HistoryStream& stream, double end_time_s, std::FILE* progress)
    : stream_(stream),
      end_time_s_(end_time_s),
      out_(progress),
      tty_(::isatty(::fileno(progress)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void CliRunWatcher::columns(const std::vector<sim::Column>& columns) {
  stream_.columns(columns);
}

void CliRunWatcher::row(const double* values) {
  stream_.row(values);
}

std::string CliRunWatcher::format(double t_s, double end_time_s, double altitude_m,
                                  double steps_per_s) {
  return fmt::format("run t = {:.2f} / {:g} s  altitude {:.1f} m  {:.0f} steps/s", t_s, end_time_s,
                     altitude_m, steps_per_s);
}

bool CliRunWatcher::proceed(double t_s, double altitude_m, long steps) {
  if (StopSignals::requested().load(std::memory_order_relaxed)) return false;
  // The clock is read every 256 steps (~0.1-1 ms of simulation), the line drawn 5 times a second.
  if (!tty_ || steps % 256 != 0) return true;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(200)) return true;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::fprintf(out_, "\r%s\033[K",
               format(t_s, end_time_s_, altitude_m, static_cast<double>(steps) / elapsed).c_str());
  std::fflush(out_);
  drawn_ = true;
  return true;
}

void CliRunWatcher::finish() {
  if (drawn_) std::fputs("\r\033[K", out_);
  drawn_ = false;
}

}  // namespace prps::cli

#include "prps/mc/progress.hpp"

#include <cmath>

#include <fmt/format.h>
#include <unistd.h>

namespace prps::mc {

ProgressLine::ProgressLine(std::FILE* out)
    : out_(out),
      enabled_(::isatty(::fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

std::string ProgressLine::format(long finished, long total, double elapsed_s) {
  const double rate = elapsed_s > 0.0 ? static_cast<double>(finished) / elapsed_s : 0.0;
  const double eta_s = rate > 0.0 ? static_cast<double>(total - finished) / rate : 0.0;
  const int width = 24;
  const int filled = total > 0 ? static_cast<int>(width * finished / total) : 0;
  return fmt::format("mc [{:<{}}] {}/{} runs  {:.1f} runs/s  ETA {:.0f} s",
                     std::string(static_cast<std::size_t>(filled), '#'), width, finished, total,
                     rate, std::ceil(eta_s));
}

bool ProgressLine::due() const {
  return enabled_ && std::chrono::steady_clock::now() - last_ >= std::chrono::milliseconds(200);
}

double ProgressLine::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::draw(const std::string& text) {
  if (!enabled_) return;
  last_ = std::chrono::steady_clock::now();
  std::fprintf(out_, "\r%s\033[K", text.c_str());
  std::fflush(out_);
  drawn_ = true;
}

void ProgressLine::update(long finished, long total) {
  if (finished < total && !due()) return;
  draw(format(finished, total, elapsed_s()));
}

void ProgressLine::finish() {
  if (enabled_ && drawn_) std::fputc('\n', out_);
  drawn_ = false;
}

void ProgressLine::clear() {
  if (enabled_ && drawn_) std::fputs("\r\033[K", out_);
  drawn_ = false;
}

}  // namespace prps::mc

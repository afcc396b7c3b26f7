#include "dispatch.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace prps::cli {

void dispatch_to_faster_build(char** argv) {
#ifdef PRPS_DISPATCH_LEVEL
  const char* mode = std::getenv("PRPS_DISPATCH");
  const bool verbose = mode && std::strcmp(mode, "verbose") == 0;
  if (mode && std::strcmp(mode, "0") == 0) return;
  __builtin_cpu_init();
  if (!__builtin_cpu_supports(PRPS_DISPATCH_LEVEL)) {
    if (verbose)
      std::fprintf(stderr, "prps: the CPU lacks %s, running the baseline\n", PRPS_DISPATCH_LEVEL);
    return;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return;
  const std::string name = std::string("prps-") + PRPS_DISPATCH_LEVEL;
  for (const fs::path& p :
       {self.parent_path() / name, self.parent_path().parent_path() / "libexec" / "prps" / name}) {
    if (::access(p.c_str(), X_OK) != 0) continue;
    if (verbose) std::fprintf(stderr, "prps: running %s\n", p.c_str());
    ::execv(p.c_str(), argv);
    // execv returned: the baseline goes on.
  }
  if (verbose) std::fprintf(stderr, "prps: no %s found, running the baseline\n", name.c_str());
#else
  (void)argv;
#endif
}

}  // namespace prps::cli

#include "tool_script.hpp"

namespace prps::cli {

std::filesystem::path tool_script(const std::string& name, const char* argv0) {
  namespace fs = std::filesystem;
  const fs::path local = fs::path("tools") / name;
  if (fs::exists(local)) return local;
  std::error_code ec;
  const fs::path exe = fs::weakly_canonical(argv0, ec);
  if (ec) return {};
  const fs::path root = exe.parent_path().parent_path();
  for (const fs::path& p : {root / "tools" / name, root / "share" / "prps" / "tools" / name}) {
    if (fs::exists(p)) return p;
  }
  return {};
}

}  // namespace prps::cli

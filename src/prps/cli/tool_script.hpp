#pragma once
// The plotting scripts the commands call (tools/*.py, run with /usr/bin/python3).
#include <filesystem>
#include <string>

namespace prps::cli {

/// tools/NAME in the working folder (a checkout), next to the binary's folder (bin/../tools: a
/// build tree) or in the installed tree (bin/../share/prps/tools); empty when none exists.
std::filesystem::path tool_script(const std::string& name, const char* argv0);

}  // namespace prps::cli

#include "process_group.hpp"

namespace prps::cli {

ProcessGroup process_group(int&, char**&) {
  ProcessGroup g;
  g.gather = [](const std::string& mine) { return mine; };
  return g;
}

void end_process_group() {}

}  // namespace prps::cli

#pragma once
// The one error type of `prps report` input: a run or campaign folder that cannot be read. The
// message names the file and what was expected; the command maps it to exit code 2.
#include <stdexcept>

namespace prps::report {

class ReportInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace prps::report

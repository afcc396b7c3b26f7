#pragma once
// The report page's template, style sheet and script, embedded at build time
// (report/CMakeLists.txt generates the definition from report/ and its node_modules).
#include "prps/report/report_page.hpp"

namespace prps::cli {

report::PageAssets report_assets();

}  // namespace prps::cli

#pragma once
// The report as one self-contained HTML file: the page template with the bundled script, the
// style sheet and the data inlined, so it opens from disk with no network.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace prps::report {

/// The page's parts, built from report/ by the build (report_assets.cpp in the build folder).
struct PageAssets {
  std::string_view html;  // template with {{PRPS_TITLE}}, /*{{PRPS_CSS}}*/, /*{{PRPS_JS}}*/,
                          // {{PRPS_DATA}}
  std::string_view css;
  std::string_view js;
};

/// Fills the template. The data is embedded as a JSON script element (never executed), with
/// "</" escaped so no string in it can close the element.
std::string render_page(const PageAssets& assets, const nlohmann::json& data,
                        const std::string& title);

}  // namespace prps::report

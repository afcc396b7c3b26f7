#include "prps/report/report_page.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace prps::report {

namespace {

std::string escape_html(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

}  // namespace

std::string render_page(const PageAssets& assets, const nlohmann::json& data,
                        const std::string& title) {
  std::string json = data.dump();
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3)) {
    json.replace(at, 2, "<\\/");
  }
  const std::string safe_title = escape_html(title);
  // Placeholders are found in the template alone, so no inserted text is ever searched.
  std::vector<std::pair<std::string_view, std::string_view>> parts{{"{{PRPS_TITLE}}", safe_title},
                                                                   {"/*{{PRPS_CSS}}*/", assets.css},
                                                                   {"/*{{PRPS_JS}}*/", assets.js},
                                                                   {"{{PRPS_DATA}}", json}};
  std::vector<std::pair<std::size_t, std::size_t>> at;  // (position in template, part)
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::size_t pos = assets.html.find(parts[k].first);
    if (pos == std::string_view::npos) {
      throw std::logic_error(fmt::format("report template lacks {}", parts[k].first));
    }
    at.emplace_back(pos, k);
  }
  std::sort(at.begin(), at.end());
  std::string page;
  page.reserve(assets.html.size() + assets.css.size() + assets.js.size() + json.size());
  std::size_t done = 0;
  for (const auto& [pos, k] : at) {
    page.append(assets.html.substr(done, pos - done));
    page.append(parts[k].second);
    done = pos + parts[k].first.size();
  }
  page.append(assets.html.substr(done));
  return page;
}

}  // namespace prps::report

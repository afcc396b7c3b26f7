#include "prps/io/modes_report.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "prps/math/types.hpp"
#include "prps/system/state_names.hpp"

namespace prps::io {

namespace {

double phase_deg(std::complex<double> c) {
  return std::arg(c) * 180.0 / std::numbers::pi;
}

}  // namespace

nlohmann::json modes_json(const system::PrpsModel& model, const sim::ModeAnalysis& a) {
  const system::StateNames names = system::state_names(model);
  nlohmann::json q = nlohmann::json::object(), u = nlohmann::json::object();
  for (Eigen::Index i = 0; i < a.trim.q.size(); ++i) {
    q[names.q[static_cast<std::size_t>(i)]] = a.trim.q[i];
    u[names.u[static_cast<std::size_t>(i)]] = a.trim.u[i];
  }
  nlohmann::json j;
  j["trim"] = {{"t_s", a.trim.t_s},
               {"q", q},
               {"u", u},
               {"max_abs_udot", a.trim.residual},
               {"iterations", a.trim.iterations},
               {"units", "SI: rad, rad/s, m, m/s"}};
  nlohmann::json modes = nlohmann::json::array();
  for (const sim::Mode& m : a.modes) {
    nlohmann::json shape = nlohmann::json::array();
    for (const sim::ModeComponent& c : m.shape) {
      shape.push_back({{"name", c.name},
                       {"amplitude", std::abs(c.amplitude)},
                       {"phase_deg", phase_deg(c.amplitude)}});
    }
    modes.push_back({{"eigenvalue_per_s", {m.eigenvalue.real(), m.eigenvalue.imag()}},
                     {"frequency_hz", m.frequency_hz},
                     {"period_s", m.frequency_hz > 0.0 ? nlohmann::json(1.0 / m.frequency_hz)
                                                       : nlohmann::json(nullptr)},
                     {"damping_ratio", m.damping_ratio},
                     {"shape", shape}});
  }
  j["modes"] = modes;
  j["note"] =
      "linearised at the trim with the positions frozen; shape: coordinate components of the "
      "eigenvector relative to the largest (angles in rad and lengths in m together)";
  return j;
}

std::string modes_table(const system::PrpsModel& model, const sim::ModeAnalysis& a) {
  const system::StateNames names = system::state_names(model);
  std::string out =
      fmt::format("steady descent at t = {:g} s (max |udot| = {:.2g} after {} iterations):\n",
                  a.trim.t_s, a.trim.residual, a.trim.iterations);
  for (Eigen::Index i = 0; i < a.trim.q.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double scale = names.is_angle[k] ? kRadToDeg : 1.0;
    const char* unit = names.is_angle[k] ? "deg" : "m";
    if (std::abs(a.trim.q[i]) * scale > 1e-9) {
      out += fmt::format("  {} = {:.6g} {}\n", names.q[k], a.trim.q[i] * scale, unit);
    }
  }
  for (Eigen::Index i = 0; i < a.trim.u.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!names.is_angle[k] && std::abs(a.trim.u[i]) > 1e-9) {
      out += fmt::format("  {} = {:.6g} m/s\n", names.u[k], a.trim.u[i]);
    }
  }
  out += "modes (positions frozen; shape: |amplitude| and phase in deg of each coordinate):\n";
  out += fmt::format("  {:>3} {:>10} {:>9} {:>9} {:>24}  {}\n", "#", "f [Hz]", "T [s]", "zeta",
                     "lambda [1/s]", "shape");
  int k = 1;
  for (const sim::Mode& m : a.modes) {
    std::string shape;
    for (std::size_t c = 0; c < m.shape.size() && c < 5; ++c) {
      if (c) shape += ", ";
      shape += fmt::format("{} {:.2f}", m.shape[c].name, std::abs(m.shape[c].amplitude));
      const double ph = phase_deg(m.shape[c].amplitude);
      if (std::abs(ph) > 1.0) shape += fmt::format("@{:.0f}", ph);
    }
    const bool oscillatory = m.frequency_hz > 0.0;
    out += fmt::format(
        "  {:>3} {:>10} {:>9} {:>9.4f} {:>24}  {}\n", k++,
        oscillatory ? fmt::format("{:.4g}", m.frequency_hz) : "-",
        oscillatory ? fmt::format("{:.4g}", 1.0 / m.frequency_hz) : "-", m.damping_ratio,
        oscillatory ? fmt::format("{:.4g} +-{:.4g}i", m.eigenvalue.real(), m.eigenvalue.imag())
                    : fmt::format("{:.4g}", m.eigenvalue.real()),
        shape);
  }
  return out;
}

}  // namespace prps::io

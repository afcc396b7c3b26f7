#include "prps/sim/compare.hpp"

#include <cmath>
#include <stdexcept>

#include "prps/newton_euler/newton_euler.hpp"

namespace prps::sim {

std::vector<Column> reaction_columns() {
  std::vector<Column> c{{"t", "s"}};
  for (const char* axis : {"x", "y", "z"}) c.push_back({std::string("F_J1_N_") + axis, "N"});
  c.push_back({"F_J1_magnitude", "N"});
  c.push_back({"F_J1_along_riser", "N"});
  for (const char* axis : {"x", "y", "z"}) c.push_back({std::string("M_J1_N_") + axis, "N_m"});
  c.push_back({"M_J1_couple", "N_m"});
  for (const char* axis : {"x", "y", "z"}) c.push_back({std::string("F_J2_N_") + axis, "N"});
  c.push_back({"F_J2_magnitude", "N"});
  c.push_back({"F_J2_along_riser", "N"});
  c.push_back({"riser_tension", "N"});
  return c;
}

namespace {

// The Newton-Euler reactions re-evaluated at every recorded state of a history.
TimeHistory reaction_history(const system::PrpsModel& model, const TimeHistory& h) {
  TimeHistory out(reaction_columns());
  out.reserve_rows(h.rows());
  newton_euler::Workspace ws;
  std::vector<double> row(out.columns().size());
  system::QVec q;
  system::UVec u;
  for (std::size_t i = 0; i < h.rows(); ++i) {
    for (int k = 0; k < system::kNq; ++k) q[k] = h.at(i, 1 + k);
    for (int k = 0; k < system::kNu; ++k) u[k] = h.at(i, 1 + system::kNq + k);
    newton_euler::evaluate(model, h.at(i, 0), q, u, ws);
    const newton_euler::JointReactions& r = ws.reactions;
    const Vec3 x_B2_N = ws.prep.kin[system::kRiser].C_N_B.col(0);
    std::size_t j = 0;
    row[j++] = h.at(i, 0);
    for (int a = 0; a < 3; ++a) row[j++] = r.f_J1_N[a];
    row[j++] = r.f_J1_N.norm();
    row[j++] = r.f_J1_N.dot(x_B2_N);
    for (int a = 0; a < 3; ++a) row[j++] = r.m_J1_N[a];
    row[j++] = r.couple_J1_Nm;
    for (int a = 0; a < 3; ++a) row[j++] = r.f_J2_N[a];
    row[j++] = r.f_J2_N.norm();
    row[j++] = r.f_J2_N.dot(x_B2_N);
    row[j++] = ws.prep.riser_tension_N[0];
    out.append(row.data());
  }
  return out;
}

}  // namespace

Comparison compare_formulations(const system::PrpsModel& model, const StateVector& q0,
                                const StateVector& u0, const IntegratorSettings& integrator,
                                const RunSettings& run) {
  Comparison c;
  RunSettings settings = run;
  settings.formulation = Formulation::kKane;
  c.kane = simulate(model, q0, u0, integrator, settings);
  settings.formulation = Formulation::kNewtonEuler;
  c.newton_euler = simulate(model, q0, u0, integrator, settings);

  // Both runs share the output grid; compare the rows both reached.
  const TimeHistory& a = c.kane.history;
  const TimeHistory& b = c.newton_euler.history;
  c.rows_compared = std::min(a.rows(), b.rows());
  const auto& cols = a.columns();
  for (std::size_t j = 1; j < cols.size(); ++j) {
    ColumnDifference d{cols[j], 0.0, 0.0};
    for (std::size_t i = 0; i < c.rows_compared; ++i) {
      const double diff = std::abs(b.at(i, j) - a.at(i, j));
      if (diff > d.max_abs) {
        d.max_abs = diff;
        d.t_at_max_s = a.at(i, 0);
      }
    }
    c.differences.push_back(d);
  }
  c.reactions = reaction_history(model, b);
  return c;
}

const ColumnDifference& difference(const Comparison& c, const std::string& name) {
  for (const ColumnDifference& d : c.differences) {
    if (d.column.name == name) return d;
  }
  throw std::out_of_range("no history column '" + name + "'");
}

}  // namespace prps::sim

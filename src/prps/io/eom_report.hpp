#pragma once
// `prps eom`: the equations of motion at one state, as JSON, for independent verification.
#include <string>

#include <nlohmann/json.hpp>

#include "prps/sim/simulation.hpp"
#include "prps/system/prps_model.hpp"
#include "prps/system/state_names.hpp"

namespace prps::io {

struct StateInput {
  sim::StateVector q;
  sim::StateVector u;
};

/// Reads {"q": {name: value}, "u": {name: value}} (SI units); every name of q and u in `names`
/// (the model's, system::state_names) must be present and no other. Throws ScenarioError naming
/// the file and the key.
StateInput read_state_json(const std::string& file, const system::StateNames& names);
StateInput state_from_json(const nlohmann::json& j, const std::string& name,
                           const system::StateNames& names);

/// t, params, q, u, qdot, udot, mass_matrix and loads per body and source (docs/cli.md). q and u
/// have the model's sizes (std::invalid_argument otherwise).
nlohmann::json eom_report(const system::PrpsModel& model, double t, const sim::StateVector& q,
                          const sim::StateVector& u);

}  // namespace prps::io

#pragma once
// `prps eom`: the equations of motion at one state, as JSON, for independent verification.
#include <string>

#include <nlohmann/json.hpp>

#include "prps/system/prps_model.hpp"

namespace prps::io {

struct StateInput {
  system::QVec q = system::QVec::Zero();
  system::UVec u = system::UVec::Zero();
};

/// Reads {"q": {name: value}, "u": {name: value}} (SI units); every name of q and u must be
/// present and no other. Throws ScenarioError naming the file and the key.
StateInput read_state_json(const std::string& file);
StateInput state_from_json(const nlohmann::json& j, const std::string& name);

/// t, params, q, u, qdot, udot, mass_matrix and loads per body and source (docs/cli.md).
nlohmann::json eom_report(const system::PrpsModel& model, double t, const system::QVec& q,
                          const system::UVec& u);

}  // namespace prps::io

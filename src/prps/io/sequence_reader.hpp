#pragma once
// The [[event]] sections of a staged sequence (docs/scenario.md, "Staged sequences"): read in two
// passes, because which canopies are attached at t = 0 (those no event deploys) decides the
// initial system the [[canopy]] reader builds, and the events' references are checked against
// those canopies afterwards.
#include <set>
#include <string>
#include <vector>

#include "prps/io/toml_reader.hpp"
#include "prps/sim/sequence.hpp"

namespace prps::io {

/// The events as read, with their tables kept for located messages.
struct SequenceReading {
  std::vector<sim::SequenceEvent> events;
  std::vector<TableReader> event_tables;
  std::vector<std::vector<TableReader>> action_tables;     // per event, per action
  std::vector<std::vector<TableReader>> condition_tables;  // per event, per trigger group
};

/// First pass: every [[event]] (name, when or when_any, delay_s, actions), each key checked.
SequenceReading read_events(TableReader& root);

/// The canopies some event deploys (deploy or extract): those are stowed at t = 0.
std::set<std::string> deployed_canopies(const SequenceReading& reading);

/// Second pass: references to canopies and events exist, no canopy is deployed or released
/// twice, nothing acts on a canopy its own event has just released, no cycle of `after`
/// references, the jettisons leave mass; then each table's unknown keys. Triggers that can never
/// fire are located warnings.
void check_sequence(SequenceReading& reading, const std::vector<sim::SequenceLeg>& legs,
                    double payload_mass_kg, const sim::RunSettings& run,
                    std::vector<std::string>& warnings);

}  // namespace prps::io

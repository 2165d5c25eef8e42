// A rig: the measurement side of a test procedure. It configures itself from the case's [rig]
// section, declares its own series columns and computes them at every series row from the
// state, the contacts and the network result. Rigs are chosen by `type` from a registry
// (rigs/registry.cpp: one row per rig, one file per rig).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "emdem/electric/network.hpp"
#include "emdem/engine/contacts.hpp"
#include "emdem/engine/world.hpp"
#include "emdem/util/section.hpp"

namespace emdem {

// What a rig reads at a series row.
struct Probe {
  const World& world;
  ContactView contacts;
  const NetworkResult* network;  // null without an [electric] section or before a solve
  int stage = -1;                 // the current stage's index (-1 without stages)
};

class Rig {
 public:
  virtual ~Rig() = default;
  // Column names, each with its unit (e.g. "closed_form_ohm").
  virtual std::vector<std::string> columns() const = 0;
  // One value per column (checked by the runner).
  virtual std::vector<double> values(const Probe& p) = 0;
  // State carried by checkpoints (rigs whose values depend on the past).
  virtual std::string save() const { return {}; }
  virtual void load(const std::string&) {}
};

// The rig named by the section's `type`; reads and checks the rest of the section.
std::shared_ptr<Rig> make_rig(const Section& s, const World& w, bool electric);

}  // namespace emdem

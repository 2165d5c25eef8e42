// A case and its stepper kept together (the stepper refers to the case's world).
#pragma once
#include <memory>

#include "helpers.hpp"

namespace emdem::test {

struct Sim {
  std::unique_ptr<Case> c;
  std::unique_ptr<Stepper> s;
  explicit Sim(const std::string& toml) : c(std::make_unique<Case>(make_case(toml))) {
    s = std::make_unique<Stepper>(c->world);
    s->setup();
  }
  World& w() { return c->world; }
  Particles& p() { return c->world.p; }
  void step(std::int64_t n = 1) {
    for (std::int64_t k = 0; k < n; ++k) s->step();
  }
  // slot of the particle with this id (slots move at rebuilds)
  std::size_t slot(std::int64_t id) {
    for (std::size_t i = 0; i < p().size(); ++i)
      if (p().id[i] == id) return i;
    return static_cast<std::size_t>(-1);
  }
};

}  // namespace emdem::test

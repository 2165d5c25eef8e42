// One exception type for everything a user can get wrong: it says where and what to do.
#pragma once
#include <stdexcept>
#include <string>

namespace emdem {

class Error : public std::runtime_error {
 public:
  // where: "case.toml:12 key materials[0].poisson_ratio", "particle 17", "mesh.stl"
  // what: the problem; fix: what the user should do about it (may be empty).
  Error(std::string where, std::string what, std::string fix = "")
      : std::runtime_error(compose(where, what, fix)), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  static std::string compose(const std::string& w, const std::string& what, const std::string& fix) {
    std::string s = w.empty() ? what : w + ": " + what;
    if (!fix.empty()) s += " (fix: " + fix + ")";
    return s;
  }
  std::string where_;
};

}  // namespace emdem

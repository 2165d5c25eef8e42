// Checked access to one TOML table of a case file: every read names its key, every value is
// validated (type, unit dimension, range), and finish() rejects keys nobody read, so a typo
// is an error naming the file, line and key rather than a silently ignored setting.
#pragma once
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "emdem/core/error.hpp"
#include "emdem/core/units.hpp"
#include "emdem/core/vec3.hpp"

namespace emdem {

class Section {
 public:
  Section(const toml::table* t, std::string path, std::string file, int line = 0);

  bool has(const std::string& key) const;
  double quantity(const std::string& key, const Dim& dim, std::optional<double> def = std::nullopt) const;
  double number(const std::string& key, std::optional<double> def = std::nullopt) const;
  long long integer(const std::string& key, std::optional<long long> def = std::nullopt) const;
  bool boolean(const std::string& key, std::optional<bool> def = std::nullopt) const;
  std::string str(const std::string& key, std::optional<std::string> def = std::nullopt) const;
  // One of the allowed words.
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::optional<std::string> def = std::nullopt) const;
  Vec3 vec3(const std::string& key, const Dim& dim, std::optional<Vec3> def = std::nullopt) const;
  // A quantity that must be > 0.
  double positive(const std::string& key, const Dim& dim, std::optional<double> def = std::nullopt) const;
  // A direction (not the zero vector), normalised.
  Vec3 direction(const std::string& key, std::optional<Vec3> def = std::nullopt) const;
  std::vector<double> quantities(const std::string& key, const Dim& dim) const;
  std::vector<std::string> strings(const std::string& key) const;
  std::vector<Vec3> vec3s(const std::string& key, const Dim& dim) const;
  Section sub(const std::string& key) const;
  std::vector<Section> tables(const std::string& key) const;

  // Rejects keys that were never read.
  void finish() const;
  // "case.toml:12: key 'materials[0].poisson_ratio'"
  std::string where(const std::string& key) const;
  Error error(const std::string& key, const std::string& what, const std::string& fix) const;
  const std::string& file() const { return file_; }

 private:
  const toml::node* get(const std::string& key, bool required) const;
  double to_quantity(const toml::node& n, const Dim& dim, const std::string& key) const;
  const toml::table* t_;
  std::string path_, file_;
  int line_;
  mutable std::set<std::string> used_;
};

}  // namespace emdem

// Checked access to one TOML table of a case file, through its key declarations
// (util/keys.hpp): every read names its key; the unit, default and allowed range come from
// the declaration; finish() rejects keys nobody read, so a typo is an error naming the file,
// line and key rather than a silently ignored setting.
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
#include "emdem/util/keys.hpp"

namespace emdem {

// TOML text parsed, or an Error naming the file and line of the syntax error.
toml::table parse_toml(const std::string& text, const std::string& path);

class Section {
 public:
  // `path` is the table's place in the file ("materials[0]", "walls[1].motion"); its keys are
  // those of the declared table of that name without indices ("materials", "walls.motion").
  Section(const toml::table* t, std::string path, std::string file, int line = 0);

  bool has(const std::string& key) const;
  // Reads with the declared default; the overloads with a value give a default the reader
  // computes (declared with a default text starting with '=').
  double quantity(const std::string& key) const;
  double quantity(const std::string& key, double computed) const;
  double number(const std::string& key) const;
  double number(const std::string& key, double computed) const;
  long long integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  bool boolean(const std::string& key, bool computed) const;
  std::string str(const std::string& key) const;
  std::string str(const std::string& key, const std::string& computed) const;
  std::string choice(const std::string& key) const;
  Vec3 vec3(const std::string& key) const;
  Vec3 vec3(const std::string& key, const Vec3& computed) const;
  Vec3 direction(const std::string& key) const;
  Vec3 direction(const std::string& key, const Vec3& computed) const;
  std::vector<double> quantities(const std::string& key) const;
  std::vector<std::string> strings(const std::string& key) const;
  std::vector<Vec3> vec3s(const std::string& key) const;
  Section sub(const std::string& key) const;
  std::vector<Section> tables(const std::string& key) const;
  // A Value or free-form Table key's node as written, or null when absent.
  const toml::node* raw(const std::string& key) const;
  // The same table read against another declaration (a rig's keys, chosen by its type).
  Section as(const std::string& table) const;

  // Rejects keys that were never read.
  void finish() const;
  // "case.toml:12: key 'materials[0].poisson_ratio'"
  std::string where(const std::string& key) const;
  // The key a where() text names ("case.toml:12: key 'simulation.dt'" -> "simulation.dt"), or ""
  // when the text names no key (an error about a particle, a file).
  static std::string key_of(const std::string& where);
  Error error(const std::string& key, const std::string& what, const std::string& fix) const;
  // "is missing" for a required key, or, where the table (or one below it) holds an undeclared
  // key, that key as unknown (misspelling()): a misspelling is the likelier mistake.
  Error missing(const std::string& key, const std::string& fix) const;
  // The first undeclared key of this table or of the tables below it, in file order, as the
  // unknown-key error (nearest name included); none when every key is declared. A table with a
  // `type` whose declaration has its own table (a rig's keys: "rig.hpt") is read against that.
  std::optional<Error> misspelling() const;
  const std::string& file() const { return file_; }

 private:
  const KeyDecl& decl(const std::string& key, KeyKind kind) const;
  // The key's node, or the declared default's (parsed from its text), or null for a computed
  // default; a missing required key is an error.
  const toml::node* node(const KeyDecl& d, bool computed) const;
  double finite(const std::string& key, double v) const;  // v, or an error naming the key when not finite
  double to_quantity(const toml::node& n, const Dim& dim, const std::string& key) const;
  double checked(const KeyDecl& d, double v) const;
  Error unknown(const std::string& key) const;  // "unknown key", with the nearest declared one
  // A read through the declaration: the key's node converted, or `computed` (null: the
  // declared default) when the key is absent.
  template <class T>
  T read(const std::string& key, KeyKind kind, const T* computed,
         T (Section::*convert)(const toml::node&, const KeyDecl&) const) const;
  double as_quantity(const toml::node& n, const KeyDecl& d) const;
  double as_number(const toml::node& n, const KeyDecl& d) const;
  bool as_bool(const toml::node& n, const KeyDecl& d) const;
  std::string as_string(const toml::node& n, const KeyDecl& d) const;
  Vec3 as_vec3(const toml::node& n, const KeyDecl& d) const;  // Vec3 or Direction
  const toml::table* t_;
  std::string path_, file_;
  int line_;
  const KeyTable* keys_ = nullptr;
  mutable std::set<std::string> used_;
  mutable std::vector<std::shared_ptr<toml::table>> defaults_;  // parsed default texts, kept alive
};

}  // namespace emdem

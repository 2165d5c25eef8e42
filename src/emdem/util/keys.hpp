// Case-file keys, declared once: each table of a case file (e.g. "materials", "walls.motion")
// lists its keys with kind, unit, default, allowed range and one line of doc. Section reads
// through these declarations (the unit to convert to, the default, the range to check), and
// docs/cases.md's key tables are generated from them (`emdem keys --update docs/cases.md`).
#pragma once
#include <string>
#include <vector>

#include "emdem/core/units.hpp"

namespace emdem {

enum class KeyKind {
  Quantity,    // a number in SI, or "value unit" converted to the key's dimension
  Number,      // a plain number
  Integer,
  Bool,
  String,
  Choice,      // one of the words of `range` ("a | b | c")
  Vec3,        // [x, y, z] of quantities
  Direction,   // [x, y, z], not zero, normalised
  Quantities,  // array of quantities
  Strings,     // array of strings
  Vec3s,       // array of [x, y, z]
  Table,       // a sub-table: `key = { ... }` or [parent.key]
  Tables,      // an array of tables: [[key]]
  Value,       // any TOML value, passed on as it is (a sweep's values for case keys)
};

struct KeyDecl {
  const char* key;
  KeyKind kind;
  Dim dim;            // Quantity, Vec3, Quantities, Vec3s (dims::none otherwise)
  const char* def;    // default as case-file text; "" required; "=text" computed by the reader (text says how)
  const char* range;  // "> 0", ">= 0", "[0, 0.5)", "(0, 1]", ...; Choice: "a | b | c"; "" none
  const char* doc;
};

struct KeyTable {
  const char* name;      // "materials", "walls.motion", "" for the top level
  const char* inherits;  // a table whose keys this one also has, or nullptr
  std::vector<KeyDecl> keys;
};

// Registers a table (at static initialisation, through a KeyTableRegistrar in the reader's file).
struct KeyTableRegistrar {
  explicit KeyTableRegistrar(const KeyTable& t);
};

// The declaration of a table by name, falling back to the last part of a dotted name
// ("particles.region" -> "region"); nullptr when none.
const KeyTable* find_key_table(const std::string& name);
// A key of a table (its own or inherited), nullptr when not declared.
const KeyDecl* find_key(const KeyTable& t, const std::string& key);
std::vector<const KeyTable*> key_tables();
// The declared key of t (or of the tables it inherits) nearest to `key` in spelling, within a
// few edits; "" when none is that near.
std::string nearest_key(const KeyTable& t, const std::string& key);

// The range check of a declaration: empty when v is allowed, else "must be ..." text.
std::string range_violation(const KeyDecl& d, double v);
// Unit words for docs ("length", "pressure", ...).
std::string dim_name(const Dim& d);
// A table's keys as a Markdown table (key, unit, default, allowed, meaning), inherited keys included.
std::string keys_markdown(const KeyTable& t);
// `text` with every <!-- keys:NAME --> ... <!-- /keys:NAME --> block replaced by that table's
// keys_markdown; `missing` gets the declared tables that have no block.
std::string update_key_blocks(const std::string& text, std::vector<std::string>* missing = nullptr);

}  // namespace emdem

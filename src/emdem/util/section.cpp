#include "emdem/util/section.hpp"

#include <cmath>
#include <memory>
#include <regex>

namespace emdem {

namespace {

// "walls[1].motion" -> "walls.motion"; "" -> "case"
std::string table_name(const std::string& path) {
  if (path.empty()) return "case";
  static const std::regex index(R"(\[[0-9]+\])");
  return std::regex_replace(path, index, "");
}

const char* kind_word(KeyKind k) {
  switch (k) {
    case KeyKind::Quantity: return "quantity";
    case KeyKind::Number: return "number";
    case KeyKind::Integer: return "integer";
    case KeyKind::Bool: return "boolean";
    case KeyKind::String: return "string";
    case KeyKind::Choice: return "choice";
    case KeyKind::Vec3: return "vector";
    case KeyKind::Direction: return "direction";
    case KeyKind::Quantities: return "array of quantities";
    case KeyKind::Strings: return "array of strings";
    case KeyKind::Vec3s: return "array of vectors";
    case KeyKind::Table: return "table";
    case KeyKind::Tables: return "array of tables";
    case KeyKind::Value: return "value";
  }
  return "?";
}

std::vector<std::string> words(const std::string& range) {
  std::vector<std::string> out;
  std::size_t p = 0;
  for (;;) {
    const auto q = range.find(" | ", p);
    out.push_back(range.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 3;
  }
  return out;
}

}  // namespace

toml::table parse_toml(const std::string& text, const std::string& path) {
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw Error(path + ":" + std::to_string(e.source().begin.line), std::string(e.description()), "fix the TOML syntax");
  }
}

Section::Section(const toml::table* t, std::string path, std::string file, int line)
    : t_(t), path_(std::move(path)), file_(std::move(file)), line_(line), keys_(find_key_table(table_name(path_))) {}

Section Section::as(const std::string& table) const {
  Section s = *this;
  s.keys_ = find_key_table(table);
  return s;
}

std::string Section::where(const std::string& key) const {
  int line = line_;
  if (t_ && !key.empty()) {
    if (const toml::node* n = t_->get(key)) line = static_cast<int>(n->source().begin.line);
  }
  std::string full = path_.empty() ? key : (key.empty() ? path_ : path_ + "." + key);
  return file_ + ":" + std::to_string(line) + ": key '" + full + "'";
}

std::string Section::key_of(const std::string& where) {
  const auto q = where.find(": key '");
  if (q == std::string::npos || where.back() != '\'') return "";
  return where.substr(q + 7, where.size() - q - 8);
}

Error Section::error(const std::string& key, const std::string& what, const std::string& fix) const {
  return Error(where(key), what, fix);
}

const KeyDecl& Section::decl(const std::string& key, KeyKind kind) const {
  const KeyDecl* d = keys_ ? find_key(*keys_, key) : nullptr;
  if (!d)
    throw error(key, "internal: the key is not declared for [" + table_name(path_) + "]",
                "declare it in the KeyTable of its reader (docs/design-notes.md, case keys)");
  if (d->kind != kind && !(kind == KeyKind::String && d->kind == KeyKind::Choice))
    throw error(key, std::string("internal: read as a ") + kind_word(kind) + " but declared a " + kind_word(d->kind),
                "make the reader and the declaration agree");
  return *d;
}

bool Section::has(const std::string& key) const {
  if (keys_ && !find_key(*keys_, key))
    throw error(key, "internal: the key is not declared for [" + table_name(path_) + "]",
                "declare it in the KeyTable of its reader");
  if (t_ && t_->contains(key)) {
    used_.insert(key);
    return true;
  }
  return false;
}

const toml::node* Section::node(const KeyDecl& d, bool computed) const {
  if (const toml::node* n = t_ ? t_->get(d.key) : nullptr) {
    used_.insert(d.key);
    return n;
  }
  const std::string def = d.def;
  if (computed) {
    if (def.empty() || def[0] != '=')
      throw error(d.key, "internal: a computed default for a key declared without one", "declare def = \"=...\"");
    return nullptr;
  }
  if (def.empty())
    throw missing(d.key, "add " + std::string(d.key) + " = ... to [" + (path_.empty() ? "top level" : path_) + "] (see docs/cases.md)");
  if (def[0] == '=') throw error(d.key, "internal: the reader must compute this default", "pass the computed default");
  auto tbl = std::make_shared<toml::table>(toml::parse("v = " + def));
  defaults_.push_back(tbl);
  return tbl->get("v");
}

double Section::to_quantity(const toml::node& n, const Dim& dim, const std::string& key) const {
  double v = 0;
  if (n.is_number()) {
    v = *n.value<double>();
  } else if (auto str = n.value<std::string>()) {
    v = parse_in(*str, dim, where(key));
  } else {
    throw error(key, "must be a number or a quantity string", "write e.g. 0.002 or \"2 mm\" (unit of " + dim.str() + ")");
  }
  return finite(key, v);
}

double Section::finite(const std::string& key, double v) const {
  if (!std::isfinite(v)) throw error(key, "is not a finite number (inf, nan or beyond the range of a double)", "give a finite value");
  return v;
}

double Section::checked(const KeyDecl& d, double v) const {
  const std::string bad = range_violation(d, v);
  if (!bad.empty())
    throw error(d.key, bad, std::string("give a value ") + (d.range[0] == '[' || d.range[0] == '(' ? "in " : "") + d.range);
  return v;
}

template <class T>
T Section::read(const std::string& key, KeyKind kind, const T* computed,
                T (Section::*convert)(const toml::node&, const KeyDecl&) const) const {
  const KeyDecl& d = decl(key, kind);
  const toml::node* n = node(d, computed != nullptr);
  return n ? (this->*convert)(*n, d) : *computed;
}

double Section::as_quantity(const toml::node& n, const KeyDecl& d) const { return checked(d, to_quantity(n, d.dim, d.key)); }

double Section::as_number(const toml::node& n, const KeyDecl& d) const {
  if (!n.is_number()) throw error(d.key, "must be a plain number", "write e.g. 0.5");
  return checked(d, finite(d.key, *n.value<double>()));
}

bool Section::as_bool(const toml::node& n, const KeyDecl& d) const {
  if (!n.is_boolean()) throw error(d.key, "must be true or false", "write true or false");
  return *n.value<bool>();
}

std::string Section::as_string(const toml::node& n, const KeyDecl& d) const {
  if (!n.is_string()) throw error(d.key, "must be a string", "write it in double quotes");
  return *n.value<std::string>();
}

Vec3 Section::as_vec3(const toml::node& n, const KeyDecl& d) const {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 3) throw error(d.key, "must be an array of three values", "write e.g. [0, 0, \"-9.81 m/s^2\"]");
  Vec3 v;
  for (int k = 0; k < 3; ++k) v[k] = to_quantity(*a->get(k), d.dim, d.key);
  if (d.kind == KeyKind::Direction) {
    if (!(norm(v) > 0)) throw error(d.key, "must not be the zero vector", "give a direction such as [0, 0, 1]");
    v = normalized(v);
  }
  return v;
}

double Section::quantity(const std::string& key) const {
  return read<double>(key, KeyKind::Quantity, nullptr, &Section::as_quantity);
}
double Section::quantity(const std::string& key, double computed) const {
  return read(key, KeyKind::Quantity, &computed, &Section::as_quantity);
}
double Section::number(const std::string& key) const {
  return read<double>(key, KeyKind::Number, nullptr, &Section::as_number);
}
double Section::number(const std::string& key, double computed) const {
  return read(key, KeyKind::Number, &computed, &Section::as_number);
}
bool Section::boolean(const std::string& key) const { return read<bool>(key, KeyKind::Bool, nullptr, &Section::as_bool); }
bool Section::boolean(const std::string& key, bool computed) const {
  return read(key, KeyKind::Bool, &computed, &Section::as_bool);
}
std::string Section::str(const std::string& key) const {
  return read<std::string>(key, KeyKind::String, nullptr, &Section::as_string);
}
std::string Section::str(const std::string& key, const std::string& computed) const {
  return read(key, KeyKind::String, &computed, &Section::as_string);
}
Vec3 Section::vec3(const std::string& key) const { return read<Vec3>(key, KeyKind::Vec3, nullptr, &Section::as_vec3); }
Vec3 Section::vec3(const std::string& key, const Vec3& computed) const {
  return read(key, KeyKind::Vec3, &computed, &Section::as_vec3);
}
Vec3 Section::direction(const std::string& key) const {
  return read<Vec3>(key, KeyKind::Direction, nullptr, &Section::as_vec3);
}
Vec3 Section::direction(const std::string& key, const Vec3& computed) const {
  return read(key, KeyKind::Direction, &computed, &Section::as_vec3);
}

long long Section::integer(const std::string& key) const {
  const KeyDecl& d = decl(key, KeyKind::Integer);
  const toml::node* n = node(d, false);
  if (!n->is_integer()) throw error(key, "must be an integer", "write e.g. 1000");
  const long long v = *n->value<long long>();
  checked(d, static_cast<double>(v));
  return v;
}

std::string Section::choice(const std::string& key) const {
  const KeyDecl& d = decl(key, KeyKind::Choice);
  const std::string v = as_string(*node(d, false), d);
  const auto allowed = words(d.range);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  throw error(key, "'" + v + "' is not allowed", "use one of " + list);
}

std::vector<double> Section::quantities(const std::string& key) const {
  const KeyDecl& d = decl(key, KeyKind::Quantities);
  const toml::array* a = node(d, false)->as_array();
  if (!a) throw error(key, "must be an array", "write e.g. [\"1 mm\", \"2 mm\"]");
  std::vector<double> out;
  for (const auto& e : *a) out.push_back(checked(d, to_quantity(e, d.dim, key)));
  return out;
}

std::vector<std::string> Section::strings(const std::string& key) const {
  const KeyDecl& d = decl(key, KeyKind::Strings);
  const toml::array* a = node(d, false)->as_array();
  if (!a) throw error(key, "must be an array of strings", "write e.g. [\"glass\", \"steel\"]");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    if (!e.is_string()) throw error(key, "must be an array of strings", "write e.g. [\"glass\", \"steel\"]");
    out.push_back(*e.value<std::string>());
  }
  return out;
}

std::vector<Vec3> Section::vec3s(const std::string& key) const {
  const KeyDecl& d = decl(key, KeyKind::Vec3s);
  const toml::array* a = node(d, false)->as_array();
  if (!a) throw error(key, "must be an array of [x, y, z] triples", "write e.g. [[0, 0, 0.01], [0, 0, 0.02]]");
  std::vector<Vec3> out;
  for (const auto& e : *a) {
    const toml::array* t = e.as_array();
    if (!t || t->size() != 3) throw error(key, "every entry must be [x, y, z]", "write e.g. [[0, 0, 0.01]]");
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = to_quantity(*t->get(k), d.dim, key);
    out.push_back(v);
  }
  return out;
}

Section Section::sub(const std::string& key) const {
  const KeyDecl& d = decl(key, KeyKind::Table);
  const toml::node* n = t_ ? t_->get(key) : nullptr;
  if (!n) {
    if (std::string(d.def) == "{}") return Section(nullptr, path_.empty() ? key : path_ + "." + key, file_, line_);
    throw missing(key, "add " + key + " = { ... } or a [" + key + "] section (see docs/cases.md)");
  }
  used_.insert(key);
  const toml::table* t = n->as_table();
  if (!t) throw error(key, "must be a table", "write " + key + " = { ... } or a [" + key + "] section");
  return Section(t, path_.empty() ? key : path_ + "." + key, file_, static_cast<int>(n->source().begin.line));
}

const toml::node* Section::raw(const std::string& key) const {
  const KeyDecl* d = keys_ ? find_key(*keys_, key) : nullptr;
  if (!d || (d->kind != KeyKind::Value && d->kind != KeyKind::Table)) decl(key, KeyKind::Value);
  const toml::node* n = t_ ? t_->get(key) : nullptr;
  if (n) used_.insert(key);
  if (n && d->kind == KeyKind::Table && !n->is_table())
    throw error(key, "must be a table", "write " + key + " = { ... }");
  return n;
}

std::vector<Section> Section::tables(const std::string& key) const {
  decl(key, KeyKind::Tables);
  std::vector<Section> out;
  const toml::node* n = t_ ? t_->get(key) : nullptr;
  if (!n) return out;
  used_.insert(key);
  const toml::array* a = n->as_array();
  if (!a) throw error(key, "must be an array of tables", "write [[" + key + "]] sections");
  for (std::size_t k = 0; k < a->size(); ++k) {
    const toml::table* t = a->get(k)->as_table();
    if (!t) throw error(key, "every entry must be a table", "write [[" + key + "]] sections");
    out.emplace_back(t, (path_.empty() ? key : path_ + "." + key) + "[" + std::to_string(k) + "]", file_,
                     static_cast<int>(a->get(k)->source().begin.line));
  }
  return out;
}

Error Section::missing(const std::string& key, const std::string& fix) const {
  if (auto m = misspelling()) return *m;  // a misspelt key is the likelier mistake: name it first
  return error(key, "is missing", fix);
}

std::optional<Error> Section::misspelling() const {
  if (!keys_ || !t_) return std::nullopt;
  Section own = *this;
  if (const toml::node* type = t_->get("type"); type && type->is_string())
    if (const KeyTable* typed = find_key_table(table_name(path_) + "." + *type->value<std::string>());
        typed && typed->inherits && table_name(path_) == typed->inherits)
      own.keys_ = typed;
  for (const auto& [k, v] : *t_) {
    const std::string key(k.str());
    const KeyDecl* d = find_key(*own.keys_, key);
    if (!d) return own.unknown(key);
    const std::string sub = path_.empty() ? key : path_ + "." + key;
    const int line = static_cast<int>(v.source().begin.line);
    if (d->kind == KeyKind::Table && v.is_table()) {
      if (auto e = Section(v.as_table(), sub, file_, line).misspelling()) return e;
    } else if (d->kind == KeyKind::Tables && v.is_array()) {
      const toml::array& a = *v.as_array();
      for (std::size_t i = 0; i < a.size(); ++i)
        if (const toml::table* t = a.get(i)->as_table())
          if (auto e = Section(t, sub + "[" + std::to_string(i) + "]", file_, line).misspelling()) return e;
    }
  }
  return std::nullopt;
}

Error Section::unknown(const std::string& key) const {
  if (keys_ && find_key(*keys_, key))  // declared, but not read for what this table is
    return error(key, "does not apply here", "remove it (docs/cases.md says where it applies)");
  const std::string near = keys_ ? nearest_key(*keys_, key) : "";
  return error(key, "unknown key", near.empty() ? "remove it or check its spelling against docs/cases.md"
                                                : "did you mean '" + near + "'? (docs/cases.md lists the keys)");
}

void Section::finish() const {
  if (!t_) return;
  for (const auto& [k, v] : *t_) {
    const std::string key(k.str());
    if (!used_.count(key)) throw unknown(key);
  }
}

}  // namespace emdem

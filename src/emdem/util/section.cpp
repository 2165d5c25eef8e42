#include "emdem/util/section.hpp"

namespace emdem {

Section::Section(const toml::table* t, std::string path, std::string file, int line)
    : t_(t), path_(std::move(path)), file_(std::move(file)), line_(line) {}

std::string Section::where(const std::string& key) const {
  int line = line_;
  if (t_ && !key.empty()) {
    if (const toml::node* n = t_->get(key)) line = static_cast<int>(n->source().begin.line);
  }
  std::string full = path_.empty() ? key : (key.empty() ? path_ : path_ + "." + key);
  return file_ + ":" + std::to_string(line) + ": key '" + full + "'";
}

Error Section::error(const std::string& key, const std::string& what, const std::string& fix) const {
  return Error(where(key), what, fix);
}

bool Section::has(const std::string& key) const {
  if (t_ && t_->contains(key)) {
    used_.insert(key);
    return true;
  }
  return false;
}

const toml::node* Section::get(const std::string& key, bool required) const {
  const toml::node* n = t_ ? t_->get(key) : nullptr;
  if (!n) {
    if (required) throw error(key, "is missing", "add " + key + " = ... to [" + (path_.empty() ? "top level" : path_) + "] (see docs/cases.md)");
    return nullptr;
  }
  used_.insert(key);
  return n;
}

double Section::to_quantity(const toml::node& n, const Dim& dim, const std::string& key) const {
  if (auto v = n.value<double>()) {
    if (n.is_number()) return *v;
  }
  if (auto s = n.value<std::string>()) return parse_in(*s, dim, where(key));
  throw error(key, "must be a number or a quantity string", "write e.g. 0.002 or \"2 mm\" (unit of " + dim.str() + ")");
}

double Section::quantity(const std::string& key, const Dim& dim, std::optional<double> def) const {
  const toml::node* n = get(key, !def.has_value());
  if (!n) return *def;
  return to_quantity(*n, dim, key);
}

double Section::number(const std::string& key, std::optional<double> def) const {
  const toml::node* n = get(key, !def.has_value());
  if (!n) return *def;
  if (!n->is_number()) throw error(key, "must be a plain number", "write e.g. 0.5");
  return *n->value<double>();
}

long long Section::integer(const std::string& key, std::optional<long long> def) const {
  const toml::node* n = get(key, !def.has_value());
  if (!n) return *def;
  if (!n->is_integer()) throw error(key, "must be an integer", "write e.g. 1000");
  return *n->value<long long>();
}

bool Section::boolean(const std::string& key, std::optional<bool> def) const {
  const toml::node* n = get(key, !def.has_value());
  if (!n) return *def;
  if (!n->is_boolean()) throw error(key, "must be true or false", "write true or false");
  return *n->value<bool>();
}

std::string Section::str(const std::string& key, std::optional<std::string> def) const {
  const toml::node* n = get(key, !def.has_value());
  if (!n) return *def;
  if (!n->is_string()) throw error(key, "must be a string", "write it in double quotes");
  return *n->value<std::string>();
}

std::string Section::choice(const std::string& key, const std::vector<std::string>& allowed,
                            std::optional<std::string> def) const {
  const std::string v = str(key, def);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  throw error(key, "'" + v + "' is not allowed", "use one of " + list);
}

Vec3 Section::vec3(const std::string& key, const Dim& dim, std::optional<Vec3> def) const {
  const toml::node* n = get(key, !def.has_value());
  if (!n) return *def;
  const toml::array* a = n->as_array();
  if (!a || a->size() != 3) throw error(key, "must be an array of three values", "write e.g. [0, 0, \"-9.81 m/s^2\"]");
  Vec3 v;
  for (int k = 0; k < 3; ++k) v[k] = to_quantity(*a->get(k), dim, key);
  return v;
}

std::vector<double> Section::quantities(const std::string& key, const Dim& dim) const {
  const toml::node* n = get(key, true);
  const toml::array* a = n->as_array();
  if (!a) throw error(key, "must be an array", "write e.g. [\"1 mm\", \"2 mm\"]");
  std::vector<double> out;
  for (const auto& e : *a) out.push_back(to_quantity(e, dim, key));
  return out;
}

std::vector<std::string> Section::strings(const std::string& key) const {
  const toml::node* n = get(key, true);
  const toml::array* a = n->as_array();
  if (!a) throw error(key, "must be an array of strings", "write e.g. [\"glass\", \"steel\"]");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    if (!e.is_string()) throw error(key, "must be an array of strings", "write e.g. [\"glass\", \"steel\"]");
    out.push_back(*e.value<std::string>());
  }
  return out;
}

std::vector<Vec3> Section::vec3s(const std::string& key, const Dim& dim) const {
  const toml::node* n = get(key, true);
  const toml::array* a = n->as_array();
  if (!a) throw error(key, "must be an array of [x, y, z] triples", "write e.g. [[0, 0, 0.01], [0, 0, 0.02]]");
  std::vector<Vec3> out;
  for (const auto& e : *a) {
    const toml::array* t = e.as_array();
    if (!t || t->size() != 3) throw error(key, "every entry must be [x, y, z]", "write e.g. [[0, 0, 0.01]]");
    Vec3 v;
    for (int k = 0; k < 3; ++k) v[k] = to_quantity(*t->get(k), dim, key);
    out.push_back(v);
  }
  return out;
}

Section Section::sub(const std::string& key) const {
  const toml::node* n = get(key, true);
  const toml::table* t = n->as_table();
  if (!t) throw error(key, "must be a table", "write " + key + " = { ... } or a [" + key + "] section");
  return Section(t, path_.empty() ? key : path_ + "." + key, file_, static_cast<int>(n->source().begin.line));
}

std::vector<Section> Section::tables(const std::string& key) const {
  std::vector<Section> out;
  const toml::node* n = get(key, false);
  if (!n) return out;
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

void Section::finish() const {
  if (!t_) return;
  for (const auto& [k, v] : *t_) {
    const std::string key(k.str());
    if (!used_.count(key))
      throw error(key, "unknown key", "remove it or check its spelling against docs/cases.md");
  }
}

double Section::positive(const std::string& key, const Dim& dim, std::optional<double> def) const {
  const double v = quantity(key, dim, def);
  if (!(v > 0)) throw error(key, "must be positive", "give a value > 0");
  return v;
}

Vec3 Section::direction(const std::string& key, std::optional<Vec3> def) const {
  const Vec3 v = vec3(key, dims::none, def);
  if (!(norm(v) > 0)) throw error(key, "must not be the zero vector", "give a direction such as [0, 0, 1]");
  return normalized(v);
}

}  // namespace emdem

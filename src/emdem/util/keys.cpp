#include "emdem/util/keys.hpp"

#include <algorithm>

#include <map>
#include <memory>

#include <fmt/format.h>

#include "emdem/core/error.hpp"

namespace emdem {

namespace {

std::map<std::string, const KeyTable*>& registry() {
  static std::map<std::string, const KeyTable*> r;
  return r;
}

struct Bound {
  bool has = false, inclusive = false;
  double v = 0;
};
struct Range {
  Bound lo, hi;
};

// "> 0", ">= 0", "< 1", "<= 1", "[0, 0.5)", "(0, 1]"; anything else has no numeric bounds.
Range parse_range(const std::string& r) {
  Range out;
  if (r.empty()) return out;
  try {
    if (r[0] == '>' || r[0] == '<') {
      const bool eq = r.size() > 1 && r[1] == '=';
      Bound b{true, eq, std::stod(r.substr(eq ? 2 : 1))};
      (r[0] == '>' ? out.lo : out.hi) = b;
    } else if (r[0] == '[' || r[0] == '(') {
      const auto comma = r.find(',');
      out.lo = {true, r[0] == '[', std::stod(r.substr(1, comma - 1))};
      out.hi = {true, r.back() == ']', std::stod(r.substr(comma + 1, r.size() - comma - 2))};
    }
  } catch (const std::exception&) {
    return Range{};
  }
  return out;
}

std::string cell(const std::string& s) { return s.empty() ? "—" : s; }

}  // namespace

KeyTableRegistrar::KeyTableRegistrar(const KeyTable& t) { registry()[t.name] = &t; }

const KeyTable* find_key_table(const std::string& name) {
  const auto& r = registry();
  if (auto it = r.find(name); it != r.end()) return it->second;
  const auto dot = name.rfind('.');
  if (dot != std::string::npos) return find_key_table(name.substr(dot + 1));
  return nullptr;
}

const KeyDecl* find_key(const KeyTable& t, const std::string& key) {
  for (const KeyDecl& d : t.keys)
    if (key == d.key) return &d;
  if (t.inherits)
    if (const KeyTable* p = find_key_table(t.inherits)) return find_key(*p, key);
  return nullptr;
}

namespace {
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

void all_keys(const KeyTable& t, std::vector<const char*>& out) {
  for (const KeyDecl& d : t.keys) out.push_back(d.key);
  if (t.inherits)
    if (const KeyTable* p = find_key_table(t.inherits)) all_keys(*p, out);
}
}  // namespace

std::string nearest_key(const KeyTable& t, const std::string& key) {
  std::vector<const char*> keys;
  all_keys(t, keys);
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const char* k : keys) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

std::vector<const KeyTable*> key_tables() {
  std::vector<const KeyTable*> out;
  for (const auto& [name, t] : registry()) out.push_back(t);
  return out;
}

std::string range_violation(const KeyDecl& d, double v) {
  const Range r = parse_range(d.range);
  const bool lo_ok = !r.lo.has || (r.lo.inclusive ? v >= r.lo.v : v > r.lo.v);
  const bool hi_ok = !r.hi.has || (r.hi.inclusive ? v <= r.hi.v : v < r.hi.v);
  if (lo_ok && hi_ok) return {};
  if (r.lo.has && !r.hi.has && !r.lo.inclusive && r.lo.v == 0) return "must be positive";
  if (r.lo.has && r.hi.has) return std::string("must be in ") + d.range;
  return std::string("must be ") + d.range;
}

std::string dim_name(const Dim& d) {
  static const std::pair<Dim, const char*> names[] = {
      {dims::none, "—"}, {dims::length, "length"}, {dims::mass, "mass"}, {dims::time, "time"},
      {dims::velocity, "velocity"}, {dims::acceleration, "acceleration"}, {dims::angular_velocity, "angular velocity"},
      {dims::force, "force"}, {dims::torque, "torque"}, {dims::pressure, "pressure"}, {dims::density, "density"},
      {dims::resistivity, "resistivity"}, {dims::resistance, "resistance"}, {dims::current, "current"},
      {dims::voltage, "voltage"}, {dims::stiffness_per_area, "N/m^3"}, {dims::area, "area"},
      {dims::servo_gain, "m/(N s)"}};
  for (const auto& [dim, name] : names)
    if (dim == d) return name;
  return d.str();
}

std::string keys_markdown(const KeyTable& t) {
  std::string s = "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
  auto rows = [&](const KeyTable& tt, auto&& self) -> void {
    for (const KeyDecl& d : tt.keys) {
      std::string unit = "—";
      if (d.kind == KeyKind::Quantity || d.kind == KeyKind::Vec3 || d.kind == KeyKind::Quantities ||
          d.kind == KeyKind::Vec3s)
        unit = dim_name(d.dim);
      std::string def = d.def;
      if (!def.empty() && def[0] == '=') def = def.substr(1);
      else if (!def.empty()) def = "`" + def + "`";
      else def = d.kind == KeyKind::Table || d.kind == KeyKind::Tables ? "" : "required";
      std::string range = d.range;
      if (d.kind == KeyKind::Choice) {
        std::string words;
        std::size_t p = 0;
        while (p <= range.size()) {
          const auto q = range.find(" | ", p);
          const std::string w = range.substr(p, q == std::string::npos ? std::string::npos : q - p);
          words += (words.empty() ? "" : ", ") + ("\"" + w + "\"");
          if (q == std::string::npos) break;
          p = q + 3;
        }
        range = words;
      }
      s += fmt::format("| `{}` | {} | {} | {} | {} |\n", d.key, unit, cell(def), cell(range), d.doc);
    }
    if (tt.inherits)
      if (const KeyTable* p = find_key_table(tt.inherits)) self(*p, self);
  };
  rows(t, rows);
  return s;
}

std::string update_key_blocks(const std::string& text, std::vector<std::string>* missing) {
  std::string out = text;
  for (const KeyTable* t : key_tables()) {
    const std::string begin = fmt::format("<!-- keys:{} -->", t->name), end = fmt::format("<!-- /keys:{} -->", t->name);
    const auto a = out.find(begin);
    const auto b = out.find(end);
    if (a == std::string::npos || b == std::string::npos || b < a) {
      if (missing) missing->push_back(t->name);
      continue;
    }
    out = out.substr(0, a + begin.size()) + "\n" + keys_markdown(*t) + out.substr(b);
  }
  return out;
}

}  // namespace emdem

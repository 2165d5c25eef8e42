#include "emdem/core/units.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>

#include "emdem/core/error.hpp"

namespace emdem {

std::string Dim::str() const {
  static const char* names[4] = {"m", "kg", "s", "A"};
  std::string s;
  for (int i = 0; i < 4; ++i) {
    if (e[i] == 0) continue;
    if (!s.empty()) s += " ";
    s += names[i];
    if (e[i] != 1) {
      s += '^';
      s += std::to_string(e[i]);
    }
  }
  return s.empty() ? "dimensionless" : s;
}

namespace {

struct UnitDef {
  double factor;
  Dim dim;
};

const std::map<std::string, UnitDef>& unit_table() {
  using namespace dims;
  static const std::map<std::string, UnitDef> t = {
      {"m", {1, length}},        {"cm", {1e-2, length}},     {"mm", {1e-3, length}},
      {"um", {1e-6, length}},    {"nm", {1e-9, length}},     {"km", {1e3, length}},
      {"kg", {1, mass}},         {"g", {1e-3, mass}},        {"mg", {1e-6, mass}},
      {"s", {1, time}},          {"ms", {1e-3, time}},       {"us", {1e-6, time}},
      {"min", {60, time}},       {"h", {3600, time}},        {"N", {1, force}},
      {"mN", {1e-3, force}},     {"kN", {1e3, force}},       {"MN", {1e6, force}},
      {"Pa", {1, pressure}},     {"kPa", {1e3, pressure}},   {"MPa", {1e6, pressure}},
      {"GPa", {1e9, pressure}},  {"J", {1, {{2, 1, -2, 0}}}}, {"W", {1, {{2, 1, -3, 0}}}},
      {"A", {1, current}},       {"mA", {1e-3, current}},    {"uA", {1e-6, current}},
      {"V", {1, voltage}},       {"mV", {1e-3, voltage}},    {"ohm", {1, resistance}},
      {"Ohm", {1, resistance}},  {"kohm", {1e3, resistance}}, {"kOhm", {1e3, resistance}},
      {"Mohm", {1e6, resistance}}, {"MOhm", {1e6, resistance}}, {"rad", {1, none}},
      {"deg", {std::numbers::pi / 180.0, none}}, {"Hz", {1, angular_velocity}},
      {"rpm", {2 * std::numbers::pi / 60.0, angular_velocity}},
  };
  return t;
}

}  // namespace

Quantity parse_quantity(const std::string& text, const std::string& where) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v))
    throw Error(where, "'" + text + "' is not a number with an optional unit",
                "write e.g. \"1.5 mm\" or 0.0015");
  Quantity q{v, dims::none};
  std::string rest(end);
  int sign = 1;
  std::size_t i = 0;
  while (i < rest.size()) {
    const char c = rest[i];
    if (std::isspace(static_cast<unsigned char>(c)) || c == '*') { ++i; continue; }
    if (c == '1' && i + 1 < rest.size() && rest[i + 1] == '/') { ++i; continue; }  // "1/s"
    if (c == '/') {
      if (sign < 0) throw Error(where, "unit '" + rest + "' has more than one '/'", "write e.g. kg/m^3 or m s^-2");
      sign = -1; ++i; continue;
    }
    std::size_t j = i;
    while (j < rest.size() && (std::isalpha(static_cast<unsigned char>(rest[j])))) ++j;
    const std::string name = rest.substr(i, j - i);
    if (name.empty()) throw Error(where, "cannot read unit '" + rest + "'", "write e.g. \"2500 kg/m^3\"");
    int expo = 1;
    if (j < rest.size() && rest[j] == '^') {
      char* e2 = nullptr;
      const long p = std::strtol(rest.c_str() + j + 1, &e2, 10);
      if (e2 == rest.c_str() + j + 1) throw Error(where, "bad exponent in unit '" + rest + "'", "write e.g. m^3");
      expo = static_cast<int>(p);
      j = static_cast<std::size_t>(e2 - rest.c_str());
    }
    const auto& t = unit_table();
    auto it = t.find(name);
    if (it == t.end())
      throw Error(where, "unknown unit '" + name + "' in '" + text + "'",
                  "use SI names such as m, mm, um, s, ms, kg, g, N, Pa, MPa, GPa, deg, rad, ohm, A, V");
    q.value *= std::pow(it->second.factor, sign * expo);
    for (int k = 0; k < 4; ++k) q.dim.e[k] += sign * expo * it->second.dim.e[k];
    i = j;
  }
  return q;
}

double parse_in(const std::string& text, const Dim& expected, const std::string& where) {
  Quantity q = parse_quantity(text, where);
  // A bare number is SI: its dimension is whatever is expected.
  bool bare = true;
  for (char c : text) {
    if (std::isalpha(static_cast<unsigned char>(c)) && c != 'e' && c != 'E') { bare = false; break; }
  }
  if (bare) return q.value;
  if (!(q.dim == expected))
    throw Error(where, "'" + text + "' has unit dimension " + q.dim.str() + " but " + expected.str() + " is expected",
                "give the value in a unit of " + expected.str());
  return q.value;
}

}  // namespace emdem

// Physical quantities in case files: "1.5 mm", "2500 kg/m^3", "1 deg/s", "5.56e6 ohm m".
// Everything inside emdem is SI; this module converts and checks the dimension.
#pragma once
#include <array>
#include <string>

namespace emdem {

// Exponents of length, mass, time, current.
struct Dim {
  std::array<int, 4> e{0, 0, 0, 0};
  bool operator==(const Dim& o) const { return e == o.e; }
  std::string str() const;  // e.g. "m kg^-1 s^-2"
};

namespace dims {
inline constexpr Dim none{{0, 0, 0, 0}};
inline constexpr Dim length{{1, 0, 0, 0}};
inline constexpr Dim mass{{0, 1, 0, 0}};
inline constexpr Dim time{{0, 0, 1, 0}};
inline constexpr Dim velocity{{1, 0, -1, 0}};
inline constexpr Dim acceleration{{1, 0, -2, 0}};
inline constexpr Dim angular_velocity{{0, 0, -1, 0}};
inline constexpr Dim strain_rate{{0, 0, -1, 0}};  // 1/s
inline constexpr Dim force{{1, 1, -2, 0}};
inline constexpr Dim torque{{2, 1, -2, 0}};
inline constexpr Dim pressure{{-1, 1, -2, 0}};
inline constexpr Dim density{{-3, 1, 0, 0}};
inline constexpr Dim resistivity{{3, 1, -3, -2}};
inline constexpr Dim resistance{{2, 1, -3, -2}};
inline constexpr Dim current{{0, 0, 0, 1}};
inline constexpr Dim voltage{{2, 1, -3, -1}};
inline constexpr Dim stiffness_per_area{{-2, 1, -2, 0}};  // N/m^3
inline constexpr Dim area{{2, 0, 0, 0}};
inline constexpr Dim servo_gain{{-1, -1, 1, 0}};  // m/(N s): wall speed per newton of load error
}  // namespace dims

struct Quantity {
  double value;  // SI
  Dim dim;
};

// Parses "<number> [unit expression]". Unit expressions: tokens separated by spaces or '*',
// an optional single '/' after which every token is in the denominator, '^n' exponents.
// Throws Error(where, ...) when the text is not a number or a unit is unknown.
Quantity parse_quantity(const std::string& text, const std::string& where);

// Parses and checks the dimension; a bare number is taken as SI.
double parse_in(const std::string& text, const Dim& expected, const std::string& where);

}  // namespace emdem

// Test helpers: build a world from an inline case file and step it.
#pragma once
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include "emdem/io/case.hpp"
#include "emdem/util/files.hpp"
#include "emdem/engine/stepper.hpp"
#include "emdem/scenario/runner.hpp"

namespace emdem::test {

inline Case make_case(const std::string& toml, const std::string& name = "test.toml") {
  const auto dir = std::filesystem::temp_directory_path() / "emdem_tests";
  std::filesystem::create_directories(dir);
  return parse_case(toml, (dir / name).string());
}

// A file in a folder of this test process's own: ctest runs tests side by side, and two of
// them writing the same name (with different contents) raced.
inline std::string temp_file(const std::string& name, const std::string& content) {
  const auto dir = std::filesystem::temp_directory_path() / ("emdem_tests_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::ofstream(p) << content;
  return p.string();
}

// A file's bytes ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
  std::string s;
  read_file(path, s);
  return s;
}

// series.csv as rows of values by column name.
inline std::vector<std::map<std::string, double>> read_series(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> head;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) head.push_back(h);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::map<std::string, double> r;
    std::string v;
    for (const auto& h : head) {
      std::getline(ss, v, ',');
      r[h] = std::strtod(v.c_str(), nullptr);
    }
    rows.push_back(r);
  }
  return rows;
}

// The values of the DataArray `name` of a VTK XML file, written as text or appended raw
// binary (a UInt64 byte count before each array), read independently of emdem's writer.
inline std::vector<double> vtk_array(const std::string& path, const std::string& name) {
  const std::string s = slurp(path);
  std::vector<double> v;
  const auto at = s.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return v;
  const auto open = s.rfind('<', at), close = s.find('>', at);
  const std::string tag = s.substr(open, close - open);
  auto attr = [&](const std::string& key) {
    const auto k = tag.find(key + "=\"");
    return k == std::string::npos ? std::string() : tag.substr(k + key.size() + 2, tag.find('"', k + key.size() + 2) - k - key.size() - 2);
  };
  if (attr("format") == "ascii") {
    std::stringstream in(s.substr(close + 1, s.find("</DataArray>", close) - close - 1));
    for (double x; in >> x;) v.push_back(x);
    return v;
  }
  const auto data = s.find('_', s.find("<AppendedData")) + 1 + std::stoull(attr("offset"));
  std::string raw;
  auto u64 = [&](std::size_t at) {
    std::uint64_t x;
    std::memcpy(&x, s.data() + at, 8);
    return x;
  };
  if (s.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos) {
    const std::uint64_t blocks = u64(data), block = u64(data + 8), last = u64(data + 16);
    std::size_t at = data + 24 + 8 * blocks;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const std::uint64_t c = u64(data + 24 + 8 * b);
      uLongf n = static_cast<uLongf>(b + 1 == blocks ? last : block);
      std::string out(n, '\0');
      uncompress(reinterpret_cast<Bytef*>(out.data()), &n, reinterpret_cast<const Bytef*>(s.data() + at), static_cast<uLong>(c));
      raw += out.substr(0, n);
      at += c;
    }
  } else {
    raw = s.substr(data + 8, u64(data));
  }
  const std::string type = attr("type");
  const std::size_t size = type == "Float64" || type == "Int64" ? 8 : type == "UInt8" ? 1 : 4;
  for (std::size_t k = 0; k < raw.size() / size; ++k) {
    const char* q = raw.data() + k * size;
    if (type == "Float32") { float x; std::memcpy(&x, q, 4); v.push_back(x); }
    else if (type == "Float64") { double x; std::memcpy(&x, q, 8); v.push_back(x); }
    else if (type == "Int64") { std::int64_t x; std::memcpy(&x, q, 8); v.push_back(static_cast<double>(x)); }
    else if (type == "Int32") { std::int32_t x; std::memcpy(&x, q, 4); v.push_back(x); }
    else { v.push_back(static_cast<unsigned char>(*q)); }
  }
  return v;
}

#ifdef EMDEM_BIN
struct CliResult {
  int code;
  std::string out;  // stdout and stderr together
};

// `emdem ARGS` as a user types it: the exit code and everything it printed.
inline CliResult run(const std::string& args) {
  const std::string cmd = std::string(EMDEM_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
#endif

// Glass (thesis-independent test material) and its self-interaction, as case-file text.
inline const std::string kGlass = R"([[materials]]
name = "glass"
youngs_modulus = "63 GPa"
poisson_ratio = 0.23
density = "2500 kg/m^3"

[[interactions]]
materials = ["glass", "glass"]
restitution = 0.5
friction = 0.3

)";

// Options for a test run: one thread, no progress lines, output in a fresh folder
// TMP/emdem_tests/NAME (emptied first).
inline RunOptions quiet_run(const std::string& name) {
  RunOptions opt;
  opt.out_dir = (std::filesystem::temp_directory_path() / "emdem_tests" / name).string();
  opt.progress = false;
  opt.threads = 1;
  std::filesystem::remove_all(opt.out_dir);
  return opt;
}

// s with the first `from` replaced by `to` (a test fails where s lacks it).
inline std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

// A number written so that it reads back exactly.
inline std::string fmt_num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
// A TOML vector [x, y, z] of such numbers.
inline std::string fmt_vec(double x, double y, double z) {
  char b[96];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", x, y, z);
  return b;
}

// Header of a case with one material and one interaction; append particles and walls.
inline std::string base_case(double restitution, double friction, double rolling = 0.0, const std::string& extra_sim = "",
                             double E = 7e10, double nu = 0.3) {
  return "[simulation]\nsteps = 1\ndt_fraction = 0.02\ngravity = [0, 0, 0]\n" + extra_sim +
         "\n[domain]\nmin = [-0.1, -0.1, -0.1]\nmax = [0.1, 0.1, 0.1]\n"
         "[[materials]]\nname = \"m\"\nyoungs_modulus = " + std::to_string(E) + "\npoisson_ratio = " + std::to_string(nu) +
         "\ndensity = 2500\n"
         "[[interactions]]\nmaterials = [\"m\", \"m\"]\nrestitution = " + std::to_string(restitution) +
         "\nfriction = " + std::to_string(friction) + "\nrolling_friction = " + std::to_string(rolling) + "\n";
}

// ASCII STL of the axis-aligned box [lo, hi], two triangles per face, outward normals.
inline std::string box_stl(double lo, double hi) {
  const double c[8][3] = {{lo, lo, lo}, {hi, lo, lo}, {hi, hi, lo}, {lo, hi, lo},
                          {lo, lo, hi}, {hi, lo, hi}, {hi, hi, hi}, {lo, hi, hi}};
  const int f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                        {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  std::string s = "solid box\n";
  for (const auto& t : f) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k : t) s += "   vertex " + fmt_num(c[k][0]) + " " + fmt_num(c[k][1]) + " " + fmt_num(c[k][2]) + "\n";
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid box\n";
}

}  // namespace emdem::test

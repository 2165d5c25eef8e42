#include "emdem/pack/psd.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "emdem/core/error.hpp"
#include "emdem/util/files.hpp"
#include "emdem/util/csv.hpp"

namespace emdem {

Psd read_psd_csv(const std::string& path) {
  std::ifstream f = open_input(path, "cannot open size distribution file", "check the path");
  std::string line;
  std::getline(f, line);
  const char sep = line.find('\t') != std::string::npos ? '\t' : ',';
  double unit = 0;
  if (line.find("size_um") != std::string::npos) unit = 1e-6;
  if (line.find("size_mm") != std::string::npos) unit = 1e-3;
  if (unit == 0)
    throw Error(path + ":1", "the header must name the size column size_um or size_mm",
                "write e.g. size_um,passing_percent");
  Psd p;
  int ln = 1;
  while (std::getline(f, line)) {
    ++ln;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + ":" + std::to_string(ln);
    const auto c = split_fields(line, sep);
    if (c.size() < 2) throw Error(where, "expected two numbers", "write size,percent");
    const double s = parse_number(c[0], where), q = parse_number(c[1], where);
    if (!(s > 0)) throw Error(where, "size must be positive", "fix the size");
    if (q < 0 || q > 100) throw Error(where, "percent passing must be in [0, 100]", "fix the percentage");
    if (!p.size.empty() && (s * unit <= p.size.back() || q < p.passing.back()))
      throw Error(where, "sizes must increase and percent passing must not decrease", "sort the rows by size");
    p.size.push_back(s * unit);
    p.passing.push_back(q);
  }
  if (p.size.size() < 2) throw Error(path, "needs at least two rows", "give the cumulative distribution");
  return p;
}

namespace {

// The size at which the cumulative curve reaches q % passing (the smallest, where it is flat).
double size_at(const Psd& p, double q) {
  double s0 = 0.5 * p.size[0], q0 = 0;
  for (std::size_t k = 0; k < p.size.size(); ++k) {
    if (q <= p.passing[k]) return p.passing[k] > q0 ? s0 + (q - q0) / (p.passing[k] - q0) * (p.size[k] - s0) : s0;
    s0 = p.size[k];
    q0 = p.passing[k];
  }
  return p.size.back();
}

}  // namespace

Psd psd_band(const Psd& psd, double lo, double hi) {
  if (!(lo >= 0 && lo < hi && hi <= 100))
    throw Error("", fmt::format("the band [{:g}, {:g}] is not a range of % passing", lo, hi),
                "give two percentages, the lower first, e.g. [30, 70]");
  const double dlo = size_at(psd, lo), dhi = size_at(psd, hi);
  if (!(dhi > dlo)) throw Error("", "the distribution has no sizes between its D_lo and D_hi", "widen the band");
  Psd b;
  b.size.push_back(dlo);
  b.passing.push_back(0);
  for (std::size_t k = 0; k < psd.size.size(); ++k)
    if (psd.size[k] > dlo && psd.size[k] < dhi) {
      b.size.push_back(psd.size[k]);
      b.passing.push_back(std::clamp((psd.passing[k] - lo) / (hi - lo) * 100.0, 0.0, 100.0));
    }
  b.size.push_back(dhi);
  b.passing.push_back(100);
  return b;
}

Psd read_psd_band(const std::string& path, double lo, double hi, const std::string& where) {
  Psd psd = read_psd_csv(path);
  if (lo <= 0 && hi >= 100) return psd;
  try {
    return psd_band(psd, lo, hi);
  } catch (const Error& e) {
    throw Error(where, e.what());
  }
}

std::vector<double> sample_diameters(const Psd& psd, double volume, Rng& rng) {
  std::vector<double> d;
  const double pi6 = 3.14159265358979323846 / 6.0;
  for (std::size_t k = 0; k < psd.size.size(); ++k) {
    const double lo = k == 0 ? 0.5 * psd.size[0] : psd.size[k - 1], hi = psd.size[k];
    const double share = (psd.passing[k] - (k == 0 ? 0.0 : psd.passing[k - 1])) / 100.0 * volume;
    double filled = 0;
    // add spheres while that brings the bin closer to its share
    for (;;) {
      const double x = rng.uniform(lo, hi);
      const double v = pi6 * x * x * x;
      if (filled + 0.5 * v > share) break;
      d.push_back(x);
      filled += v;
    }
  }
  std::sort(d.begin(), d.end(), std::greater<>());
  return d;
}

double expected_count(const Psd& psd, double volume) {
  const double pi6 = 3.14159265358979323846 / 6.0;
  double n = 0;
  for (std::size_t k = 0; k < psd.size.size(); ++k) {
    const double lo = k == 0 ? 0.5 * psd.size[0] : psd.size[k - 1], hi = psd.size[k];
    const double share = (psd.passing[k] - (k == 0 ? 0.0 : psd.passing[k - 1])) / 100.0 * volume;
    const double mean_x3 = (hi * hi * hi * hi - lo * lo * lo * lo) / (4 * (hi - lo));  // x uniform in the bin
    n += share / (pi6 * mean_x3);
  }
  return n;
}

std::vector<double> passing_of(const std::vector<double>& d, const std::vector<double>& at) {
  double total = 0;
  for (double x : d) total += x * x * x;
  std::vector<double> out;
  for (double s : at) {
    double v = 0;
    for (double x : d)
      if (x <= s) v += x * x * x;
    out.push_back(total > 0 ? 100.0 * v / total : 0.0);
  }
  return out;
}

double r_squared(const std::vector<double>& x, const std::vector<double>& y) {
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    ss_res += (x[i] - y[i]) * (x[i] - y[i]);
    ss_tot += (mean - y[i]) * (mean - y[i]);
  }
  return 1.0 - ss_res / ss_tot;
}

double rmse(const std::vector<double>& x, const std::vector<double>& y) {
  double s = 0;
  for (std::size_t i = 0; i < y.size(); ++i) s += (x[i] - y[i]) * (x[i] - y[i]);
  return std::sqrt(s / static_cast<double>(y.size()));
}

}  // namespace emdem

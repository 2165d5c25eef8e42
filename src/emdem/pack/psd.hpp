// Fragment size distributions: the binned target (size, cumulative % passing by volume) read
// from CSV, and the goodness of fit of a produced distribution, R^2 (eq. 3.6) and RMSE (3.7).
#pragma once
#include <string>
#include <vector>

#include "emdem/core/rng.hpp"

namespace emdem {

struct Psd {
  std::vector<double> size;     // m, ascending
  std::vector<double> passing;  // cumulative % passing by volume, non-decreasing, last 100
};

// Two columns with the size unit in the header (size_um or size_mm), comma or tab separated.
Psd read_psd_csv(const std::string& path);
// The part of a distribution between its D_lo and D_hi (0 <= lo < hi <= 100, % passing), renormalised
// to 0-100 % over that range: the thesis takes the D30-D70 of a measured curve (ch. 3.6.4). D_p
// interpolates size linearly in % passing between rows, the first row's bin starting at half its
// size with 0 % as in sample_diameters. Throws when the range is empty or out of order.
Psd psd_band(const Psd& psd, double lo, double hi);
// read_psd_csv, then its psd_band(lo, hi) unless the band is the whole range; a bad band is
// reported at `where` (the key or option that gave it).
Psd read_psd_band(const std::string& path, double lo, double hi, const std::string& where);
// Voro-Pack step 1: diameters drawn to a total solid volume, each bin (size_{k-1}, size_k]
// filled with spheres of diameters uniform in the bin until it holds its volume share
// (P_k - P_{k-1}) / 100 of the total (the first bin starts at half the first size). Largest first.
std::vector<double> sample_diameters(const Psd& psd, double volume, Rng& rng);
// The number of spheres sample_diameters is expected to draw for `volume` (bin by bin, share /
// mean sphere volume of the bin), computed without drawing them.
double expected_count(const Psd& psd, double volume);
// Cumulative % passing by volume of the spheres (diameters in m) at each size of `at`.
std::vector<double> passing_of(const std::vector<double>& diameters, const std::vector<double>& at);
// R^2 = 1 - sum (X - Y)^2 / sum (mean(Y) - Y)^2 and RMSE = sqrt(mean (X - Y)^2), X predicted.
double r_squared(const std::vector<double>& predicted, const std::vector<double>& actual);
double rmse(const std::vector<double>& predicted, const std::vector<double>& actual);

}  // namespace emdem

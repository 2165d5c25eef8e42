// `emdem sweep FILE`: a family of cases made from one base case by setting some of its keys,
// run side by side (one thread each, as many at once as there are cores), resumed where they
// stopped after a kill, and summarised in one CSV row per member and one plot per family.
#pragma once
#include <string>
#include <vector>

namespace emdem {

struct SweepOptions {
  std::string file;          // the sweep file (TOML, docs/cases.md "Sweep files")
  std::string out;           // overrides [sweep] out when not empty
  int jobs = 0;              // runs at once; 0: [sweep] jobs, else the cores
  bool summary_only = false; // write the summary and plots of what has finished, run nothing
  std::vector<std::string> only;  // when not empty: run only the runs of these members
  bool progress = true;
};

// Sets `key` ("clusters[0].bond.tensile_strength") of the TOML text `text` to the TOML value
// written in `value` ("\"1e7 Pa\"", "4", "[0, 0, 1]") and returns the new text; used by the
// sweep and its tests.
std::string set_case_key(const std::string& text, const std::string& key, const std::string& value);

// Runs (or resumes) the sweep; returns the exit code (non-zero when a member failed).
int sweep_command(const SweepOptions& opt);

}  // namespace emdem

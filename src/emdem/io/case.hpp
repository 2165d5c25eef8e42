// A case file (TOML) turned into a World plus run and output settings. docs/cases.md lists
// every key; unknown keys, wrong units and impossible physics are errors naming the place.
#pragma once
#include <cstdint>
#include <string>

#include "emdem/electric/network.hpp"
#include "emdem/rigs/rig.hpp"
#include "emdem/rigs/stages.hpp"
#include "emdem/engine/world.hpp"
#include "emdem/util/vtk_xml.hpp"

namespace emdem {

struct OutputSettings {
  std::string directory;             // default out/NAME
  std::int64_t series_every = 0;     // steps between series rows
  std::int64_t vtk_every = 0;        // 0 = no snapshots
  std::int64_t checkpoint_every = 0; // 0 = only at the end
  bool final_csv = false;            // particles_final.csv at the end (x,y,z,radius,material)
  vtk::Format vtk_format = vtk::Format::Binary;
  std::vector<std::string> series_columns;  // the columns of the case's series.csv, in order
  // Snapshots at chosen values of a series column as well: one at the first row whose
  // `column` reaches each of `values` (ascending), from the stage named `stage` on (any stage
  // when empty).
  struct SnapshotsAt {
    std::string column, stage;
    std::vector<double> values;
  } snapshots_at;
};

// A probe: columns of series.csv that follow one particle (position, velocity, resultant
// force) or the averages over a region (particles, solid fraction, coordination number,
// Love-Weber stress; engine/packing.hpp).
struct SeriesProbe {
  std::string name;
  enum class Kind { Particle, Region } kind = Kind::Particle;
  std::int64_t id = -1;  // Particle
  Region region;         // Region
};

struct Case {
  std::string path;   // file the case came from
  std::string text;   // its full text (stored in checkpoints)
  std::string name;
  World world;
  std::int64_t steps = 0;  // total steps of the run (from step 0)
  std::uint64_t seed = 1;
  OutputSettings output;
  ElectricSettings electric;
  Stages stages;              // [[stages]], empty when the walls keep their motions
  std::shared_ptr<Rig> rig;   // [rig], null when none
  std::vector<SeriesProbe> probes;  // [[probes]]
};

// Reads and validates a case file and builds its world (a restart rebuilds it from the text
// stored in the checkpoint, then overwrites the state).
Case load_case(const std::string& path);

// `text` (docs/cases.md) with its generated key tables made fresh from the declarations of
// every case-file table; an error names a declared table that has no block in it.
std::string refresh_case_keys(const std::string& text);
// Every declared table of a case file as Markdown (`emdem keys`).
std::string case_keys_markdown();
Case parse_case(const std::string& text, const std::string& path);

}  // namespace emdem

// A cluster written for emdem and for the DEM codes the thesis names (ch. 3.6.2): EDEM (CSV),
// PFC3D (ball commands, grouped), YADE (Python sphere list) and LAMMPS (data file and
// molecule file). Every file is written atomically; lengths in metres.
#pragma once
#include <string>
#include <vector>

#include "emdem/pack/cluster.hpp"

namespace emdem {

// The formats --format accepts, and the file each writes next to `out` (CLUSTER.csv ->
// CLUSTER_edem.csv, CLUSTER_pfc3d.p3dat, CLUSTER_yade.py, CLUSTER.data, CLUSTER.mol).
const std::vector<std::string>& cluster_formats();
std::string cluster_file_for(const std::string& out, const std::string& format);
// `out` without its extension: the prefix of every file a pack writes.
std::string cluster_stem(const std::string& out);
// density: kg/m^3, for the masses the LAMMPS files carry.
void write_cluster(const std::string& path, const std::string& format, const std::vector<Fragment>& f,
                   double density = 2650.0, const std::string& comment = "");

}  // namespace emdem

// Cluster templates: the fragments of one grain, relative to its centre.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "emdem/core/rng.hpp"
#include "emdem/engine/bonds.hpp"
#include "emdem/core/vec3.hpp"
#include "emdem/geometry/stl.hpp"

namespace emdem {

struct Fragment {
  Vec3 x;    // relative to the cluster centre
  double r;
};

// Mono-sized fragments of diameter `frag` on a simple cubic lattice (spacing frag, one site
// at the centre), keeping those wholly inside the ellipsoid of full axis lengths `axes`
// (a sphere when all three are equal).
std::vector<Fragment> fill_ellipsoid(const Vec3& axes, double frag);
// Same lattice, keeping the fragments wholly inside a closed triangle mesh (inside by the
// winding number, clear of the surface by the fragment radius), centred on the mesh's
// bounding-box centre. Throws Error naming the file if the mesh is not closed.
std::vector<Fragment> fill_mesh(const Mesh& mesh, double frag, const std::string& name);
// Winding number of a closed mesh about p: 1 inside, 0 outside (robust near the surface).
double winding_number(const Mesh& mesh, const Vec3& p);
// Fragments from a CSV file x,y,z,radius (relative to the cluster centre), lengths scaled.
std::vector<Fragment> read_cluster_csv(const std::string& path, double length_scale);
// Pairs of fragments of one cluster by their index in it (i < j), e.g. Voro-Pack cells that
// share a face.
using FragmentPairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
// Bond pairs from a CSV file i,j (0-based rows of the cluster file; emdem pack's OUT_bonds.csv),
// each checked against the fragment count.
FragmentPairs read_fragment_pairs_csv(const std::string& path, std::size_t count);
// Radius of the sphere about the centre that holds every fragment.
double bounding_radius(const std::vector<Fragment>& t);
// Uniformly random rotation (a unit quaternion, Shoemake) applied to v.
struct Rotation {
  double m[3][3];
  Vec3 operator()(const Vec3& v) const;
  static Rotation random(Rng& rng);
};

// Bonds between fragments of the same cluster whose spheres, scaled by the contact factor,
// overlap. `first` is the slot of the cluster's first fragment, `count` its fragments. With
// `pairs` (fragment indices within the cluster, e.g. Voro-Pack cells sharing a face) exactly
// those are bonded instead, touching or not.
void form_cluster_bonds(const Particles& p, std::size_t first, std::size_t count, std::uint16_t param_index,
                        const BondParams& bp, Bonds& bonds, const FragmentPairs* pairs = nullptr);

}  // namespace emdem

// Walls: analytic planes versus an STL box, mesh edge/vertex handling, cylinders, annuli, servo.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "emdem/core/error.hpp"
#include "emdem/geometry/stl.hpp"
#include "helpers_sim.hpp"

using namespace emdem;
using namespace emdem::test;

namespace {

const char* kHead = R"(
[simulation]
steps = 1
dt_fraction = 0.1
gravity = [0, 0, -9.81]
skin = 2e-4
[domain]
min = [-0.02, -0.02, -0.02]
max = [0.03, 0.03, 0.03]
[[materials]]
name = "m"
youngs_modulus = 1e7
poisson_ratio = 0.3
density = 2500
[[interactions]]
materials = ["m", "m"]
restitution = 0.7
friction = 0.4
)";

std::string particle(double x, double y, double z, double vx, double vy, double vz, double r = 1e-3) {
  return "[[particles]]\nsource = \"list\"\nmaterial = \"m\"\nradius = " + fmt_num(r) + "\npositions = [[" + fmt_num(x) +
         ", " + fmt_num(y) + ", " + fmt_num(z) + "]]\nvelocities = [[" + fmt_num(vx) + ", " + fmt_num(vy) + ", " +
         fmt_num(vz) + "]]\n";
}

std::string plane(const std::string& name, Vec3 p, Vec3 n) {
  return "[[walls]]\nname = \"" + name + "\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [" + fmt_num(p.x) + ", " +
         fmt_num(p.y) + ", " + fmt_num(p.z) + "]\nnormal = [" + fmt_num(n.x) + ", " + fmt_num(n.y) + ", " +
         fmt_num(n.z) + "]\n";
}

}  // namespace

TEST(Mesh, ReadsAsciiStlAndChecksClosure) {
  const std::string path = temp_file("box.stl", box_stl(0, 10));
  const Mesh m = read_stl(path);
  EXPECT_EQ(m.tris.size(), 12u);
  EXPECT_TRUE(m.closed());
  Mesh open = m;
  open.tris.pop_back();
  EXPECT_FALSE(open.closed());
  EXPECT_THROW(read_stl(temp_file("bad.stl", "this is not an stl")), Error);
  EXPECT_THROW(read_stl("/nonexistent/file.stl"), Error);
}

TEST(Mesh, ClosestPointFeatures) {
  const Triangle t{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  Feature f;
  Vec3 c = closest_point_on_triangle({0.2, 0.2, 1}, t, f);
  EXPECT_EQ(f, Feature::Face);
  EXPECT_NEAR(norm(c - Vec3{0.2, 0.2, 0}), 0, 1e-15);
  c = closest_point_on_triangle({0.5, -1, 0.3}, t, f);
  EXPECT_EQ(f, Feature::Edge);
  EXPECT_NEAR(norm(c - Vec3{0.5, 0, 0}), 0, 1e-15);
  c = closest_point_on_triangle({-1, -1, 0}, t, f);
  EXPECT_EQ(f, Feature::Vertex);
  EXPECT_NEAR(norm(c), 0, 1e-15);
}

// The same bouncing sphere inside analytic planes and inside an STL box of the same walls
// follows the same trajectory. The STL vertices (mm x 0.001) differ from the plane positions
// at round-off, which dozens of impacts amplify; 1e-7 of the box (1 nm) bounds that.
TEST(Mesh, StlBoxMatchesAnalyticPlanes) {
  const double L = 0.01;
  const std::string ball = particle(0.003, 0.004, 0.006, 0.21, -0.13, 0.05);
  std::string planes = std::string(kHead) + ball + plane("x0", {0, 0, 0}, {1, 0, 0}) + plane("x1", {L, 0, 0}, {-1, 0, 0}) +
                       plane("y0", {0, 0, 0}, {0, 1, 0}) + plane("y1", {0, L, 0}, {0, -1, 0}) +
                       plane("z0", {0, 0, 0}, {0, 0, 1}) + plane("z1", {0, 0, L}, {0, 0, -1});
  const std::string stl = temp_file("box_mm.stl", box_stl(0, 10));
  std::string mesh = std::string(kHead) + ball + "[[walls]]\nname = \"box\"\ntype = \"mesh\"\nmaterial = \"m\"\nfile = \"" +
                     stl + "\"\nscale = 0.001\n";
  Sim a(planes), b(mesh);
  int contacts = 0;
  for (int k = 0; k < 40000; ++k) {
    a.step();
    b.step();
    ASSERT_EQ(a.s->wall_contacts(), b.s->wall_contacts()) << "step " << k;
    contacts += a.s->wall_contacts() > 0;
  }
  EXPECT_GT(contacts, 100);  // it did hit walls
  EXPECT_LT(norm(a.p().x[0] - b.p().x[0]), 1e-7 * L);
  EXPECT_LT(norm(a.p().v[0] - b.p().v[0]), 1e-7 * 0.3);
}

// A sphere resting on the shared diagonal of two coplanar triangles, and one resting on a
// convex box edge, each gets exactly one contact carrying its weight.
TEST(Mesh, SharedEdgesAndVerticesAreCountedOnce) {
  const std::string stl = temp_file("box_mm2.stl", box_stl(0, 10));
  for (Vec3 at : {Vec3{0.005, 0.005, 0.011}, Vec3{0.0, 0.005, 0.011}, Vec3{0.0, 0.0, 0.011}}) {
    // on the top face: over the diagonal, over the edge x = 0, over the corner (0, 0)
    Sim s(std::string(kHead) + particle(at.x, at.y, at.z, 0, 0, 0) +
          "[[walls]]\nname = \"box\"\ntype = \"mesh\"\nmaterial = \"m\"\nfile = \"" + stl + "\"\nscale = 0.001\n");
    s.step(20000);  // settle
    ASSERT_EQ(s.p().size(), 1u);
    EXPECT_EQ(s.s->wall_contacts(), 1u) << at.x << " " << at.y << " z " << s.p().x[0].z << " n " << s.s->wc.size();
    const double weight = s.p().m[0] * 9.81;
    EXPECT_NEAR(-s.w().walls[0].force.z / weight, 1.0, 1e-3);
  }
}

// A sphere rolling inside a cylinder stays in it; one outside bounces off it.
TEST(Cylinder, InsideAndOutsideContact) {
  const std::string cyl_in = "[[walls]]\nname = \"tube\"\ntype = \"cylinder\"\nmaterial = \"m\"\npoint = [0, 0, -0.02]\n"
                             "axis = [0, 0, 1]\nradius = 0.005\nside = \"inside\"\n";
  Sim a(std::string(kHead) + particle(0, 0, 0, 0.3, 0.1, 0) + cyl_in + plane("floor", {0, 0, -0.001}, {0, 0, 1}));
  ASSERT_EQ(a.p().size(), 1u);
  double rmax = 0;
  for (int k = 0; k < 20000; ++k) {
    a.step();
    const Vec3 x = a.p().x[0];
    rmax = std::max(rmax, std::hypot(x.x, x.y));
  }
  EXPECT_LT(rmax, 0.005);            // never through the wall
  EXPECT_GT(rmax, 0.005 - 1e-3 - 1e-4);  // but it reached it
  const std::string cyl_out = "[[walls]]\nname = \"post\"\ntype = \"cylinder\"\nmaterial = \"m\"\npoint = [0, 0, -0.02]\n"
                              "axis = [0, 0, 1]\nradius = 0.002\nside = \"outside\"\n";
  Sim b(std::string(kHead) + particle(0.0035, 0, 0, -0.2, 0, 0) + cyl_out + plane("floor", {0, 0, -0.001}, {0, 0, 1}));
  b.step(5000);
  ASSERT_EQ(b.p().size(), 1u);
  EXPECT_GT(b.p().v[0].x, 0);  // bounced back
  EXPECT_GT(b.p().x[0].x, 0.003);
}

// Sphere at rest on an annulus: weight carried; a sphere over the hole falls through.
TEST(Annulus, SupportsOnRingAndNotInHole) {
  const std::string ring = "[[walls]]\nname = \"ring\"\ntype = \"annulus\"\nmaterial = \"m\"\ncenter = [0, 0, 0]\n"
                           "normal = [0, 0, 1]\ninner_radius = 0.003\nouter_radius = 0.006\n";
  Sim a(std::string(kHead) + particle(0.0045, 0, 0.00105, 0, 0, 0) + ring);
  a.step(20000);
  EXPECT_NEAR(-a.w().walls[0].force.z / (a.p().m[0] * 9.81), 1.0, 1e-3);
  Sim b(std::string(kHead) + particle(0, 0, 0.002, 0, 0, 0) + ring);
  b.step(5000);  // 43 ms: free fall of 9 mm
  ASSERT_EQ(b.p().size(), 1u);
  EXPECT_LT(b.p().x[0].z, -0.005);
}

// An annulus is the face of a solid body: a sphere driven onto it so hard that its centre passes
// the face plane (at 45 m/s the Hertz overlap peaks near 1.7 radii) is pushed back out along
// the normal, exactly as by a plane through the face, not through to the other side.
TEST(Annulus, FaceIsSolidBeyondTheCentre) {
  std::string head = replace(kHead, "dt_fraction = 0.1", "dt_fraction = 0.01\nmax_overlap = 2");
  head = replace(head, "gravity = [0, 0, -9.81]", "gravity = [0, 0, 0]");
  const std::string ring = "[[walls]]\nname = \"ring\"\ntype = \"annulus\"\nmaterial = \"m\"\ncenter = [0, 0, 0]\n"
                           "normal = [0, 0, 1]\ninner_radius = 0.003\nouter_radius = 0.006\n";
  Sim a(head + particle(0.0045, 0, 0.002, 0, 0, -45) + ring);
  Sim b(head + particle(0.0045, 0, 0.002, 0, 0, -45) + plane("floor", {0, 0, 0}, {0, 0, 1}));
  double deepest = 1;
  for (int k = 0; k < 400; ++k) {
    a.step(1);
    b.step(1);
    deepest = std::min(deepest, a.p().x[0].z);
  }
  EXPECT_LT(deepest, 0);  // the centre went past the face plane
  ASSERT_EQ(a.p().size(), 1u);
  EXPECT_GT(a.p().v[0].z, 0);  // and came back
  EXPECT_NEAR(a.p().v[0].z, b.p().v[0].z, 1e-9 * 45);
  EXPECT_NEAR(a.p().x[0].z, b.p().x[0].z, 1e-12);
}

// Behind its face plane the annulus' body has the cylinders r_in and r_out as sides: a sphere
// beside the body, below the face, meets the outer side as it would a cylinder wall of radius
// r_out from outside, and one in the hole meets the inner side as a cylinder of radius r_in from
// inside (the same rebound to round-off).
TEST(Annulus, SidesBehindTheFaceAreTheBodysSides) {
  const std::string head = replace(kHead, "gravity = [0, 0, -9.81]", "gravity = [0, 0, 0]");
  const std::string ring = "[[walls]]\nname = \"ring\"\ntype = \"annulus\"\nmaterial = \"m\"\ncenter = [0, 0, 0]\n"
                           "normal = [0, 0, 1]\ninner_radius = 0.003\nouter_radius = 0.006\n";
  auto cylinder = [](double radius, const char* side) {
    return "[[walls]]\nname = \"side\"\ntype = \"cylinder\"\nmaterial = \"m\"\npoint = [0, 0, 0]\nradius = " +
           fmt_num(radius) + "\nside = \"" + side + "\"\n";
  };
  struct Case {
    double x, vx, radius;
    const char* side;
  } cases[] = {{0.0075, -1.0, 0.006, "outside"}, {0.0015, 1.0, 0.003, "inside"}};
  for (const Case& c : cases) {
    Sim a(head + particle(c.x, 0, -0.002, c.vx, 0, 0) + ring);
    Sim b(head + particle(c.x, 0, -0.002, c.vx, 0, 0) + cylinder(c.radius, c.side));
    a.step(3000);
    b.step(3000);
    ASSERT_EQ(a.p().size(), 1u);
    EXPECT_NEAR(a.p().v[0].x, b.p().v[0].x, 1e-9) << c.side;
    EXPECT_LT(a.p().v[0].x * c.vx, 0) << c.side;  // turned back
    EXPECT_NEAR(a.p().x[0].x, b.p().x[0].x, 1e-12) << c.side;
    EXPECT_NEAR(a.p().x[0].z, -0.002, 1e-12) << c.side;
  }
}

namespace {
// One sphere on a floor under a servo lid at height z holding 0.05 N; `extra` adds motion keys.
std::string lid_case(double z, const std::string& extra) {
  return std::string(kHead) + particle(0, 0, 0.001, 0, 0, 0) + plane("floor", {0, 0, 0}, {0, 0, 1}) +
         "[[walls]]\nname = \"lid\"\ntype = \"plane\"\nmaterial = \"m\"\npoint = [0, 0, " + fmt_num(z) +
         "]\nnormal = [0, 0, -1]\nmotion = { type = \"servo\", target_force = \"0.05 N\", gain = 0.02, "
         "max_speed = \"0.05 m/s\"" + extra + " }\n";
}
}  // namespace

// A servo lid pressing a column of one sphere on a floor reaches the target force.
TEST(Servo, DrivesWallToTargetForce) {
  Sim s(lid_case(0.0021, ""));
  s.step(60000);
  ASSERT_EQ(s.p().size(), 1u);
  const Wall& lid = s.w().walls[1];
  EXPECT_NEAR(lid.force.z / 0.05, 1.0, 0.01);  // lid pushed up by 0.05 N
  EXPECT_NEAR(-s.w().walls[0].force.z, 0.05 + s.p().m[0] * 9.81, 1e-3 * 0.05);
}

// With an approach speed the servo closes a gap at that speed while it carries no load, then
// follows the proportional law to the target (the sphere's bounces die out).
TEST(Servo, ApproachSpeedClosesTheGapThenHolds) {
  Sim s(lid_case(0.007, ", approach_speed = \"0.1 m/s\""));
  const double dt = s.w().dt;
  // 5 mm gap at 0.1 m/s: contact after 50 ms; without approach speed gain x target = 1 mm/s
  const auto steps = static_cast<std::int64_t>(0.045 / dt);
  s.step(steps);
  EXPECT_NEAR(s.w().walls[1].disp.z, -0.1 * (steps - 1) * dt, 1e-9);  // the servo acts from the second step
  s.step(static_cast<std::int64_t>(0.4 / dt));
  EXPECT_NEAR(s.w().walls[1].force.z / 0.05, 1.0, 0.01);
}

// A sphere sliding, then rolling with rolling friction, across the shared diagonal of a
// two-triangle STL floor follows the analytic plane: same end point within 1e-6 of the
// distance travelled. (The tangential spring is kept per triangle; while sliding it sits at
// the Coulomb limit and while rolling it is tiny, so the hand-over at the edge does not show.
// A particle at rest on a triangle edge under a tangential load would show it.)
TEST(Mesh, CrossingTriangleEdgesMatchesPlane) {
  const std::string floor_stl = temp_file("floor.stl",
                                          "solid f\n facet normal 0 0 1\n  outer loop\n   vertex -20 -20 0\n   vertex 20 -20 0\n"
                                          "   vertex 20 20 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n"
                                          "   vertex -20 -20 0\n   vertex 20 20 0\n   vertex -20 20 0\n  endloop\n endfacet\nendsolid f\n");
  const std::string head = std::string(kHead) + "rolling_friction = 0.05\n";
  // start left of the diagonal y = x and slide in +x across it (contact at y = -2 mm: crosses at
  // x = -2 mm, 5 ms in, while still sliding: rolling starts after 2 v0 / (7 mu g) = 7 ms)
  const double overlap = 3.3e-6;
  const std::string ball = "[[particles]]\nsource = \"list\"\nmaterial = \"m\"\nradius = 0.001\npositions = [[-0.0025, -0.002, " +
                           fmt_num(0.001 - overlap) + "]]\nvelocities = [[0.1, 0, 0]]\nangular_velocities = [[0, 0, 0]]\n";  // sliding: the spring sits at the Coulomb limit
  Sim a(head + ball + plane("floor", {0, 0, 0}, {0, 0, 1}));
  Sim b(head + ball + "[[walls]]\nname = \"floor\"\ntype = \"mesh\"\nmaterial = \"m\"\nfile = \"" + floor_stl + "\"\nscale = 0.001\n");
  for (int k = 0; k < 20000; ++k) {
    a.step();
    b.step();
  }
  const double rolled = a.p().x[0].x + 0.0025;
  EXPECT_GT(a.p().x[0].x, 0.0);  // it crossed the diagonal (x = -2 mm) well before stopping
  EXPECT_LT(std::fabs(a.p().x[0].x - b.p().x[0].x), 1e-6 * rolled);
  EXPECT_LT(std::fabs(a.p().x[0].y - b.p().x[0].y), 1e-6 * rolled);
}

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "dem_test_support.hpp"
#include "fluidbed/dem/insertion.hpp"
#include "fluidbed/io/particle_csv.hpp"
#include "fluidbed/io/progress.hpp"
#include "fluidbed/io/snapshot.hpp"
#include "scratch_dir.hpp"

namespace fluidbed {
namespace {

namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) { return testing::fresh_scratch_dir("test", name); }

ParticleState some_particles(const Spherocylinder& shape) {
  InsertionSettings g;
  g.count = 50;
  g.region_max = Vec3(0.05, 0.05, 0.05);
  g.seed = 9;
  ParticleState p = insert_random_particles(g, shape);
  RandomStream rng(3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(rng.normal(), rng.normal(), rng.normal());
    p.angular_momentum[i] = 1e-8 * Vec3(rng.normal(), rng.normal(), rng.normal());
    p.force[i] = Vec3(rng.normal(), rng.normal(), rng.normal());
  }
  return p;
}

// A run resumed at 9 s of 18 s that has done 0.5 s of its own in a wall time w has 8.5 s to go:
// its ETA is 17 w, not the (18 - 9.5) / 9.5 w = 0.9 w that counting the checkpoint's 9 s as its
// own work would give. w is at least the 0.2 s slept, so the ETA is at least 3.4 s; the wrong
// formula would reach the 3 s asserted only if this test stalled for 3.3 s.
TEST(Progress, EtaOfAResumedRunCountsOnlyItsOwnSimulatedTime) {
  std::ostringstream out;
  ProgressReporter progress(out, "run", 18.0, 0.0, false);
  const double dt_s = 1e-4;
  std::int64_t step = 90000;
  while (!progress.due(static_cast<double>(step) * dt_s, step)) ++step;  // the first call marks the start
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  step += 5000;
  while (!progress.due(static_cast<double>(step) * dt_s, step)) ++step;
  progress.show(static_cast<double>(step) * dt_s, step, "");
  const std::string line = out.str();
  const auto at = line.find("ETA ");
  ASSERT_NE(at, std::string::npos) << line;
  const std::string eta = line.substr(at + 4, line.find(',', at) - at - 4);
  const bool a_minute_or_more = eta.find('m') != std::string::npos;  // "1m05s", "1h02m"
  EXPECT_TRUE(a_minute_or_more || std::stod(eta) >= 3.0) << line;
}

TEST(Snapshot, RoundTripIsExact) {
  const auto dir = scratch_dir("roundtrip");
  const Spherocylinder shape = testing::paper_particle();
  const ParticleState p = some_particles(shape);
  write_snapshot(dir / "s.h5", p, shape, SnapshotMetadata{1.25, 125000, R"({"a": 1})"});
  const Snapshot s = read_snapshot(dir / "s.h5");
  EXPECT_EQ(s.metadata.time_s, 1.25);
  EXPECT_EQ(s.metadata.step, 125000);
  EXPECT_EQ(s.metadata.config_json, R"({"a": 1})");
  EXPECT_EQ(s.shape.radius_m, shape.radius_m);
  EXPECT_EQ(s.shape.shaft_length_m, shape.shaft_length_m);
  ASSERT_EQ(s.particles.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(s.particles.id[i], p.id[i]);
    EXPECT_EQ(s.particles.position[i], p.position[i]);
    EXPECT_EQ(s.particles.velocity[i], p.velocity[i]);
    EXPECT_EQ(s.particles.angular_momentum[i], p.angular_momentum[i]);
    EXPECT_LT(s.particles.orientation[i].angularDistance(p.orientation[i]), 1e-15);
  }
  // Only the snapshot is left: the temporary was renamed, not copied.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(Snapshot, TruncatedFileIsAClearError) {
  const auto dir = scratch_dir("truncated");
  const Spherocylinder shape = testing::paper_particle();
  write_snapshot(dir / "s.h5", some_particles(shape), shape, SnapshotMetadata{});
  fs::resize_file(dir / "s.h5", fs::file_size(dir / "s.h5") / 2);
  try {
    read_snapshot(dir / "s.h5");
    FAIL() << "read a truncated file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("s.h5"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Snapshot, ForeignFileIsAClearError) {
  const auto dir = scratch_dir("foreign");
  { std::ofstream(dir / "x.h5") << "not hdf5"; }
  EXPECT_THROW(read_snapshot(dir / "x.h5"), std::runtime_error);
  EXPECT_THROW(read_snapshot(dir / "missing.h5"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(Snapshot, UnwritableFolderIsAnErrorAndLeavesNothing) {
  const Spherocylinder shape = testing::paper_particle();
  EXPECT_THROW(write_snapshot("/nonexistent_dir/s.h5", some_particles(shape), shape, SnapshotMetadata{}),
               std::runtime_error);
}

TEST(ParticleCsv, ReadsPositionsAxesAndOptionalVelocities) {
  const auto dir = scratch_dir("csv");
  const Spherocylinder shape = testing::paper_particle();
  {
    std::ofstream out(dir / "p.csv");
    out << "# two rods\nx,y,z,ux,uy,uz,vx,vy,vz,wx,wy,wz\n"
           "0.02,0.05,0.05,0,0,2,1,0,0,0,0,0\n"
           "0.08,0.05,0.05,1,0,0,-1,0,0,0,5,0\n";
  }
  const ParticleState p = read_particle_csv(dir / "p.csv", shape);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_TRUE(p.axis(0).isApprox(Vec3::UnitZ()));
  EXPECT_TRUE(p.axis(1).isApprox(Vec3::UnitX()));
  EXPECT_EQ(p.velocity[1], Vec3(-1, 0, 0));
  EXPECT_TRUE(angular_velocity(p.angular_momentum[1], p.axis(1), shape).isApprox(Vec3(0, 5, 0)));
  fs::remove_all(dir);
}

void expect_csv_error(const std::string& text, const std::string& words) {
  const auto dir = scratch_dir("csv_bad");
  { std::ofstream(dir / "bad.csv") << text; }
  try {
    read_particle_csv(dir / "bad.csv", testing::paper_particle());
    FAIL() << "accepted: " << text;
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.csv"), std::string::npos) << msg;
    EXPECT_NE(msg.find(words), std::string::npos) << msg;
  }
  fs::remove_all(dir);
}

TEST(ParticleCsv, BadInputNamesFileLineAndProblem) {
  expect_csv_error("x,y,z,ux,uy\n0,0,0,1,0\n", "missing column \"uz\"");
  expect_csv_error("x,y,z,ux,uy,uz,vx\n0,0,0,1,0,0,1\n", "must be given together");
  expect_csv_error("x,y,z,ux,uy,uz\n0.1,0.1,abc,0,0,1\n", ":2: column z");
  expect_csv_error("x,y,z,ux,uy,uz\n0.1,0.1\n", "has 2 fields");
  expect_csv_error("x,y,z,ux,uy,uz\n0.1,0.1,0.1,0,0,0\n", "zero length");
  expect_csv_error("x,y,z,ux,uy,uz\n", "no particle rows");
  expect_csv_error("x,y,z,ux,uy,uz,q\n", "unknown column");
  expect_csv_error("x,y,z,ux,uy,uz\n0.1,0.1,nan,0,0,1\n", "not a finite number");
}

TEST(Insertion, ParticlesDoNotOverlapAndStayInTheRegion) {
  const Spherocylinder shape = testing::paper_particle();
  InsertionSettings g;
  g.count = 2000;
  g.region_min = Vec3(0.0, 0.0, 0.1);
  g.region_max = Vec3(0.1, 0.1, 0.3);
  g.seed = 4;
  const ParticleState p = insert_random_particles(g, shape);
  ASSERT_EQ(p.size(), 2000u);
  DemSettings s = testing::free_space_settings(shape, Vec3(0.1, 0.1, 0.4));
  DemSolver dem(s);
  ParticleState copy = p;
  dem.initialize(copy);
  EXPECT_EQ(dem.contact_stats().particle_contacts, 0u);
  EXPECT_EQ(dem.contact_stats().wall_contacts, 0u);
  Vec3 mean_axis_sq = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 u = p.axis(i);
    mean_axis_sq += u.cwiseAbs2() / static_cast<double>(p.size());
    for (double sign : {-1.0, 1.0}) {
      const Vec3 end = p.position[i] + sign * 0.5 * shape.shaft_length_m * u;
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(end[a], g.region_min[a] + shape.radius_m - 1e-15);
        EXPECT_LE(end[a], g.region_max[a] - shape.radius_m + 1e-15);
      }
    }
  }
  // Random orientations: <u_a^2> = 1/3 on each axis, to within a few standard errors
  // (sd of u_a^2 is 0.298, so 5 sd / sqrt(2000) = 0.033).
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(mean_axis_sq[a], 1.0 / 3.0, 0.033) << a;
}

TEST(Insertion, SameSeedSameBed) {
  const Spherocylinder shape = testing::paper_particle();
  InsertionSettings g;
  g.count = 100;
  g.region_max = Vec3(0.1, 0.1, 0.1);
  const ParticleState a = insert_random_particles(g, shape), b = insert_random_particles(g, shape);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.position[i], b.position[i]);
}

TEST(Insertion, ImpossibleRequestIsAnError) {
  const Spherocylinder shape = testing::paper_particle();
  InsertionSettings g;
  g.count = 5000;
  g.region_max = Vec3(0.05, 0.05, 0.05);
  g.max_attempts_per_particle = 100;
  EXPECT_THROW(insert_random_particles(g, shape), std::runtime_error);
}

}  // namespace
}  // namespace fluidbed

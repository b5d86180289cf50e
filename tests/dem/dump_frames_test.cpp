// Multi-frame LIGGGHTS/LAMMPS custom dumps: the frames `dem penetrate --particle-output dump`
// writes (dem/vtk_frames.hpp) read back by dem::read_dump, any frame or the last, with the frame
// number and TIMESTEP reported; a resumed series drops the frames after its first step.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/layer.hpp"
#include "dem/vtk_frames.hpp"

namespace granpen::dem {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

Particles three(double shift) {
  Particles p;
  for (int k = 0; k < 3; ++k) p.add(10 - k, 1e-3 * (1 + k), 1e-6, {1e-3 * k + shift, 2e-3, 3e-3 * (k + 1)});
  p.vx[0] = 0.25;
  p.wz[1] = -4.0;
  p.fz[2] = 0.125;
  return p;
}

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("granpen_dump_frames_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(DumpFrames, RoundTripOfEveryFrameAndTheLast) {
  const fs::path f = scratch("round") / "two.dump";
  std::ofstream(f) << dump_frame(three(0.0), 0.02, 0.03, 0.04, 100, true)
                   << dump_frame(three(5e-3), 0.02, 0.03, 0.04, 200, true);
  const Layer last = read_dump(f);
  EXPECT_EQ(last.frame, 1u);
  EXPECT_EQ(last.frames, 2u);
  ASSERT_TRUE(last.timestep.has_value());
  EXPECT_EQ(*last.timestep, 200);
  const Layer first = read_dump(f, 0);
  EXPECT_EQ(first.frame, 0u);
  EXPECT_EQ(*first.timestep, 100);
  EXPECT_DOUBLE_EQ(first.width_x, 0.02);
  EXPECT_DOUBLE_EQ(first.width_y, 0.03);
  // rows by id: 8, 9, 10 (particles 2, 1, 0)
  ASSERT_EQ(first.id, (std::vector<std::int64_t>{8, 9, 10}));
  EXPECT_DOUBLE_EQ(first.x[2], 0.0);
  EXPECT_DOUBLE_EQ(last.x[2], 5e-3);
  EXPECT_DOUBLE_EQ(first.radius[0], 3e-3);
  EXPECT_DOUBLE_EQ(first.z[1], 6e-3);
  EXPECT_THROW(
      {
        try {
          (void)read_dump(f, 2);
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("has 2 frame(s), numbered 0 to 1"));
          throw;
        }
      },
      InputError);
}

TEST(DumpFrames, CustomColumnsAreTheOvitoOnes) {
  std::istringstream in(dump_frame(three(0.0), 0.02, 0.03, 0.04, 7, true));
  std::string line, atoms, row_of_id10;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) atoms = line;
    if (line.rfind("10 ", 0) == 0) row_of_id10 = line;
  }
  EXPECT_EQ(atoms, "ITEM: ATOMS id type x y z vx vy vz fx fy fz omegax omegay omegaz radius");
  std::istringstream row(row_of_id10);
  double v[15];
  for (double& x : v) row >> x;
  EXPECT_EQ(v[5], 0.25);   // vx of id 10
  EXPECT_EQ(v[14], 1e-3);  // its radius
}

TEST(DumpFrames, ResumedSeriesKeepsTheFramesUpToItsFirstStep) {
  const fs::path d = scratch("resume");
  const VtkFrame frame{0.01, 0.015, 0.0, "test"};
  {
    FrameSeries s(d, ParticleOutput::kBoth, 1e-4, 10, 0, frame, 0.02, 0.03, 0.04);
    for (const std::int64_t step : {10, 20, 30}) s.write(three(0.0), {}, step, std::nullopt);
  }
  EXPECT_EQ(read_dump(d / "particles.dump").frames, 3u);
  FrameSeries resumed(d, ParticleOutput::kBoth, 1e-4, 10, 20, frame, 0.02, 0.03, 0.04);
  const Layer l = read_dump(d / "particles.dump");
  EXPECT_EQ(l.frames, 2u);
  EXPECT_EQ(*l.timestep, 20);
  std::ifstream pvd(d / "particles.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("timestep=\"0.002\" group=\"\" part=\"0\" file=\"particles_20.vtp\""));
  EXPECT_EQ(text.str().find("particles_30.vtp"), std::string::npos);
  // a fresh run (first step 0) starts an empty dump
  FrameSeries fresh(d, ParticleOutput::kDump, 1e-4, 10, 0, frame, 0.02, 0.03, 0.04);
  EXPECT_EQ(fs::file_size(d / "particles.dump"), 0u);
}

TEST(DumpFrames, CoordinationCountsBothParticlesOfAPairButNoWall) {
  const std::vector<ContactRecord> c{{0, 1, {}, {}}, {1, 2, {}, {}}, {2, ContactRecord::kCone, {}, {}},
                                     {0, ContactRecord::kFloor, {}, {}}};
  EXPECT_EQ(coordination_numbers(c, 3), (std::vector<double>{1, 2, 1}));
}

}  // namespace
}  // namespace granpen::dem

// `granpen dem`: error messages and exit codes of the command line.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct Result {
  int code = 0;
  std::string output;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(GRANPEN_EXE) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 512> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), pipe)) r.output += buf.data();
  const int status = pclose(pipe);
  r.code = WEXITSTATUS(status);
  return r;
}

TEST(DemCli, UnknownCaseKeyIsAnInputError) {
  const std::string path = testing::TempDir() + "/dem_bad_case.toml";
  std::ofstream(path) << "material = \"spherical\"\n[box]\nwidth_x = \"30 mm\"\nlayer_height = \"12 mm\"\n"
                         "[cone]\nhalf_angle = \"30 deg\"\nradius = \"6 mm\"\nspeeed = 1\n";
  const Result r = run("dem pack " + path + " -o " + testing::TempDir() + " --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown key 'cone.speeed'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'speed'"), std::string::npos) << r.output;
}

TEST(DemCli, PenetrateNeedsALayer) {
  const Result r = run("dem penetrate " + std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/small.toml -o " +
                       testing::TempDir() + " --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--layer"), std::string::npos) << r.output;
}

TEST(DemCli, ImportReportsTheSharedLayer) {
  const std::string dump = "/work/shared/bench/liggghts/out/layer.dump";
  if (!std::ifstream(dump)) GTEST_SKIP() << "shared benchmark layer not present";
  const Result r = run("dem import " + dump + " -o " + testing::TempDir());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("12976 particles"), std::string::npos) << r.output;
  // analyze.py of the benchmark: psi_bulk 0.6024, z_s = 45.0 mm
  EXPECT_NE(r.output.find("packing fraction 0.602"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("free surface 45 mm"), std::string::npos) << r.output;
}

TEST(DemCli, ReposeRejectsAPouringColumnNarrowerThanAGrain) {
  const std::string path = testing::TempDir() + "/dem_repose_bad.toml";
  std::ofstream(path) << "name = \"bad\"\nmaterial = \"spherical\"\n[box]\nwidth_x = \"30 mm\"\n"
                         "layer_height = \"14 mm\"\n[repose]\ndisk_radius = \"20 mm\"\n"
                         "pour_radius = \"1 mm\"\nparticles = 50\n";
  const Result r = run("dem repose " + path + " -o " + testing::TempDir() + " --quiet");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("repose.pour_radius 1 mm is smaller than the largest diameter"),
            std::string::npos) << r.output;
}

}  // namespace

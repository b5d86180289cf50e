// Replays every kept fuzz input through the code the fuzz target runs (fuzz/targets*.hpp):
// the seed corpora fuzz/corpus/<target>/ and the inputs that once crashed or hung a parser,
// fuzz/crashes/<target>/ (docs/reliability.md lists them and their fixes). Each must be
// answered by a granpen error or a result: an escaping std:: exception fails the test, a crash
// or a sanitizer report (in the ASan + UBSan build of .ci/run) kills it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "fuzz/targets.hpp"
#include "fuzz/targets_compare.hpp"
#include "fuzz/targets_dem.hpp"

namespace granpen::test {
namespace {

namespace fs = std::filesystem;

const std::map<std::string, std::function<void(const std::string&)>>& targets() {
  static const std::map<std::string, std::function<void(const std::string&)>> t = {
      {"toml_reader", fuzz::toml_reader_one}, {"material", fuzz::material_one},
      {"csv", fuzz::csv_one},                 {"dem_case", fuzz::dem_case_one},
      {"dump", fuzz::dump_one},               {"study", fuzz::study_one},
      {"force_csv", fuzz::force_csv_one},     {"checkpoint", fuzz::checkpoint_one},
      {"snapshot", fuzz::snapshot_one},       {"resume", fuzz::resume_one},
  };
  return t;
}

std::vector<fs::path> inputs(const std::string& kind, const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(GRANPEN_SOURCE_DIR) / "fuzz" / kind / target;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class FuzzReplay : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzReplay, CorpusAndKeptCrashesAreAnsweredCleanly) {
  const auto& run = targets().at(GetParam());
  const auto corpus = inputs("corpus", GetParam());
  EXPECT_FALSE(corpus.empty()) << "no seed corpus for " << GetParam();
  for (const auto& kind : {"corpus", "crashes"})
    for (const auto& f : inputs(kind, GetParam())) {
      SCOPED_TRACE(f.string());
      EXPECT_NO_THROW(run(bytes_of(f)));
    }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay,
                         ::testing::Values("toml_reader", "material", "csv", "dem_case", "dump",
                                           "study", "force_csv", "checkpoint", "snapshot",
                                           "resume"));

// The resume target's seeds must be checkpoints its cases accept (else every mutation would
// stop at the fingerprint): each resumes its own command, which then stops after one step.
TEST(FuzzReplay, ResumeSeedsAreAcceptedByTheirCommand) {
  const fs::path data = fs::path(GRANPEN_SOURCE_DIR) / "fuzz" / "data";
  const fs::path corpus = fs::path(GRANPEN_SOURCE_DIR) / "fuzz" / "corpus" / "resume";
  const fs::path dir = fs::temp_directory_path() / ("granpen_resume_seed_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(corpus / "pack.ckpt", dir / "checkpoint.bin");
  dem::RunControl ctl;
  ctl.out_dir = dir;
  ctl.stop_requested = [] { return true; };
  dem::ResumeOptions opt;
  opt.resume_dir = dir;
  const dem::PackResult p = dem::pack(dem::load_case(data / "pack_tiny.toml"), ctl, opt);
  EXPECT_TRUE(p.resumed);
  EXPECT_TRUE(p.interrupted);
  EXPECT_EQ(p.kept, 38u);  // the seed is from the end of the packing: 45 inserted, 38 kept
  fs::copy_file(corpus / "repose.ckpt", dir / "checkpoint.bin", fs::copy_options::overwrite_existing);
  const dem::ReposeResult r = dem::repose(dem::load_case(data / "repose_tiny.toml"), ctl, opt);
  EXPECT_TRUE(r.resumed);
  EXPECT_TRUE(r.interrupted);
  EXPECT_EQ(r.poured, 12u);
  // The mid-pour seed (interrupted while pouring): fewer grains poured, the pour goes on.
  fs::copy_file(corpus / "repose_midpour.ckpt", dir / "checkpoint.bin",
                fs::copy_options::overwrite_existing);
  const dem::ReposeResult m = dem::repose(dem::load_case(data / "repose_tiny.toml"), ctl, opt);
  EXPECT_TRUE(m.resumed);
  EXPECT_TRUE(m.interrupted);
  EXPECT_GT(m.poured, 0u);
  EXPECT_LT(m.poured, 12u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granpen::test

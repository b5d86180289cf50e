// dem::read_dump: LIGGGHTS/LAMMPS text dumps (`id type radius x y z ...`) are read, and bad
// rows are refused with the file and line (the fuzz target fuzz/dump_fuzz.cpp covers the rest).
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "dem/layer.hpp"

namespace granpen::dem {
namespace {

using ::testing::HasSubstr;

std::filesystem::path write_dump_text(const std::string& name, const std::string& atoms) {
  const auto p = std::filesystem::temp_directory_path() / ("granpen_dump_" + name + ".dump");
  std::ofstream(p) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n"
                      "ITEM: BOX BOUNDS pp pp fm\n0 0.01\n0 0.01\n0 0.02\n"
                      "ITEM: ATOMS id type radius x y z\n"
                   << atoms;
  return p;
}

TEST(DumpImport, ReadsIdsRadiiAndPositions) {
  const auto p = write_dump_text("ok", "7 1 0.001 0.002 0.003 0.004\n9 1 0.0012 0.005 0.006 0.007\n");
  const Layer l = read_dump(p);
  ASSERT_EQ(l.id.size(), 2u);
  EXPECT_EQ(l.id[0], 7);
  EXPECT_EQ(l.id[1], 9);
  EXPECT_DOUBLE_EQ(l.radius[1], 0.0012);
  EXPECT_DOUBLE_EQ(l.z[0], 0.004);
  std::filesystem::remove(p);
}

// An id beyond any integer type (the fuzzer found 8.9e94, undefined behaviour in the
// conversion) or a fractional or negative one is refused, naming the line.
TEST(DumpImport, RefusesIdsThatAreNotWholeNumbers) {
  for (const char* bad : {"8.9e94", "1e300", "-3", "2.5"}) {
    const auto p = write_dump_text("bad_id", std::string(bad) + " 1 0.001 0.002 0.003 0.004\n");
    try {
      (void)read_dump(p);
      ADD_FAILURE() << "id " << bad << " accepted";
    } catch (const FileError& e) {
      EXPECT_THAT(e.what(), HasSubstr("bad id")) << bad;
      EXPECT_THAT(e.what(), HasSubstr(":10:")) << bad;  // the first atom line
    }
    std::filesystem::remove(p);
  }
}

}  // namespace
}  // namespace granpen::dem

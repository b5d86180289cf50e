// Reference force files read as streams: a BOM and CRLF line ends, a unit override that
// contradicts the header, and a 10^5-row file read row for row (only two columns kept).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_run.hpp"

#include "compare/reference_io.hpp"
#include "core/error.hpp"

namespace granpen::compare {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using test::scratch_dir;

TEST(ReferenceStream, ByteOrderMarkAndCrlfInBothFormats) {
  const fs::path d = scratch_dir("ref_bom");
  std::ofstream(d / "f.csv", std::ios::binary) << "\xEF\xBB\xBFz_p_mm,F_z_N\r\n1.5,0.25\r\n2.5,0.5\r\n";
  const Series s = read_reference(d / "f.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.depth[1], 2.5e-3);
  EXPECT_DOUBLE_EQ(s.force[1], 0.5);
  std::ofstream(d / "a.txt", std::ios::binary)
      << "\xEF\xBB\xBF# Time-averaged data for fix f\r\n# TimeStep v_zp v_Fz\r\n100 0.001 0.2\r\n200 0.002 0.4\r\n";
  const Series a = read_reference(d / "a.txt");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_DOUBLE_EQ(a.depth[1], 0.002);
  EXPECT_DOUBLE_EQ(a.force[1], 0.4);
}

TEST(ReferenceStream, AUnitOverrideContradictingTheHeaderIsRefused) {
  const fs::path d = scratch_dir("ref_unit");
  std::ofstream(d / "f.csv") << "depth_m,F_N\n0.001,0.25\n";
  const ReferenceFormat kn{"", "", "", "kN"};
  try {
    (void)read_reference(d / "f.csv", kn);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("force_unit = kN contradicts the unit 'N' in the column header 'F_N'"));
    EXPECT_THAT(e.what(), HasSubstr("f.csv"));
  }
  const ReferenceFormat n{"", "", "", "N"};
  EXPECT_DOUBLE_EQ(read_reference(d / "f.csv", n).force[0], 0.25);
  std::ofstream(d / "bare.csv") << "depth,force\n1,0.25\n";  // no units in the header: the override is the unit
  const ReferenceFormat mm{"", "", "mm", "mN"};
  const Series s = read_reference(d / "bare.csv", mm);
  EXPECT_DOUBLE_EQ(s.depth[0], 1e-3);
  EXPECT_DOUBLE_EQ(s.force[0], 0.25e-3);
}

TEST(ReferenceStream, AHundredThousandRowsWithExtraColumns) {
  const fs::path d = scratch_dir("ref_rows");
  constexpr int kRows = 100000;
  {
    std::ofstream out(d / "big.csv");
    out << "step,z_tip_m,z_p_mm,F_z_N,F_x_N,F_y_N\n";
    char line[128];
    for (int i = 0; i < kRows; ++i) {
      std::snprintf(line, sizeof line, "%d,0.05,%.6f,%.6f,0.1,0.2\n", i, 0.001 * i, 0.5 * i);
      out << line;
    }
  }
  const Series s = read_reference(d / "big.csv");
  ASSERT_EQ(s.size(), static_cast<std::size_t>(kRows));
  EXPECT_DOUBLE_EQ(s.depth[12345], 12.345e-3);
  EXPECT_DOUBLE_EQ(s.force[kRows - 1], 0.5 * (kRows - 1));
  fs::remove_all(d);
}

}  // namespace
}  // namespace granpen::compare

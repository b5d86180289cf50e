// Import of reference forces: the shared LIGGGHTS files, granpen's own CSV, generic CSVs with
// units in the header, raw fix ave/time output, and malformed files with line-numbered errors.
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "compare/reference_io.hpp"
#include "core/error.hpp"

namespace granpen::compare {
namespace {

using ::testing::HasSubstr;

template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(ForceCsv, SharedLiggghtsFormatInMillimetres) {
  const Series s = parse_force_csv(
      "step,z_tip_m,z_p_mm,F_z_N,F_x_N,F_y_N,F_eq10_N\n"
      "85250,4.547420e-02,-0.4742,0.000000e+00,0,0,0\n"
      "85500,4.542420e-02,2.5,1.5e-01,0,0,0\n", "force_depth.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.depth[0], -0.4742e-3);
  EXPECT_DOUBLE_EQ(s.depth[1], 2.5e-3);
  EXPECT_DOUBLE_EQ(s.force[1], 0.15);
}

TEST(ForceCsv, GranpenDemFormat) {
  const Series s = parse_force_csv("depth_m,F_z_N,F_x_N,F_y_N,time_s\n0.001,0.5,0,0,0.02\n", "f.csv");
  EXPECT_DOUBLE_EQ(s.depth[0], 1e-3);
  EXPECT_DOUBLE_EQ(s.force[0], 0.5);
}

TEST(ForceCsv, GenericColumnsUnitsAndSign) {
  ReferenceFormat f;
  f.depth_column = "z [cm]";
  f.force_column = "load [mN]";
  f.force_sign = -1.0;
  f.depth_offset = 1e-3;
  const Series s = parse_force_csv("z [cm],load [mN]\n1.5,-250\n", "g.csv", f);
  EXPECT_DOUBLE_EQ(s.depth[0], 0.016);
  EXPECT_DOUBLE_EQ(s.force[0], 0.25);
  const ReferenceFormat g{"z", "F", "mm", "N"};  // aggregate: GCC 12 -Wrestrict misfires on "z"
  EXPECT_DOUBLE_EQ(parse_force_csv("z,F\n3,1\n", "h.csv", g).depth[0], 3e-3);
}

TEST(ForceCsv, ClearErrors) {
  EXPECT_THAT(message_of<FileError>([] { parse_force_csv("depth_m,F_z_N\n0.001,0.5\n0.002,abc\n", "bad.csv"); }),
              HasSubstr("bad.csv:3"));
  EXPECT_THAT(message_of<FileError>([] { parse_force_csv("depth_m,F_z_N\n0.001\n", "short.csv"); }),
              HasSubstr("short.csv:2"));
  EXPECT_THAT(message_of<InputError>([] { parse_force_csv("a_m,b_N\n1,2\n", "cols.csv"); }),
              HasSubstr("no depth column found"));
  EXPECT_THAT(message_of<InputError>([] { parse_force_csv("z_p,F_z_N\n1,2\n", "unit.csv"); }),
              HasSubstr("carries no length unit"));
  ReferenceFormat f;
  f.force_column = "F_missing";
  EXPECT_THAT(message_of<InputError>([&] { parse_force_csv("depth_m,F_z_N\n1,2\n", "named.csv", f); }),
              HasSubstr("no force column 'F_missing'"));
  EXPECT_THAT(message_of<FileError>([] { parse_force_csv("depth_m,F_z_N\n", "empty.csv"); }),
              HasSubstr("no data rows"));
}

TEST(AveTime, RawLiggghtsOutput) {
  const std::string text =
      "# Time-averaged data for fix fout\n"
      "# TimeStep v_ztip v_zp v_Fx v_Fy v_Fz\n"
      "85250 0.0454742 -0.0004742 0 0 0\n"
      "\n"
      "85500 0.0454242 0.0012 5.8e-04 3.0e-04 1.18e-03\n";
  const Series s = parse_liggghts_ave_time(text, "force_run.txt");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.depth[1], 0.0012);
  EXPECT_DOUBLE_EQ(s.force[1], 1.18e-3);
}

TEST(AveTime, ClearErrors) {
  EXPECT_THAT(message_of<FileError>([] {
                parse_liggghts_ave_time("# TimeStep v_ztip v_zp v_Fx v_Fy v_Fz\n1 2 3 4 5\n", "f.txt");
              }),
              HasSubstr("f.txt:2: 5 values"));
  EXPECT_THAT(message_of<FileError>([] {
                parse_liggghts_ave_time("# TimeStep v_zp v_Fz\n1 2 x3\n", "g.txt");
              }),
              HasSubstr("g.txt:2: 'x3' is not a number"));
  EXPECT_THAT(message_of<FileError>([] { parse_liggghts_ave_time("1 2 3\n", "h.txt"); }),
              HasSubstr("h.txt:1: data before"));
  EXPECT_THAT(message_of<InputError>([] { parse_liggghts_ave_time("# TimeStep v_a v_b\n", "i.txt"); }),
              HasSubstr("no depth column"));
  EXPECT_THAT(message_of<FileError>([] { parse_liggghts_ave_time("# TimeStep v_zp v_Fz\n1 nan 2\n", "j.txt"); }),
              HasSubstr("j.txt:2: non-finite"));
}

TEST(ReadReference, TheSharedBenchmarkFileAndFormatDetection) {
  const std::filesystem::path shared = "/work/shared/bench/liggghts/force_depth.csv";
  const std::filesystem::path local =
      std::filesystem::path(GRANPEN_SOURCE_DIR) / "tests/compare/data/force_liggghts_sample.txt";
  if (std::filesystem::exists(shared)) {
    const Series s = read_reference(shared);
    EXPECT_GT(s.size(), 400u);
    EXPECT_GT(s.force.back(), 0.1);  // about 0.6 N at full burial
  }
  const Series raw = read_reference(local);
  EXPECT_EQ(raw.size(), 6u);
  EXPECT_DOUBLE_EQ(raw.depth.back(), 0.0021258);
  EXPECT_THROW(read_reference("/nonexistent/force.csv"), FileError);
}

}  // namespace
}  // namespace granpen::compare

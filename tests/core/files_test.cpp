// Case files, CSV and atomic writes: what users get when their files are wrong.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/material.hpp"
#include "core/toml_reader.hpp"

namespace granpen {
namespace {

using ::testing::HasSubstr;

TEST(Material, BuiltInsCarryTable1OfThePaper) {
  const Material a = load_material("angular");
  EXPECT_EQ(a.name, "ANGULAR");
  EXPECT_DOUBLE_EQ(a.friction_angle, 30.0 * kDegree);
  EXPECT_DOUBLE_EQ(a.packing_fraction, 0.60);
  EXPECT_DOUBLE_EQ(a.youngs_modulus, 1.0e9);
  EXPECT_DOUBLE_EQ(a.friction_pp, 0.70);
  EXPECT_DOUBLE_EQ(a.rolling_shape_chi, 0.30);
  ASSERT_EQ(a.diameters.size(), 3u);
  EXPECT_DOUBLE_EQ(a.diameters[1], 2.0e-3);
  ASSERT_EQ(a.cohesion_study.size(), 4u);
  EXPECT_DOUBLE_EQ(a.cohesion_study[3], 2100.0);
  const Material s = load_material("SPHERICAL");
  EXPECT_DOUBLE_EQ(s.friction_angle, 21.0 * kDegree);
  EXPECT_DOUBLE_EQ(s.youngs_modulus, 1.0e8);
  EXPECT_DOUBLE_EQ(s.cohesion_study[1], 9.6);
}

TEST(Material, FilesInCasesMatchTheBuiltIns) {
  const Material f = load_material(std::string(GRANPEN_SOURCE_DIR) + "/cases/materials/angular.toml");
  EXPECT_DOUBLE_EQ(f.friction_pw, load_material("angular").friction_pw);
}

TEST(Material, UnknownKeyIsNamedWithSuggestion) {
  const std::string text = R"(name = "X"
friction_angel = "30 deg")";
  try {
    parse_material(text, "my.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown key 'friction_angel' in my.toml"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'friction_angle'"));
  }
}

TEST(Material, MissingKeyAndBadValueAreNamed) {
  try {
    parse_material("name = \"X\"\n", "m.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing key 'friction_angle' in m.toml"));
  }
  std::string text = std::string("name = \"X\"\n") + "friction_angle = \"95 deg\"\n";
  try {
    parse_material(text, "m.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("friction angle phi"));
    EXPECT_THAT(e.what(), HasSubstr("95 deg must be in (0, 60] deg"));
  }
}

TEST(Toml, SyntaxErrorNamesFileAndLine) {
  try {
    TomlReader::from_string("a = 1\nb = = 2\n", "case.toml");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("case.toml:2:"));
  }
  EXPECT_THROW(TomlReader::from_string(std::string("a = 1\0\x01", 7), "bin.toml"), FileError);
}

// Whole numbers: integers and integral floats up to 2^53; 1e308, 2.5, inf, nan and strings are
// not (1e308 through toml++'s value<long long>() was a float-cast overflow).
TEST(Toml, WholeNumberRefusesOutOfRangeAndFractionalFloats) {
  const TomlReader t = TomlReader::from_string(
      "a = 12\nb = 12.0\nc = 1e308\nd = 2.5\ne = inf\nf = nan\ng = \"7\"\nh = -9007199254740992.0\n"
      "i = 9007199254740994.0\nj = -4\n",
      "int.toml");
  EXPECT_EQ(t.whole_number("a"), 12);
  EXPECT_EQ(t.whole_number("b"), 12);
  EXPECT_EQ(t.whole_number("h"), -9007199254740992LL);
  EXPECT_EQ(t.whole_number("j"), -4);
  for (const char* k : {"c", "d", "e", "f", "g", "i", "missing"})
    EXPECT_EQ(t.whole_number(k), std::nullopt) << k;
}

TEST(Csv, RoundTripAndLineNumberedErrors) {
  Table t;
  t.names = {"depth_m", "F_N"};
  t.columns = {{0.001, 0.002}, {1.5, 3.25}};
  const Table back = parse_csv(to_csv(t), "x.csv");
  EXPECT_EQ(back.names, t.names);
  EXPECT_EQ(back.columns, t.columns);
  try {
    parse_csv("depth_m,F_N\n# comment\n0.1,2\n0.2,abc\n", "c.csv");
    FAIL();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.csv:4: field 2 ('F_N') = 'abc' is not a number"));
  }
  EXPECT_THROW(parse_csv("depth_m,F_N\n0.1\n", "c.csv"), FileError);
  EXPECT_THROW(parse_csv("depth_m,F_N\n0.1,nan\n", "c.csv"), FileError);
  EXPECT_THROW(parse_csv("", "c.csv"), FileError);
  EXPECT_EQ(split_header("z_p_mm").unit, "mm");
  EXPECT_EQ(split_header("F [N]").unit, "N");
}

TEST(AtomicFile, FailedWriteLeavesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "granpen_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "out.csv";
  {
    AtomicFile f(path);
    f.stream() << "partial";
    // no commit: simulates an exception before the write finished
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  write_file_atomic(path, "whole\n");
  EXPECT_EQ(read_text_file(path), "whole\n");
  EXPECT_THROW(write_file_atomic(dir / "missing" / "x.csv", "x"), FileError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace granpen

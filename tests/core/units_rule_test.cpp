// The unit rule (docs/units.md): a dimensional quantity needs a unit, a bare number is refused
// with an example, 0 needs no unit; unusual values are warned about; CSV headers carry units.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "compare/reference_io.hpp"
#include "compare/study.hpp"
#include "core/atomic_file.hpp"
#include "core/material.hpp"
#include "dem/case.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/input_units.hpp"
#include "core/params.hpp"
#include "core/toml_reader.hpp"
#include "core/units.hpp"

namespace granpen {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(UnitRule, BareNumberIsRefusedForADimensionalQuantity) {
  EXPECT_THAT(input_error([] { (void)parse_quantity("28.6", Dimension::kLength, "radius"); }),
              HasSubstr("radius = 28.6 has no unit"));
  EXPECT_THAT(input_error([] { (void)parse_quantity("30", Dimension::kAngle, "Theta"); }),
              HasSubstr("(accepted: rad, deg)"));
  EXPECT_THAT(input_error([] { (void)parse_quantity("-2", Dimension::kPressure, "C"); }),
              HasSubstr("has no unit"));
}

TEST(UnitRule, ZeroAndDimensionlessNeedNoUnit) {
  EXPECT_EQ(parse_quantity("0", Dimension::kLength, "gap"), 0.0);
  EXPECT_EQ(parse_quantity("0.0", Dimension::kPressure, "C"), 0.0);
  EXPECT_EQ(parse_quantity("0 Pa", Dimension::kPressure, "C"), 0.0);
  EXPECT_DOUBLE_EQ(parse_quantity("0.6", Dimension::kDimensionless, "psi"), 0.6);
  EXPECT_DOUBLE_EQ(parse_quantity("60%", Dimension::kDimensionless, "psi"), 0.6);
  EXPECT_DOUBLE_EQ(parse_quantity("28.6mm", Dimension::kLength, "radius"), 0.0286);
  EXPECT_DOUBLE_EQ(parse_quantity("28.6 \u00b5m", Dimension::kLength, "radius"), 28.6e-6);
}

TEST(UnitRule, AFlagIsRefusedWithAnExampleInAUsualUnit) {
  const std::string flag = input_error([] {
    (void)params::kRadius.parse("28.6", ValueSite::flag("--radius", "radius"));
  });
  EXPECT_EQ(flag,
            "radius = 28.6 has no unit; write it with one, e.g. --radius 28.6mm (accepted: m, mm, "
            "cm, um, km)");
  EXPECT_THAT(input_error([] { (void)params::kHalfAngle.parse("30"); }),
              HasSubstr("e.g. --half-angle 30deg"));
  EXPECT_THAT(input_error([] { (void)params::kDepthMax.parse("10"); }),
              HasSubstr("depth-max = 10 has no unit; write it with one, e.g. --depth-max 10mm"));
  EXPECT_DOUBLE_EQ(params::kCohesion.parse("0"), 0.0);
}

TEST(UnitRule, TomlNumbersAreRefusedButZeroAndDimensionlessAreNot) {
  const auto r = TomlReader::from_string(
      "radius = 0.0286\nhalf_angle = \"30 deg\"\ncohesion = 0\npacking_fraction = 0.6\n"
      "density = \"2500\"\ngravity = 9\n",
      "case.toml");
  EXPECT_EQ(input_error([&] { (void)r.quantity(params::kRadius); }),
            "'radius' in case.toml = 0.0286 has no unit; write it with one, e.g. radius = "
            "\"0.0286 m\" (accepted: m, mm, cm, um, km)");
  EXPECT_THAT(input_error([&] { (void)r.quantity(params::kDensity); }),
              HasSubstr("'density' in case.toml = 2500 has no unit"));
  EXPECT_THAT(input_error([&] { (void)r.quantity(params::kGravity); }),
              HasSubstr("e.g. gravity = \"9 m/s2\""));
  EXPECT_DOUBLE_EQ(r.quantity(params::kHalfAngle), 30.0 * kDegree);
  EXPECT_EQ(r.quantity(params::kCohesion), 0.0);
  EXPECT_DOUBLE_EQ(r.quantity(params::kPackingFraction), 0.6);
  const auto ok = TomlReader::from_string("radius = \"28.6 mm\"\n", "ok.toml");
  EXPECT_DOUBLE_EQ(ok.quantity(params::kRadius), 0.0286);
}

TEST(UnitRule, FarOutsideTheUsualRangeWarnsOnceNamingTheValue) {
  auto& log = InputUnitLog::instance();
  log.clear();
  EXPECT_DOUBLE_EQ(params::kRadius.parse("28.6m"), 28.6);  // still used
  EXPECT_DOUBLE_EQ(params::kRadius.parse("28.6m"), 28.6);
  EXPECT_THAT(log.warnings(), ElementsAre("radius = 28.6 m is far outside the usual 0.1 mm - 1 m; "
                                          "did you mean 28.6mm?"));
  log.clear();
  (void)params::kRadius.parse("28.6mm");
  (void)params::kCohesion.parse("0");
  EXPECT_TRUE(log.warnings().empty());
  const auto r = TomlReader::from_string("diameters = [\"2 m\"]\n", "m.toml");
  (void)r.quantity_list(ParamSpec{"diameters", "particle diameter", Dimension::kLength, "mm",
                                  Range::positive(), std::nullopt, "", usual::kGrainSize});
  ASSERT_EQ(log.warnings().size(), 1u);
  EXPECT_EQ(log.warnings()[0], "'diameters' in m.toml = 2 m is far outside the usual 10 um - 0.1 "
                               "m; did you mean \"2 mm\"?");
  log.clear();
}

TEST(UnitRule, TheUnitsTakenAreRecordedForTheJson) {
  auto& log = InputUnitLog::instance();
  log.clear();
  (void)params::kRadius.parse("28.6mm", ValueSite::flag("--radius", "radius"));
  const auto r = TomlReader::from_string("[cone]\nhalf_angle = \"30 deg\"\n", "c.toml");
  (void)r.section("cone").quantity(params::kHalfAngle);
  const auto j = input_units_json();
  EXPECT_EQ(j["radius"]["unit"], "mm");
  EXPECT_EQ(j["radius"]["from"], "--radius");
  EXPECT_EQ(j["radius"]["written"], "28.6mm");
  EXPECT_DOUBLE_EQ(j["radius"]["si"].get<double>(), 0.0286);
  EXPECT_EQ(j["cone.half_angle"]["unit"], "deg");
  EXPECT_EQ(j["cone.half_angle"]["from"], "c.toml");
  log.clear();
}

TEST(CsvUnits, EveryHeaderStyleGivesNameAndUnit) {
  struct Case { const char* header; const char* name; const char* unit; };
  for (const Case& c : {Case{"depth (mm)", "depth", "mm"}, Case{"force (N)", "force", "N"},
                        Case{"Load (kN)", "Load", "kN"}, Case{"F [N]", "F", "N"},
                        Case{"z_p_mm", "z_p", "mm"}, Case{"depth/mm", "depth", "mm"},
                        Case{"depth(mm)", "depth", "mm"}, Case{"F_z_N", "F_z", "N"},
                        Case{"depth", "depth", ""}}) {
    const HeaderField h = split_header(c.header);
    EXPECT_EQ(h.name, c.name) << c.header;
    EXPECT_EQ(h.unit, c.unit) << c.header;
  }
}

TEST(CsvUnits, CommaSemicolonAndTabSeparatorsCommentsAndATitle) {
  for (const char* text : {"# test 3\ndepth (mm), force (N)\n1.5, 2\n3, 4\n",
                           "Test 3, sample A\ndepth (mm);force (N)\n1,5;2\n3;4\n",
                           "depth (mm)\tforce (N)\n# halfway\n1.5\t2\n3\t4\n",
                           "\"depth (mm)\",\"force (N)\"\n1.5,2\n3,4\n"}) {
    const Table t = parse_csv(text, "lab.csv");
    EXPECT_THAT(t.names, ElementsAre("depth (mm)", "force (N)")) << text;
    ASSERT_EQ(t.rows(), 2u) << text;
    EXPECT_DOUBLE_EQ(t.columns[0][0], 1.5) << text;
    EXPECT_DOUBLE_EQ(t.columns[1][1], 4.0) << text;
  }
  EXPECT_THROW(parse_csv("1,2\n3,4\n", "noheader.csv"), FileError);
}

TEST(CsvUnits, AColumnWithoutUnitIsRefusedNamingIt) {
  EXPECT_EQ(input_error([] {
              (void)take_column_unit("depth", "", Dimension::kLength, "--depth-unit", "c.csv",
                                     "depth");
            }),
            "c.csv: the depth column 'depth' carries no length unit; write it in the header, e.g. 'depth "
            "(mm)', or give --depth-unit (accepted: m, mm, cm, um, km)");
  InputUnitLog::instance().clear();
  const ColumnUnit h = take_column_unit("Load (kN)", "", Dimension::kForce, "--force-unit",
                                        "c.csv", "force");
  EXPECT_DOUBLE_EQ(h.factor, 1e3);
  EXPECT_FALSE(h.from_option);
  const ColumnUnit f = take_column_unit("depth", "mm", Dimension::kLength, "--depth-unit",
                                        "c.csv", "depth");
  EXPECT_TRUE(f.from_option);
  const auto j = input_units_json();
  EXPECT_EQ(j["force column"]["from"], "header of c.csv");
  EXPECT_EQ(j["force column"]["unit"], "kN");
  EXPECT_EQ(j["depth column"]["from"], "--depth-unit");
  InputUnitLog::instance().clear();
}

TEST(CsvUnits, StudyReferenceFilesReadEveryStyle) {
  const compare::Series s = compare::parse_force_csv(
      "# lab export\nDepth (mm);Load (kN)\n1,0;0,5\n2,0;1,5\n", "ref.csv");
  ASSERT_EQ(s.depth.size(), 2u);
  EXPECT_DOUBLE_EQ(s.depth[1], 2e-3);
  EXPECT_DOUBLE_EQ(s.force[1], 1500.0);
  const compare::Series t = compare::parse_force_csv("depth/mm\tF [N]\n4\t2\n", "ref.tsv");
  EXPECT_DOUBLE_EQ(t.depth[0], 4e-3);
  EXPECT_DOUBLE_EQ(t.force[0], 2.0);
  EXPECT_THROW(compare::parse_force_csv("depth,force\n1,2\n", "bare.csv"), InputError);
}

TEST(UnitsDoc, EveryDimensionalFileKeyIsInTheTable) {
  const std::string doc = read_text_file(std::string(GRANPEN_SOURCE_DIR) + "/docs/units.md");
  std::vector<const ParamSpec*> specs;
  for (const auto& s : material_schema()) specs.push_back(&s);
  for (const auto& s : compare::study_schema()) specs.push_back(&s);
  for (const auto& s : compare::case_schema()) specs.push_back(&s);
  for (const auto& [section, list] : dem::case_schema())
    for (const auto& s : list) specs.push_back(&s);
  for (const ParamSpec* s : specs) {
    if (s->dim == Dimension::kDimensionless) continue;
    std::string quoted = "`";  // appended: GCC 12 warns falsely (-Wrestrict) on "`" + string
    quoted.append(s->key).append("`");
    EXPECT_THAT(doc, HasSubstr(quoted)) << s->key;
  }
}

}  // namespace
}  // namespace granpen

// core/input_file.hpp (regular files only, size limits, BOM and CRLF) and the streamed CSV
// reader of core/csv.hpp that keeps only the columns it is asked for.
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_run.hpp"

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/toml_reader.hpp"
#include "core/units.hpp"

namespace granpen {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using test::scratch_dir;

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

template <class F>
std::string file_error(F&& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "no FileError";
}

TEST(InputFile, RefusesWhatIsNotARegularFileAndWhatIsTooLarge) {
  const fs::path d = scratch_dir("input_kinds");
  fs::create_directories(d / "dir.toml");
  EXPECT_THAT(file_error([&] { read_input_text(d / "dir.toml", kMaxTextInputBytes, "case file"); }),
              HasSubstr("case file '" + (d / "dir.toml").string() + "' is a directory, not a regular file"));
  EXPECT_THAT(file_error([&] { read_input_text(d / "none.toml"); }), HasSubstr("none.toml' not found"));
  EXPECT_THAT(file_error([&] { LineReader("/dev/null"); }), HasSubstr("is a character device"));
  fs::create_symlink("loop", d / "loop");  // a symlink loop: a clear message, no filesystem_error
  EXPECT_THAT(file_error([&] { read_input_text(d / "loop"); }), HasSubstr("cannot read input file"));
  put(d / "ten.txt", "0123456789");
  EXPECT_EQ(read_input_text(d / "ten.txt", 10), "0123456789");
  EXPECT_THAT(file_error([&] { read_input_text(d / "ten.txt", 9, "TOML file"); }),
              HasSubstr("ten.txt' is larger than the limit of 9 bytes for a TOML file"));
  EXPECT_THAT(file_error([&] { LineReader(d / "ten.txt", 9); }), HasSubstr("larger than the limit"));
  // A file that grows past its limit while it is read is caught by the byte count.
  put(d / "lines.txt", "a\nb\nc\n");
  LineReader in(d / "lines.txt", 6);
  put(d / "lines.txt", "a\nb\nc\nd\ne\n");  // same inode, now 10 bytes
  std::string line;
  EXPECT_THAT(file_error([&] { while (in.next(line)) {} }), HasSubstr("larger than the limit of 6 bytes"));
  EXPECT_EQ(describe_bytes(std::uintmax_t{64} << 20), "64 MiB");
  EXPECT_EQ(describe_bytes(std::uintmax_t{4} << 30), "4 GiB");
}

TEST(InputFile, DropsTheByteOrderMarkAndCarriageReturns) {
  const fs::path d = scratch_dir("input_bom");
  put(d / "a.txt", "\xEF\xBB\xBFone\r\ntwo\r\n\xEF\xBB\xBFthree");
  EXPECT_EQ(read_input_text(d / "a.txt"), "one\r\ntwo\r\n\xEF\xBB\xBFthree");
  LineReader in(d / "a.txt");
  std::vector<std::string> lines;
  for (std::string l; in.next(l);) lines.push_back(l);
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two", "\xEF\xBB\xBFthree"}));  // only the first
  EXPECT_EQ(in.line_number(), 3u);
  TextLines text("\xEF\xBB\xBFx\r\ny");
  std::string l;
  ASSERT_TRUE(text.next(l));
  EXPECT_EQ(l, "x");
  ASSERT_TRUE(text.next(l));
  EXPECT_EQ(l, "y");
  EXPECT_FALSE(text.next(l));
  const TomlReader t = TomlReader::from_string("\xEF\xBB\xBF" "a = 1\r\n[b]\r\nc = \"x\"\r\n", "bom.toml");
  EXPECT_TRUE(t.has("a"));
  EXPECT_EQ(t.section("b").string("c"), "x");
}

TEST(Csv, BomAndCrlfHeaderIsReadAsWritten) {
  const Table t = parse_csv("\xEF\xBB\xBF" "depth_m,F_N\r\n0.001,0.5\r\n0.002,1.5\r\n", "bom.csv");
  EXPECT_EQ(t.names, (std::vector<std::string>{"depth_m", "F_N"}));
  EXPECT_EQ(t.columns[1], (std::vector<double>{0.5, 1.5}));
}

TEST(Csv, KeepsOnlyThePickedColumnsAndChecksEveryField) {
  const fs::path d = scratch_dir("input_pick");
  put(d / "c.csv", "a,b,c\n1,2,3\n4,5,6\n");
  const ColumnPicker cb = [](const std::vector<std::string>& names) {
    EXPECT_EQ(names.size(), 3u);
    return std::vector<std::size_t>{2, 0};
  };
  const Table t = read_csv(d / "c.csv", cb);
  EXPECT_EQ(t.names, (std::vector<std::string>{"c", "a"}));
  EXPECT_EQ(t.columns, (std::vector<std::vector<double>>{{3, 6}, {1, 4}}));
  EXPECT_EQ(read_csv(d / "c.csv").names.size(), 3u);
  put(d / "bad.csv", "a,b,c\n1,2,3\n4,x,6\n");  // the dropped column is still checked
  EXPECT_THAT(file_error([&] { read_csv(d / "bad.csv", cb); }),
              HasSubstr("bad.csv:3: field 2 ('b') = 'x' is not a number"));
  put(d / "short.csv", "a,b,c\n1,2\n");
  EXPECT_THAT(file_error([&] { read_csv(d / "short.csv", cb); }),
              HasSubstr("short.csv:2: expected 3 fields, found 2"));
  EXPECT_THROW(read_csv(d / "c.csv", [](const std::vector<std::string>&) {
                 return std::vector<std::size_t>{1, 1};
               }),
               InputError);
}

TEST(Csv, AUnitFlagMayNotContradictTheHeader) {
  EXPECT_DOUBLE_EQ(*column_unit("F_N", "", Dimension::kForce, "--force-unit"), 1.0);
  EXPECT_DOUBLE_EQ(*column_unit("F_N", "N", Dimension::kForce, "--force-unit"), 1.0);
  EXPECT_DOUBLE_EQ(*column_unit("force", "kN", Dimension::kForce, "--force-unit"), 1e3);
  EXPECT_DOUBLE_EQ(*column_unit("z_p_mm", "", Dimension::kLength, "--depth-unit"), 1e-3);
  EXPECT_FALSE(column_unit("force", "", Dimension::kForce, "--force-unit"));
  // A header "unit" that is none of this dimension's ("F_wet") leaves the flag in charge.
  EXPECT_DOUBLE_EQ(*column_unit("F_wet", "mN", Dimension::kForce, "--force-unit"), 1e-3);
  try {
    (void)column_unit("F_N", "kN", Dimension::kForce, "--force-unit");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--force-unit = kN contradicts the unit 'N' in the column header 'F_N'"));
  }
}

}  // namespace
}  // namespace granpen

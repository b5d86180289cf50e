// The report's table model: one table rendered to Markdown, HTML and CSV, each escaping what its
// format needs, so a cell's text reads back the same in every rendering.
#include <gtest/gtest.h>

#include <stdexcept>

#include "compare/report_table.hpp"

namespace granpen::compare {
namespace {

ReportTable sample() {
  ReportTable t({"case", "why"});
  t.add_row({"a", "ratio 1.2 | band [0.75, 1.25]"});
  t.add_row({"b<1>", "said \"agree\", then\nstopped"});
  return t;
}

TEST(ReportTable, MarkdownEscapesPipesAndKeepsOneLinePerRow) {
  EXPECT_EQ(to_markdown(sample()),
            "| case | why |\n|---|---|\n| a | ratio 1.2 \\| band [0.75, 1.25] |\n"
            "| b<1> | said \"agree\", then stopped |\n");
}

TEST(ReportTable, HtmlEscapesMarkupAndHasAHeaderRow) {
  EXPECT_EQ(to_html(sample()),
            "<table>\n<tr><th>case</th><th>why</th></tr>\n"
            "<tr><td>a</td><td>ratio 1.2 | band [0.75, 1.25]</td></tr>\n"
            "<tr><td>b&lt;1&gt;</td><td>said &quot;agree&quot;, then\nstopped</td></tr>\n</table>\n");
}

TEST(ReportTable, CsvQuotesOnlyTheCellsThatNeedIt) {
  EXPECT_EQ(to_csv(sample()),
            "case,why\na,\"ratio 1.2 | band [0.75, 1.25]\"\n"
            "b<1>,\"said \"\"agree\"\", then\nstopped\"\n");
  ReportTable t({"x", "y"});
  t.add_row({" padded", "plain"});
  EXPECT_EQ(to_csv(t), "x,y\n\" padded\",plain\n");
}

TEST(ReportTable, ARowOfTheWrongWidthIsRefused) {
  ReportTable t({"x", "y"});
  EXPECT_THROW(t.add_row({"1"}), std::logic_error);
  EXPECT_THROW(t.add_row({"1", "2", "3"}), std::logic_error);
  EXPECT_TRUE(t.rows.empty());
}

}  // namespace
}  // namespace granpen::compare

// A CSV's columns as panels and series, against the panels built by hand, and its errors.
#include "core/csv_plot.h"

#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/test_util.h"

namespace ddvnb {
namespace {

TEST(CsvPlot, APanelPerYColumnAndASeriesPerGroupInTheRowsOrder) {
  testing::TempDir dir;
  const std::string csv = dir.Path("table.csv");
  WriteFileAtomically(csv, "series,mm,ate_mm,sr5\nstatic,0,1.5,98\nstatic,2,3.25,80\nbreathing,5,2,90\n\nstatic,4,7,40\n");
  CsvPlotOptions options;
  options.x = "mm";
  options.y = {"ate_mm", "sr5"};
  options.group = "series";
  const std::vector<CurvePanel> panels = CsvPanels(csv, options);
  ASSERT_EQ(panels.size(), 2u);
  EXPECT_EQ(panels[1].title, "sr5");
  ASSERT_EQ(panels[0].series.size(), 2u);
  EXPECT_EQ(panels[0].series[0].name, "static");
  EXPECT_EQ(panels[0].series[1].name, "breathing");
  EXPECT_EQ(panels[0].series[0].x, (std::vector<double>{0, 2, 4}));
  EXPECT_EQ(panels[0].series[0].y, (std::vector<double>{1.5, 3.25, 7}));
  EXPECT_EQ(panels[1].series[1].y, (std::vector<double>{90}));
  // The picture is PlotCurves' of the same panels.
  std::vector<CurvePanel> by_hand(2);
  by_hand[0] = {"ate_mm", {{"static", {0, 2, 4}, {1.5, 3.25, 7}}, {"breathing", {5}, {2}}}};
  by_hand[1] = {"sr5", {{"static", {0, 2, 4}, {98, 80, 40}}, {"breathing", {5}, {90}}}};
  EXPECT_EQ(cv::norm(PlotCsv(csv, options), PlotCurves(by_hand, "mm"), cv::NORM_INF), 0);
  // Without a group, one series per panel, named for its column.
  options.group.clear();
  EXPECT_EQ(CsvPanels(csv, options)[0].series.size(), 1u);
  EXPECT_EQ(CsvPanels(csv, options)[0].series[0].x.size(), 4u);
}

TEST(CsvPlot, ErrorsNameTheFileTheLineAndTheColumn) {
  testing::TempDir dir;
  const std::string csv = dir.Path("t.csv");
  CsvPlotOptions options;
  options.x = "mm";
  options.y = {"ate"};
  WriteFileAtomically(csv, "mm,ate\n1,2\n3,x\n");
  EXPECT_ERROR_MENTIONS(CsvPanels(csv, options), "t.csv", "line 3", "ate", "'x'");
  WriteFileAtomically(csv, "mm,ate\n1,2,4\n");
  EXPECT_ERROR_MENTIONS(CsvPanels(csv, options), "t.csv", "line 2", "3 cells");
  WriteFileAtomically(csv, "mm,ate\n");
  EXPECT_ERROR_MENTIONS(CsvPanels(csv, options), "t.csv", "no rows");
  options.y = {"rmse"};
  EXPECT_ERROR_MENTIONS(CsvPanels(csv, options), "t.csv", "'rmse'");
  EXPECT_ERROR_MENTIONS(CsvPanels(dir.Path("none.csv"), options), "none.csv", "cannot read");
}

}  // namespace
}  // namespace ddvnb

#pragma once
// Columns of a CSV table (a header row, then one row per point) as curves: a panel per y column, a series per
// value of a group column (or one series), points in the order of the rows. For the figures scripts make from
// the tables they write (scripts/mismatch.sh).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/curve_plot.h"

namespace ddvnb {

struct CsvPlotOptions {
  std::string x;               // the x column
  std::vector<std::string> y;  // a panel each
  std::string group;           // optional: a series per distinct value, in order of first appearance
  std::string x_label;         // default: the x column's name
};

// The panels PlotCsv draws. Error naming the file and the column for a column the header lacks, and the file,
// the line and the column for a row of another width or a cell that is not a number.
std::vector<CurvePanel> CsvPanels(const std::string& csv_path, const CsvPlotOptions& options);
cv::Mat3b PlotCsv(const std::string& csv_path, const CsvPlotOptions& options);

}  // namespace ddvnb

#include "core/csv_plot.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace ddvnb {

namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

int ColumnIndex(const std::vector<std::string>& header, const std::string& name, const std::string& path) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw Error(Cat(path, ": no column '", name, "' in the header"));
  return int(it - header.begin());
}

double Number(const std::string& cell, const std::string& path, int line, const std::string& column) {
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  if (cell.empty() || *end != '\0') throw Error(Cat(path, ": line ", line, ", column ", column, ": '", cell, "' is not a number"));
  return value;
}

}  // namespace

std::vector<CurvePanel> CsvPanels(const std::string& csv_path, const CsvPlotOptions& options) {
  if (options.y.empty()) throw Error(Cat(csv_path, ": no y column to plot"));
  std::ifstream in(csv_path);
  if (!in) throw Error(Cat(csv_path, ": cannot read"));
  std::string line;
  if (!std::getline(in, line)) throw Error(Cat(csv_path, ": empty (no header row)"));
  const std::vector<std::string> header = SplitCsvLine(line);
  const int x = ColumnIndex(header, options.x, csv_path);
  const int group = options.group.empty() ? -1 : ColumnIndex(header, options.group, csv_path);
  std::vector<int> ys;
  for (const std::string& name : options.y) ys.push_back(ColumnIndex(header, name, csv_path));
  std::vector<CurvePanel> panels(ys.size());
  for (size_t k = 0; k < ys.size(); ++k) panels[k].title = options.y[k];
  std::vector<std::string> groups;  // in order of first appearance
  int line_number = 1, rows = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() != header.size())
      throw Error(Cat(csv_path, ": line ", line_number, " has ", cells.size(), " cells, the header ", header.size()));
    const std::string name = group < 0 ? "" : cells[group];
    auto slot = std::find(groups.begin(), groups.end(), name);
    if (slot == groups.end()) {
      groups.push_back(name);
      for (CurvePanel& panel : panels) panel.series.push_back({name.empty() ? panel.title : name, {}, {}});
      slot = groups.end() - 1;
    }
    const size_t s = size_t(slot - groups.begin());
    const double x_value = Number(cells[x], csv_path, line_number, options.x);
    for (size_t k = 0; k < ys.size(); ++k) {
      panels[k].series[s].x.push_back(x_value);
      panels[k].series[s].y.push_back(Number(cells[ys[k]], csv_path, line_number, options.y[k]));
    }
    ++rows;
  }
  if (rows == 0) throw Error(Cat(csv_path, ": no rows below the header"));
  return panels;
}

cv::Mat3b PlotCsv(const std::string& csv_path, const CsvPlotOptions& options) {
  return PlotCurves(CsvPanels(csv_path, options), options.x_label.empty() ? options.x : options.x_label);
}

}  // namespace ddvnb

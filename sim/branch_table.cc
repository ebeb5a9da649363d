#include "sim/branch_table.h"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"

namespace ddvnb {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) {
    const size_t a = cell.find_first_not_of(" \t\r\""), b = cell.find_last_not_of(" \t\r\"");
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// Endpoints closer than this are the same junction.
constexpr double kJunctionToleranceMm = 0.01;

}  // namespace

AirwayTree ParseBranchTable(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") != std::string::npos) header = SplitCsv(line);
  }
  if (header.empty()) throw Error(Cat(source, ": empty branch table"));
  std::map<std::string, int> column;
  for (size_t i = 0; i < header.size(); ++i) column[header[i]] = static_cast<int>(i);
  for (const char* required : {"x1", "y1", "z1", "x2", "y2", "z2", "radius"})
    if (!column.count(required)) throw Error(Cat(source, ": missing column '", required, "' in the header"));
  const bool has_id = column.count("id"), has_parent = column.count("parent"), has_generation = column.count("generation");

  struct Row { int line; int id; int parent_id; int generation; Branch branch; };
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != header.size())
      throw Error(Cat(source, ":", line_number, ": expected ", header.size(), " columns, got ", cells.size()));
    const auto number = [&](const std::string& name) {
      const std::string& cell = cells[column.at(name)];
      double value = 0;
      const auto result = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (result.ec != std::errc() || result.ptr != cell.data() + cell.size() || !std::isfinite(value))
        throw Error(Cat(source, ":", line_number, ": column '", name, "' is not a finite number ('", cell, "')"));
      return value;
    };
    const auto integer = [&](const std::string& name) {
      const double value = number(name);
      // Within int's range too: a cell of 10^46 is a number, but no id, parent or generation.
      if (value != std::floor(value) || std::abs(value) > 1e9)
        throw Error(Cat(source, ":", line_number, ": column '", name, "' must be an integer of at most 9 digits ('",
                        cells[column.at(name)], "')"));
      return static_cast<int>(value);
    };
    Row row;
    row.line = line_number;
    row.id = has_id ? integer("id") : static_cast<int>(rows.size());
    row.parent_id = has_parent ? integer("parent") : -2;  // -2: infer
    row.generation = has_generation ? integer("generation") : -1;
    row.branch.start_mm = Eigen::Vector3d(number("x1"), number("y1"), number("z1"));
    row.branch.end_mm = Eigen::Vector3d(number("x2"), number("y2"), number("z2"));
    row.branch.radius_mm = number("radius");
    if (!(row.branch.radius_mm > 0))
      throw Error(Cat(source, ":", line_number, ": column 'radius' must be > 0 (got ", row.branch.radius_mm, ")"));
    if (!(row.branch.Length() > 0)) throw Error(Cat(source, ":", line_number, ": branch has zero length"));
    rows.push_back(row);
  }
  if (rows.empty()) throw Error(Cat(source, ": branch table has no rows"));

  std::map<int, int> row_of_id;
  for (size_t i = 0; i < rows.size(); ++i)
    if (!row_of_id.emplace(rows[i].id, static_cast<int>(i)).second)
      throw Error(Cat(source, ":", rows[i].line, ": duplicate id ", rows[i].id));
  // Parent row of each row (-1 for the trachea).
  std::vector<int> parent_row(rows.size(), -1);
  for (size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].parent_id >= 0 || (has_parent && rows[i].parent_id != -1)) {
      const auto it = row_of_id.find(rows[i].parent_id);
      if (it == row_of_id.end())
        throw Error(Cat(source, ":", rows[i].line, ": column 'parent' names no row (", rows[i].parent_id, ")"));
      parent_row[i] = it->second;
    } else {
      for (size_t j = 0; j < rows.size(); ++j)
        if (j != i && (rows[j].branch.end_mm - rows[i].branch.start_mm).norm() < kJunctionToleranceMm) parent_row[i] = int(j);
    }
    if (parent_row[i] < 0)
      throw Error(Cat(source, ":", rows[i].line, ": branch has no parent (no branch ends where it starts)"));
  }
  // Breadth-first from the trachea, so parents come before children and ids become 0..n-1.
  std::vector<std::vector<int>> children(rows.size());
  for (size_t i = 1; i < rows.size(); ++i) children[parent_row[i]].push_back(static_cast<int>(i));
  std::vector<int> order{0}, new_id(rows.size(), -1);
  new_id[0] = 0;
  for (size_t k = 0; k < order.size(); ++k)
    for (int child : children[order[k]]) {
      new_id[child] = static_cast<int>(order.size());
      order.push_back(child);
    }
  if (order.size() != rows.size()) throw Error(Cat(source, ": some branches do not connect to the trachea (row 0)"));
  AirwayTree tree;
  bool renumbered = false;
  for (size_t k = 0; k < order.size(); ++k) {
    const Row& row = rows[order[k]];
    Branch b = row.branch;
    b.id = static_cast<int>(k);
    b.parent = k == 0 ? -1 : new_id[parent_row[order[k]]];
    b.generation = row.generation >= 0 ? row.generation : (k == 0 ? 0 : tree.branches[b.parent].generation + 1);
    b.lobe = k == 0 ? "trachea" : "";
    for (int child : children[order[k]]) b.children.push_back(new_id[child]);
    renumbered |= row.id != static_cast<int>(k);
    tree.branches.push_back(b);
  }
  if (renumbered) LogInfo(Cat(source, ": branches renumbered breadth-first from the trachea (see centerline.yaml)"));
  tree.Check(source);
  return tree;
}

AirwayTree LoadBranchTable(const std::string& path) { return ParseBranchTable(ReadFile(path), path); }

}  // namespace ddvnb

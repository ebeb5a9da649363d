#include "train/training_log.h"

#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ddvnb {

namespace {
std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}
}  // namespace

void ReadTrainingLog(const std::string& path, const std::string& header, const std::string& what,
                     const std::function<void(const std::vector<std::string>&)>& read_line) {
  std::istringstream log(ReadFile(path));
  std::string line;
  std::getline(log, line);
  if (line != header) throw Error(Cat(path, ": not a ", what, " (header ", line, ")"));
  const size_t columns = SplitFields(header).size();
  for (int number = 2; std::getline(log, line); ++number) {
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() != columns) throw Error(Cat(path, ":", number, ": ", fields.size(), " fields, not ", columns));
    try {
      read_line(fields);
    } catch (const std::exception&) {  // std::invalid_argument, std::out_of_range
      throw Error(Cat(path, ":", number, ": not a log line ('", line, "')"));
    }
  }
}

}  // namespace ddvnb

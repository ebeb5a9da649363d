#pragma once
// A training's per-epoch log (OUT/train_log.csv), read back when a run resumes: a header line, then one line of
// comma-separated fields per epoch. Each trainer knows its columns; this checks the shape and names the line.
#include <functional>
#include <string>
#include <vector>

namespace ddvnb {

// Checks that `path` starts with `header`, splits every further line into fields (an empty field stays, as an
// unvalidated epoch writes it) and hands them to `read_line`. A wrong header, a line of another field count than
// the header's, or a field `read_line` cannot convert (std::stoi / std::stod throwing) is an Error naming the file
// and line; `what` names the log in the header's message ("depth training log").
void ReadTrainingLog(const std::string& path, const std::string& header, const std::string& what,
                     const std::function<void(const std::vector<std::string>& fields)>& read_line);

}  // namespace ddvnb

#pragma once
// Outputs are written to a temporary name beside the target and renamed, so an interrupted run never leaves a
// file that looks complete.
#include <functional>
#include <string>

namespace ddvnb {

// Writes `bytes` to `path` atomically; creates missing parent folders. Throws Error naming the path.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

// Calls write_to(temporary_path), then renames it to `path`; the temporary keeps `path`'s extension so writers
// that pick a format by extension work. Removes the temporary when write_to throws.
void WriteAtomically(const std::string& path, const std::function<void(const std::string& temporary_path)>& write_to);

// Reads a whole file; throws Error naming the path when it cannot.
std::string ReadFile(const std::string& path);

}  // namespace ddvnb

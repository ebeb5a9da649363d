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

// The file ddvnb writes last into an output folder: the command that wrote it and every file it holds.
inline constexpr const char* kOutputMarker = ".ddvnb-output";

// The same for an output folder: calls write_to(temporary_folder), a hidden sibling of `path`, writes the marker
// into it, and replaces `path` with it, so that an interrupted run leaves no folder at `path` that looks complete
// and a second run leaves nothing of the first (cases or frames it no longer writes). `path` must be missing,
// empty, or a finished output of `command` holding nothing but the files its marker lists: a folder the project did
// not mark, or that holds a file it did not write, is refused, never deleted. Removes the temporary when write_to
// throws, and earlier runs' temporaries of `path` whose process is gone. Throws Error naming the path.
void WriteFolderAtomically(const std::string& path, const std::string& command,
                           const std::function<void(const std::string& temporary_folder)>& write_to);

// Reads a whole file; throws Error naming the path when it cannot.
std::string ReadFile(const std::string& path);

}  // namespace ddvnb

#pragma once
// A command never writes over what it reads: an output that is one of its inputs, that would replace or delete
// one, or that lies inside a folder it reads frames or depth maps from is refused before anything is read.
#include <string>
#include <vector>

namespace ddvnb {

// What a command reads, as the user named it (flag and path). A folder input is one the command reads frames,
// depth maps or nets from: nothing may be written inside it.
struct CommandInput {
  std::string flag;  // "--gt"
  std::string path;  // empty or missing: nothing to overwrite (skipped)
};

// Throws Error naming both flags unless writing the file `out` leaves every input as it is: `out` is no input
// file (nor the same file under another name or through a link), and lies inside no input folder.
void CheckOutputFile(const std::string& out_flag, const std::string& out, const std::vector<CommandInput>& inputs);

// The same for an output folder that a run replaces whole: besides, no input lies inside it.
void CheckOutputFolder(const std::string& out_flag, const std::string& out, const std::vector<CommandInput>& inputs);

}  // namespace ddvnb

#include "core/input_guard.h"

#include <filesystem>

#include "core/error.h"

namespace ddvnb {
namespace fs = std::filesystem;
namespace {

// The path with links and "." / ".." resolved as far as it exists, so two names of one file compare equal.
fs::path Resolved(const std::string& path) {
  std::error_code ec;
  fs::path resolved = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) resolved = fs::absolute(path).lexically_normal();
  if (!resolved.has_filename()) resolved = resolved.parent_path();  // "dir/" is "dir"
  return resolved;
}

// Whether `inner` is `outer` or lies below it.
bool Within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

// `input` exists; `out` may not yet.
bool SameFile(const std::string& out, const std::string& input) {
  std::error_code ec;
  return fs::exists(out, ec) ? fs::equivalent(out, input, ec) : false;  // hard links and symbolic ones too
}

void Check(const std::string& out_flag, const std::string& out, const std::vector<CommandInput>& inputs,
           bool replaced_whole) {
  const fs::path output = Resolved(out);
  for (const CommandInput& input : inputs) {
    std::error_code ec;
    if (input.path.empty() || !fs::exists(input.path, ec)) continue;  // nothing there to overwrite
    const fs::path read = Resolved(input.path);
    const std::string both = Cat(out_flag, " ", out, " and ", input.flag, " ", input.path);
    if (SameFile(out, input.path)) throw Error(Cat(both, ": the output would overwrite the input; write elsewhere"));
    if (fs::is_directory(read) && Within(output, read))
      throw Error(Cat(both, ": the output lies inside a folder the command reads; write elsewhere"));
    if (replaced_whole && Within(read, output))
      throw Error(Cat(both, ": the input lies inside the output folder, which a run replaces whole; write elsewhere"));
  }
}

}  // namespace

void CheckOutputFile(const std::string& out_flag, const std::string& out, const std::vector<CommandInput>& inputs) {
  Check(out_flag, out, inputs, /*replaced_whole=*/false);
}

void CheckOutputFolder(const std::string& out_flag, const std::string& out, const std::vector<CommandInput>& inputs) {
  Check(out_flag, out, inputs, /*replaced_whole=*/true);
}

}  // namespace ddvnb

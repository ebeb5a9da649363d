#include "nets/checkpoint.h"

#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ddvnb {
namespace {
constexpr const char* kArchitectureKey = "ddvnb_architecture";
}

void SaveArchive(torch::serialize::OutputArchive& archive, const std::string& path) {
  // Through memory: an archive saved to a file records that file's name (here the temporary one, with the process
  // id) inside it, so the same net saved twice was not the same bytes, and results kept by the nets' checksums
  // looked stale.
  std::ostringstream bytes;
  archive.save_to(bytes);
  WriteFileAtomically(path, bytes.str());
}

void LoadArchive(torch::serialize::InputArchive& archive, const std::string& path) {
  // LibTorch's message for a missing file is an fopen errno; say it plainly.
  if (!std::filesystem::is_regular_file(path)) throw Error(Cat(path, ": no such checkpoint file"));
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw Error(Cat(path, ": not a readable checkpoint (", std::string(e.what_without_backtrace()).substr(0, 120), ")"));
  }
}

void SaveNet(torch::nn::Module& net, const std::string& architecture, const std::string& path) {
  torch::serialize::OutputArchive archive;
  net.save(archive);
  archive.write(kArchitectureKey, c10::IValue(architecture));
  SaveArchive(archive, path);
}

std::string CheckpointArchitecture(const std::string& path) {
  torch::serialize::InputArchive archive;
  LoadArchive(archive, path);
  c10::IValue value;
  if (!archive.try_read(kArchitectureKey, value) || !value.isString())
    throw Error(Cat(path, ": checkpoint records no architecture (not written by ddvnb?)"));
  return value.toStringRef();
}

void LoadNet(torch::nn::Module& net, const std::string& architecture, const std::string& path) {
  torch::serialize::InputArchive archive;
  LoadArchive(archive, path);
  c10::IValue value;
  if (!archive.try_read(kArchitectureKey, value) || !value.isString())
    throw Error(Cat(path, ": checkpoint records no architecture (not written by ddvnb?)"));
  if (value.toStringRef() != architecture)
    throw Error(Cat(path, ": checkpoint is a ", value.toStringRef(), ", expected a ", architecture));
  try {
    net.load(archive);
  } catch (const c10::Error& e) {
    throw Error(Cat(path, ": checkpoint does not fit ", architecture, " (",
                    std::string(e.what_without_backtrace()).substr(0, 120), ")"));
  }
}

}  // namespace ddvnb

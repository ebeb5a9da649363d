#include "nets/checkpoint.h"

#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"

namespace ddvnb {
namespace {
constexpr const char* kArchitectureKey = "ddvnb_architecture";

uint64_t LittleEndian(const std::string& bytes, size_t at, int width) {
  uint64_t value = 0;
  for (int i = width - 1; i >= 0; --i) value = value << 8 | static_cast<unsigned char>(bytes[at + i]);
  return value;
}

// The CRC-32 of a record's content: `length` bytes at `data`, stored as they are or deflated (the archive's code
// records are) into `size` bytes; a deflated stream that does not inflate to `size` bytes gets a CRC no record has.
uint64_t RecordCrc(const char* data, uint64_t length, bool deflated, uint64_t size) {
  const auto crc_of = [](uLong crc, const char* bytes, uint64_t n) {
    for (uint64_t done = 0; done < n;) {
      const uInt chunk = static_cast<uInt>(std::min<uint64_t>(n - done, 1u << 30));
      crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes + done), chunk);
      done += chunk;
    }
    return crc;
  };
  if (!deflated) return crc_of(crc32(0, nullptr, 0), data, length);
  z_stream stream{};
  if (inflateInit2(&stream, -MAX_WBITS) != Z_OK) return ~uint64_t(0);
  std::vector<char> out(1 << 16);
  uLong crc = crc32(0, nullptr, 0);
  uint64_t inflated = 0;
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
  stream.avail_in = static_cast<uInt>(std::min<uint64_t>(length, 1u << 30));
  int status = Z_OK;
  while (status == Z_OK) {
    stream.next_out = reinterpret_cast<Bytef*>(out.data());
    stream.avail_out = static_cast<uInt>(out.size());
    status = inflate(&stream, Z_NO_FLUSH);
    const uint64_t produced = out.size() - stream.avail_out;
    crc = crc_of(crc, out.data(), produced);
    inflated += produced;
    if (status == Z_OK && produced == 0 && stream.avail_in == 0) break;  // the input ended early
  }
  inflateEnd(&stream);
  return status == Z_STREAM_END && inflated == size ? crc : ~uint64_t(0);
}

}  // namespace

void VerifyArchiveChecksums(const std::string& bytes, const std::string& path) {
  const auto bad = [&](const std::string& why) { return Error(Cat(path, ": damaged checkpoint (", why, ")")); };
  const auto need = [&](uint64_t at, uint64_t size, const char* what) {
    if (at > bytes.size() || bytes.size() - at < size) throw bad(Cat("truncated: ", what, " runs past the end"));
  };
  // The end-of-central-directory record: the last one within a comment's reach (64 KiB) of the end.
  if (bytes.size() < 22) throw bad("too short to be an archive");
  size_t eocd = std::string::npos;
  for (size_t at = bytes.size() - 22 + 1; at-- > 0 && bytes.size() - at <= 22 + 65535;)
    if (LittleEndian(bytes, at, 4) == 0x06054b50) {
      eocd = at;
      break;
    }
  if (eocd == std::string::npos) throw bad("no zip directory: not a LibTorch archive");
  uint64_t entries = LittleEndian(bytes, eocd + 10, 2), directory = LittleEndian(bytes, eocd + 16, 4);
  if ((entries == 0xffff || directory == 0xffffffff) && eocd >= 20 && LittleEndian(bytes, eocd - 20, 4) == 0x07064b50) {
    const uint64_t record = LittleEndian(bytes, eocd - 20 + 8, 8);  // zip64 end of central directory
    need(record, 56, "the zip64 directory record");
    if (LittleEndian(bytes, record, 4) != 0x06064b50) throw bad("no zip64 directory record");
    entries = LittleEndian(bytes, record + 32, 8);
    directory = LittleEndian(bytes, record + 48, 8);
  }
  uint64_t at = directory;
  for (uint64_t e = 0; e < entries; ++e) {
    need(at, 46, "the zip directory");
    if (LittleEndian(bytes, at, 4) != 0x02014b50) throw bad(Cat("zip directory entry ", e, " is malformed"));
    const uint64_t method = LittleEndian(bytes, at + 10, 2), crc = LittleEndian(bytes, at + 16, 4);
    uint64_t size = LittleEndian(bytes, at + 24, 4), local = LittleEndian(bytes, at + 42, 4);
    const uint64_t name_length = LittleEndian(bytes, at + 28, 2), extra_length = LittleEndian(bytes, at + 30, 2),
                   comment_length = LittleEndian(bytes, at + 32, 2);
    need(at + 46, name_length + extra_length + comment_length, "the zip directory");
    const std::string name = bytes.substr(at + 46, name_length);
    // Sizes and offsets past 4 GiB live in the zip64 extra field, in this order, where the 32-bit field is full.
    uint64_t compressed = LittleEndian(bytes, at + 20, 4);
    const bool wide_size = size == 0xffffffff, wide_compressed = compressed == 0xffffffff,
               wide_local = local == 0xffffffff;
    for (uint64_t x = at + 46 + name_length; x + 4 <= at + 46 + name_length + extra_length;) {
      const uint64_t id = LittleEndian(bytes, x, 2), length = LittleEndian(bytes, x + 2, 2);
      if (id == 0x0001) {
        uint64_t field = x + 4;
        if (wide_size) size = LittleEndian(bytes, field, 8), field += 8;
        if (wide_compressed) compressed = LittleEndian(bytes, field, 8), field += 8;
        if (wide_local) local = LittleEndian(bytes, field, 8);
      }
      x += 4 + length;
    }
    need(local, 30, "a record header");
    if (LittleEndian(bytes, local, 4) != 0x04034b50) throw bad(Cat(name, "'s record header is malformed"));
    const uint64_t data = local + 30 + LittleEndian(bytes, local + 26, 2) + LittleEndian(bytes, local + 28, 2);
    if (method != 0 && method != 8) throw bad(Cat(name, " is packed by method ", method, ": not a LibTorch archive"));
    need(data, method == 0 ? size : compressed, name.c_str());
    // LibTorch reads its archives without checking these CRCs, so a weight changed on disk would load and run.
    if (RecordCrc(bytes.data() + data, method == 0 ? size : compressed, method == 8, size) != crc)
      throw bad(Cat(name, " fails its checksum: the file changed after it was written"));
    at += 46 + name_length + extra_length + comment_length;
  }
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
  const std::string bytes = ReadFile(path);
  VerifyArchiveChecksums(bytes, path);
  try {
    // To the CPU, whatever device wrote it: a GPU-trained net opens on a CPU-only LibTorch, and each caller moves
    // what it loaded to its own device (a net's to(), MoveAdamState).
    archive.load_from(bytes.data(), bytes.size(), torch::Device(torch::kCPU));
  } catch (const c10::Error& e) {
    throw Error(Cat(path, ": not a readable checkpoint (", std::string(e.what_without_backtrace()).substr(0, 120), ")"));
  }
}

namespace {

// A net's weights and the architecture they fit, in `archive`.
void PutNet(torch::serialize::OutputArchive& archive, torch::nn::Module& net, const std::string& architecture) {
  net.save(archive);
  archive.write(kArchitectureKey, c10::IValue(architecture));
}

std::string RecordedArchitecture(torch::serialize::InputArchive& archive, const std::string& where) {
  c10::IValue value;
  if (!archive.try_read(kArchitectureKey, value) || !value.isString())
    throw Error(Cat(where, ": checkpoint records no architecture (not written by ddvnb?)"));
  return value.toStringRef();
}

void TakeNet(torch::serialize::InputArchive& archive, torch::nn::Module& net, const std::string& architecture,
             const std::string& where) {
  const std::string recorded = RecordedArchitecture(archive, where);
  if (recorded != architecture) throw Error(Cat(where, ": checkpoint is a ", recorded, ", expected a ", architecture));
  try {
    net.load(archive);
  } catch (const c10::Error& e) {
    throw Error(Cat(where, ": checkpoint does not fit ", architecture, " (",
                    std::string(e.what_without_backtrace()).substr(0, 120), ")"));
  }
}

}  // namespace

void MoveAdamState(torch::optim::Adam& adam, torch::Device device) {
  for (auto& entry : adam.state()) {
    auto& state = static_cast<torch::optim::AdamParamState&>(*entry.second);
    state.exp_avg(state.exp_avg().to(device));
    state.exp_avg_sq(state.exp_avg_sq().to(device));
    if (state.max_exp_avg_sq().defined()) state.max_exp_avg_sq(state.max_exp_avg_sq().to(device));
  }
}

void SaveNet(torch::nn::Module& net, const std::string& architecture, const std::string& path) {
  torch::serialize::OutputArchive archive;
  PutNet(archive, net, architecture);
  SaveArchive(archive, path);
}

std::string CheckpointArchitecture(const std::string& path) {
  torch::serialize::InputArchive archive;
  LoadArchive(archive, path);
  return RecordedArchitecture(archive, path);
}

void LoadNet(torch::nn::Module& net, const std::string& architecture, const std::string& path) {
  torch::serialize::InputArchive archive;
  LoadArchive(archive, path);
  TakeNet(archive, net, architecture, path);
}

void WriteNet(torch::serialize::OutputArchive& archive, const std::string& key, torch::nn::Module& net,
              const std::string& architecture) {
  torch::serialize::OutputArchive sub;
  PutNet(sub, net, architecture);
  archive.write(key, sub);
}

bool ReadNet(torch::serialize::InputArchive& archive, const std::string& key, torch::nn::Module& net,
             const std::string& architecture, const std::string& path) {
  torch::serialize::InputArchive sub;
  if (!archive.try_read(key, sub)) return false;
  TakeNet(sub, net, architecture, Cat(path, " (", key, ")"));
  return true;
}

}  // namespace ddvnb

#include "core/atomic_file.hpp"

#include <atomic>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "core/error.hpp"

namespace granpen {
namespace {

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  return tmp;
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), tmp_(temporary_sibling(path_)) {
  const auto parent = path_.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw FileError("cannot write '" + path_.string() + "': folder '" + parent.string() +
                    "' does not exist");
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw FileError("cannot write '" + path_.string() + "'");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw FileError("write to '" + path_.string() + "' failed");
  out_.close();
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw FileError("cannot move '" + tmp_.string() + "' to '" + path_.string() +
                          "': " + ec.message());
  committed_ = true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace granpen

#include "core/atomic_file.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <mutex>
#include <set>
#include <sstream>
#include <system_error>

#include "core/error.hpp"

namespace granpen {
namespace {

constexpr std::string_view kTemporaryPrefix = ".granpen-tmp.";
// Keeps "<prefix><pid>.<n>.<name>" within the 255-byte file name limit of common filesystems.
constexpr std::size_t kMaxNameInTemporary = 200;


}  // namespace

std::string quoted(const std::filesystem::path& p) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "'" + s + "'".
  std::string out(1, '\'');
  out.append(p.string()).push_back('\'');
  return out;
}

const char* file_type_name(std::filesystem::file_type t) {
  using std::filesystem::file_type;
  switch (t) {
    case file_type::regular: return "a regular file";
    case file_type::directory: return "a folder";
    case file_type::symlink: return "a symbolic link (not followed)";
    case file_type::block: return "a block device";
    case file_type::character: return "a character device";
    case file_type::fifo: return "a FIFO (named pipe)";
    case file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

namespace {

// The pid in a temporary's name, or 0 if `name` is not one.
long temporary_pid(std::string_view name) {
  if (name.substr(0, kTemporaryPrefix.size()) != kTemporaryPrefix) return 0;
  name.remove_prefix(kTemporaryPrefix.size());
  long pid = 0;
  const auto [p, ec] = std::from_chars(name.data(), name.data() + name.size(), pid);
  if (ec != std::errc() || p == name.data() || p == name.data() + name.size() || *p != '.') return 0;
  std::string_view rest(p + 1, static_cast<std::size_t>(name.data() + name.size() - (p + 1)));
  unsigned long n = 0;
  const auto [q, ec2] = std::from_chars(rest.data(), rest.data() + rest.size(), n);
  if (ec2 != std::errc() || q == rest.data() || q == rest.data() + rest.size() || *q != '.') return 0;
  return pid;
}

bool process_gone(long pid) { return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH; }

// Each folder is swept once per process, at its first write.
void sweep_once(const std::filesystem::path& dir) {
  static std::mutex mutex;
  static std::set<std::string> swept;
  const std::lock_guard<std::mutex> lock(mutex);
  if (swept.insert(dir.lexically_normal().string()).second) remove_stale_temporaries(dir);
}

}  // namespace

void require_writable_target(const std::filesystem::path& path, std::string_view what) {
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw FileError(std::string(what) + " " + quoted(path) + ": " + ec.message());
  const auto t = st.type();
  if (t == std::filesystem::file_type::not_found || t == std::filesystem::file_type::regular) return;
  throw FileError(std::string(what) + " " + quoted(path) + " is " + file_type_name(t) +
                  ", not a regular file; granpen writes only regular files");
}

bool is_temporary_name(std::string_view name) { return temporary_pid(name) > 0; }

std::filesystem::path temporary_sibling(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  sweep_once(dir);
  std::string name = path.filename().string().substr(0, kMaxNameInTemporary);
  return path.parent_path() / (std::string(kTemporaryPrefix) + std::to_string(::getpid()) + "." +
                               std::to_string(counter++) + "." + name);
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  std::size_t removed = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const long pid = temporary_pid(name);
    if (pid <= 0 || pid == static_cast<long>(::getpid()) || !process_gone(pid)) continue;
    std::error_code e2;
    if (!std::filesystem::is_regular_file(it->symlink_status(e2))) continue;
    if (std::filesystem::remove(it->path(), e2)) ++removed;
  }
  return removed;
}

AtomicFile::AtomicFile(std::filesystem::path path, std::string_view what)
    : path_(std::move(path)), what_(what) {
  require_writable_target(path_, what_);
  const auto parent = path_.parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw FileError("cannot write " + quoted(path_) + ": folder " + quoted(parent) +
                    (std::filesystem::exists(std::filesystem::symlink_status(parent, ec))
                         ? " is not a folder"
                         : " does not exist"));
  tmp_ = temporary_sibling(path_);
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw FileError("cannot write " + quoted(path_));
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::finish() {
  if (!out_.is_open()) return;
  out_.flush();
  if (!out_) throw FileError("write to " + quoted(path_) + " failed");
  out_.close();
  if (!out_) throw FileError("write to " + quoted(path_) + " failed");
}

void AtomicFile::commit() {
  finish();
  require_writable_target(path_, what_);  // it may have been replaced since the start
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw FileError("cannot move " + quoted(tmp_) + " to " + quoted(path_) + ": " + ec.message());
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

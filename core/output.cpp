#include "core/output.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <system_error>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace granpen {
namespace {

std::string errno_text(int err) { return std::error_code(err, std::generic_category()).message(); }

void require_folder_of(const std::filesystem::path& p, std::string_view what) {
  const auto parent = p.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  if (std::filesystem::is_directory(parent, ec)) return;
  const bool exists = std::filesystem::exists(std::filesystem::symlink_status(parent, ec));
  throw FileError("cannot write " + std::string(what) + " " + quoted(p) + ": folder " +
                  quoted(parent) + (exists ? " is not a folder" : " does not exist"));
}

}  // namespace

bool is_stdout_path(const std::filesystem::path& p) { return p == "-"; }

FileIdentity file_identity(const std::filesystem::path& p) {
  FileIdentity k;
  std::error_code ec;
  // absolute() first: weakly_canonical leaves a relative path whose first part does not exist
  // relative ("c.csv" and "./c.csv" would differ).
  k.resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
  if (ec) throw FileError("cannot resolve " + quoted(p) + ": " + ec.message());
  struct stat st {};
  if (::stat(p.c_str(), &st) == 0) {
    k.exists = true;
    k.device = static_cast<std::uint64_t>(st.st_dev);
    k.inode = static_cast<std::uint64_t>(st.st_ino);
  }
  return k;
}

bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  return file_identity(a) == file_identity(b);
}

void require_safe_file_name(std::string_view name, std::string_view what) {
  std::string problem;
  if (name.empty()) problem = "it is empty";
  else if (name == "." || name == "..") problem = "it is '" + std::string(name) + "'";
  else if (name.find('/') != std::string_view::npos) problem = "it contains '/'";
  else if (name.find('\\') != std::string_view::npos) problem = "it contains '\\'";
  else if (name.find("..") != std::string_view::npos) problem = "it contains '..'";
  else if (std::any_of(name.begin(), name.end(),
                       [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    problem = "it contains a control character";
  if (problem.empty()) return;
  std::string shown;
  for (const char c : name)
    shown += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  throw InputError(std::string(what) + " '" + shown + "' cannot be part of a file name: " + problem +
                   " (it names files inside the output folder; use letters, digits, '_', '-', '.')");
}

FolderLock::FolderLock(const std::filesystem::path& dir, std::string_view what)
    : file_(dir / kFileName) {
  const std::string where = std::string(what) + " " + quoted(dir);
  // The previous owner removes the lock file when it releases the lock: if the file we
  // locked is no longer the one under the name, open the new one.
  for (int attempt = 0; attempt < 64; ++attempt) {
    const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0) throw FileError("cannot lock " + where + ": " + errno_text(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      if (err != EWOULDBLOCK) throw FileError("cannot lock " + where + ": " + errno_text(err));
      std::string pid(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      throw FileError(where + " is in use by another granpen run (pid " +
                      (pid.empty() ? std::string("not yet recorded") : pid) +
                      "); wait for it to end or choose another folder");
    }
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::stat(file_.c_str(), &named) == 0 &&
        held.st_dev == named.st_dev && held.st_ino == named.st_ino) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) != 0 ||
          ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
        const int err = errno;
        ::close(fd);
        throw FileError("cannot lock " + where + ": " + errno_text(err));
      }
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw FileError("cannot lock " + where + ": the lock file keeps changing");
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(file_.c_str());
  ::close(fd_);
}

std::vector<std::filesystem::path> create_folder(const std::filesystem::path& dir,
                                                 std::string_view what) {
  const std::string w(what);
  std::error_code ec;
  const auto st = std::filesystem::status(dir, ec);  // a link to a folder is a folder
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw FileError(w + " " + quoted(dir) + ": " + ec.message());
  if (std::filesystem::exists(st)) {
    if (std::filesystem::is_directory(st)) return {};
    throw FileError(w + " " + quoted(dir) + " is " + file_type_name(st.type()) + ", not a folder");
  }
  std::vector<std::filesystem::path> missing;
  for (auto p = dir; !p.empty(); p = p.parent_path()) {
    std::error_code e2;
    if (std::filesystem::exists(std::filesystem::symlink_status(p, e2))) break;
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  std::filesystem::create_directories(dir, ec);
  if (ec) throw FileError("cannot create " + w + " " + quoted(dir) + ": " + ec.message());
  return {missing.rbegin(), missing.rend()};
}

void remove_empty_folders(const std::vector<std::filesystem::path>& created) {
  std::error_code ec;
  for (auto it = created.rbegin(); it != created.rend(); ++it)
    std::filesystem::remove(*it, ec);  // refused when not empty: it (and its parents) stay
}

OutputFolder::OutputFolder(std::filesystem::path dir, std::string what) : dir_(std::move(dir)) {
  if (dir_.empty() || is_stdout_path(dir_))
    throw FileError(what + " " + quoted(dir_) + ": an output folder cannot be standard output or "
                    "empty; give a folder name");
  created_ = create_folder(dir_, what);
  try {
    lock_ = std::make_unique<FolderLock>(dir_, what);
  } catch (...) {
    remove_empty_folders(created_);
    throw;
  }
  // Locked: no other granpen writes here now, so the temporaries of ended processes anywhere
  // below (a killed run's checkpoint, a DEM run folder of a study) can go.
  remove_stale_temporaries(dir_);
  std::error_code ec;
  for (std::filesystem::recursive_directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code e2;
    if (it->is_directory(e2) && !it->is_symlink(e2)) remove_stale_temporaries(it->path());
  }
}

OutputFolder::~OutputFolder() {
  lock_.reset();
  // What a failed command left in the folder (a checkpoint, DEM runs a later run reuses)
  // stays, and so does the folder.
  if (!keep_) remove_empty_folders(created_);
}

OutputSet::OutputSet() = default;

OutputSet::~OutputSet() {
  outputs_.clear();  // an AtomicFile not committed removes its temporary
  std::error_code ec;
  for (const auto& s : scratch_) std::filesystem::remove(s, ec);
  if (!committed_) remove_empty_folders(created_folders_);
  release_stdout();
}

const std::filesystem::path& OutputSet::folder(const std::filesystem::path& dir, std::string_view what) {
  if (is_stdout_path(dir))
    throw FileError(std::string(what) + " '-': standard output cannot hold a folder of files");
  for (auto& f : create_folder(dir, what)) created_folders_.push_back(std::move(f));
  return dir;
}

void OutputSet::input(const std::filesystem::path& p, std::string_view what) {
  if (p.empty() || is_stdout_path(p)) return;
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return;  // a built-in name ("angular"), or refused on reading
  inputs_.push_back({p, std::string(what), file_identity(p)});
}

void OutputSet::declare(const std::filesystem::path& p, std::string_view what, bool allow_stdout) {
  if (p.empty()) return;
  const std::string w(what);
  if (is_stdout_path(p)) {
    if (!allow_stdout)
      throw FileError(w + " '-': this output cannot go to standard output; give a file name");
    for (const auto& o : outputs_)
      if (is_stdout_path(o.path)) {
        if (o.what == w) return;
        throw FileError(w + " '-' and " + o.what + " '-' both write to standard output; give one "
                        "of them a file name");
      }
    outputs_.push_back({p, w, {}, nullptr});
    claim_stdout();
    return;
  }
  require_writable_target(p, w);
  const FileIdentity key = file_identity(p);
  for (const auto& o : outputs_) {
    if (is_stdout_path(o.path) || !(o.key == key)) continue;
    if (o.path == p && o.what == w) return;  // declared again
    throw FileError(w + " " + quoted(p) + " is the same file as " + o.what + " " + quoted(o.path) +
                    "; give each output a file of its own");
  }
  for (const auto& i : inputs_)
    if (i.key == key)
      throw FileError(w + " " + quoted(p) + " is the input " + i.what + " " + quoted(i.path) +
                      "; granpen does not overwrite its inputs");
  require_folder_of(p, w);
  outputs_.push_back({p, w, key, nullptr});
}

OutputSet::Output& OutputSet::find_or_declare(const std::filesystem::path& p) {
  for (auto& o : outputs_)
    if (o.path == p) return o;
  declare(p, "output file");
  for (auto& o : outputs_)
    if (o.path == p) return o;
  throw FileError("cannot write " + quoted(p));  // not reached: declare() added it or threw
}

void OutputSet::write(const std::filesystem::path& p, std::string_view content) {
  Output& o = find_or_declare(p);
  if (is_stdout_path(o.path)) {
    stdout_data_->append(content);
    return;
  }
  o.file = std::make_unique<AtomicFile>(o.path, o.what);
  o.file->stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  o.file->finish();
}

std::filesystem::path OutputSet::reserve(const std::filesystem::path& p) {
  Output& o = find_or_declare(p);
  if (is_stdout_path(o.path)) throw FileError("cannot reserve standard output for a program");
  o.file = std::make_unique<AtomicFile>(o.path, o.what);
  o.file->finish();
  return o.file->temporary();
}

std::filesystem::path OutputSet::scratch(const std::filesystem::path& p) {
  scratch_.push_back(temporary_sibling(p));
  return scratch_.back();
}

void OutputSet::commit() {
  if (committed_) return;
  for (const auto& o : outputs_)
    if (o.file) require_writable_target(o.path, o.what);
  for (auto& o : outputs_)
    if (o.file) o.file->commit();
  if (stdout_data_ && saved_stdout_ >= 0) {
    const char* data = stdout_data_->data();
    std::size_t left = stdout_data_->size();
    while (left > 0) {
      const ssize_t n = ::write(saved_stdout_, data, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw FileError("write to standard output failed: " + errno_text(errno));
      data += n;
      left -= static_cast<std::size_t>(n);
    }
  }
  committed_ = true;
}

void OutputSet::claim_stdout() {
  if (saved_stdout_ >= 0) return;
  std::cout.flush();
  std::fflush(stdout);
  saved_stdout_ = ::dup(1);
  if (saved_stdout_ < 0) throw FileError("cannot use standard output: " + errno_text(errno));
  ::dup2(2, 1);
  stdout_data_.emplace();
}

void OutputSet::release_stdout() {
  if (saved_stdout_ < 0) return;
  std::cout.flush();
  std::fflush(stdout);
  ::dup2(saved_stdout_, 1);
  ::close(saved_stdout_);
  saved_stdout_ = -1;
}

}  // namespace granpen

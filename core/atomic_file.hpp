#pragma once
// The lowest level of granpen's output layer (core/output.hpp builds on it). Every file is
// written to a temporary sibling and renamed into place, so a failed or interrupted run never
// leaves a half-written file under the final name. Only regular files are written: an existing
// target that is a folder, device, FIFO, socket or symbolic link is refused, never replaced.
// Temporaries are named ".granpen-tmp.<pid>.<n>.<name>"; the first write into a folder removes
// those of processes that no longer run (left by a kill -9).
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace granpen {

/// Throws FileError unless `path` is absent or a regular file (a symbolic link is not followed
/// and refused). `what` names it in the message ("--out", "output file").
void require_writable_target(const std::filesystem::path& path, std::string_view what = "output file");

/// The path in single quotes, for messages.
std::string quoted(const std::filesystem::path& p);

/// "a folder", "a FIFO (named pipe)", ... for messages.
const char* file_type_name(std::filesystem::file_type t);

/// The temporary sibling a write of `path` uses (unique in this process).
std::filesystem::path temporary_sibling(const std::filesystem::path& path);

/// Whether `name` (a file name, no folder) is one of granpen's temporaries.
bool is_temporary_name(std::string_view name);

/// Removes the temporaries in `dir` whose process no longer runs; returns how many.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
/// Throws FileError naming the path if the folder is missing, the target is not a regular
/// file or the write fails.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// A file being written: stream into `stream()`, then `commit()` renames it into place.
/// Destroyed without commit (an exception on the way), it removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path, std::string_view what = "output file");
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ofstream& stream() { return out_; }
  /// Flushes and closes the temporary; throws FileError if a write failed.
  void finish();
  /// finish(), then renames the temporary into place.
  void commit();
  [[nodiscard]] const std::filesystem::path& temporary() const { return tmp_; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::string what_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Reads a whole text file; throws FileError naming the path if it cannot be opened.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace granpen

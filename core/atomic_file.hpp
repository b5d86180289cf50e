#pragma once
// Output files are written to a temporary sibling and renamed into place, so a failed or
// interrupted run never leaves a half-written file under the final name.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace granpen {

/// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
/// Throws FileError naming the path if the folder is missing or the write fails.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// A file being written: stream into `stream()`, then `commit()` renames it into place.
/// Destroyed without commit (an exception on the way), it removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ofstream& stream() { return out_; }
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Reads a whole text file; throws FileError naming the path if it cannot be opened.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace granpen

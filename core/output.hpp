#pragma once
// granpen's output layer: every file a command writes goes through here (or, for files written
// while a long run goes on, such as DEM checkpoints, through write_file_atomic beneath it).
//  - OutputSet: the files of one command, staged as temporaries and renamed together at the
//    end, so a command that fails writes nothing and changes no old file. "-" is standard
//    output. An output that is an input or another output is refused before anything is
//    written; so is a target that exists and is not a regular file.
//  - OutputFolder: an output folder, created if missing (and removed again if the command
//    fails before putting anything in it), locked for the run so a second granpen writing
//    into the same folder stops at once, naming the first one's pid.
//  - require_safe_file_name: a name read from a file (case, study) that becomes part of a
//    file name must stay one plain path component, inside its output folder.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace granpen {

class AtomicFile;

/// Whether `p` is "-" (standard output).
bool is_stdout_path(const std::filesystem::path& p);

/// What identifies a file: device and inode while it exists (so hard links match), else its
/// resolved path. Throws FileError naming the path if it cannot be resolved (a loop of links).
struct FileIdentity {
  std::filesystem::path resolved;
  bool exists = false;
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  [[nodiscard]] bool operator==(const FileIdentity& o) const {
    return exists && o.exists ? device == o.device && inode == o.inode : resolved == o.resolved;
  }
};
FileIdentity file_identity(const std::filesystem::path& p);

/// Whether `a` and `b` name the same file (after ".", "..", symbolic links and hard links).
/// Throws FileError naming the path if one cannot be resolved (a loop of links, ...).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);

/// Throws InputError unless `name` can be one component of a file name: not empty, not "." or
/// "..", no "/" or "\", no ".." inside, no control characters. `what` names it in the message
/// ("case name in study.toml").
void require_safe_file_name(std::string_view name, std::string_view what);

/// An exclusive lock on a folder (flock on DIR/.granpen.lock, which holds the owner's pid),
/// held while the object lives; the lock file is removed on release.
class FolderLock {
 public:
  /// Throws FileError naming the folder and the pid of the process that holds it.
  explicit FolderLock(const std::filesystem::path& dir, std::string_view what = "output folder");
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  static constexpr const char* kFileName = ".granpen.lock";

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

/// Creates `dir` and its missing parents; returns those it created, outermost first. Throws
/// FileError naming `what` if `dir` (or a parent) exists and is not a folder, or cannot be
/// resolved.
std::vector<std::filesystem::path> create_folder(const std::filesystem::path& dir, std::string_view what);

/// Removes the folders of `created` (each before its subfolders) that are empty, innermost
/// first.
void remove_empty_folders(const std::vector<std::filesystem::path>& created);

/// An output folder for one command. Refuses "-", an existing file that is not a folder and
/// an unresolvable path; creates the folder (and missing parents) if needed; locks it; removes
/// the temporaries of ended processes in it and its subfolders. If the command ends without
/// keep() (an error), folders it created are removed again when empty.
class OutputFolder {
 public:
  OutputFolder(std::filesystem::path dir, std::string what);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder();

  [[nodiscard]] const std::filesystem::path& path() const { return dir_; }
  /// The command succeeded (or stopped with a checkpoint): the folder stays.
  void keep() { keep_ = true; }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> created_;  // deepest last
  std::unique_ptr<FolderLock> lock_;
  bool keep_ = false;
};

/// The files one command writes, committed together. declare() checks a target as soon as it
/// is known; write() stages the content in a temporary next to the target; commit() renames
/// every temporary into place and writes what goes to standard output. Destroyed without
/// commit, it removes its temporaries and no target changes.
///
/// While an output is standard output ("-"), whatever the program prints to standard output
/// goes to standard error instead, so the data on standard output stay clean.
class OutputSet {
 public:
  OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();

  /// An input of the command: no output may be the same file. Ignores "", "-" and a path
  /// that does not exist (a built-in material name).
  void input(const std::filesystem::path& p, std::string_view what);
  /// Checks an output named by `what` ("--out"): "-" (unless !allow_stdout), absent or a
  /// regular file, not an input, not another output, in an existing folder. Ignores "".
  void declare(const std::filesystem::path& p, std::string_view what, bool allow_stdout = true);
  /// Stages `content` for `p` (declared now if it was not).
  void write(const std::filesystem::path& p, std::string_view content);
  /// A temporary for `p` that another program fills (gnuplot's SVG); renamed at commit.
  std::filesystem::path reserve(const std::filesystem::path& p);
  /// A temporary next to `p` that is always removed, never renamed.
  std::filesystem::path scratch(const std::filesystem::path& p);
  /// Creates the folder `dir` (and missing parents) for outputs; refuses an existing file that
  /// is not a folder. Destroyed without commit, the set removes the folders it created when
  /// they are empty again. Returns `dir`.
  const std::filesystem::path& folder(const std::filesystem::path& dir, std::string_view what = "output folder");
  /// Renames every staged file into place (targets are checked again first).
  void commit();

 private:
  struct Output {
    std::filesystem::path path;
    std::string what;
    FileIdentity key;
    std::unique_ptr<AtomicFile> file;  // the staged temporary; none for standard output
  };
  struct Input {
    std::filesystem::path path;
    std::string what;
    FileIdentity key;
  };
  Output& find_or_declare(const std::filesystem::path& p);
  void claim_stdout();
  void release_stdout();

  std::vector<Input> inputs_;
  std::vector<Output> outputs_;
  std::vector<std::filesystem::path> scratch_;
  std::vector<std::filesystem::path> created_folders_;  // in creation order
  std::optional<std::string> stdout_data_;
  int saved_stdout_ = -1;
  bool committed_ = false;
};

}  // namespace granpen

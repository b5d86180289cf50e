// The output layer (core/output.hpp, core/atomic_file.hpp) on its own: staged writes that are
// all or nothing, refused targets, same-file checks, safe names, folder locks and the clean-up
// of temporaries left by killed processes.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/output.hpp"

namespace granpen {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path fresh_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("granpen_output_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// A pid that belonged to a process that has ended (a child reaped at once).
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(OutputSet, NothingChangesUntilCommitAndAllFilesAppearTogether) {
  const auto dir = fresh_dir("commit");
  std::ofstream(dir / "old.csv") << "old\n";
  {
    OutputSet out;
    out.write(dir / "old.csv", "new\n");
    out.write(dir / "a.json", "{}\n");
    EXPECT_EQ(read_text_file(dir / "old.csv"), "old\n");
    EXPECT_FALSE(fs::exists(dir / "a.json"));
    out.commit();
    EXPECT_EQ(read_text_file(dir / "old.csv"), "new\n");
    EXPECT_EQ(read_text_file(dir / "a.json"), "{}\n");
  }
  EXPECT_EQ(entries(dir), 2u) << "a temporary was left behind";
  fs::remove_all(dir);
}

TEST(OutputSet, DestroyedWithoutCommitLeavesOldFilesAndNoNewOnes) {
  const auto dir = fresh_dir("abort");
  std::ofstream(dir / "old.csv") << "old\n";
  try {
    OutputSet out;
    out.folder(dir / "series" / "deep");
    out.write(dir / "old.csv", "one row\n");
    out.write(dir / "series" / "deep" / "x.csv", "x\n");
    static_cast<void>(out.reserve(dir / "plot.svg"));
    throw ComputeError("the run failed after staging");
  } catch (const ComputeError&) {
  }
  EXPECT_EQ(read_text_file(dir / "old.csv"), "old\n");
  EXPECT_EQ(entries(dir), 1u) << "a temporary or a created folder was left behind";
  fs::remove_all(dir);
}

TEST(OutputSet, RefusesTargetsThatAreNotRegularFiles) {
  const auto dir = fresh_dir("targets");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  fs::create_symlink(dir / "elsewhere", dir / "link");
  fs::create_directories(dir / "folder");
  OutputSet out;
  for (const auto& [name, kind] : {std::pair{"fifo", "FIFO"}, std::pair{"link", "symbolic link"},
                                   std::pair{"folder", "a folder"}}) {
    try {
      out.declare(dir / name, "--out");
      ADD_FAILURE() << name << " accepted";
    } catch (const FileError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--out '" + (dir / name).string() + "' is "));
      EXPECT_THAT(e.what(), HasSubstr(kind));
    }
  }
  EXPECT_THROW(write_file_atomic(dir / "fifo", "x"), FileError);
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(dir / "fifo")));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link")));
  EXPECT_FALSE(fs::exists(dir / "elsewhere"));
  EXPECT_THROW(out.declare(dir / "missing" / "x.csv", "--out"), FileError);
  fs::remove_all(dir);
}

TEST(OutputSet, RefusesAnOutputThatIsAnInputOrAnotherOutput) {
  const auto dir = fresh_dir("same");
  std::ofstream(dir / "case.toml") << "n = 3\n";
  fs::create_hard_link(dir / "case.toml", dir / "hard.toml");
  OutputSet out;
  out.input(dir / "case.toml", "case file");
  out.input("angular", "--material");  // a built-in name, not a file: ignored
  try {
    out.declare(dir / "sub" / ".." / "case.toml", "--out-vtu");
    ADD_FAILURE();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is the input case file"));
  }
  EXPECT_THROW(out.declare(dir / "hard.toml", "--json"), FileError);
  out.declare(dir / "c.csv", "--out");
  try {
    out.declare(dir / "." / "c.csv", "--json");
    ADD_FAILURE();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is the same file as --out"));
  }
  out.declare("-", "--out-csv");
  EXPECT_THROW(out.declare("-", "--json"), FileError);
  EXPECT_THROW(out.declare("-", "--out-grid", false), FileError);
  fs::remove_all(dir);
}

TEST(SafeFileName, RefusesNamesThatLeaveTheirFolder) {
  for (const char* ok : {"s30", "wg-malt_1.5", "ANGULAR t30"}) EXPECT_NO_THROW(require_safe_file_name(ok, "case"));
  for (const char* bad : {"", ".", "..", "../../evil", "a/b", "/abs", "a\\b", "x..y", "tab\there"}) {
    try {
      require_safe_file_name(bad, "s.toml: case name");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("s.toml: case name '")) << bad;
    }
  }
}

TEST(FolderLock, SecondLockFailsNamingTheHolderAndTheLockFileGoesWithTheFirst) {
  const auto dir = fresh_dir("lock");
  {
    const FolderLock first(dir);
    try {
      const FolderLock second(dir, "--out");
      ADD_FAILURE() << "locked twice";
    } catch (const FileError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--out '" + dir.string() + "' is in use by another granpen run (pid " +
                                      std::to_string(::getpid()) + ")"));
    }
  }
  EXPECT_FALSE(fs::exists(dir / FolderLock::kFileName));
  EXPECT_NO_THROW(FolderLock again(dir));
  fs::remove_all(dir);
}

TEST(OutputFolder, CreatedFolderGoesAgainIfTheCommandFailsBeforeWritingIntoIt) {
  const auto dir = fresh_dir("folder");
  { const OutputFolder f(dir / "a" / "b", "--out-dir"); EXPECT_TRUE(fs::is_directory(dir / "a" / "b")); }
  EXPECT_FALSE(fs::exists(dir / "a")) << "an empty folder created by a failed command stayed";
  {
    const OutputFolder f(dir / "c", "--out-dir");
    std::ofstream(dir / "c" / "checkpoint.bin") << "x";
  }
  EXPECT_TRUE(fs::exists(dir / "c" / "checkpoint.bin"));
  { OutputFolder f(dir / "d", "--out-dir"); f.keep(); }
  EXPECT_TRUE(fs::is_directory(dir / "d"));
  std::ofstream(dir / "file") << "x";
  try {
    const OutputFolder f(dir / "file", "--out");
    ADD_FAILURE();
  } catch (const FileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--out '" + (dir / "file").string() + "' is a regular file, not a folder"));
  }
  fs::create_symlink("loop", dir / "loop");
  EXPECT_THROW(OutputFolder(dir / "loop", "--out"), FileError);
  EXPECT_THROW(OutputFolder("-", "--out"), FileError);
  fs::remove_all(dir);
}

TEST(Temporaries, ThoseOfEndedProcessesAreRemovedOnTheNextWriteIntoTheFolder) {
  const auto dir = fresh_dir("stale");
  const std::string dead = ".granpen-tmp." + std::to_string(dead_pid()) + ".4.force_depth.csv";
  const std::string alive = ".granpen-tmp." + std::to_string(::getppid()) + ".0.summary.json";
  for (const auto& n : {dead, alive, std::string(".granpen-tmp.x.1.y"), std::string("notes.txt")})
    std::ofstream(dir / n) << "x";
  EXPECT_TRUE(is_temporary_name(dead));
  EXPECT_FALSE(is_temporary_name(".granpen-tmp.x.1.y"));
  write_file_atomic(dir / "c.csv", "c\n");
  EXPECT_FALSE(fs::exists(dir / dead));
  EXPECT_TRUE(fs::exists(dir / alive)) << "a running process's temporary was removed";
  EXPECT_TRUE(fs::exists(dir / ".granpen-tmp.x.1.y"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "c.csv"));
  const auto t = temporary_sibling(dir / "c.csv");
  EXPECT_TRUE(is_temporary_name(t.filename().string())) << t;
  EXPECT_EQ(t.parent_path(), dir);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granpen

// The installed C++ package: `cmake --install` into a scratch prefix, then a project outside
// granpen (tests/install/consumer) finds it with find_package(granpen), builds against the
// installed headers and libraries (granpen::closedform) and prints the closed form's K_phi, K_c and
// f(Theta) at phi = 30 deg, which must be this build's values.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include "cli/cli_run.hpp"
#include "core/atomic_file.hpp"
#include "core/units.hpp"
#include "core/version.hpp"
#include "closedform/wg_malt.hpp"

namespace granpen {
namespace {

// Appended, not `"'" + s + "'"`: GCC 12 at -O3 warns (-Wrestrict, a false positive) on that.
std::string quoted(const std::filesystem::path& p) {
  std::string q(1, '\'');
  q.append(p.string()).push_back('\'');
  return q;
}

struct Shell {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `command` through the shell with its output in `log`.
Shell shell(const std::string& command, const std::filesystem::path& log) {
  const int status = std::system((command + " > " + quoted(log) + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1,
          std::filesystem::exists(log) ? read_text_file(log) : std::string()};
}


TEST(Install, ConsumerFindsThePackageAndPrintsTheLibrarysKphi) {
  const auto dir = test::scratch_dir("install");
  const auto prefix = dir / "prefix";
  const std::string cmake = quoted(GRANPEN_CMAKE_COMMAND);

  const Shell install =
      shell(cmake + " --install " + quoted(GRANPEN_BINARY_DIR) + " --prefix " + quoted(prefix),
            dir / "install.log");
  ASSERT_EQ(install.exit_code, 0) << install.output;
  for (const char* f : {"include/granpen/closedform/wg_malt.hpp", "include/granpen/core/version.hpp",
                        "include/granpen/dem/workflow.hpp", "lib/cmake/granpen/granpenConfig.cmake",
                        "lib/cmake/granpen/granpenConfigVersion.cmake",
                        "lib/cmake/granpen/granpenTargets.cmake", "lib/libgranpen_closedform.a",
                        "lib/libgranpen_core.a", "lib/libgranpen_slipline.a",
                        "lib/libgranpen_fem.a", "bin/granpen", "bin/granpen-fem"})
    EXPECT_TRUE(std::filesystem::exists(prefix / f)) << f << " not installed";

  // Only the scratch prefix may provide granpen (no package registry, no source tree).
  const auto build = dir / "build";
  const Shell configure = shell(
      cmake + " -S " + quoted(std::filesystem::path(GRANPEN_SOURCE_DIR) / "tests/install/consumer") +
      " -B " + quoted(build) + " -G '" GRANPEN_CMAKE_GENERATOR "' -DCMAKE_BUILD_TYPE=Release" +
      " -DCMAKE_CXX_COMPILER=" + quoted(GRANPEN_CXX_COMPILER) + " -DCMAKE_PREFIX_PATH=" +
      quoted(prefix) + " -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF" +
      " '-DCMAKE_EXE_LINKER_FLAGS=" GRANPEN_CONSUMER_LINK_FLAGS "'",
      dir / "configure.log");
  ASSERT_EQ(configure.exit_code, 0) << configure.output;
  std::ifstream cache(build / "CMakeCache.txt");
  std::stringstream cache_text;
  cache_text << cache.rdbuf();
  EXPECT_NE(cache_text.str().find("granpen_DIR:PATH=" + (prefix / "lib/cmake/granpen").string()),
            std::string::npos)
      << "granpen was not found in the scratch prefix";

  const Shell compile = shell(cmake + " --build " + quoted(build), dir / "build.log");
  ASSERT_EQ(compile.exit_code, 0) << compile.output;

  const Shell run = shell(quoted(build / "consumer"), dir / "run.log");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::map<std::string, std::string> printed;
  std::istringstream lines(run.output);
  for (std::string key, value; lines >> key >> value;) printed[key] = value;
  ASSERT_EQ(printed.count("K_phi"), 1u) << run.output;
  const double phi = 30.0 * kDegree;
  EXPECT_EQ(printed["granpen"], kVersion);
  EXPECT_DOUBLE_EQ(std::stod(printed["K_phi"]), wgmalt::K_phi(phi)) << run.output;
  EXPECT_DOUBLE_EQ(std::stod(printed["K_c"]), wgmalt::K_c(phi)) << run.output;
  EXPECT_DOUBLE_EQ(std::stod(printed["f_theta"]), wgmalt::f_theta(phi, phi)) << run.output;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace granpen

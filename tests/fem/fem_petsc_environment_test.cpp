// PETSc (and MPI) initialised once per test process by a gtest global environment registered
// from a static object; every finite-element solver test lives in this folder.
#include <gtest/gtest.h>
#include <petscsys.h>

namespace {

class PetscEnvironment : public ::testing::Environment {
 public:
  void SetUp() override { ASSERT_EQ(PetscInitializeNoArguments(), 0); }
  void TearDown() override { PetscFinalize(); }
};

[[maybe_unused]] ::testing::Environment* const kPetsc =
    ::testing::AddGlobalTestEnvironment(new PetscEnvironment);

TEST(PetscEnvironment, IsInitialised) {
  PetscBool initialised = PETSC_FALSE;
  ASSERT_EQ(PetscInitialized(&initialised), 0);
  EXPECT_TRUE(initialised);
}

}  // namespace

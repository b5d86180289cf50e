// core/hash.hpp: FNV-1a 64-bit against the published test vectors of the FNV specification.
#include <gtest/gtest.h>

#include "core/hash.hpp"

namespace granpen {
namespace {

static_assert(fnv1a64("") == 0xcbf29ce484222325ULL);  // the offset basis

TEST(Hash, Fnv1a64KnownVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(Hash, Fnv1a64SeesEveryByte) {
  const std::string_view with_nul("ab\0c", 4), without("abc", 3);
  EXPECT_NE(fnv1a64(with_nul), fnv1a64(without));
  EXPECT_NE(fnv1a64("ab"), fnv1a64("ba"));
}

}  // namespace
}  // namespace granpen

#include <gtest/gtest.h>
TEST(Placeholder, gltf) { GTEST_SKIP() << "not written yet"; }

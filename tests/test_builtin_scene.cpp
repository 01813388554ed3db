#include <gtest/gtest.h>
TEST(Placeholder, builtin_scene) { GTEST_SKIP() << "not written yet"; }

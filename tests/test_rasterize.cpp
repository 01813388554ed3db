#include <gtest/gtest.h>
TEST(Placeholder, rasterize) { GTEST_SKIP() << "not written yet"; }

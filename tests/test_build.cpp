#include <gtest/gtest.h>
TEST(Placeholder, build) { GTEST_SKIP() << "not written yet"; }

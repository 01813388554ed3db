#include <gtest/gtest.h>
TEST(Placeholder, obj) { GTEST_SKIP() << "not written yet"; }

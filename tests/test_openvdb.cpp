#include <gtest/gtest.h>
TEST(Placeholder, openvdb) { GTEST_SKIP() << "not written yet"; }

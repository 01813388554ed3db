#include <gtest/gtest.h>
#include "core/raster.h"
TEST(Overlap, Smoke) { EXPECT_TRUE(true); }

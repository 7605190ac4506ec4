#include <gtest/gtest.h>
#include "chromatag/family.hpp"
TEST(Family, Loads) { EXPECT_EQ(chromatag::Family::get("tag36h11").size(), 587u); }

#include <gtest/gtest.h>
TEST(Placeholder, urdf) {}

#include <gtest/gtest.h>
TEST(Placeholder, gravity_torques) {}

#include <gtest/gtest.h>
TEST(Placeholder, PendingWrite) { GTEST_SKIP(); }

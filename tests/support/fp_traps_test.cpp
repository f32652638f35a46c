// Guards the guard: in the host-asan preset the traps must really be armed, or every
// "no NaN, no overflow" claim of the other tests would pass vacuously.
#include <gtest/gtest.h>

#include "fp_traps.hpp"

TEST(FpTraps, ArmedExactlyWhenRequested) {
  EXPECT_EQ(saw::test::fp_traps_armed(), saw::test::kFpTrapsRequested);
}

// tp::bus::SampleAge: timeouts in bus time that do not fire early when the simulation's bus clock
// runs faster than the wall.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "bus/service.hpp"

namespace {
using tp::bus::SampleAge;
using tp::time::from_seconds;
}  // namespace

TEST(SampleAge, InfiniteBeforeAnySample) {
  const SampleAge a;
  EXPECT_TRUE(std::isinf(a.age_s(from_seconds(3.0))));
}

TEST(SampleAge, RealTimeIsTheBusAge) {
  // Taken 0.2 s after its stamp; 0.1 s of wall later the bus clock (= wall) says 0.3 s.
  SampleAge a;
  a.taken(from_seconds(10.2), from_seconds(10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double age = a.age_s(from_seconds(10.3));
  EXPECT_NEAR(age, 0.3, 0.02);  // min(bus 0.3, 0.2 + ~0.1 wall)
}

TEST(SampleAge, FastBusClockWaitsForTheWallFloor) {
  // Bus time 20x the wall: 5 bus seconds after the sample only ~0 s of wall have passed, so a
  // 0.5 s timeout has not fired yet; after kMinWall_s of wall it is the bus age again.
  SampleAge a;
  a.taken(from_seconds(100.0), from_seconds(100.0));
  EXPECT_LT(a.age_s(from_seconds(105.0)), 0.1);
  std::this_thread::sleep_for(std::chrono::duration<double>(SampleAge::kMinWall_s + 0.02));
  EXPECT_DOUBLE_EQ(a.age_s(from_seconds(121.0)), 21.0);
}

TEST(SampleAge, NeverMoreThanTheBusAge) {
  // A bus clock slower than the wall (a paused plant): the bus age rules.
  SampleAge a;
  a.taken(from_seconds(1.0), from_seconds(0.0));
  EXPECT_DOUBLE_EQ(a.age_s(from_seconds(0.5)), 0.5);
}

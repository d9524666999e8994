#include <gtest/gtest.h>

#include "estimation/nav_validity.hpp"

namespace {

using tp::estimation::NavValidity;

TEST(NavValidity, ValidOnlyAfterTenConsecutiveAcceptedFixes) {
  NavValidity v(10);
  for (int i = 0; i < 9; ++i) {
    v.on_fix(true);
    EXPECT_FALSE(v.update(true)) << "after " << i + 1 << " fixes";
  }
  v.on_fix(true);
  EXPECT_TRUE(v.update(true));
}

TEST(NavValidity, AnOutageClearsOnlyAfterTenFixesAgainAndARejectedFixRestartsTheCount) {
  NavValidity v(10);
  for (int i = 0; i < 10; ++i) v.on_fix(true);
  ASSERT_TRUE(v.update(true));
  EXPECT_TRUE(v.update(true)) << "no fix for a while, the filter still valid: stays valid";
  EXPECT_FALSE(v.update(false)) << "the filter lost it (fix outage)";
  v.on_fix(true);
  EXPECT_FALSE(v.update(true)) << "the first fix back is not enough";
  for (int i = 0; i < 5; ++i) v.on_fix(true);
  v.on_fix(false);  // one rejected by the innovation gate
  for (int i = 0; i < 9; ++i) {
    v.on_fix(true);
    EXPECT_FALSE(v.update(true));
  }
  v.on_fix(true);
  EXPECT_TRUE(v.update(true));
  EXPECT_EQ(v.accepted_run(), 10);
}

TEST(NavValidity, TheFilterVerdictAlwaysWins) {
  NavValidity v(1);
  v.on_fix(true);
  EXPECT_FALSE(v.update(false));
  v.on_fix(true);
  EXPECT_TRUE(v.update(true));
}

}  // namespace

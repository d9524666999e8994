#include <gtest/gtest.h>

#include <cmath>

#include "estimation/ekf_params.hpp"
#include "params/params.hpp"

namespace te = tp::estimation;

TEST(EkfParams, DefaultsValidate) {
  EXPECT_NO_THROW(te::EkfParams{}.validate());
}

TEST(EkfParams, DeclaresEveryMemberUnderThePrefix) {
  te::EkfParams p;
  tp::params::Registry r;
  p.declare(r, "fusion.");
  EXPECT_TRUE(r.has("fusion.slip_random_walk"));
  EXPECT_TRUE(r.has("fusion.gate_probability"));
  EXPECT_TRUE(r.has("fusion.estimate_slips"));
  EXPECT_TRUE(r.has("fusion.history_s"));
  EXPECT_EQ(r.names().size(), 24u);
  r.set("fusion.history_s", "3.5");
  EXPECT_DOUBLE_EQ(p.history_s, 3.5);
  EXPECT_THROW(r.set("fusion.gate_probability", "0.1"), tp::params::ParamError);  // below 0.5
}

TEST(EkfParams, RejectsContradictions) {
  te::EkfParams p;
  p.slip_min = 0.5;
  p.slip_max = 0.4;
  EXPECT_THROW(p.validate(), tp::params::ParamError);

  p = te::EkfParams{};
  p.initial_slip = 0.95;  // above slip_max 0.9
  EXPECT_THROW(p.validate(), tp::params::ParamError);

  p = te::EkfParams{};
  p.valid_max_position_std_m = 2000;  // above the cap: could never become invalid
  EXPECT_THROW(p.validate(), tp::params::ParamError);

  p = te::EkfParams{};
  p.max_step_s = 0.5;
  p.history_s = 0.2;
  EXPECT_THROW(p.validate(), tp::params::ParamError);
}

TEST(EkfParams, ChiSquareQuantilesMatchTables) {
  // Standard chi-square table, 3 degrees of freedom.
  EXPECT_NEAR(te::chi_square_3dof_quantile(0.95), 7.8147, 1e-4);
  EXPECT_NEAR(te::chi_square_3dof_quantile(0.99), 11.3449, 1e-4);
  EXPECT_NEAR(te::chi_square_3dof_quantile(0.999), 16.2662, 1e-4);
  EXPECT_NEAR(te::chi_square_3dof_quantile(0.5), 2.3660, 1e-4);
  EXPECT_TRUE(std::isinf(te::chi_square_3dof_quantile(1.0)));
  EXPECT_EQ(te::chi_square_3dof_quantile(std::nan("")), 0.0);
  te::EkfParams p;
  EXPECT_NEAR(p.gate_threshold(), 16.2662, 1e-4);
}

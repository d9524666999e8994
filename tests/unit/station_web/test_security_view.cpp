// What the web station says about DDS Security from the services' Health: services without it and
// certificates ending within 30 days, soonest first (services/station/web/view.hpp).
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "station/web/view.hpp"

namespace tp::station::web {
namespace {

constexpr std::int64_t kNow = 1'800'000'000;  // 2027-01-15
constexpr std::int64_t kDay = 86400;

std::pair<std::string, HealthSeen> seen(const std::string& service, const std::string& identity,
                                        std::int64_t expires_s) {
  HealthSeen h;
  h.h.service(service);
  h.h.identity(identity);
  h.h.identity_expires_s(expires_s);
  return {service, h};
}

TEST(SecurityView, NamesInsecureServicesAndCertificatesEndingWithinThirtyDays) {
  const std::vector<std::pair<std::string, HealthSeen>> health{
      seen("control", "vehicle/control", kNow + 400 * kDay),
      seen("fusion", "vehicle/fusion", kNow + 12 * kDay), seen("guidance", "", 0),
      seen("motor_io", "vehicle/motor_io", kNow - 2 * kDay),
      seen("vision", "vehicle/vision", kNow + 30 * kDay + 60)};
  const SecurityView v = security_view(health, kNow);
  ASSERT_EQ(v.insecure, std::vector<std::string>{"guidance"});
  ASSERT_EQ(v.expiring.size(), 2u);
  EXPECT_EQ(v.expiring[0].service, "motor_io");
  EXPECT_NEAR(v.expiring[0].days_left, -2.0, 1e-9);
  EXPECT_EQ(v.expiring[1].service, "fusion");
  EXPECT_EQ(v.expiring[1].identity, "vehicle/fusion");
  EXPECT_NEAR(v.expiring[1].days_left, 12.0, 1e-9);
}

TEST(SecurityView, ASecuredSetInItsValidityIsQuiet) {
  const SecurityView v =
      security_view({seen("control", "vehicle/control", kNow + 365 * kDay)}, kNow);
  EXPECT_TRUE(v.insecure.empty());
  EXPECT_TRUE(v.expiring.empty());
}

}  // namespace
}  // namespace tp::station::web

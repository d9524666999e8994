#include "bus/bus_clock.hpp"

#include <algorithm>

namespace tp::bus {

BusClock::BusClock(Bus& bus) {
  const std::string me = bus.vehicle_id();
  reader_ =
      bus.reader<msg::Clock>(topic::kClock, qos::kClock, false, [this, me](dds::DataReader* r) {
        msg::Clock c;
        dds::SampleInfo info;
        while (r->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          const time::Nanos t = c.hdr().stamp_ns(), cur = now_.load();
          const double f = c.real_time_factor();
          if (c.vehicle_id().to_string() != me || !(f >= 0.0 && f <= 10000.0) || t < 0) {
            rejected_.fetch_add(1);
            continue;
          }
          if (cur >= 0 && time::to_seconds(t - cur) > kMaxStep_s && !confirms_jump(t)) {
            rejected_.fetch_add(1);
            continue;
          }
          // Time never runs backwards for a reader (a late best-effort sample is ignored).
          if (t > cur) {
            now_.store(t);
            rtf_.store(f);
          }
        }
        tick_.notify();
      });
}

bool BusClock::confirms_jump(time::Nanos t) {
  // A run of samples, each within kMaxStep_s after the one before, is the plant's clock seen
  // again after an outage; a lone far-future sample never starts such a run that holds.
  if (jump_run_ > 0 && t > jump_last_ && time::to_seconds(t - jump_last_) <= kMaxStep_s) {
    ++jump_run_;
  } else {
    jump_run_ = 1;
  }
  jump_last_ = t;
  if (jump_run_ < kConfirmSamples) return false;
  jump_run_ = 0;
  return true;
}

double BusClock::future_tolerance_s() const {
  const double f = rtf_.load();
  return 0.5 + 0.5 * (f > 1.0 ? f : 1.0);
}

bool BusClock::wait_until(time::Nanos t, const std::atomic<bool>& stop) {
  std::uint64_t seen = tick_.generation();
  while (!stop.load()) {
    if (now_.load() >= t) return true;
    seen = tick_.wait(seen, std::chrono::milliseconds(50));
  }
  return false;
}

void VehicleTime::heard(time::Nanos vehicle_stamp) {
  std::lock_guard<std::mutex> lk(m_);
  if (vehicle_stamp < stamp_) return;
  stamp_ = vehicle_stamp;
  at_ = std::chrono::steady_clock::now();
}

bool VehicleTime::known(const time::Clock& own) const {
  if (own.shared_by_all_hosts() && own.now() >= 0) return true;
  std::lock_guard<std::mutex> lk(m_);
  return stamp_ >= 0;
}

time::Nanos VehicleTime::now(const time::Clock& own) const {
  const time::Nanos mine = own.now();
  std::lock_guard<std::mutex> lk(m_);
  if ((own.shared_by_all_hosts() && mine >= 0) || stamp_ < 0) return std::max<time::Nanos>(mine, 0);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - at_).count();
  return stamp_ + time::from_seconds(wall_s * own.real_time_factor());
}

time::Nanos VehicleTime::last_heard() const {
  std::lock_guard<std::mutex> lk(m_);
  return std::max<time::Nanos>(stamp_, 0);
}

std::unique_ptr<time::Clock> make_clock(Bus& bus, const std::string& kind) {
  if (kind == "bus") return std::make_unique<BusClock>(bus);
  if (kind == "system") return std::make_unique<time::SystemClock>();
  throw BusError("clock must be 'bus' or 'system', not '" + kind + "'");
}

}  // namespace tp::bus

#include "bus/bus_clock.hpp"

namespace tp::bus {

BusClock::BusClock(Bus& bus) {
  reader_ = bus.reader<msg::Clock>(topic::kClock, qos::kClock, false, [this](dds::DataReader* r) {
    msg::Clock c;
    dds::SampleInfo info;
    while (r->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      // Time never runs backwards for a reader (a late best-effort sample is ignored).
      if (info.valid_data && c.hdr().stamp_ns() > now_.load()) {
        now_.store(c.hdr().stamp_ns());
        rtf_.store(c.real_time_factor());
      }
    }
    tick_.notify();
  });
}

bool BusClock::wait_until(time::Nanos t, const std::atomic<bool>& stop) {
  std::uint64_t seen = tick_.generation();
  while (!stop.load()) {
    if (now_.load() >= t) return true;
    seen = tick_.wait(seen, std::chrono::milliseconds(50));
  }
  return false;
}

std::unique_ptr<time::Clock> make_clock(Bus& bus, const std::string& kind) {
  if (kind == "bus") return std::make_unique<BusClock>(bus);
  if (kind == "system") return std::make_unique<time::SystemClock>();
  throw BusError("clock must be 'bus' or 'system', not '" + kind + "'");
}

}  // namespace tp::bus

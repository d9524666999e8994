#include "motor_io/sim_driver.hpp"

#include <algorithm>
#include <cmath>

namespace tp::motor_io {

SimDriver::SimDriver(bus::Bus& bus, const time::Clock& clock)
    : clock_(clock),
      drive_w_(bus.writer<msg::MotorDrive>(bus::topic::kMotorDrive, bus::qos::kCommands)),
      feedback_r_(bus.reader<msg::DriveFeedback>(bus::topic::kDriveFeedback, bus::qos::kSensors)),
      vehicle_id_(bus.vehicle_id()) {}

void SimDriver::command(double left_rad_s, double right_rad_s, bool enable) {
  msg::MotorDrive d;
  d.left_rad_s(enable ? left_rad_s : 0.0);
  d.right_rad_s(enable ? right_rad_s : 0.0);
  d.enable(enable);
  drive_w_->publish(d, std::max<time::Nanos>(clock_.now(), 0));
}

std::vector<tp::drive::Feedback> SimDriver::read() {
  std::vector<tp::drive::Feedback> out;
  for (const auto& f : feedback_r_->take()) {
    if (f.vehicle_id().to_string() != vehicle_id_) {
      ++foreign_;
      continue;
    }
    if (!std::isfinite(f.left_rad_s()) || !std::isfinite(f.right_rad_s()) ||
        f.counts_per_rev() == 0) {
      ++rejected_;
      continue;
    }
    tp::drive::Feedback fb;
    fb.stamp_ns = f.hdr().stamp_ns();
    fb.left_counts = f.left_counts();
    fb.right_counts = f.right_counts();
    fb.left_rad_s = f.left_rad_s();
    fb.right_rad_s = f.right_rad_s();
    fb.fault = f.fault().to_string();
    counts_per_rev_ = f.counts_per_rev();
    out.push_back(fb);
  }
  return out;
}

SimGyro::SimGyro(bus::Bus& bus)
    : r_(bus.reader<msg::GyroSample>(bus::topic::kGyroSample, bus::qos::kSensors)),
      vehicle_id_(bus.vehicle_id()) {}

std::vector<std::pair<time::Nanos, double>> SimGyro::read() {
  std::vector<std::pair<time::Nanos, double>> out;
  for (const auto& g : r_->take()) {
    if (g.vehicle_id().to_string() != vehicle_id_) {
      ++foreign_;
      continue;
    }
    if (!std::isfinite(g.rate_rad_s())) {
      ++rejected_;
      continue;
    }
    out.emplace_back(g.hdr().stamp_ns(), g.rate_rad_s());
  }
  return out;
}

}  // namespace tp::motor_io

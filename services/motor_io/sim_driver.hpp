// The simulation backend of the motor drivers and the rate gyro: talks to the plant over the
// bus (tp/hw/*), exactly as a hardware gateway would talk to a CAN bus.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "bus/bus.hpp"
#include "bus/topics.hpp"
#include "drive/driver.hpp"

namespace tp::motor_io {

class SimDriver final : public tp::drive::MotorDriver {
 public:
  SimDriver(bus::Bus& bus, const time::Clock& clock);
  void command(double left_rad_s, double right_rad_s, bool enable) override;
  std::optional<tp::drive::Feedback> read() override;
  std::string name() const override { return "sim"; }
  /// Encoder resolution reported by the drivers [counts/rev]; 0 before the first feedback.
  std::uint32_t counts_per_rev() const { return counts_per_rev_; }

 private:
  const time::Clock& clock_;
  std::unique_ptr<bus::Writer<msg::MotorDrive>> drive_w_;
  std::unique_ptr<bus::Reader<msg::DriveFeedback>> feedback_r_;
  std::uint32_t counts_per_rev_ = 0;
};

/// A rate gyro: the samples that arrived since the last call (stamp, rate).
class SimGyro {
 public:
  explicit SimGyro(bus::Bus& bus);
  std::vector<std::pair<time::Nanos, double>> read();

 private:
  std::unique_ptr<bus::Reader<msg::GyroSample>> r_;
};

}  // namespace tp::motor_io

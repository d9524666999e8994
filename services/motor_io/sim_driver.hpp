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
  /// The plant's drives stop by themselves when no MotorDrive arrives for plant.drive_timeout_s
  /// (0.25 s by default): the driver-side command timeout of the MotorDriver interface.
  double command_timeout_s() const override { return 0.25; }
  void command(double left_rad_s, double right_rad_s, bool enable) override;
  std::vector<tp::drive::Feedback> read() override;
  std::string name() const override { return "sim"; }
  std::uint32_t counts_per_rev() const override { return counts_per_rev_; }
  /// Feedback samples rejected (non-finite, no encoder resolution) since the start.
  std::uint64_t rejected() const { return rejected_; }
  /// Another vehicle's feedback samples, ignored.
  std::uint64_t foreign() const { return foreign_; }

 private:
  const time::Clock& clock_;
  std::unique_ptr<bus::Writer<msg::MotorDrive>> drive_w_;
  std::unique_ptr<bus::Reader<msg::DriveFeedback>> feedback_r_;
  std::uint32_t counts_per_rev_ = 0;
  std::string vehicle_id_;
  std::uint64_t rejected_ = 0, foreign_ = 0;
};

/// A rate gyro: the samples that arrived since the last call (stamp, rate).
class SimGyro {
 public:
  explicit SimGyro(bus::Bus& bus);
  /// Another vehicle's samples (foreign()) and non-finite rates (rejected()) are dropped and
  /// counted.
  std::vector<std::pair<time::Nanos, double>> read();
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t foreign() const { return foreign_; }

 private:
  std::unique_ptr<bus::Reader<msg::GyroSample>> r_;
  std::string vehicle_id_;
  std::uint64_t rejected_ = 0, foreign_ = 0;
};

}  // namespace tp::motor_io

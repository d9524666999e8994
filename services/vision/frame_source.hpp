// Where the vision service gets its frames: a camera through OpenCV (device, video file, image
// folder, stream URL) or the simulated camera's frame topic on the bus.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "bus/bus.hpp"
#include "time/clock.hpp"

namespace tp::vision_service {

struct Frame {
  cv::Mat image;            ///< 8-bit grey or BGR
  time::Nanos capture_ns;   ///< capture time on the bus clock
  std::uint64_t index = 0;  ///< 1, 2, ... per source
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Waits up to `timeout_ms` for the next frame; nullopt when none came (or the source ended:
  /// see finished()).
  virtual std::optional<Frame> next(int timeout_ms) = 0;
  virtual bool finished() const { return false; }
  virtual std::string describe() const = 0;
};

/// "bus" -> the CameraFrame topic; a folder -> its images in name order; "N" -> video device N;
/// anything else -> cv::VideoCapture(path or URL). Throws std::runtime_error when it cannot be
/// opened, naming the source.
std::unique_ptr<FrameSource> open_source(const std::string& spec, bus::Bus& bus,
                                         const time::Clock& clock, double folder_rate_hz);

}  // namespace tp::vision_service

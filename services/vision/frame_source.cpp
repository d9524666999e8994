#include "frame_source.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bus/topics.hpp"

namespace tp::vision_service {
namespace {

class BusSource final : public FrameSource {
 public:
  explicit BusSource(bus::Bus& bus)
      : bus_(bus), r_(bus.reader<msg::CameraFrame>(bus::topic::kCameraFrame, bus::qos::kFrames)) {}

  std::optional<Frame> next(int timeout_ms) override {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    auto seen = bus_.notifier().generation();
    while (true) {
      // Only the newest frame matters: a late one is dropped rather than queued behind.
      auto frames = r_->take();
      for (auto it = frames.rbegin(); it != frames.rend(); ++it) {
        if (it->vehicle_id().to_string() != bus_.vehicle_id()) continue;
        return to_frame(*it);
      }
      if (std::chrono::steady_clock::now() >= until) return std::nullopt;
      seen = bus_.notifier().wait(seen, std::chrono::milliseconds(20));
    }
  }
  std::string describe() const override {
    return std::string("bus topic ") + bus::topic::kCameraFrame;
  }

 private:
  Frame to_frame(const msg::CameraFrame& m) {
    Frame f;
    f.capture_ns = m.hdr().stamp_ns();
    f.index = ++count_;
    const auto w = static_cast<int>(m.width_px()), h = static_cast<int>(m.height_px());
    // A frame whose size does not match its data is passed on empty: the pipeline reports it.
    if (m.encoding() == msg::ENC_MONO8 && w > 0 && h > 0 &&
        m.data().size() == static_cast<std::size_t>(w) * h) {
      f.image = cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(m.data().data())).clone();
    }
    return f;
  }
  bus::Bus& bus_;
  std::unique_ptr<bus::Reader<msg::CameraFrame>> r_;
  std::uint64_t count_ = 0;
};

class FolderSource final : public FrameSource {
 public:
  FolderSource(const std::string& dir, const time::Clock& clock, double rate_hz)
      : dir_(dir), clock_(clock), period_(std::chrono::duration<double>(1.0 / rate_hz)) {
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const auto ext = e.path().extension().string();
      if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".pgm") {
        files_.push_back(e.path().string());
      }
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw std::runtime_error("no images (.png .jpg .bmp .pgm) in " + dir);
  }
  std::optional<Frame> next(int) override {
    if (i_ >= files_.size()) return std::nullopt;
    std::this_thread::sleep_until(next_);
    next_ = std::chrono::steady_clock::now() +
            std::chrono::duration_cast<std::chrono::steady_clock::duration>(period_);
    Frame f;
    f.image = cv::imread(files_[i_], cv::IMREAD_UNCHANGED);  // empty if unreadable: reported
    f.capture_ns = clock_.now();
    f.index = ++i_;
    return f;
  }
  bool finished() const override { return i_ >= files_.size(); }
  std::string describe() const override {
    return "image folder " + dir_ + " (" + std::to_string(files_.size()) + " images)";
  }

 private:
  std::string dir_;
  const time::Clock& clock_;
  std::chrono::duration<double> period_;
  std::vector<std::string> files_;
  std::size_t i_ = 0;
  std::chrono::steady_clock::time_point next_ = std::chrono::steady_clock::now();
};

class CaptureSource final : public FrameSource {
 public:
  CaptureSource(const std::string& spec, const time::Clock& clock) : spec_(spec), clock_(clock) {
    const bool device = !spec.empty() && std::all_of(spec.begin(), spec.end(), ::isdigit);
    const bool ok = device ? cap_.open(std::stoi(spec)) : cap_.open(spec);
    if (!ok || !cap_.isOpened())
      throw std::runtime_error("cannot open camera source '" + spec + "'");
  }
  std::optional<Frame> next(int) override {
    Frame f;
    if (!cap_.read(f.image)) {
      ended_ = true;
      return std::nullopt;
    }
    f.capture_ns = clock_.now();
    f.index = ++count_;
    return f;
  }
  bool finished() const override { return ended_; }
  std::string describe() const override { return "OpenCV capture '" + spec_ + "'"; }

 private:
  std::string spec_;
  const time::Clock& clock_;
  cv::VideoCapture cap_;
  std::uint64_t count_ = 0;
  bool ended_ = false;
};

}  // namespace

std::unique_ptr<FrameSource> open_source(const std::string& spec, bus::Bus& bus,
                                         const time::Clock& clock, double folder_rate_hz) {
  if (spec == "bus") return std::make_unique<BusSource>(bus);
  if (std::filesystem::is_directory(spec)) {
    return std::make_unique<FolderSource>(spec, clock, folder_rate_hz);
  }
  return std::make_unique<CaptureSource>(spec, clock);
}

}  // namespace tp::vision_service

#include "vision/pipeline.hpp"

#include <algorithm>
#include <chrono>

#include <opencv2/imgproc.hpp>

namespace tp::vision {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// Grey-level range over a sparse grid (a blank frame is uniform everywhere).
std::pair<int, int> sampled_range(const cv::Mat& gray) {
  int lo = 255, hi = 0;
  const int sy = std::max(1, gray.rows / 48), sx = std::max(1, gray.cols / 64);
  for (int y = sy / 2; y < gray.rows; y += sy) {
    const uint8_t* row = gray.ptr<uint8_t>(y);
    for (int x = sx / 2; x < gray.cols; x += sx) {
      lo = std::min<int>(lo, row[x]);
      hi = std::max<int>(hi, row[x]);
    }
  }
  return {lo, hi};
}

}  // namespace

VisionPipeline::VisionPipeline(const PipelineParams& params, TagMap map,
                               CameraCalibration calibration)
    : params_(params),
      map_(std::move(map)),
      calibration_(std::move(calibration)),
      detector_((params_.validate(), params_.detector)) {
  map_.validate();
  calibration_.validate();
  if (map_.family != params_.detector.family) {
    throw VisionError("the tag map's family " + map_.family + " differs from the detector's " +
                      params_.detector.family);
  }
}

void VisionPipeline::reset() {
  camera_.reset();
  camera_age_frames_ = 0;
  window_.reset();
  frames_since_full_ = 0;
}

bool VisionPipeline::cached_pose_usable() const {
  return params_.reuse_camera_pose && camera_.has_value() &&
         (params_.max_camera_pose_age_frames == 0 ||
          camera_age_frames_ <= params_.max_camera_pose_age_frames);
}

FrameResult VisionPipeline::process(const cv::Mat& frame) {
  const auto t_start = Clock::now();
  FrameResult r;
  r.frame_index = ++frames_;
  ++camera_age_frames_;
  ++frames_since_full_;
  const auto finish = [&](VisionStatus s, const std::string& why) {
    r.status = s;
    r.reason = why;
    r.times.total_ms = ms_since(t_start);
    return r;
  };

  // --- frame checks and grey ---------------------------------------------------------------
  if (frame.empty()) {
    return finish(VisionStatus::kBadFrame, "empty frame");
  }
  const int ch = frame.channels();
  if (frame.depth() != CV_8U || !(ch == 1 || ch == 3 || ch == 4)) {
    return finish(VisionStatus::kBadFrame, "frame type " + cv::typeToString(frame.type()) +
                                               " (8-bit grey, BGR or BGRA expected)");
  }
  if (frame.cols < kMinFrameSidePx || frame.rows < kMinFrameSidePx) {
    return finish(VisionStatus::kBadFrame, "frame " + std::to_string(frame.cols) + "x" +
                                               std::to_string(frame.rows) + " is too small");
  }
  try {
    calibration_.check_frame_size(frame.cols, frame.rows);
  } catch (const VisionError& e) {
    return finish(VisionStatus::kBadCalibration, e.what());
  }
  cv::Mat gray;
  if (ch == 1) {
    gray = frame;
  } else {
    cv::cvtColor(frame, gray, ch == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  }
  const auto [lo, hi] = sampled_range(gray);
  r.times.gray_ms = ms_since(t_start);
  if (hi - lo < params_.min_frame_contrast) {
    return finish(VisionStatus::kBadFrame, "frame is blank: grey levels " + std::to_string(lo) +
                                               ".." + std::to_string(hi) +
                                               " (black frame, lens cap or dead camera?)");
  }

  // --- detection: the tracking window when it may be used, else (or on a miss) the frame -----
  const auto t_detect = Clock::now();
  const cv::Rect full(0, 0, gray.cols, gray.rows);
  const bool try_window = params_.track_vehicle_window && window_.has_value() &&
                          cached_pose_usable() && frames_since_full_ < params_.full_frame_period;
  if (try_window) {
    r.detections = detector_.detect(gray, *window_);
    r.windowed = true;
    r.detect_region = *window_ & full;
    const int vid = map_.vehicle_tag.id;
    if (std::none_of(r.detections.begin(), r.detections.end(),
                     [vid](const Detection& d) { return d.id == vid; })) {
      r.windowed = false;  // lost it: look at the whole frame this time
    }
  }
  if (!r.windowed) {
    r.detections = detector_.detect(gray);
    r.detect_region = full;
    frames_since_full_ = 0;
  }
  r.times.detect_ms = ms_since(t_detect);

  // --- camera pose ---------------------------------------------------------------------------
  const auto t_camera = Clock::now();
  const bool have_camera = camera_step(&r);
  r.times.camera_pose_ms = ms_since(t_camera);
  if (!have_camera) {
    window_.reset();
    r.times.total_ms = ms_since(t_start);
    return r;
  }

  // --- vehicle pose --------------------------------------------------------------------------
  const auto t_vehicle = Clock::now();
  vehicle_step(&r);
  r.times.vehicle_pose_ms = ms_since(t_vehicle);
  r.times.total_ms = ms_since(t_start);
  return r;
}

bool VisionPipeline::camera_step(FrameResult* r) {
  if (!r->windowed) {
    CameraPoseResult cp =
        estimate_camera_pose(r->detections, map_, calibration_, params_.camera_pose);
    r->rejected_fixed_tag_ids = cp.rejected_tag_ids;
    if (cp.ok()) {
      camera_ = cp.pose;
      camera_age_frames_ = 0;
      r->camera_pose = cp.pose;
      r->camera_pose_source = CameraPoseSource::kFresh;
      r->camera_pose_age_frames = 0;
      return true;
    }
    if (cp.status == VisionStatus::kBadCameraPose) {
      // Enough fixed tags and still no fit: the calibration, the map or the camera changed.
      // The old pose is no longer trusted either.
      camera_.reset();
      r->status = cp.status;
      r->reason = cp.reason;
      return false;
    }
    if (!cached_pose_usable()) {
      r->status = cp.status;
      r->reason = cp.reason + (camera_.has_value() ? " and the cached camera pose is too old"
                                                   : " and no camera pose is cached yet");
      return false;
    }
  }
  if (!cached_pose_usable()) {
    r->status = VisionStatus::kNoFixedTags;
    r->reason = "no usable camera pose";
    return false;
  }
  r->camera_pose = *camera_;
  r->camera_pose_source = CameraPoseSource::kCached;
  r->camera_pose_age_frames = camera_age_frames_;
  return true;
}

void VisionPipeline::vehicle_step(FrameResult* r) {
  const int vid = map_.vehicle_tag.id;
  const Detection* seen = nullptr;
  int count = 0;
  for (const auto& d : r->detections) {
    if (d.id == vid) {
      seen = &d;
      ++count;
    }
  }
  window_.reset();
  if (count == 0) {
    r->status = VisionStatus::kNoVehicleTag;
    r->reason = "vehicle tag " + std::to_string(vid) + " not detected";
    return;
  }
  if (count > 1) {
    r->status = VisionStatus::kVehicleTagDuplicate;
    r->reason = "vehicle tag " + std::to_string(vid) + " detected " + std::to_string(count) +
                " times: which one is the vehicle is unknown";
    return;
  }
  VehiclePoseResult v =
      estimate_vehicle_pose(*seen, r->camera_pose, calibration_, map_, params_.vehicle_pose);
  r->status = v.status;
  r->reason = v.reason;
  if (!v.ok()) {
    return;
  }
  r->fix = v.fix;
  // Next frame's window: the tag's box grown by a margin that covers its motion between frames.
  std::vector<cv::Point2f> c;
  for (const auto& p : seen->corners_px) {
    c.emplace_back(float(p.x), float(p.y));
  }
  const cv::Rect box = cv::boundingRect(c);
  const int grow = static_cast<int>(params_.window_margin_tag_sizes * v.fix.tag_size_px) + 8;
  window_ = cv::Rect(box.x - grow, box.y - grow, box.width + 2 * grow, box.height + 2 * grow) &
            cv::Rect(0, 0, calibration_.width_px, calibration_.height_px);
  if (window_->width < 2 * kMinFrameSidePx || window_->height < 2 * kMinFrameSidePx) {
    window_.reset();
  }
}

}  // namespace tp::vision

// tp::vision — AprilTag 3 detection (Olson, "AprilTag: A robust and flexible visual fiducial
// system", ICRA 2011; Wang & Olson, "AprilTag 2", IROS 2016), wrapped with RAII.
//
// The detector, its family and every detection array are owned here; callers get plain structs
// with corners in OpenCV's pixel convention.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "params/params.hpp"

namespace tp::vision {

struct DetectorParams {
  std::string family = "tag36h11";  ///< one of supported_families()
  /// Quad detection runs on the image shrunk by this factor; decoding and edge refinement use
  /// the full image. 2 halves the cost at 1280x960 with no loss on 0.3 m tags at 4 m.
  double decimate = 2.0;
  int threads = 1;           ///< worker threads of the detector
  double sigma_px = 0.0;     ///< Gaussian blur before quad detection [px]; 0.8 for noisy images
  bool refine_edges = true;  ///< snap quad edges to strong gradients (cheap, needed with decimate)
  double decode_sharpening = 0.25;  ///< sharpening of the sampled payload
  /// Detections whose decision margin is below this are dropped (weak decodes are where false
  /// positives and blurred tags live).
  double min_decision_margin = 20.0;
  int max_hamming = 1;  ///< most bit errors corrected in an accepted detection (detector max 2)
  /// Added to AprilTag's corner coordinates to put them in OpenCV's convention (pixel centre at
  /// integer coordinates). AprilTag 3 puts them half a pixel the other way (its issue #121);
  /// measured on rendered tags, see tests/unit/vision.
  double corner_offset_px = -0.5;

  void declare(tp::params::Registry& r, const std::string& prefix = "vision.detector.");
  /// Throws tp::params::ParamError naming the contradiction.
  void validate() const;
};

/// One decoded tag.
struct Detection {
  int id = -1;
  int hamming = 0;               ///< bit errors corrected
  double decision_margin = 0.0;  ///< mean payload contrast over the threshold [grey levels]
  /// Corners [px, OpenCV convention] in AprilTag's order: the printed tag's bottom-left,
  /// bottom-right, top-right, top-left (tag frame (-1,-1), (1,-1), (1,1), (-1,1) with y up).
  std::array<cv::Point2d, 4> corners_px{};
  cv::Point2d center_px;  ///< where the quad's diagonals cross [px]
};

/// Smallest frame side the detector accepts [px].
constexpr int kMinFrameSidePx = 32;

class TagDetector {
 public:
  /// Validates `params` (throws tp::params::ParamError) and creates the detector.
  explicit TagDetector(const DetectorParams& params);
  ~TagDetector();
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;

  /// Detects tags in an 8-bit single-channel image (any row stride, e.g. a cv::Mat ROI).
  /// Throws VisionError for an empty image, another type, or a side below kMinFrameSidePx.
  /// Detections with hamming > max_hamming or decision margin < min_decision_margin are dropped.
  std::vector<Detection> detect(const cv::Mat& gray);

  /// Same on the region `roi` of `gray` (clipped to the image); corners are in full-image pixels.
  std::vector<Detection> detect(const cv::Mat& gray, const cv::Rect& roi);

  const DetectorParams& params() const { return params_; }

 private:
  struct Impl;
  DetectorParams params_;
  std::unique_ptr<Impl> impl_;
};

/// Throws VisionError naming what is wrong when `image` cannot be given to the detector.
void check_detector_image(const cv::Mat& image);

}  // namespace tp::vision

#include "vision/detector.hpp"

#include <apriltag/apriltag.h>

#include <cmath>

#include "vision/family_handle.hpp"
#include "vision/tag_family.hpp"
#include "vision/types.hpp"

namespace tp::vision {

void DetectorParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "family", &family, "AprilTag family of every tag", supported_families())
      .add(p + "decimate", &decimate, "-", 1.0, 8.0,
           "quad detection on the image shrunk by this factor")
      .add(p + "threads", &threads, "-", 1, 64, "detector worker threads")
      .add(p + "sigma_px", &sigma_px, "px", 0.0, 5.0, "Gaussian blur before quad detection")
      .add(p + "refine_edges", &refine_edges, "snap quad edges to strong gradients")
      .add(p + "decode_sharpening", &decode_sharpening, "-", 0.0, 5.0,
           "sharpening of the sampled payload")
      .add(p + "min_decision_margin", &min_decision_margin, "grey levels", 0.0, 255.0,
           "detections with a weaker decode are dropped")
      .add(p + "max_hamming", &max_hamming, "bits", 0, 2,
           "most bit errors corrected in an accepted detection")
      .add(p + "corner_offset_px", &corner_offset_px, "px", -1.0, 1.0,
           "added to AprilTag's corners to get OpenCV's pixel convention");
}

void DetectorParams::validate() const {
  using tp::params::require;
  bool known = false;
  for (const auto& f : supported_families()) {
    known = known || f == family;
  }
  require(known, "vision.detector: unknown family '" + family + "'");
  require(std::isfinite(decimate) && decimate >= 1.0,
          "vision.detector: decimate must be at least 1");
  require(threads >= 1, "vision.detector: threads must be at least 1");
  require(std::isfinite(sigma_px) && sigma_px >= 0.0, "vision.detector: sigma_px must be >= 0");
  require(std::isfinite(decode_sharpening) && decode_sharpening >= 0.0,
          "vision.detector: decode_sharpening must be >= 0");
  require(std::isfinite(min_decision_margin) && min_decision_margin >= 0.0,
          "vision.detector: min_decision_margin must be >= 0");
  require(max_hamming >= 0 && max_hamming <= 2,
          "vision.detector: max_hamming must be 0, 1 or 2 (the detector corrects at most 2)");
  require(std::isfinite(corner_offset_px) && std::abs(corner_offset_px) <= 1.0,
          "vision.detector: corner_offset_px must be within [-1, 1]");
}

namespace {

struct DetectorDeleter {
  void operator()(apriltag_detector_t* d) const { apriltag_detector_destroy(d); }
};
struct DetectionsDeleter {
  void operator()(zarray_t* z) const { apriltag_detections_destroy(z); }
};

}  // namespace

struct TagDetector::Impl {
  // Declaration order matters: the detector refers to the family, so it is destroyed first.
  detail::FamilyHandle family;
  std::unique_ptr<apriltag_detector_t, DetectorDeleter> detector;
  explicit Impl(const std::string& name) : family(name) {}
};

TagDetector::TagDetector(const DetectorParams& params) : params_(params) {
  params_.validate();
  impl_ = std::make_unique<Impl>(params_.family);
  impl_->detector.reset(apriltag_detector_create());
  if (!impl_->detector) {
    throw VisionError("apriltag_detector_create failed");
  }
  apriltag_detector_t* td = impl_->detector.get();
  // Bits corrected sets the size of the decode table: never more than we accept.
  apriltag_detector_add_family_bits(td, impl_->family.get(), params_.max_hamming);
  td->quad_decimate = static_cast<float>(params_.decimate);
  td->quad_sigma = static_cast<float>(params_.sigma_px);
  td->nthreads = params_.threads;
  td->refine_edges = params_.refine_edges;
  td->decode_sharpening = params_.decode_sharpening;
  td->debug = false;
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

void check_detector_image(const cv::Mat& image) {
  if (image.empty()) {
    throw VisionError("empty frame");
  }
  if (image.depth() != CV_8U || image.channels() != 1) {
    throw VisionError("the detector needs an 8-bit single-channel image, got type " +
                      cv::typeToString(image.type()));
  }
  if (image.cols < kMinFrameSidePx || image.rows < kMinFrameSidePx) {
    throw VisionError("frame " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                      " is too small (each side at least " + std::to_string(kMinFrameSidePx) +
                      " px)");
  }
}

std::vector<Detection> TagDetector::detect(const cv::Mat& gray) {
  return detect(gray, cv::Rect(0, 0, gray.cols, gray.rows));
}

std::vector<Detection> TagDetector::detect(const cv::Mat& gray, const cv::Rect& roi_in) {
  check_detector_image(gray);
  const cv::Rect roi = roi_in & cv::Rect(0, 0, gray.cols, gray.rows);
  const cv::Mat sub = gray(roi);
  check_detector_image(sub);
  // image_u8_t is a view: the buffer stays the cv::Mat's, so nothing here needs image_u8_destroy.
  image_u8_t im{sub.cols, sub.rows, static_cast<int32_t>(sub.step[0]), sub.data};
  std::unique_ptr<zarray_t, DetectionsDeleter> found(
      apriltag_detector_detect(impl_->detector.get(), &im));
  std::vector<Detection> out;
  if (!found) {
    return out;
  }
  const double ox = roi.x + params_.corner_offset_px;
  const double oy = roi.y + params_.corner_offset_px;
  for (int i = 0; i < zarray_size(found.get()); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found.get(), i, &d);
    if (d->hamming > params_.max_hamming || d->decision_margin < params_.min_decision_margin) {
      continue;
    }
    Detection o;
    o.id = d->id;
    o.hamming = d->hamming;
    o.decision_margin = d->decision_margin;
    bool finite = std::isfinite(d->c[0]) && std::isfinite(d->c[1]);
    for (int k = 0; k < 4; ++k) {
      o.corners_px[k] = {d->p[k][0] + ox, d->p[k][1] + oy};
      finite = finite && std::isfinite(d->p[k][0]) && std::isfinite(d->p[k][1]);
    }
    o.center_px = {d->c[0] + ox, d->c[1] + oy};
    if (finite) {
      out.push_back(o);
    }
  }
  return out;
}

}  // namespace tp::vision

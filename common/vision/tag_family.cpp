#include "vision/tag_family.hpp"

#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>

#include <cmath>

#include "math/angle.hpp"
#include "vision/family_handle.hpp"
#include "vision/types.hpp"

namespace tp::vision {

const char* to_string(VisionStatus s) {
  switch (s) {
    case VisionStatus::kOk:
      return "ok";
    case VisionStatus::kBadFrame:
      return "bad_frame";
    case VisionStatus::kBadCalibration:
      return "bad_calibration";
    case VisionStatus::kNoFixedTags:
      return "no_fixed_tags";
    case VisionStatus::kTooFewFixedTags:
      return "too_few_fixed_tags";
    case VisionStatus::kBadCameraPose:
      return "bad_camera_pose";
    case VisionStatus::kNoVehicleTag:
      return "no_vehicle_tag";
    case VisionStatus::kVehicleTagAtBorder:
      return "vehicle_tag_at_border";
    case VisionStatus::kVehicleTagDuplicate:
      return "vehicle_tag_duplicate";
    case VisionStatus::kVehicleTagInconsistent:
      return "vehicle_tag_inconsistent";
    case VisionStatus::kVehicleOutsideBed:
      return "vehicle_outside_bed";
  }
  return "unknown";
}

double wrap_angle_rad(double a_rad) {
  return tp::math::wrap_angle_rad(a_rad);
}

namespace detail {

FamilyHandle::FamilyHandle(const std::string& name) {
  if (name == "tag36h11") {
    family_ = tag36h11_create();
    destroy_ = tag36h11_destroy;
  } else if (name == "tag25h9") {
    family_ = tag25h9_create();
    destroy_ = tag25h9_destroy;
  } else if (name == "tag16h5") {
    family_ = tag16h5_create();
    destroy_ = tag16h5_destroy;
  } else if (name == "tagStandard41h12") {
    family_ = tagStandard41h12_create();
    destroy_ = tagStandard41h12_destroy;
  } else {
    std::string list;
    for (const auto& f : supported_families()) {
      list += (list.empty() ? "" : ", ") + f;
    }
    throw VisionError("unknown AprilTag family '" + name + "' (supported: " + list + ")");
  }
  if (family_ == nullptr) {
    throw VisionError("could not create AprilTag family " + name);
  }
}

FamilyHandle::~FamilyHandle() {
  if (family_ != nullptr) {
    destroy_(family_);
  }
}

}  // namespace detail

const std::vector<std::string>& supported_families() {
  static const std::vector<std::string> names = {"tag36h11", "tag25h9", "tag16h5",
                                                 "tagStandard41h12"};
  return names;
}

int family_size(const std::string& family) {
  const detail::FamilyHandle f(family);
  return static_cast<int>(f.get()->ncodes);
}

TagLayout tag_layout(const std::string& family, int id) {
  const detail::FamilyHandle h(family);
  const apriltag_family_t& f = *h.get();
  if (id < 0 || id >= static_cast<int>(f.ncodes)) {
    throw VisionError("tag id " + std::to_string(id) + " is not in " + family + " (ids 0.." +
                      std::to_string(f.ncodes - 1) + ")");
  }
  // The same construction as apriltag_to_image() (which we cannot use: its result needs
  // image_u8_destroy, which Debian's libapriltag does not export): black everywhere, a one-cell
  // white ring just outside the black border (or inside it, for reversed-border families), then
  // the code bits at (bit_x, bit_y) relative to the border's top-left cell. bit_x/bit_y may be
  // "negative" (stored as uint32) for the bits of the Standard families outside the border.
  TagLayout t;
  t.total_width = f.total_width;
  t.width_at_border = f.width_at_border;
  t.reversed_border = f.reversed_border;
  t.cells = cv::Mat1b(f.total_width, f.total_width, uint8_t{0});
  const int n = f.total_width;
  const int white_width = f.width_at_border + (f.reversed_border ? 0 : 2);
  const int ws = (n - white_width) / 2;
  for (int i = 0; i < white_width - 1; ++i) {
    t.cells(ws, ws + i) = 255;
    t.cells(ws + i, n - 1 - ws) = 255;
    t.cells(n - 1 - ws, ws + i + 1) = 255;
    t.cells(ws + 1 + i, ws) = 255;
  }
  const int border_start = (n - f.width_at_border) / 2;
  const uint64_t code = f.codes[id];
  for (uint32_t i = 0; i < f.nbits; ++i) {
    if (code & (uint64_t{1} << (f.nbits - i - 1))) {
      const int x = static_cast<int>(static_cast<int32_t>(f.bit_x[i])) + border_start;
      const int y = static_cast<int>(static_cast<int32_t>(f.bit_y[i])) + border_start;
      if (x >= 0 && y >= 0 && x < n && y < n) {
        t.cells(y, x) = 255;
      }
    }
  }
  return t;
}

}  // namespace tp::vision

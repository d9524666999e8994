// tp::vision — AprilTag 3 family layouts (Krogius, Haggenmiller & Olson, "Flexible Layouts for
// Fiducial Tags", IROS 2019): which families are supported and the printed bitmap of a tag, taken
// from the family's own code bits so that a rendered tag is exactly what the detector decodes.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace tp::vision {

/// The families trackpilot supports: tag36h11 (default), tag25h9, tag16h5, tagStandard41h12.
const std::vector<std::string>& supported_families();

/// The printed layout of one tag.
///
/// `cells` is total_width x total_width, rows top to bottom as printed, 0 = black, 255 = white,
/// including the outer white ring of the classic families. The detector's quad (and a tag's
/// size_m in the tag map) is the inner width_at_border x width_at_border cells, centred.
struct TagLayout {
  cv::Mat1b cells;
  int total_width = 0;
  int width_at_border = 0;
  bool reversed_border = false;
};

/// Layout of tag `id` of `family`; throws VisionError for an unknown family or an id outside
/// [0, family_size(family)).
TagLayout tag_layout(const std::string& family, int id);

/// Number of codes (tag ids) in `family`; throws VisionError for an unknown family.
int family_size(const std::string& family);

}  // namespace tp::vision

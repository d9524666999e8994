// Internal to tp_vision: RAII ownership of an AprilTag 3 family (apriltag_family_t).
// Only the .cpp files of tp_vision include this; the public headers carry no apriltag types.
#pragma once

#include <string>

#include <apriltag/apriltag.h>

namespace tp::vision::detail {

/// Owns one apriltag_family_t made by its <name>_create() and frees it with <name>_destroy().
/// A family must not be shared between detectors (the detector keeps decode tables in it).
class FamilyHandle {
 public:
  /// Throws VisionError naming the supported families when `name` is not one of them.
  explicit FamilyHandle(const std::string& name);
  ~FamilyHandle();
  FamilyHandle(const FamilyHandle&) = delete;
  FamilyHandle& operator=(const FamilyHandle&) = delete;
  FamilyHandle(FamilyHandle&& o) noexcept : family_(o.family_), destroy_(o.destroy_) {
    o.family_ = nullptr;
  }
  FamilyHandle& operator=(FamilyHandle&&) = delete;

  apriltag_family_t* get() const { return family_; }

 private:
  apriltag_family_t* family_ = nullptr;
  void (*destroy_)(apriltag_family_t*) = nullptr;
};

}  // namespace tp::vision::detail

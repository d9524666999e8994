// The recorder's view of trackpilot's topic types: the list of every type, dispatch from a DDS
// type name to the C++ type, and CDR encoding of a sample exactly as DDS puts it on the wire
// (the generated PubSubType's serialize, with its 4-byte encapsulation header), so a recorded
// payload decodes to the sample that was received and replays unchanged.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "bus/types.hpp"
#include "recorder/bag.hpp"

namespace tp::recorder {

/// Every topic type of common/bus/types.hpp. A type added there must be added here (the unit
/// test of the CSV columns checks each IDL struct with a header is listed).
using AllTypes =
    std::tuple<msg::TrackSpeedCommand, msg::TrackOdometry, msg::YawRate, msg::MotorDrive,
               msg::DriveFeedback, msg::GyroSample, msg::PoseFix, msg::NavState, msg::Mission,
               msg::MissionCommand, msg::GuidanceReference, msg::PathStatus, msg::Clock,
               msg::Health, msg::PlantTruth, msg::CameraFrame, msg::DrawbarPull>;

/// The DDS type name of T, e.g. "tp::msg::NavState".
template <class T>
const std::string& type_name_of() {
  static const std::string name = typename bus::TypeSupportOf<T>::type().getName();
  return name;
}

namespace detail {
template <class F, class... Ts>
bool visit_type_in(const std::string& name, F& f, std::tuple<Ts...>*) {
  return ((name == type_name_of<Ts>() ? (f(static_cast<Ts*>(nullptr)), true) : false) || ...);
}
}  // namespace detail

/// Calls `f(static_cast<T*>(nullptr))` for the type T whose DDS name is `name`; false when no
/// trackpilot type has that name.
template <class F>
bool visit_type(const std::string& name, F&& f) {
  return detail::visit_type_in(name, f, static_cast<AllTypes*>(nullptr));
}

/// Encodes and decodes samples of T, reusing one buffer. One thread at a time per Codec.
template <class T>
class Codec {
 public:
  /// The sample as CDR bytes (encapsulation header included) into `out`.
  void encode(const T& sample, std::vector<std::uint8_t>& out) {
    T* p = const_cast<T*>(&sample);  // the generated API takes void*; serialize only reads
    const std::uint32_t size = ts_.getSerializedSizeProvider(p)();
    if (payload_.max_size < size) payload_.reserve(size);
    if (!ts_.serialize(p, &payload_))
      throw BagError("cannot serialize a " + type_name_of<T>() + " sample");
    out.assign(payload_.data, payload_.data + payload_.length);
  }
  /// Decodes `data` into `sample`; throws BagError when it is not a valid sample of T.
  void decode(const std::vector<std::uint8_t>& data, T& sample) {
    if (data.size() < 4 || data.size() > kMaxPayload)
      throw BagError("payload of " + std::to_string(data.size()) + " bytes is not a valid " +
                     type_name_of<T>());
    const auto n = static_cast<std::uint32_t>(data.size());
    if (payload_.max_size < n) payload_.reserve(n);
    std::memcpy(payload_.data, data.data(), n);
    payload_.length = n;
    bool ok = false;
    try {
      ok = ts_.deserialize(&payload_, &sample);
    } catch (const std::exception& e) {
      throw BagError("payload is not a valid " + type_name_of<T>() + ": " + e.what());
    }
    if (!ok) throw BagError("payload is not a valid " + type_name_of<T>() + " (too short)");
  }
  T decode(const std::vector<std::uint8_t>& data) {
    T sample;
    decode(data, sample);
    return sample;
  }

 private:
  static constexpr std::size_t kMaxPayload = 64u << 20;
  typename bus::TypeSupportOf<T>::type ts_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_{256};
};

}  // namespace tp::recorder

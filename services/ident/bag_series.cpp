#include "ident/bag_series.hpp"

#include <algorithm>
#include <cmath>

#include "bus/topics.hpp"
#include "recorder/bag.hpp"
#include "recorder/codec.hpp"

namespace tp::ident {
namespace {

using tp::recorder::BagReader;

/// Every recorded sample of type T on topic `name` for `vehicle` (all vehicles when empty), in
/// bus-stamp order.
template <class T>
std::vector<T> read_topic(const BagReader& bag, const std::string& name,
                          const std::string& vehicle) {
  std::vector<T> out;
  const auto info = bag.topic(name);
  if (!info || info->type != tp::recorder::type_name_of<T>()) return out;
  tp::recorder::Codec<T> codec;
  bag.for_each(
      [&](const tp::recorder::Message& m) {
        T s = codec.decode(m.data);
        if (vehicle.empty() || s.vehicle_id().to_string() == vehicle) out.push_back(std::move(s));
        return true;
      },
      {info->id});
  std::stable_sort(out.begin(), out.end(),
                   [](const T& a, const T& b) { return a.hdr().stamp_ns() < b.hdr().stamp_ns(); });
  return out;
}

double secs(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-9;
}

}  // namespace

BagSeries read_bag_series(const std::string& path, const BagSeriesOptions& o) {
  namespace topic = tp::bus::topic;
  BagReader bag(path);
  BagSeries out;
  auto& s = out.series;
  std::string vehicle = o.vehicle_id;

  // Track angles.
  auto odo = (o.tracks == "feedback")
                 ? std::vector<msg::TrackOdometry>{}
                 : read_topic<msg::TrackOdometry>(bag, topic::kTrackOdometry, vehicle);
  if (!odo.empty()) {
    if (vehicle.empty()) vehicle = odo.front().vehicle_id().to_string();
    out.tracks_topic = topic::kTrackOdometry;
    for (const auto& m : odo) {
      if (m.vehicle_id().to_string() != vehicle) continue;
      s.track_t_s.push_back(secs(m.hdr().stamp_ns()));
      s.left_angle_rad.push_back(m.left_rad());
      s.right_angle_rad.push_back(m.right_rad());
    }
  } else if (o.tracks != "odometry") {
    auto fb = read_topic<msg::DriveFeedback>(bag, topic::kDriveFeedback, vehicle);
    if (!fb.empty() && vehicle.empty()) vehicle = fb.front().vehicle_id().to_string();
    out.tracks_topic = topic::kDriveFeedback;
    for (const auto& m : fb) {
      if (m.vehicle_id().to_string() != vehicle) continue;
      if (m.counts_per_rev() == 0) throw IdentError(path + ": DriveFeedback with 0 counts/rev");
      const double k = 2 * M_PI / m.counts_per_rev();
      s.track_t_s.push_back(secs(m.hdr().stamp_ns()));
      s.left_angle_rad.push_back(k * static_cast<double>(m.left_counts()));
      s.right_angle_rad.push_back(k * static_cast<double>(m.right_counts()));
    }
  }
  if (s.track_t_s.empty()) {
    throw IdentError(path + ": no track motion recorded (" + topic::kTrackOdometry + " or " +
                     topic::kDriveFeedback + (vehicle.empty() ? "" : " of vehicle " + vehicle) +
                     ")");
  }
  out.vehicle_id = vehicle;

  // Motion over ground.
  if (o.ground != "nav") {
    for (const auto& m : read_topic<msg::PoseFix>(bag, topic::kPoseFix, vehicle)) {
      s.pos_t_s.push_back(secs(m.hdr().stamp_ns()));
      s.x_m.push_back(m.pose().x_m());
      s.y_m.push_back(m.pose().y_m());
      s.yaw_rad.push_back(m.pose().yaw_rad());
    }
    if (!s.pos_t_s.empty()) out.ground_topic = topic::kPoseFix;
  }
  if (s.pos_t_s.empty() && o.ground != "fix") {
    for (const auto& m : read_topic<msg::NavState>(bag, topic::kNavState, vehicle)) {
      if (!m.valid()) continue;
      s.pos_t_s.push_back(secs(m.hdr().stamp_ns()));
      s.x_m.push_back(m.pose().x_m());
      s.y_m.push_back(m.pose().y_m());
      s.yaw_rad.push_back(m.pose().yaw_rad());
      s.speed_t_s.push_back(secs(m.hdr().stamp_ns()));
      s.speed_m_s.push_back(m.speed_m_s());
    }
    if (!s.pos_t_s.empty()) out.ground_topic = topic::kNavState;
  }
  if (s.pos_t_s.empty()) {
    throw IdentError(path + ": no motion over ground recorded (" + topic::kPoseFix + " or " +
                     topic::kNavState + ")");
  }

  // Load cell.
  for (const auto& m : read_topic<msg::DrawbarPull>(bag, topic::kDrawbarPull, vehicle)) {
    s.load_t_s.push_back(secs(m.hdr().stamp_ns()));
    s.load_n.push_back(m.force_n());
  }
  if (!s.load_t_s.empty()) out.load_topic = topic::kDrawbarPull;
  return out;
}

}  // namespace tp::ident

#include "recorder/csv_fields.hpp"

#include <charconv>
#include <cmath>
#include <functional>
#include <type_traits>

#include "recorder/codec.hpp"

namespace tp::recorder {
namespace {

template <std::size_t N>
using FixedString = eprosima::fastrtps::fixed_string<N>;

/// Collects column names; values are ignored.
struct NameSink {
  std::vector<std::string> names;
  template <class V>
  void operator()(const std::string& name, const V&) {
    names.push_back(name);
  }
};

/// Formats values; names are ignored.
struct ValueSink {
  std::vector<std::string> cells;
  void operator()(const std::string&, double v) { cells.push_back(csv_number(v)); }
  void operator()(const std::string&, bool v) { cells.push_back(v ? "1" : "0"); }
  void operator()(const std::string&, const std::string& v) { cells.push_back(csv_escape(v)); }
  template <std::size_t N>
  void operator()(const std::string&, const FixedString<N>& v) {
    cells.push_back(csv_escape(v.to_string()));
  }
  template <class I, std::enable_if_t<std::is_integral_v<I> && !std::is_same_v<I, bool>, int> = 0>
  void operator()(const std::string&, I v) {
    cells.push_back(std::is_signed_v<I> ? std::to_string(static_cast<long long>(v))
                                        : std::to_string(static_cast<unsigned long long>(v)));
  }
};

// One visitor per IDL struct, fields in IDL order. S is NameSink or ValueSink.
template <class S>
void visit(S& s, const msg::Header& h, const std::string& p) {
  s(p + "seq", h.seq());
  s(p + "stamp_ns", h.stamp_ns());
}
template <class S>
void visit(S& s, const msg::Pose2D& x, const std::string& p) {
  s(p + "x_m", x.x_m());
  s(p + "y_m", x.y_m());
  s(p + "yaw_rad", x.yaw_rad());
}
template <class S, class A>
void visit_array(S& s, const A& a, const std::string& name) {
  for (std::size_t i = 0; i < a.size(); ++i) s(name + std::to_string(i), a[i]);
}
template <class S, class M>
void visit_head(S& s, const M& m) {
  s("vehicle_id", m.vehicle_id());
  visit(s, m.hdr(), "hdr.");
}
template <class S, class Seq>
void visit_size(S& s, const Seq& q, const std::string& name) {
  s(name + "_size", static_cast<std::uint64_t>(q.size()));
}

template <class S>
void visit(S& s, const msg::TrackSpeedCommand& m) {
  visit_head(s, m);
  s("left_rad_s", m.left_rad_s());
  s("right_rad_s", m.right_rad_s());
  s("slip_left", m.slip_left());
  s("slip_right", m.slip_right());
  s("active", m.active());
}
template <class S>
void visit(S& s, const msg::TrackOdometry& m) {
  visit_head(s, m);
  s("left_rad_s", m.left_rad_s());
  s("right_rad_s", m.right_rad_s());
  s("left_rad", m.left_rad());
  s("right_rad", m.right_rad());
  s("cmd_left_rad_s", m.cmd_left_rad_s());
  s("cmd_right_rad_s", m.cmd_right_rad_s());
  s("gate_state", m.gate_state());
  s("latched", m.latched());
  s("stop_cause", m.stop_cause());
}
template <class S>
void visit(S& s, const msg::YawRate& m) {
  visit_head(s, m);
  s("rate_rad_s", m.rate_rad_s());
}
template <class S>
void visit(S& s, const msg::MotorDrive& m) {
  visit_head(s, m);
  s("left_rad_s", m.left_rad_s());
  s("right_rad_s", m.right_rad_s());
  s("enable", m.enable());
}
template <class S>
void visit(S& s, const msg::DriveFeedback& m) {
  visit_head(s, m);
  s("left_counts", m.left_counts());
  s("right_counts", m.right_counts());
  s("left_rad_s", m.left_rad_s());
  s("right_rad_s", m.right_rad_s());
  s("counts_per_rev", m.counts_per_rev());
  s("fault", m.fault());
}
template <class S>
void visit(S& s, const msg::GyroSample& m) {
  visit_head(s, m);
  s("rate_rad_s", m.rate_rad_s());
}
template <class S>
void visit(S& s, const msg::PoseFix& m) {
  visit_head(s, m);
  visit(s, m.pose(), "pose.");
  visit_array(s, m.cov(), "cov");
  s("source", m.source());
  s("latency_s", m.latency_s());
}
template <class S>
void visit(S& s, const msg::NavState& m) {
  visit_head(s, m);
  visit(s, m.pose(), "pose.");
  s("speed_m_s", m.speed_m_s());
  s("yaw_rate_rad_s", m.yaw_rate_rad_s());
  s("slip_left", m.slip_left());
  s("slip_right", m.slip_right());
  s("gyro_bias_rad_s", m.gyro_bias_rad_s());
  visit_array(s, m.cov(), "cov");
  s("since_fix_s", m.since_fix_s());
  s("valid", m.valid());
}
template <class S>
void visit(S& s, const msg::Mission& m) {
  visit_head(s, m);
  s("mission_id", m.mission_id());
  visit_size(s, m.waypoints(), "waypoints");
  s("los_k", m.los_k());
  s("vehicle_length_m", m.vehicle_length_m());
  s("accept_radius_m", m.accept_radius_m());
  s("law", m.law());
  s("link_loss_policy", m.link_loss_policy());
  s("link_loss_timeout_s", m.link_loss_timeout_s());
}
template <class S>
void visit(S& s, const msg::MissionCommand& m) {
  visit_head(s, m);
  s("mission_id", m.mission_id());
  s("command", m.command());
  s("command_id", m.command_id());
  s("status_stamp_ns", m.status_stamp_ns());
}
template <class S>
void visit(S& s, const msg::GuidanceReference& m) {
  visit_head(s, m);
  s("speed_m_s", m.speed_m_s());
  s("heading_rad", m.heading_rad());
  s("heading_rate_rad_s", m.heading_rate_rad_s());
  s("active", m.active());
}
template <class S>
void visit(S& s, const msg::PathStatus& m) {
  visit_head(s, m);
  s("mission_id", m.mission_id());
  s("state", m.state());
  s("segment", m.segment());
  s("u", m.u());
  s("cross_track_m", m.cross_track_m());
  s("along_track_m", m.along_track_m());
  s("progress", m.progress());
  s("remaining_m", m.remaining_m());
  visit(s, m.los_point(), "los_point.");
  s("last_command_id", m.last_command_id());
  s("last_command_accepted", m.last_command_accepted());
  s("reason", m.reason());
  s("stop_cause", m.stop_cause());
}
template <class S>
void visit(S& s, const msg::Clock& m) {
  visit_head(s, m);
  s("real_time_factor", m.real_time_factor());
  s("paused", m.paused());
}
template <class S>
void visit(S& s, const msg::Health& m) {
  s("vehicle_id", m.vehicle_id());
  s("service", m.service());
  visit(s, m.hdr(), "hdr.");
  s("state", m.state());
  s("last_error", m.last_error());
  s("steps", m.steps());
  s("identity", m.identity());
  s("identity_expires_s", m.identity_expires_s());
}
template <class S>
void visit(S& s, const msg::PlantTruth& m) {
  visit_head(s, m);
  visit(s, m.pose(), "pose.");
  s("vx_m_s", m.vx_m_s());
  s("vy_m_s", m.vy_m_s());
  s("yaw_rate_rad_s", m.yaw_rate_rad_s());
  s("left_rad_s", m.left_rad_s());
  s("right_rad_s", m.right_rad_s());
  s("slip_left", m.slip_left());
  s("slip_right", m.slip_right());
  s("traction_left_n", m.traction_left_n());
  s("traction_right_n", m.traction_right_n());
  s("hose_fx_n", m.hose_fx_n());
  s("hose_fy_n", m.hose_fy_n());
}
template <class S>
void visit(S& s, const msg::CameraFrame& m) {
  visit_head(s, m);
  s("camera_id", m.camera_id());
  s("width_px", m.width_px());
  s("height_px", m.height_px());
  s("encoding", m.encoding());
  visit_size(s, m.data(), "data");
}
template <class S>
void visit(S& s, const msg::DrawbarPull& m) {
  visit_head(s, m);
  s("force_n", m.force_n());
  s("lateral_n", m.lateral_n());
}

}  // namespace

struct CsvTable::Impl {
  std::vector<std::string> columns;
  std::function<std::vector<std::string>(const std::vector<std::uint8_t>&)> cells;
};

CsvTable::CsvTable(const std::string& type) : impl_(std::make_unique<Impl>()) {
  const bool known = visit_type(type, [this](auto* tag) {
    using T = std::remove_pointer_t<decltype(tag)>;
    NameSink names;
    visit(names, T{});
    impl_->columns = names.names;
    auto codec = std::make_shared<Codec<T>>();
    auto sample = std::make_shared<T>();
    impl_->cells = [codec, sample](const std::vector<std::uint8_t>& data) {
      codec->decode(data, *sample);
      ValueSink values;
      visit(values, *sample);
      return values.cells;
    };
  });
  if (!known) throw BagError("no CSV layout for type '" + type + "' (not a trackpilot type)");
}

CsvTable::~CsvTable() = default;

const std::vector<std::string>& CsvTable::columns() const {
  return impl_->columns;
}

std::vector<std::string> CsvTable::cells(const std::vector<std::uint8_t>& data) {
  return impl_->cells(data);
}

std::string csv_escape(const std::string& text) {
  const bool quote = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // Shortest text that reads back to the same double (0.7, not 0.69999999999999996).
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace tp::recorder

// TrackEkf: input validation, entry points and estimates (history and replay in
// track_ekf_replay.cpp).
#include "estimation/track_ekf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tp::estimation {

namespace {
// Stamps beyond this (about 146 years) are rejected so that stamp + timeout never overflows.
constexpr Nanos kMaxStamp = std::numeric_limits<Nanos>::max() / 2;

bool stamp_ok(Nanos t) {
  return t >= 0 && t <= kMaxStamp;
}

bool finite(const StateVector& x, const StateMatrix& P) {
  return x.allFinite() && P.allFinite();
}

FixResult invalid(const char* why) {
  return {FixStatus::RejectedInvalid, 0.0, why};
}

/// Reads a row-major 3x3 pose covariance; empty reason when it is finite, symmetric and positive
/// definite.
const char* read_covariance(const std::array<double, 9>& c, Eigen::Matrix3d& R) {
  for (double e : c) {
    if (!std::isfinite(e)) {
      return "covariance is not finite";
    }
  }
  R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(c.data());
  const double scale = R.diagonal().cwiseAbs().maxCoeff();
  if ((R - R.transpose()).cwiseAbs().maxCoeff() > 1e-6 * scale) {
    return "covariance not symmetric";
  }
  R = 0.5 * (R + R.transpose()).eval();
  if ((R.diagonal().array() <= 0).any() || R.llt().info() != Eigen::Success) {
    return "covariance not positive definite";
  }
  return "";
}
}  // namespace

TrackEkf::TrackEkf(const tp::vehicle::VehicleParams& vehicle, const EkfParams& params)
    : v_(vehicle), p_(params) {
  v_.validate();
  p_.validate();
  tp::params::require(v_.sprocket_radius_m > 0 && v_.half_gauge_m > 0,
                      "fusion: vehicle sprocket_radius_m and half_gauge_m must be positive");
  gate_ = p_.gate_threshold();
}

void TrackEkf::reset() {
  events_.clear();
  base_ = Filter{};
  current_ = Filter{};
  pruned_ = false;
  base_stamp_ = 0;
  stats_ = EkfStats{};
}

InputStatus TrackEkf::insert_input(Event e, long& accepted_counter) {
  const FixResult r = insert(std::move(e));
  if (r.status == FixStatus::RejectedStale) return InputStatus::RejectedStale;
  if (r.status == FixStatus::RejectedInvalid) return InputStatus::RejectedInvalid;
  ++accepted_counter;
  return InputStatus::Accepted;
}

InputStatus TrackEkf::on_tracks(Nanos stamp, double left_rad_s, double right_rad_s) {
  if (!stamp_ok(stamp) || !std::isfinite(left_rad_s) || !std::isfinite(right_rad_s) ||
      std::abs(left_rad_s) > p_.max_track_speed_rad_s ||
      std::abs(right_rad_s) > p_.max_track_speed_rad_s) {
    ++stats_.rejected_invalid;
    return InputStatus::RejectedInvalid;
  }
  Event e;
  e.stamp = stamp;
  e.kind = Kind::Tracks;
  e.a = left_rad_s;
  e.b = right_rad_s;
  return insert_input(std::move(e), stats_.tracks);
}

InputStatus TrackEkf::on_gyro(Nanos stamp, double rate_rad_s) {
  if (!stamp_ok(stamp) || !std::isfinite(rate_rad_s) ||
      std::abs(rate_rad_s) > p_.max_gyro_rate_rad_s) {
    ++stats_.rejected_invalid;
    return InputStatus::RejectedInvalid;
  }
  Event e;
  e.stamp = stamp;
  e.kind = Kind::Gyro;
  e.a = rate_rad_s;
  return insert_input(std::move(e), stats_.gyros);
}

FixResult TrackEkf::on_fix(Nanos capture_stamp, double x_m, double y_m, double yaw_rad,
                           const std::array<double, 9>& cov) {
  Event e;
  e.stamp = capture_stamp;
  e.kind = Kind::Fix;
  e.a = x_m;
  e.b = y_m;
  e.c = yaw_rad;
  FixResult r;
  const char* why = read_covariance(cov, e.R);
  if (!stamp_ok(capture_stamp)) {
    r = invalid("stamp out of range");
  } else if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad)) {
    r = invalid("pose is not finite");
  } else if (*why) {
    r = invalid(why);
  } else {
    e.c = wrap_angle(yaw_rad);
    r = insert(std::move(e));
  }
  switch (r.status) {
    case FixStatus::Accepted:
      ++stats_.fixes_accepted;
      break;
    case FixStatus::Initialised:
    case FixStatus::Reinitialised:
      ++stats_.fixes_initialised;
      break;
    case FixStatus::RejectedGate:
      ++stats_.fixes_gated;
      break;
    case FixStatus::RejectedStale:
      break;  // counted in insert()
    case FixStatus::RejectedInvalid:
      ++stats_.rejected_invalid;
      break;
  }
  return r;
}

FixResult TrackEkf::init(Nanos stamp, double x_m, double y_m, double yaw_rad,
                         const std::array<double, 9>& cov) {
  Event e;
  e.stamp = stamp;
  e.kind = Kind::Init;
  e.a = x_m;
  e.b = y_m;
  e.c = wrap_angle(yaw_rad);
  const char* why = read_covariance(cov, e.R);
  FixResult r;
  if (!stamp_ok(stamp)) {
    r = invalid("stamp out of range");
  } else if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(yaw_rad)) {
    r = invalid("pose is not finite");
  } else if (*why) {
    r = invalid(why);
  } else {
    r = insert(std::move(e));
  }
  if (r.status == FixStatus::Initialised) {
    ++stats_.fixes_initialised;
  }
  if (r.status == FixStatus::RejectedInvalid) {
    ++stats_.rejected_invalid;
  }
  return r;
}

NavEstimate TrackEkf::estimate() const {
  if (events_.empty()) {
    return NavEstimate{};
  }
  return estimate_at(events_.back().stamp);
}

NavEstimate TrackEkf::estimate_at(Nanos stamp) const {
  if (events_.empty() || !stamp_ok(stamp)) {
    NavEstimate n;
    n.stamp_ns = stamp;
    return n;
  }
  if (stamp >= events_.back().stamp) {
    Filter f = current_;
    predict_to(f, stamp);
    return make_estimate(f, stamp);
  }
  if (stale(stamp)) {
    NavEstimate n;
    n.stamp_ns = stamp;
    return n;
  }
  auto pos = std::upper_bound(events_.begin(), events_.end(), stamp,
                              [](Nanos s, const Event& ev) { return s < ev.stamp; });
  Filter f = pos == events_.begin() ? base_ : std::prev(pos)->after;
  predict_to(f, stamp);
  return make_estimate(f, stamp);
}

NavEstimate TrackEkf::make_estimate(const Filter& f, Nanos stamp) const {
  NavEstimate n;
  n.stamp_ns = stamp;
  if (!f.initialised || !finite(f.x, f.P)) {
    return n;
  }
  const bool fresh =
      f.have_tracks && stamp < f.tracks_stamp + tp::time::from_seconds(p_.track_timeout_s);
  const double wl = fresh ? f.left_rad_s : 0.0, wr = fresh ? f.right_rad_s : 0.0;
  n.initialised = true;
  n.x_m = f.x(kX);
  n.y_m = f.x(kY);
  n.yaw_rad = f.x(kYaw);
  n.speed_m_s = kinematic_speed(f.x, wl, wr, v_);
  n.yaw_rate_rad_s = kinematic_yaw_rate(f.x, wl, wr, v_);
  n.slip_left = f.x(kSlipLeft);
  n.slip_right = f.x(kSlipRight);
  n.gyro_bias_rad_s = f.x(kGyroBias);
  Eigen::Map<Eigen::Matrix<double, kStateSize, kStateSize, Eigen::RowMajor>>(n.covariance.data()) =
      f.P;
  const double a = f.P(kX, kX), c = f.P(kY, kY), b = f.P(kX, kY);
  const double largest = 0.5 * (a + c) + std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  n.position_std_m = std::sqrt(std::max(0.0, largest));
  n.time_since_fix_s = tp::time::to_seconds(stamp - f.last_fix_stamp);
  n.tracks_age_s = f.have_tracks ? tp::time::to_seconds(stamp - f.tracks_stamp) : 0.0;
  // Dead reckoning is trusted for at most fix_timeout_s, and only while its uncertainty is small.
  n.valid =
      n.time_since_fix_s <= p_.fix_timeout_s && n.position_std_m <= p_.valid_max_position_std_m;
  return n;
}

const char* to_string(FixStatus s) {
  switch (s) {
    case FixStatus::Accepted:
      return "accepted";
    case FixStatus::Initialised:
      return "initialised";
    case FixStatus::Reinitialised:
      return "reinitialised";
    case FixStatus::RejectedGate:
      return "rejected_gate";
    case FixStatus::RejectedStale:
      return "rejected_stale";
    case FixStatus::RejectedInvalid:
      return "rejected_invalid";
  }
  return "unknown";
}

const char* to_string(InputStatus s) {
  switch (s) {
    case InputStatus::Accepted:
      return "accepted";
    case InputStatus::RejectedInvalid:
      return "rejected_invalid";
    case InputStatus::RejectedStale:
      return "rejected_stale";
  }
  return "unknown";
}

}  // namespace tp::estimation

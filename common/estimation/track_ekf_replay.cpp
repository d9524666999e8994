// TrackEkf: the input history, replay of late inputs, and the filter steps each input makes.
// (The entry points that validate inputs, and the estimates, are in track_ekf.cpp.)
#include <algorithm>
#include <cmath>

#include "estimation/track_ekf.hpp"

namespace tp::estimation {

namespace {
bool finite(const StateVector& x, const StateMatrix& P) {
  return x.allFinite() && P.allFinite();
}

FixResult invalid(const char* why) {
  return {FixStatus::RejectedInvalid, 0.0, why};
}
}  // namespace

bool TrackEkf::stale(Nanos stamp) const {
  if (pruned_ && stamp < base_stamp_) {
    return true;
  }
  if (events_.empty()) {
    return false;
  }
  return stamp < events_.back().stamp - tp::time::from_seconds(p_.history_s);
}

FixResult TrackEkf::insert(Event e) {
  if (stale(e.stamp)) {
    ++stats_.rejected_stale;
    return {FixStatus::RejectedStale, 0.0, "older than the history"};
  }
  // After every stored input with a stamp <= e.stamp: equal stamps keep their arrival order.
  auto pos = std::upper_bound(events_.begin(), events_.end(), e.stamp,
                              [](Nanos s, const Event& ev) { return s < ev.stamp; });
  Filter f = pos == events_.begin() ? base_ : std::prev(pos)->after;
  const FixResult result = apply(f, e);
  if (result.status == FixStatus::RejectedInvalid) {
    return result;
  }
  e.after = f;
  pos = events_.insert(pos, std::move(e));
  if (std::next(pos) != events_.end()) {
    ++stats_.replays;
    for (auto it = std::next(pos); it != events_.end(); ++it) {
      apply(f, *it);  // a replayed input that now fails leaves f as it was
      it->after = f;
    }
  }
  current_ = f;
  prune();
  return result;
}

void TrackEkf::prune() {
  const Nanos horizon = events_.back().stamp - tp::time::from_seconds(p_.history_s);
  while (events_.size() > 1 && (events_.front().stamp < horizon ||
                                events_.size() > static_cast<size_t>(p_.history_max_events))) {
    base_ = std::move(events_.front().after);
    base_stamp_ = events_.front().stamp;
    pruned_ = true;
    events_.pop_front();
  }
}

void TrackEkf::predict_to(Filter& f, Nanos t) const {
  if (!f.initialised) {
    return;
  }
  const Nanos max_step = std::max<Nanos>(1, tp::time::from_seconds(p_.max_step_s));
  const Nanos timeout = tp::time::from_seconds(p_.track_timeout_s);
  while (f.t < t) {
    Nanos end = t;
    double wl = 0, wr = 0;
    const bool moving = f.have_tracks && (f.left_rad_s != 0 || f.right_rad_s != 0) &&
                        f.t < f.tracks_stamp + timeout;
    if (moving) {
      end = std::min({t, f.tracks_stamp + timeout, f.t + max_step});
      wl = f.left_rad_s;
      wr = f.right_rad_s;
    }
    // Standing still the model is linear (F = I), so one step of any length is exact.
    const double dt_s = tp::time::to_seconds(end - f.t);
    predict(f.x, f.P, wl, wr, dt_s, v_, p_);
    f.left_angle_rad += wl * dt_s;
    f.right_angle_rad += wr * dt_s;
    f.t = end;
  }
}

void TrackEkf::set_pose(Filter& f, const Event& e) const {
  const bool was_initialised = f.initialised;
  if (was_initialised) {
    predict_to(f, e.stamp);  // slips and bias keep their (grown) uncertainty
    f.P.block<3, kStateSize - 3>(0, 3).setZero();
    f.P.block<kStateSize - 3, 3>(3, 0).setZero();
    f.P.topLeftCorner<3, 3>() = e.R;
  } else {
    f.x.setZero();
    f.x(kSlipLeft) = f.x(kSlipRight) = p_.initial_slip;
    f.P = initial_covariance(e.R, p_);
  }
  f.x(kX) = e.a;
  f.x(kY) = e.b;
  f.x(kYaw) = e.c;
  f.initialised = true;
  f.t = e.stamp;
  f.last_fix_stamp = e.stamp;
  f.rejected.clear();
  if (!was_initialised) {
    f.window_start = e.stamp;
    f.gyro_samples = 0;
    f.gyro_sum_rad_s = f.left_angle_rad = f.right_angle_rad = 0;
  }
}

FixResult TrackEkf::apply(Filter& f, const Event& e) const {
  switch (e.kind) {
    case Kind::Tracks:
      predict_to(f, e.stamp);
      f.left_rad_s = e.a;
      f.right_rad_s = e.b;
      f.have_tracks = true;
      f.tracks_stamp = e.stamp;
      return {FixStatus::Accepted, 0.0, ""};
    case Kind::Gyro:
      if (!f.initialised) {
        return {FixStatus::Accepted, 0.0, "not initialised: ignored"};
      }
      if (!apply_gyro(f, e)) {
        return invalid("gyro update not finite");
      }
      return {FixStatus::Accepted, 0.0, ""};
    case Kind::Fix:
      return apply_fix(f, e);
    case Kind::Init:
      set_pose(f, e);
      return {FixStatus::Initialised, 0.0, "init"};
  }
  return invalid("unknown input");
}

bool TrackEkf::apply_gyro(Filter& f, const Event& e) const {
  Filter g = f;
  predict_to(g, e.stamp);
  g.gyro_sum_rad_s += e.a;
  ++g.gyro_samples;
  const Nanos span = g.t - g.window_start;
  if (span >= tp::time::from_seconds(p_.gyro_window_s)) {
    const double window_s = tp::time::to_seconds(span);
    double wl = 0, wr = 0;
    if (span > 0) {
      wl = g.left_angle_rad / window_s;
      wr = g.right_angle_rad / window_s;
    } else if (g.have_tracks && g.t < g.tracks_stamp + tp::time::from_seconds(p_.track_timeout_s)) {
      wl = g.left_rad_s;
      wr = g.right_rad_s;
    }
    const double var = gyro_variance(g.x, g.gyro_samples, window_s, v_, p_);
    gyro_update(g.x, g.P, g.gyro_sum_rad_s / g.gyro_samples, wl, wr, var, v_, p_);
    g.window_start = g.t;
    g.gyro_samples = 0;
    g.gyro_sum_rad_s = g.left_angle_rad = g.right_angle_rad = 0;
  }
  if (!finite(g.x, g.P)) {
    return false;
  }
  f = std::move(g);
  return true;
}

FixResult TrackEkf::apply_fix(Filter& f, const Event& e) const {
  if (!f.initialised) {
    set_pose(f, e);
    return {FixStatus::Initialised, 0.0, "first fix"};
  }
  Filter g = f;
  predict_to(g, e.stamp);
  const Eigen::Vector3d z(e.a, e.b, e.c);
  const PoseInnovation in = pose_innovation(g.x, g.P, z, e.R);
  if (!std::isfinite(in.nis)) {
    return invalid("innovation not finite");
  }
  if (in.nis <= gate_) {
    pose_update(g.x, g.P, in, e.R, p_);
    if (!finite(g.x, g.P)) {
      return invalid("fix update not finite");
    }
    g.last_fix_stamp = e.stamp;
    g.rejected.clear();
    f = std::move(g);
    return {FixStatus::Accepted, in.nis, ""};
  }
  // Gated: the state stays as it was (not even predicted), only the run of rejections grows.
  f.rejected.push_back({in.nu, in.S});
  const size_t n = static_cast<size_t>(p_.gate_max_consecutive_rejects);
  if (f.rejected.size() > n) {
    f.rejected.erase(f.rejected.begin());
  }
  if (f.rejected.size() >= n && consistent(f.rejected)) {
    set_pose(g, e);
    f = std::move(g);
    return {FixStatus::Reinitialised, in.nis, "consistent run of gated fixes: pose reset"};
  }
  return {FixStatus::RejectedGate, in.nis, "innovation outside the gate"};
}

bool TrackEkf::consistent(const std::vector<Rejected>& run) const {
  // A genuine jump shifts every innovation by the same offset; scattered outliers do not. Each
  // innovation must lie within the gate of the run's mean, under its own S.
  std::vector<Eigen::Vector3d> d;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Rejected& r : run) {
    Eigen::Vector3d di = r.nu - run.front().nu;
    di(2) = wrap_angle(di(2));
    d.push_back(di);
    mean += di;
  }
  mean /= static_cast<double>(run.size());
  for (size_t i = 0; i < run.size(); ++i) {
    Eigen::Vector3d r = d[i] - mean;
    r(2) = wrap_angle(r(2));
    if (!(r.dot(run[i].S.llt().solve(r)) <= gate_)) {
      return false;
    }
  }
  return true;
}

}  // namespace tp::estimation

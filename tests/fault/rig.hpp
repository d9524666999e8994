// The fault tests' vehicle: plant, motor_io, fusion, guidance and control on the system clock at
// 1x real time (as on the vehicle PC, the plant standing in for the drives, gyro and fixes), the
// observation probe beside them, and stations started by the test; on one host, or with the
// station on a surface host joined by a tether (two network namespaces) that the test can cut,
// delay and make lossy. Processes are stopped and the namespaces removed when the rig goes.
#pragma once

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "../system/stack.hpp"
#include "../system_netns/netns.hpp"

namespace tp::fault {

using Process = tp::systest::Process;

/// CLOCK_MONOTONIC [ns].
long long steady_ns();

/// What tp-fault-probe wrote (see probe.cpp); wall is CLOCK_MONOTONIC at reception.
struct Truth {
  long long wall, stamp;
  double x, y, yaw, vx, wl, wr;
};
struct Drive {
  long long wall, stamp;
  double l, r;
  bool enable;
};
struct Command {
  long long wall, stamp;
  double l, r;
  bool active;
};
struct Status {
  long long wall, stamp;
  std::string state;
  int cause;  // STOP_*
  unsigned id;
  bool accepted;
};
struct Odometry {
  long long wall, stamp;
  bool latched;
  int cause;
  double cl, cr;
};
struct Nav {
  long long wall, stamp;
  bool valid;
  double x, y, since_fix;
};
struct HealthLine {
  long long wall, stamp;
  std::string service, state, error;
};

struct Observations {
  std::vector<Truth> truth;
  std::vector<Drive> drive;
  std::vector<Command> cmd;
  std::vector<Status> status;
  std::vector<Odometry> odo;
  std::vector<Nav> nav;
  std::vector<HealthLine> health;
};

struct RigOptions {
  bool two_hosts = false;  ///< station on a surface namespace across a veth tether
  /// With two_hosts: the surface host is this machine's own network namespace (the tether's
  /// surface end, 10.77.0.2, on it), so impair() can delay packets: the NFQUEUE delay tool gets
  /// no packets inside a network namespace on this kernel, only in the initial one.
  bool surface_on_root = false;
  std::set<std::string> without;  ///< services not started (forged-input test)
  std::string mission = "lane_change_0p1";
  std::string vehicle_id = "tp1";
  int domain = -1;  ///< one host: -1 picks a domain of its own; another rig's domain() shares it
  /// Extra arguments per service name (plant, motor_io, fusion, guidance, control).
  std::map<std::string, std::vector<std::string>> extra;
  /// Extra environment per service name (libfaketime).
  std::map<std::string, std::map<std::string, std::string>> env;
};

class Rig {
 public:
  /// A Health state of a service that is otherwise fine ("ok", or the standing warning of a
  /// bus run --insecure).
  static bool healthy(const std::string& state, const std::string& error);
  /// Skips (GTEST_SKIP in the caller) when `skip_reason()` is set after construction.
  Rig(const std::string& test_name, RigOptions o);
  ~Rig();

  const std::string& skip_reason() const { return skip_; }
  const std::string& dir() const { return dir_; }
  int domain() const { return domain_; }
  std::string mission_file() const;

  /// Starts the vehicle services and the probe.
  void start();
  /// Starts (or restarts, after it died) one vehicle service.
  void start_service(const std::string& name);
  Process& service(const std::string& name) { return *procs_.at(name); }
  /// Names of vehicle services that have exited.
  std::vector<std::string> dead();

  /// Waits until every service reports OK and navigation has been valid for `settle_s`.
  bool wait_ready(std::chrono::seconds limit, double settle_s = 2.0);

  /// tp-station with `args` (its common options added) on the station's host.
  std::unique_ptr<Process> station(const std::vector<std::string>& args, const std::string& log);
  /// Runs a station command (e.g. {"command", "resume"}) to its end; returns its exit code.
  int station_command(const std::vector<std::string>& args, std::chrono::seconds timeout);
  /// A process on the vehicle host (for the forger).
  std::unique_ptr<Process> on_vehicle(const std::string& name, std::vector<std::string> argv);
  /// Options every trackpilot process of the vehicle gets (domain, profile, configs, id, clock).
  std::vector<std::string> vehicle_args() const;

  /// nftables on the surface end of the tether. Direction: which packets.
  enum class Dir { Both, ToVehicle, ToSurface };
  void cut(Dir d);
  void heal();
  /// `loss_percent` random drops and, with delay_ms > 0, the NFQUEUE delay tool on both
  /// directions of the tether.
  void impair(int loss_percent, double delay_ms, double jitter_ms);
  void clear_impairment();

  /// Re-reads the probe file (incrementally).
  const Observations& observe();
  /// Polls observe() every 50 ms until `pred` holds or the wall time runs out.
  bool wait_for(const std::function<bool(const Observations&)>& pred,
                std::chrono::milliseconds limit);

  /// The tails of every log, for failure messages.
  std::string logs(int lines = 12) const;
  static std::string tail(const std::string& path, int lines);
  static std::string slurp(const std::string& path);

 private:
  std::vector<std::string> host_cmd(tp::netns_test::Host h, std::vector<std::string> argv) const;
  void nft(const std::string& rules);

  std::string name_, dir_, skip_;
  RigOptions o_;
  int domain_ = 0;
  std::unique_ptr<tp::netns_test::HostPair> net_;
  // surface_on_root: the vehicle namespace, the tether's two ends and the vehicle's /dev/shm.
  std::string vns_, vif_, sif_, vshm_;
  void build_root_tether();
  void remove_root_tether();
  std::string surface_if() const;
  int queue_num() const { return 100 + getpid() % 60000; }
  std::vector<std::vector<std::string>> queue_rules() const;
  bool queued_ = false;
  std::string table() const { return "tp_fault_" + std::to_string(getpid()); }
  int on_surface_net(const std::vector<std::string>& argv, std::string* out);
  std::map<std::string, std::unique_ptr<Process>> procs_;
  std::unique_ptr<Process> probe_, delay_;
  std::vector<std::unique_ptr<Process>> extra_procs_;
  Observations obs_;
  long long read_pos_ = 0;
  std::string partial_;
  bool nft_table_ = false;
};

/// Max |left|, |right| of the drive set-points from wall time `from` on (0 if none).
double max_drive(const Observations& o, long long from, long long to = -1);
/// Max |true sprocket speed| from `from` on.
double max_omega(const Observations& o, long long from, long long to = -1);

}  // namespace tp::fault

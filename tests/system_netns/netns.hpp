// Two hosts on one machine for system tests: a vehicle and a surface network namespace joined by
// a veth pair (the tether), each with its own /dev/shm so Fast DDS's shared memory stays inside
// a host as on two real PCs; processes started in them; the link cut and restored with nftables.
// Everything is removed when the owning objects go, even when a test fails half-way.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../system/stack.hpp"

namespace tp::netns_test {

/// A step of building the two-host network failed (the message has the command and its output).
struct SetupError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Runs argv (PATH lookup) to completion; returns the exit code, output (stdout and stderr) in
/// `output` if given. -1 if it could not be started.
int run_command(const std::vector<std::string>& argv, std::string* output = nullptr);

/// A child process (the system tests' one, tests/system/stack.hpp).
using Child = tp::systest::Process;

enum class Host { Vehicle, Surface };

/// The vehicle host (10.77.0.1/24) and the surface host (10.77.0.2/24) in namespaces named with
/// this process's id; those addresses exist only inside them.
class HostPair {
 public:
  /// Builds both namespaces, the veth pair and their addresses, loopback up in each. Removes
  /// the namespaces of earlier runs whose process is gone. Throws SetupError.
  explicit HostPair(const std::string& work_dir);
  ~HostPair();
  HostPair(const HostPair&) = delete;
  HostPair& operator=(const HostPair&) = delete;

  /// `cmd` wrapped to run in the host's namespace with the host's own /dev/shm.
  std::vector<std::string> on(Host h, const std::vector<std::string>& cmd) const;
  /// Drops every packet on the surface end of the tether (nftables, inside the surface host).
  void cut();
  /// Removes the drop rules.
  void restore();
  const std::string& ns(Host h) const { return h == Host::Vehicle ? vehicle_ns_ : surface_ns_; }
  /// The tether's interface on each host.
  const std::string& interface(Host h) const {
    return h == Host::Vehicle ? vehicle_if_ : surface_if_;
  }

 private:
  void must(const std::vector<std::string>& argv, const std::string& what);
  void remove();

  std::string vehicle_ns_, surface_ns_, vehicle_if_, surface_if_, vehicle_shm_, surface_shm_,
      work_dir_;
  bool cut_ = false;
};

/// Kills what still runs in namespace `ns` (SIGTERM, then SIGKILL) and deletes it.
void destroy_namespace(const std::string& ns);

}  // namespace tp::netns_test

#include "netns.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace tp::netns_test {
namespace {

std::atomic<int> g_pairs{0};
const char* kCutTable = "trackpilot_cut";

std::vector<char*> c_args(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const auto& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

std::vector<pid_t> namespace_pids(const std::string& ns) {
  std::string out;
  std::vector<pid_t> pids;
  if (run_command({"ip", "netns", "pids", ns}, &out) != 0) return pids;
  std::istringstream in(out);
  long p = 0;
  while (in >> p) {
    if (p > 1 && p != getpid()) pids.push_back(static_cast<pid_t>(p));
  }
  return pids;
}

/// "tp-veh-1234-0" -> 1234; -1 if `ns` is not one of ours.
long owner_pid(const std::string& ns) {
  for (const char* prefix : {"tp-veh-", "tp-srf-"}) {
    if (ns.rfind(prefix, 0) == 0) {
      const std::string rest = ns.substr(std::string(prefix).size());
      return std::strtol(rest.c_str(), nullptr, 10);
    }
  }
  return -1;
}

}  // namespace

int run_command(const std::vector<std::string>& argv, std::string* output) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    close(fds[0]);
    dup2(fds[1], 1);
    dup2(fds[1], 2);
    auto args = c_args(argv);
    execvp(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) text.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  if (output) *output = text;
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

void destroy_namespace(const std::string& ns) {
  // Only processes inside our own namespace: everything there was started by a test.
  for (int sig : {SIGTERM, SIGKILL}) {
    auto pids = namespace_pids(ns);
    for (pid_t p : pids) ::kill(p, sig);
    for (int i = 0; i < 50 && !namespace_pids(ns).empty(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  run_command({"ip", "netns", "del", ns});
}

HostPair::HostPair(const std::string& work_dir) : work_dir_(work_dir) {
  // Namespaces left by a run that was killed (its process is gone).
  std::string list;
  if (run_command({"ip", "netns", "list"}, &list) == 0) {
    std::istringstream in(list);
    std::string line;
    while (std::getline(in, line)) {
      const std::string name = line.substr(0, line.find(' '));
      const long owner = owner_pid(name);
      if (owner > 0 && ::kill(static_cast<pid_t>(owner), 0) != 0 && errno == ESRCH)
        destroy_namespace(name);
    }
  }
  const std::string id = std::to_string(getpid()) + "-" + std::to_string(g_pairs++);
  vehicle_ns_ = "tp-veh-" + id;
  surface_ns_ = "tp-srf-" + id;
  vehicle_if_ = "tpv" + id;  // at most 15 characters: "tpv" + 7-digit pid + "-" + n
  surface_if_ = "tps" + id;
  vehicle_shm_ = work_dir + "/shm-vehicle";
  surface_shm_ = work_dir + "/shm-surface";
  std::filesystem::create_directories(vehicle_shm_);
  std::filesystem::create_directories(surface_shm_);
  try {
    must({"ip", "netns", "add", vehicle_ns_}, "create the vehicle namespace");
    must({"ip", "netns", "add", surface_ns_}, "create the surface namespace");
    must({"ip", "link", "add", vehicle_if_, "type", "veth", "peer", "name", surface_if_},
         "create the veth pair");
    must({"ip", "link", "set", vehicle_if_, "netns", vehicle_ns_}, "move the vehicle end");
    must({"ip", "link", "set", surface_if_, "netns", surface_ns_}, "move the surface end");
    must({"ip", "-n", vehicle_ns_, "addr", "add", "10.77.0.1/24", "dev", vehicle_if_},
         "address the vehicle end");
    must({"ip", "-n", surface_ns_, "addr", "add", "10.77.0.2/24", "dev", surface_if_},
         "address the surface end");
    for (const auto* ns : {&vehicle_ns_, &surface_ns_})
      must({"ip", "-n", *ns, "link", "set", "lo", "up"}, "bring up loopback");
    must({"ip", "-n", vehicle_ns_, "link", "set", vehicle_if_, "up"}, "bring up the vehicle end");
    must({"ip", "-n", surface_ns_, "link", "set", surface_if_, "up"}, "bring up the surface end");
  } catch (...) {
    remove();
    throw;
  }
}

HostPair::~HostPair() {
  remove();
}

void HostPair::must(const std::vector<std::string>& argv, const std::string& what) {
  std::string out;
  const int rc = run_command(argv, &out);
  if (rc != 0) {
    std::string cmd;
    for (const auto& a : argv) cmd += a + " ";
    throw SetupError("cannot " + what + " (" + cmd + "-> " + std::to_string(rc) + "): " + out);
  }
}

void HostPair::remove() {
  // Deleting a namespace deletes the veth end in it, and with it the pair.
  destroy_namespace(vehicle_ns_);
  destroy_namespace(surface_ns_);
  run_command({"ip", "link", "del", vehicle_if_});  // if it never left this namespace
  std::error_code ec;
  std::filesystem::remove_all(vehicle_shm_, ec);
  std::filesystem::remove_all(surface_shm_, ec);
}

std::vector<std::string> HostPair::on(Host h, const std::vector<std::string>& cmd) const {
  // `ip netns exec` gives the command its own mount namespace: bind the host's /dev/shm there.
  std::vector<std::string> argv{"ip",
                                "netns",
                                "exec",
                                ns(h),
                                "sh",
                                "-c",
                                "mount --bind \"$0\" /dev/shm && exec \"$@\"",
                                h == Host::Vehicle ? vehicle_shm_ : surface_shm_};
  argv.insert(argv.end(), cmd.begin(), cmd.end());
  return argv;
}

void HostPair::cut() {
  const std::string file = work_dir_ + "/cut.nft";
  std::ofstream(file) << "table inet " << kCutTable << " {\n"
                      << "  chain in { type filter hook input priority 0; policy accept; "
                      << "iifname \"" << surface_if_ << "\" drop; }\n"
                      << "  chain out { type filter hook output priority 0; policy accept; "
                      << "oifname \"" << surface_if_ << "\" drop; }\n"
                      << "}\n";
  must({"ip", "netns", "exec", surface_ns_, "nft", "-f", file}, "cut the link with nftables");
  cut_ = true;
}

void HostPair::restore() {
  if (!cut_) return;
  must({"ip", "netns", "exec", surface_ns_, "nft", "delete", "table", "inet", kCutTable},
       "restore the link");
  cut_ = false;
}

}  // namespace tp::netns_test

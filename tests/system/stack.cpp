#include "stack.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace tp::systest {
namespace {
std::atomic<int> g_counter{0};
}

std::string source_dir() {
  const char* s = std::getenv("TP_SOURCE_DIR");
  return s ? s : ".";
}
std::string bin_dir() {
  const char* b = std::getenv("TP_BUILD_DIR");
  return std::string(b ? b : "build") + "/bin";
}

Process::Process(const std::string& name, const std::vector<std::string>& argv,
                 const std::string& log, const std::map<std::string, std::string>& env)
    : name_(name), log_(log) {
  if (argv.empty()) throw std::invalid_argument("Process " + name + ": empty argv");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = getpid();
  start_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                  std::chrono::steady_clock::now().time_since_epoch())
                  .count();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // Die with the test: a crashed or killed test must not leave services running (and loading
    // the machine) after it. SIGTERM lets launch.sh stop its own services cleanly.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(126);  // the parent died before prctl
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    execvp(args[0], args.data());
    _exit(127);
  }
}

Process::~Process() {
  terminate();
}

bool Process::alive() {
  return !wait(std::chrono::milliseconds(0)).has_value();
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout) {
  if (status_) return status_;
  const auto until = std::chrono::steady_clock::now() + timeout;
  do {
    int st = 0;
    const pid_t r = waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return status_;
    }
    if (timeout.count() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (std::chrono::steady_clock::now() < until);
  return std::nullopt;
}

void Process::stop(int sig, std::chrono::milliseconds grace) {
  if (status_ || pid_ <= 0) return;
  ::kill(pid_, sig);
  if (!wait(grace)) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::seconds(2));
  }
}

void Process::kill_now() {
  if (status_ || pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  wait(std::chrono::seconds(2));
}

int Stack::next_domain() {
  return 20 + (getpid() * 7 + g_counter.load() * 13) % 200;
}

Stack::Stack(const std::string& test_name, const std::string& start_mission, double rtf,
             const std::vector<std::string>& extra_sets, bool with_vision,
             const std::string& keystore, std::chrono::milliseconds start_gap)
    : with_vision_(with_vision), keystore_(keystore) {
  // A unique domain per test and process: other DDS traffic may share the machine.
  domain_ = next_domain();
  ++g_counter;
  dir_ = std::filesystem::temp_directory_path().string() + "/tp-systest-" + test_name + "-" +
         std::to_string(getpid());
  std::filesystem::create_directories(dir_);
  const std::string bin = bin_dir();
  auto start = [&](const std::string& name, const std::string& exe,
                   std::vector<std::string> extra) {
    std::vector<std::string> argv{bin + "/" + exe};
    for (const auto& a : common_args()) argv.push_back(a);
    for (const auto& a : extra) argv.push_back(a);
    for (const auto& a : security_args("vehicle/" + name)) argv.push_back(a);
    for (const auto& s : extra_sets) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    procs_[name] = std::make_unique<Process>(name, argv, dir_ + "/" + name + ".log");
    std::this_thread::sleep_for(start_gap);
  };
  // --set values apply to every process that declares them; others would reject them, so
  // extra_sets must name parameters every process declares, or be empty.
  start("plant", "tp-plant", {"--rtf", std::to_string(rtf), "--start-from", start_mission});
  start("motor_io", "tp-motor-io", {});
  start("fusion", "tp-fusion", {});
  start("guidance", "tp-guidance", {});
  start("control", "tp-control", {});
  if (with_vision_) {
    start("camera", "tp-camera-sim", {});
    start("vision", "tp-vision", {});
  }
}

std::vector<std::string> Stack::common_args() const {
  const std::string d = source_dir() + "/deploy";
  std::vector<std::string> a{"--domain",     std::to_string(domain_),
                             "--profile",    d + "/dds/trackpilot.xml",
                             "--config",     d + "/config/vehicle.yaml",
                             "--config",     d + "/config/sim.yaml",
                             "--vehicle-id", "tp1"};
  if (with_vision_) {
    a.push_back("--config");
    a.push_back(d + "/config/sim_vision.yaml");
  }
  return a;
}

std::vector<std::string> Stack::security_args(const std::string& identity) const {
  if (keystore_.empty()) return {};
  return {"--keystore", keystore_, "--identity", identity};
}

int Stack::station(const std::vector<std::string>& args, std::chrono::seconds timeout) {
  std::vector<std::string> argv{bin_dir() + "/tp-station"};
  for (const auto& a : args) argv.push_back(a);
  for (const auto& a : common_args()) argv.push_back(a);
  for (const auto& a : security_args("surface/station")) argv.push_back(a);
  Process p("station", argv, dir_ + "/station.log");
  const auto rc = p.wait(timeout);
  if (!rc) {
    p.terminate();
    return -1;
  }
  return *rc;
}

std::vector<std::string> Stack::dead() {
  std::vector<std::string> out;
  for (auto& [name, p] : procs_) {
    if (!p->alive()) out.push_back(name);
  }
  return out;
}

std::string Stack::tail(const std::string& path, int lines) {
  std::ifstream f(path);
  std::deque<std::string> last;
  std::string line;
  while (std::getline(f, line)) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::ostringstream o;
  for (const auto& l : last) o << "  " << l << "\n";
  return o.str();
}

}  // namespace tp::systest

#include "rig.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <tuple>

namespace tp::fault {

namespace {
int g_rigs = 0;
const char* kServices[] = {"plant", "motor_io", "fusion", "guidance", "control"};
const std::map<std::string, std::string> kExe = {{"plant", "tp-plant"},
                                                 {"motor_io", "tp-motor-io"},
                                                 {"fusion", "tp-fusion"},
                                                 {"guidance", "tp-guidance"},
                                                 {"control", "tp-control"}};
}  // namespace

long long steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Rig::Rig(const std::string& test_name, RigOptions o) : name_(test_name), o_(std::move(o)) {
  dir_ = std::filesystem::temp_directory_path().string() + "/tp-fault-" + test_name + "-" +
         std::to_string(getpid());
  std::filesystem::remove_all(dir_);
  std::filesystem::create_directories(dir_);
  // A domain of its own on one host (other DDS traffic may share the machine); the namespaces
  // are a network of their own, so the deploy profiles' domain there.
  domain_ = o_.two_hosts ? 0 : 30 + (getpid() * 11 + g_rigs++ * 17) % 190;
  if (!o_.two_hosts && o_.domain >= 0) domain_ = o_.domain;
  if (o_.two_hosts) {
    if (geteuid() != 0) {
      skip_ = "needs root: it creates network namespaces, a veth pair and nftables rules";
      return;
    }
    try {
      if (o_.surface_on_root) {
        build_root_tether();
      } else {
        net_ = std::make_unique<tp::netns_test::HostPair>(dir_);
      }
    } catch (const tp::netns_test::SetupError& e) {
      skip_ = std::string("cannot build the two-host network here: ") + e.what();
    }
  }
}

Rig::~Rig() {
  clear_impairment();
  for (auto& p : extra_procs_) p.reset();
  delay_.reset();
  probe_.reset();
  for (const char* n : {"control", "guidance", "fusion", "motor_io", "plant"}) {
    auto it = procs_.find(n);
    if (it != procs_.end()) {
      ::kill(it->second->pid(), SIGCONT);  // a stopped process cannot act on SIGTERM
      it->second.reset();
    }
  }
  net_.reset();
  remove_root_tether();
}

void Rig::build_root_tether() {
  const std::string id = std::to_string(getpid());
  vns_ = "tp-fveh-" + id;
  vif_ = "tfv" + id;
  sif_ = "tfs" + id;
  vshm_ = dir_ + "/shm-vehicle";
  std::filesystem::create_directories(vshm_);
  auto must = [&](const std::vector<std::string>& argv) {
    std::string out;
    if (tp::netns_test::run_command(argv, &out) != 0) {
      std::string cmd;
      for (const auto& a : argv) cmd += a + " ";
      remove_root_tether();
      throw tp::netns_test::SetupError(cmd + ": " + out);
    }
  };
  std::string out;
  tp::netns_test::run_command({"ip", "link", "del", sif_}, &out);  // a killed earlier run's
  must({"ip", "netns", "add", vns_});
  must({"ip", "link", "add", vif_, "type", "veth", "peer", "name", sif_});
  must({"ip", "link", "set", vif_, "netns", vns_});
  must({"ip", "-n", vns_, "addr", "add", "10.77.0.1/24", "dev", vif_});
  must({"ip", "addr", "add", "10.77.0.2/24", "dev", sif_});
  must({"ip", "-n", vns_, "link", "set", "lo", "up"});
  must({"ip", "-n", vns_, "link", "set", vif_, "up"});
  must({"ip", "link", "set", sif_, "up"});
}

void Rig::remove_root_tether() {
  if (vns_.empty()) return;
  tp::netns_test::destroy_namespace(vns_);
  std::string out;
  tp::netns_test::run_command({"ip", "link", "del", sif_}, &out);
  std::error_code ec;
  std::filesystem::remove_all(vshm_, ec);
  vns_.clear();
}

std::string Rig::surface_if() const {
  return net_ ? net_->interface(tp::netns_test::Host::Surface) : sif_;
}

int Rig::on_surface_net(const std::vector<std::string>& argv, std::string* out) {
  if (net_) {
    std::vector<std::string> a{"ip", "netns", "exec", net_->ns(tp::netns_test::Host::Surface)};
    a.insert(a.end(), argv.begin(), argv.end());
    return tp::netns_test::run_command(a, out);
  }
  return tp::netns_test::run_command(argv, out);
}

std::string Rig::mission_file() const {
  return tp::systest::source_dir() + "/deploy/missions/" + o_.mission + ".yaml";
}

std::vector<std::string> Rig::vehicle_args() const {
  const std::string d = tp::systest::source_dir() + "/deploy";
  std::vector<std::string> a{
      "--domain",     std::to_string(domain_),
      "--profile",    d + (o_.two_hosts ? "/dds/vehicle.xml" : "/dds/trackpilot.xml"),
      "--config",     d + "/config/vehicle.yaml",
      "--config",     d + "/config/sim.yaml",
      "--vehicle-id", o_.vehicle_id,
      "--clock",      "system"};
  // The failsafes are tested without DDS Security: they must hold against a participant that
  // got onto the bus anyway (the forged-input rows need one). tests/security runs secured.
  if (o_.two_hosts) a.push_back("--insecure");
  return a;
}

bool Rig::healthy(const std::string& state, const std::string& error) {
  // --insecure is a standing WARN that replaces only OK (bus/service.hpp, HealthReporter).
  return state == "ok" ||
         (state == "warn" && error.find("WITHOUT DDS Security") != std::string::npos);
}

std::vector<std::string> Rig::host_cmd(tp::netns_test::Host h,
                                       std::vector<std::string> argv) const {
  if (net_) return net_->on(h, argv);
  if (vns_.empty() || h == tp::netns_test::Host::Surface) return argv;
  // As HostPair::on: the vehicle host's own /dev/shm, so no shared memory crosses the tether.
  std::vector<std::string> a{
      "ip", "netns", "exec", vns_, "sh", "-c", "mount --bind \"$0\" /dev/shm && exec \"$@\"",
      vshm_};
  a.insert(a.end(), argv.begin(), argv.end());
  return a;
}

void Rig::start_service(const std::string& name) {
  std::vector<std::string> argv{tp::systest::bin_dir() + "/" + kExe.at(name)};
  for (const auto& a : vehicle_args()) argv.push_back(a);
  if (name == "plant") {
    argv.push_back("--start-from");
    argv.push_back(mission_file());
  }
  if (auto it = o_.extra.find(name); it != o_.extra.end())
    argv.insert(argv.end(), it->second.begin(), it->second.end());
  std::map<std::string, std::string> env;
  if (auto it = o_.env.find(name); it != o_.env.end()) env = it->second;
  const std::string log = dir_ + "/" + name + ".log";
  // A restart appends to the log of the first run (Process truncates: keep the old one).
  if (procs_.count(name) && std::filesystem::exists(log))
    std::filesystem::rename(log, log + "." + std::to_string(steady_ns()));
  procs_[name] =
      std::make_unique<Process>(name, host_cmd(tp::netns_test::Host::Vehicle, argv), log, env);
}

void Rig::start() {
  for (const char* n : kServices) {
    if (o_.without.count(n)) continue;
    start_service(n);
  }
  std::vector<std::string> argv{TP_FAULT_PROBE};
  for (const auto& a : vehicle_args()) argv.push_back(a);
  argv.push_back("--out");
  argv.push_back(dir_ + "/probe.txt");
  probe_ = std::make_unique<Process>("probe", host_cmd(tp::netns_test::Host::Vehicle, argv),
                                     dir_ + "/probe.log");
}

std::vector<std::string> Rig::dead() {
  std::vector<std::string> out;
  for (auto& [n, p] : procs_)
    if (!p->alive()) out.push_back(n);
  return out;
}

bool Rig::wait_ready(std::chrono::seconds limit, double settle_s) {
  long long valid_since = -1;
  return wait_for(
      [&](const Observations& o) {
        std::map<std::string, bool> last;
        for (const auto& h : o.health) last[h.service] = healthy(h.state, h.error);
        for (const char* n : kServices) {
          if (o_.without.count(n)) continue;
          if (!last[n]) return false;
        }
        if (o.nav.empty() || !o.nav.back().valid) {
          valid_since = -1;
          return false;
        }
        if (valid_since < 0) valid_since = o.nav.back().wall;
        return o.nav.back().wall - valid_since > static_cast<long long>(settle_s * 1e9);
      },
      limit);
}

std::unique_ptr<Process> Rig::station(const std::vector<std::string>& args,
                                      const std::string& log) {
  const std::string d = tp::systest::source_dir() + "/deploy";
  std::vector<std::string> argv{tp::systest::bin_dir() + "/tp-station"};
  argv.insert(argv.end(), args.begin(), args.end());
  if (o_.two_hosts) {
    for (const auto& a :
         std::vector<std::string>{"--domain", "0", "--profile", d + "/dds/surface.xml", "--config",
                                  d + "/hosts/surface/params.yaml", "--vehicle-id", o_.vehicle_id,
                                  "--clock", "system", "--insecure"})
      argv.push_back(a);
  } else {
    for (const auto& a : vehicle_args()) argv.push_back(a);
  }
  auto p = std::make_unique<Process>(log, host_cmd(tp::netns_test::Host::Surface, argv),
                                     dir_ + "/" + log);
  p->set_stop_grace(std::chrono::seconds(5));
  return p;
}

int Rig::station_command(const std::vector<std::string>& args, std::chrono::seconds timeout) {
  auto p = station(args, "station-" + args.back() + "-" + std::to_string(steady_ns()) + ".log");
  const auto rc = p->wait(timeout);
  return rc ? *rc : -1;
}

std::unique_ptr<Process> Rig::on_vehicle(const std::string& name, std::vector<std::string> argv) {
  return std::make_unique<Process>(name, host_cmd(tp::netns_test::Host::Vehicle, argv),
                                   dir_ + "/" + name + ".log");
}

void Rig::nft(const std::string& rules) {
  const std::string file = dir_ + "/rules.nft";
  std::ofstream(file) << rules;
  std::string out;
  const int rc = on_surface_net({"nft", "-f", file}, &out);
  if (rc != 0) throw std::runtime_error("nft -f failed (" + std::to_string(rc) + "): " + out);
}

void Rig::cut(Dir d) {
  heal();
  const std::string i = surface_if();
  std::ostringstream r;
  r << "table inet " << table() << " {\n";
  if (d != Dir::ToVehicle)  // packets arriving at the surface: vehicle -> surface
    r << "  chain in { type filter hook input priority 0; policy accept; iifname \"" << i
      << "\" drop; }\n";
  if (d != Dir::ToSurface)  // packets leaving the surface: surface -> vehicle
    r << "  chain out { type filter hook output priority 0; policy accept; oifname \"" << i
      << "\" drop; }\n";
  r << "}\n";
  nft(r.str());
  nft_table_ = true;
}

void Rig::heal() {
  if (!nft_table_) return;
  std::string out;
  on_surface_net({"nft", "delete", "table", "inet", table()}, &out);
  nft_table_ = false;
}

void Rig::impair(int loss_percent, double delay_ms, double jitter_ms) {
  clear_impairment();
  const std::string i = surface_if();
  if (loss_percent > 0) {
    std::ostringstream r;
    r << "table inet " << table() << " {\n";
    for (const auto& [chain, hook, dirkw] :
         {std::tuple{"in", "input", "iifname"}, std::tuple{"out", "output", "oifname"}})
      r << "  chain " << chain << " { type filter hook " << hook << " priority -10; policy accept; "
        << dirkw << " \"" << i << "\" numgen random mod 100 < " << loss_percent << " drop; }\n";
    r << "}\n";
    nft(r.str());
    nft_table_ = true;
  }
  if (delay_ms <= 0) return;
  if (net_)
    throw std::runtime_error(
        "delay needs RigOptions::surface_on_root (NFQUEUE gets no packets "
        "inside a network namespace here)");
  delay_ = std::make_unique<Process>(
      "nfq-delay",
      std::vector<std::string>{TP_NFQ_DELAY, "--queue", std::to_string(queue_num()), "--delay-ms",
                               std::to_string(delay_ms), "--jitter-ms", std::to_string(jitter_ms)},
      dir_ + "/nfq-delay.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // bound before packets queue
  if (!delay_->alive())
    throw std::runtime_error("tp-nfq-delay did not start: " + tail(dir_ + "/nfq-delay.log", 5));
  // The iptables NFQUEUE target (the nftables 'queue' expression is missing on this kernel).
  for (const auto& rule : queue_rules()) {
    std::string out;
    std::vector<std::string> a{"iptables", "-A"};
    a.insert(a.end(), rule.begin(), rule.end());
    if (tp::netns_test::run_command(a, &out) != 0)
      throw std::runtime_error("iptables failed: " + out);
  }
  queued_ = true;
}

std::vector<std::vector<std::string>> Rig::queue_rules() const {
  const std::string q = std::to_string(queue_num());
  return {{"OUTPUT", "-o", sif_, "-j", "NFQUEUE", "--queue-num", q},
          {"INPUT", "-i", sif_, "-j", "NFQUEUE", "--queue-num", q}};
}

void Rig::clear_impairment() {
  heal();
  if (queued_) {
    for (const auto& rule : queue_rules()) {
      std::string out;
      std::vector<std::string> a{"iptables", "-D"};
      a.insert(a.end(), rule.begin(), rule.end());
      tp::netns_test::run_command(a, &out);
    }
    queued_ = false;
  }
  if (delay_) delay_->terminate();
  delay_.reset();
}

const Observations& Rig::observe() {
  std::ifstream f(dir_ + "/probe.txt");
  if (!f.good()) return obs_;
  f.seekg(read_pos_);
  std::string chunk((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  read_pos_ += static_cast<long long>(chunk.size());
  partial_ += chunk;
  size_t start = 0, nl;
  while ((nl = partial_.find('\n', start)) != std::string::npos) {
    std::istringstream in(partial_.substr(start, nl - start));
    start = nl + 1;
    char k = 0;
    long long w = 0, s = 0;
    if (!(in >> k >> w >> s)) continue;
    switch (k) {
      case 'T': {
        Truth t{w, s, 0, 0, 0, 0, 0, 0};
        if (in >> t.x >> t.y >> t.yaw >> t.vx >> t.wl >> t.wr) obs_.truth.push_back(t);
        break;
      }
      case 'D': {
        Drive d{w, s, 0, 0, false};
        int en = 0;
        if (in >> d.l >> d.r >> en) {
          d.enable = en != 0;
          obs_.drive.push_back(d);
        }
        break;
      }
      case 'C': {
        Command c{w, s, 0, 0, false};
        int a = 0;
        if (in >> c.l >> c.r >> a) {
          c.active = a != 0;
          obs_.cmd.push_back(c);
        }
        break;
      }
      case 'S': {
        Status st{w, s, "", 0, 0, false};
        int acc = 0;
        if (in >> st.state >> st.cause >> st.id >> acc) {
          st.accepted = acc != 0;
          obs_.status.push_back(st);
        }
        break;
      }
      case 'O': {
        Odometry od{w, s, false, 0, 0, 0};
        int l = 0;
        if (in >> l >> od.cause >> od.cl >> od.cr) {
          od.latched = l != 0;
          obs_.odo.push_back(od);
        }
        break;
      }
      case 'N': {
        Nav n{w, s, false, 0, 0, 0};
        int v = 0;
        if (in >> v >> n.x >> n.y >> n.since_fix) {
          n.valid = v != 0;
          obs_.nav.push_back(n);
        }
        break;
      }
      case 'H': {
        HealthLine h{w, s, "", "", ""};
        if (in >> h.service >> h.state) {
          std::getline(in, h.error);
          if (!h.error.empty() && h.error[0] == ' ') h.error.erase(0, 1);
          obs_.health.push_back(h);
        }
        break;
      }
      default:
        break;
    }
  }
  partial_.erase(0, start);
  return obs_;
}

bool Rig::wait_for(const std::function<bool(const Observations&)>& pred,
                   std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (true) {
    if (pred(observe())) return true;
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::string Rig::slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string Rig::tail(const std::string& path, int lines) {
  std::ifstream f(path);
  std::deque<std::string> last;
  for (std::string l; std::getline(f, l);) {
    last.push_back(l);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out = "--- " + path + "\n";
  for (const auto& l : last) out += "  " + l + "\n";
  return out;
}

std::string Rig::logs(int lines) const {
  std::string out;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) {
    const auto p = e.path();
    if (p.extension() == ".log") out += tail(p.string(), lines);
  }
  return out;
}

double max_drive(const Observations& o, long long from, long long to) {
  double m = 0;
  for (const auto& d : o.drive)
    if (d.wall >= from && (to < 0 || d.wall <= to) && d.enable)
      m = std::max({m, std::abs(d.l), std::abs(d.r)});
  return m;
}

double max_omega(const Observations& o, long long from, long long to) {
  double m = 0;
  for (const auto& t : o.truth)
    if (t.wall >= from && (to < 0 || t.wall <= to))
      m = std::max({m, std::abs(t.wl), std::abs(t.wr)});
  return m;
}

}  // namespace tp::fault

// tp-nfq-delay: delay and jitter for the fault tests, where `tc netem` is not available. nftables
// hands the tether's packets to an NFQUEUE (`queue num N`); this program holds each one for
// --delay-ms +- --jitter-ms (uniform; packets may reorder, as on netem) and lets it go on. Loss
// is nftables' job (`numgen random`), but --loss is here too for a quick try by hand.
//
//   ip netns exec SURFACE tp-nfq-delay --queue 0 --delay-ms 200 --jitter-ms 20
//
// On SIGTERM/SIGINT it releases what it holds and prints packets, drops and the mean delay.
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sys/socket.h>

#include <CLI/CLI.hpp>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <queue>
#include <random>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) {
  g_stop = 1;
}

struct Held {
  Clock::time_point release;
  std::uint32_t id;
  bool operator>(const Held& o) const { return release > o.release; }
};

struct State {
  std::priority_queue<Held, std::vector<Held>, std::greater<Held>> held;
  std::mt19937_64 rng{1};
  double delay_ms = 0, jitter_ms = 0, loss = 0;
  nfq_q_handle* q = nullptr;
  long long packets = 0, dropped = 0;
  double delay_sum_ms = 0;
};

int on_packet(nfq_q_handle* q, nfgenmsg*, nfq_data* nfa, void* data) {
  auto& s = *static_cast<State*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (!ph) return 0;
  const std::uint32_t id = ntohl(ph->packet_id);
  ++s.packets;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (s.loss > 0 && u(s.rng) < s.loss) {
    ++s.dropped;
    return nfq_set_verdict(q, id, NF_DROP, 0, nullptr);
  }
  const double d = std::max(0.0, s.delay_ms + s.jitter_ms * (2.0 * u(s.rng) - 1.0));
  s.delay_sum_ms += d;
  s.held.push({Clock::now() + std::chrono::microseconds(static_cast<long long>(d * 1000)), id});
  return 0;
}

void release_due(State& s, bool all) {
  const auto now = Clock::now();
  while (!s.held.empty() && (all || s.held.top().release <= now)) {
    nfq_set_verdict(s.q, s.held.top().id, NF_ACCEPT, 0, nullptr);
    s.held.pop();
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tp-nfq-delay: hold NFQUEUE packets for a delay with jitter (fault tests)"};
  State s;
  int queue = 0;
  unsigned long long seed = 1;
  app.add_option("--queue", queue, "NFQUEUE number (nftables 'queue num N')")
      ->check(CLI::Range(0, 65535));
  app.add_option("--delay-ms", s.delay_ms, "mean delay [ms]")->check(CLI::Range(0.0, 10000.0));
  app.add_option("--jitter-ms", s.jitter_ms, "uniform jitter, +- [ms]")
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--loss", s.loss, "drop probability [0, 1]")->check(CLI::Range(0.0, 1.0));
  app.add_option("--seed", seed, "random seed");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  s.rng.seed(seed);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  nfq_handle* h = nfq_open();
  if (!h) {
    std::cerr << "tp-nfq-delay: nfq_open failed (" << std::strerror(errno)
              << "): needs root and the nfnetlink_queue module\n";
    return 1;
  }
  nfq_unbind_pf(h, AF_INET);
  if (nfq_bind_pf(h, AF_INET) < 0) {
    std::cerr << "tp-nfq-delay: nfq_bind_pf failed: " << std::strerror(errno) << "\n";
    return 1;
  }
  s.q = nfq_create_queue(h, static_cast<std::uint16_t>(queue), &on_packet, &s);
  if (!s.q) {
    std::cerr << "tp-nfq-delay: cannot bind queue " << queue << " (in use?)\n";
    return 1;
  }
  nfq_set_mode(s.q, NFQNL_COPY_PACKET, 64);  // the headers are enough: only the verdict matters
  nfq_set_queue_maxlen(s.q, 65536);
  const int fd = nfq_fd(h);
  // A large receive buffer: a burst (discovery, a reliable resend) must not overflow it.
  const int rcvbuf = 8 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf);
  std::cerr << "tp-nfq-delay: queue " << queue << ", delay " << s.delay_ms << " +- " << s.jitter_ms
            << " ms, loss " << s.loss << "\n";
  std::vector<char> buf(1 << 17);
  while (!g_stop) {
    int timeout_ms = 50;
    if (!s.held.empty()) {
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(s.held.top().release - Clock::now())
              .count();
      timeout_ms = static_cast<int>(std::max<long long>(0, std::min<long long>(wait, 50)));
    }
    pollfd p{fd, POLLIN, 0};
    const int r = poll(&p, 1, timeout_ms);
    if (r > 0 && (p.revents & POLLIN)) {
      // Drain everything queued now, then release what is due.
      while (true) {
        const ssize_t n = recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
        if (n <= 0) break;
        nfq_handle_packet(h, buf.data(), static_cast<int>(n));
      }
    }
    release_due(s, false);
  }
  release_due(s, true);
  nfq_destroy_queue(s.q);
  nfq_close(h);
  const long long passed = s.packets - s.dropped;
  std::printf("tp-nfq-delay: %lld packets, %lld dropped, mean delay %.1f ms\n", s.packets,
              s.dropped, passed > 0 ? s.delay_sum_ms / passed : 0.0);
  return 0;
}

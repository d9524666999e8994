#include "recorder/recorder.hpp"

#include <chrono>
#include <condition_variable>
#include <iomanip>
#include <map>
#include <mutex>
#include <ostream>
#include <sstream>
#include <thread>

#include "recorder/codec.hpp"

namespace tp::recorder {

namespace dds = eprosima::fastdds::dds;

void RecorderParams::declare(tp::params::Registry& r, const std::string& p) {
  r.add(p + "progress_period_s", &progress_period_s, "s", 0.5, 3600,
        "wall time between progress lines")
      .add(p + "flush_period_s", &flush_period_s, "s", 0.01, 10,
           "wall time a received sample waits at most before its batch is committed")
      .add(p + "max_queue_mb", &max_queue_mb, "MB", 1, 65536,
           "queued payload beyond this is dropped and counted (disk too slow)");
}

void RecorderParams::validate() const {
  tp::params::require(flush_period_s < progress_period_s,
                      "recorder: flush_period_s must be shorter than progress_period_s, or a "
                      "progress line could report samples not yet in the file");
}

namespace {
std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

/// Samples waiting for their commit; filled by listener threads, emptied by run().
class Recorder::Queue {
 public:
  explicit Queue(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  bool push(Message&& m) {
    std::lock_guard<std::mutex> lk(m_);
    if (bytes_ + m.data.size() > max_bytes_) return false;
    bytes_ += m.data.size();
    q_.push_back(std::move(m));
    if (q_.size() == kWakeAt) cv_.notify_one();
    return true;
  }
  /// Swaps the queue into `out` after `wait`, or at once when it is long.
  void pop_all(std::vector<Message>& out, std::chrono::milliseconds wait) {
    out.clear();
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait_for(lk, wait, [&] { return q_.size() >= kWakeAt; });
    out.swap(q_);
    bytes_ = 0;
  }

 private:
  static constexpr std::size_t kWakeAt = 8192;
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<Message> q_;
  std::size_t bytes_ = 0;
  const std::size_t max_bytes_;
};

class Recorder::Channel {
 public:
  Channel(TopicSpec spec, std::int64_t topic_id, Queue& queue)
      : spec_(std::move(spec)), topic_id_(topic_id), queue_(queue) {}
  virtual ~Channel() = default;
  virtual int writers() const = 0;
  /// Deletes the reader: no callback runs after this returns.
  virtual void unsubscribe() = 0;
  const TopicSpec& spec() const { return spec_; }
  std::int64_t topic_id() const { return topic_id_; }

  std::atomic<std::int64_t> stored{0}, stored_bytes{0}, dropped{0};

 protected:
  void push(Message&& m) {
    if (!queue_.push(std::move(m))) ++dropped;
  }
  TopicSpec spec_;
  std::int64_t topic_id_;
  Queue& queue_;
};

namespace {

template <class T>
class TypedChannel final : public Recorder::Channel {
 public:
  TypedChannel(bus::Bus& bus, TopicSpec spec, std::int64_t topic_id, Recorder::Queue& queue)
      : Channel(std::move(spec), topic_id, queue) {
    // wake=false: nothing waits on the bus notifier; the hook takes every sample at once.
    reader_ = bus.reader<T>(spec_.name, spec_.qos_class, false,
                            [this](dds::DataReader* r) { on_data(r); });
  }
  ~TypedChannel() override { unsubscribe(); }
  int writers() const override { return reader_ ? reader_->matched() : 0; }
  void unsubscribe() override { reader_.reset(); }

 private:
  void on_data(dds::DataReader* r) {
    // One listener may be entered from more than one transport thread.
    std::lock_guard<std::mutex> lk(m_);
    dds::SampleInfo info;
    while (r->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Message m;
      m.topic_id = topic_id_;
      m.recv_ns = wall_ns();
      m.stamp_ns = sample_.hdr().stamp_ns();
      m.source_ns = info.source_timestamp.to_ns();
      const auto& guid = info.sample_identity.writer_guid();
      if (!(guid == last_guid_) || guid_text_.empty()) {
        std::ostringstream o;
        o << guid;
        guid_text_ = o.str();
        last_guid_ = guid;
      }
      m.writer_guid = guid_text_;
      m.writer_seq = info.sample_identity.sequence_number().to64long();
      try {
        codec_.encode(sample_, m.data);
      } catch (const BagError&) {
        ++dropped;
        continue;
      }
      push(std::move(m));
    }
  }

  std::mutex m_;
  T sample_;
  Codec<T> codec_;
  eprosima::fastrtps::rtps::GUID_t last_guid_;
  std::string guid_text_;
  std::unique_ptr<bus::Reader<T>> reader_;  // last: destroyed first, before what on_data uses
};

std::string short_name(const std::string& topic) {
  return topic.rfind("tp/", 0) == 0 ? topic.substr(3) : topic;
}

}  // namespace

Recorder::Recorder(bus::Bus& bus, BagWriter& bag, const std::vector<TopicSpec>& topics,
                   const RecorderParams& params)
    : bag_(bag),
      params_(params),
      queue_(std::make_unique<Queue>(static_cast<std::size_t>(params.max_queue_mb * 1e6))) {
  for (const auto& t : topics) {
    const std::int64_t id = bag_.add_topic(t.name, t.type, t.qos_class);
    const bool known = visit_type(t.type, [&](auto* tag) {
      using T = std::remove_pointer_t<decltype(tag)>;
      channels_.push_back(std::make_unique<TypedChannel<T>>(bus, t, id, *queue_));
    });
    if (!known) throw BagError("topic '" + t.name + "' has unknown type '" + t.type + "'");
  }
}

Recorder::~Recorder() {
  for (auto& c : channels_) c->unsubscribe();
}

void Recorder::run(const std::atomic<bool>& stop, std::ostream& log,
                   const std::function<std::int64_t()>& tick) {
  std::map<std::int64_t, Channel*> by_id;
  for (auto& c : channels_) by_id[c->topic_id()] = c.get();
  const auto period = std::chrono::milliseconds(static_cast<int>(params_.flush_period_s * 1000));
  const auto t0 = std::chrono::steady_clock::now();
  auto next_progress =
      t0 + std::chrono::milliseconds(static_cast<int>(params_.progress_period_s * 1000));
  std::vector<Message> batch;
  auto commit = [&] {
    bag_.write(batch);
    for (const auto& m : batch) {
      Channel* c = by_id.at(m.topic_id);
      ++c->stored;
      c->stored_bytes += static_cast<std::int64_t>(m.data.size());
    }
  };
  while (!stop.load()) {
    queue_->pop_all(batch, period);
    commit();
    const std::int64_t bt = tick ? tick() : -1;
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_progress) {
      const double elapsed = std::chrono::duration<double>(now - t0).count();
      log << "recorder: " << std::fixed << std::setprecision(1) << elapsed << " s";
      if (bt >= 0) log << " (bus " << bt * 1e-9 << " s)";
      log << "  " << progress_line(elapsed) << std::endl;
      next_progress +=
          std::chrono::milliseconds(static_cast<int>(params_.progress_period_s * 1000));
    }
  }
  // Unsubscribe first so nothing more arrives, then store what is queued.
  for (auto& c : channels_) c->unsubscribe();
  queue_->pop_all(batch, std::chrono::milliseconds(0));
  commit();
}

std::vector<TopicStats> Recorder::stats() const {
  std::vector<TopicStats> out;
  for (const auto& c : channels_) {
    out.push_back({c->spec().name, c->stored.load(), c->stored_bytes.load(), c->dropped.load(),
                   c->writers()});
  }
  return out;
}

std::string Recorder::progress_line(double elapsed_s) const {
  std::int64_t n = 0, bytes = 0, dropped = 0;
  std::ostringstream topics;
  topics << std::fixed << std::setprecision(1);
  const double dt = elapsed_s > 0 ? elapsed_s : 1.0;
  for (const auto& s : stats()) {
    n += s.messages;
    bytes += s.bytes;
    dropped += s.dropped;
    if (s.messages == 0 && s.dropped == 0) continue;
    topics << "; " << short_name(s.topic) << " " << s.messages << " (" << s.messages / dt << "/s)";
    if (s.dropped) topics << " DROPPED " << s.dropped;
  }
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << n << " msgs (" << n / dt << " msg/s), " << bytes / 1e6
    << " MB";
  if (dropped) o << ", " << dropped << " DROPPED";
  return o.str() + topics.str();
}

}  // namespace tp::recorder

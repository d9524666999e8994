// Writes the seeds of tests/fuzz/corpus that are not text files: one serialized sample of every
// topic type for fuzz_cdr (its first byte the type's number, topic_types.hpp) and a small run
// file with one sample on every topic for fuzz_bag. Run it when a topic type changes:
//   build/fuzz/fuzz_make_seeds tests/fuzz/corpus
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <type_traits>
#include <vector>

#include <sqlite3.h>

#include "recorder/bag.hpp"
#include "recorder/topic_table.hpp"
#include "topic_types.hpp"

namespace {

// A plausible sample of T: every type has a vehicle id and a header; the Mission is one that
// guidance accepts and the camera frame a tiny image.
template <class T>
T sample() {
  T s;
  s.vehicle_id("tp1");
  s.hdr().seq(7);
  s.hdr().stamp_ns(1500000000);
  if constexpr (std::is_same_v<T, tp::msg::Mission>) {
    s.mission_id("lane_change");
    for (double x : {0.5, 2.5, 4.5}) {
      tp::msg::Waypoint w;
      w.x_m(x);
      w.y_m(1.0);
      w.speed_m_s(0.1);
      s.waypoints().push_back(w);
    }
    s.los_k(1.0);
    s.vehicle_length_m(0.9);
    s.accept_radius_m(0.05);
    s.law(tp::msg::LAW_TANGENT_LOS);
    s.link_loss_policy(tp::msg::LINK_LOSS_STOP);
    s.link_loss_timeout_s(5.0);
  } else if constexpr (std::is_same_v<T, tp::msg::CameraFrame>) {
    s.camera_id("cam0");
    s.width_px(4);
    s.height_px(2);
    s.data(std::vector<std::uint8_t>{0, 32, 64, 96, 128, 160, 192, 255});
  } else if constexpr (std::is_same_v<T, tp::msg::Health>) {
    s.service("guidance");
    s.state(tp::msg::HEALTH_OK);
    s.last_error("");
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_make_seeds <corpus folder>\n";
    return 2;
  }
  const std::string dir = argv[1];
  std::vector<std::vector<std::uint8_t>> payloads(tp::fuzz::kTopicTypes);
  std::vector<std::string> names(tp::fuzz::kTopicTypes);
  for (std::size_t i = 0; i < tp::fuzz::kTopicTypes; ++i) {
    tp::fuzz::with_type_at(i, [&](auto* type) {
      using T = std::remove_pointer_t<decltype(type)>;
      tp::recorder::Codec<T>().encode(sample<T>(), payloads[i]);
      names[i] = tp::recorder::type_name_of<T>();
    });
    std::string file = names[i].substr(names[i].rfind(':') + 1);
    std::ofstream out(dir + "/fuzz_cdr/" + file + ".cdr", std::ios::binary);
    out.put(static_cast<char>(i));
    out.write(reinterpret_cast<const char*>(payloads[i].data()),
              static_cast<std::streamsize>(payloads[i].size()));
    if (!out) {
      std::cerr << "fuzz_make_seeds: cannot write " << dir << "/fuzz_cdr/" << file << ".cdr\n";
      return 1;
    }
  }

  const std::string bag_path = dir + "/fuzz_bag/run.tpbag";
  tp::recorder::BagWriter bag(bag_path, /*overwrite=*/true);
  bag.set_metadata("recorder", "fuzz_make_seeds");
  std::vector<tp::recorder::Message> batch;
  std::int64_t t = 1700000000000000000;
  for (const auto& spec : tp::recorder::trackpilot_topics()) {
    const std::int64_t id = bag.add_topic(spec.name, spec.type, spec.qos_class);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] != spec.type) continue;
      tp::recorder::Message m;
      m.topic_id = id;
      m.recv_ns = t += 1000000;
      m.stamp_ns = 1500000000;
      m.writer_guid = "01.0f.aa.bb.cc.dd.00.00.01.00.00.00|0.0.1.3";
      m.writer_seq = 7;
      m.data = payloads[i];
      batch.push_back(m);
    }
  }
  bag.write(batch);
  bag.close();
  // The smallest pages SQLite allows keep the seed a few kB: libFuzzer mutates small inputs
  // far better than a 36 kB file of 4 kB pages.
  sqlite3* db = nullptr;
  const bool compact =
      sqlite3_open(bag_path.c_str(), &db) == SQLITE_OK &&
      sqlite3_exec(db, "PRAGMA page_size=512; VACUUM;", nullptr, nullptr, nullptr) == SQLITE_OK;
  sqlite3_close(db);
  if (!compact) {
    std::cerr << "fuzz_make_seeds: cannot compact " << bag_path << "\n";
    return 1;
  }
  std::cout << "fuzz_make_seeds: " << names.size() << " CDR seeds and " << bag_path << " ("
            << batch.size() << " messages)\n";
  return 0;
}

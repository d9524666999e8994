// The recorder's typed side without a bus: CDR round trips of the generated types, CSV columns
// against the IDL files, CSV export of a bag, and a mission run rebuilt from a bag.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "recorder/codec.hpp"
#include "recorder/csv_fields.hpp"
#include "recorder/export.hpp"
#include "recorder/run_data.hpp"
#include "recorder/topic_table.hpp"

namespace fs = std::filesystem;
using namespace tp::recorder;
namespace msg = tp::msg;

namespace {

std::string source_dir() {
  const char* d = std::getenv("TP_SOURCE_DIR");
  return d ? d : ".";
}

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("tp-rec-codec-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// ---- IDL: the expected CSV columns, derived from the IDL text itself ----------------------
struct IdlMember {
  std::string type, name;
  int array = 0;  // fixed array length, 0 when not an array
};
using IdlStructs = std::map<std::string, std::vector<IdlMember>>;

IdlStructs parse_idl() {
  IdlStructs out;
  const std::regex struct_re(R"(struct\s+(\w+)\s*\{([^}]*)\})");
  const std::regex member_re(R"(^\s*(?:@\w+\s+)*(.+?)\s+(\w+)\s*(?:\[(\d+)\])?\s*;)");
  for (const auto& e : fs::directory_iterator(source_dir() + "/idl")) {
    if (e.path().extension() != ".idl") continue;
    std::ifstream f(e.path());
    std::string text, line;
    while (std::getline(f, line)) text += line.substr(0, line.find("//")) + "\n";
    for (std::sregex_iterator it(text.begin(), text.end(), struct_re), end; it != end; ++it) {
      std::vector<IdlMember> members;
      std::istringstream body((*it)[2].str());
      while (std::getline(body, line)) {
        std::smatch m;
        if (std::regex_search(line, m, member_re))
          members.push_back({m[1], m[2], m[3].matched ? std::stoi(m[3]) : 0});
      }
      out[(*it)[1]] = members;
    }
  }
  return out;
}

void expected_columns(const IdlStructs& s, const std::string& type, const std::string& prefix,
                      std::vector<std::string>& out) {
  for (const auto& m : s.at(type)) {
    if (s.count(m.type)) {
      expected_columns(s, m.type, prefix + m.name + ".", out);
    } else if (m.type.rfind("sequence<", 0) == 0) {
      out.push_back(prefix + m.name + "_size");
    } else if (m.array > 0) {
      for (int i = 0; i < m.array; ++i) out.push_back(prefix + m.name + std::to_string(i));
    } else {
      out.push_back(prefix + m.name);
    }
  }
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          cell += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

template <class T>
Message sample_msg(std::int64_t topic, std::int64_t recv_ns, const T& sample) {
  Message m;
  m.topic_id = topic;
  m.recv_ns = recv_ns;
  m.stamp_ns = sample.hdr().stamp_ns();
  Codec<T>().encode(sample, m.data);
  return m;
}

std::int64_t ns(double s) {
  return static_cast<std::int64_t>(std::llround(s * 1e9));
}

}  // namespace

TEST(RecorderCodec, SamplesSurviveEncodeDecodeBitForBit) {
  msg::NavState n;
  n.vehicle_id("tp1");
  n.hdr().seq(42);
  n.hdr().stamp_ns(1234567890123);
  n.pose().x_m(1.25);
  n.pose().y_m(-0.1);
  n.pose().yaw_rad(3.0);
  n.speed_m_s(0.1);
  n.slip_left(std::nan(""));  // a NaN is recorded as it came, not cleaned
  for (int i = 0; i < 9; ++i) n.cov()[i] = i * 0.5;
  n.valid(true);
  Codec<msg::NavState> c;
  std::vector<std::uint8_t> bytes, again;
  c.encode(n, bytes);
  EXPECT_GE(bytes.size(), 4u + 8 * 16);
  const auto back = c.decode(bytes);
  EXPECT_EQ(back.vehicle_id().to_string(), "tp1");
  EXPECT_EQ(back.hdr().seq(), 42u);
  EXPECT_EQ(back.hdr().stamp_ns(), 1234567890123);
  EXPECT_EQ(back.pose().y_m(), -0.1);
  EXPECT_TRUE(std::isnan(back.slip_left()));
  EXPECT_EQ(back.cov()[8], 4.0);
  EXPECT_TRUE(back.valid());
  c.encode(back, again);
  EXPECT_EQ(again, bytes);

  msg::CameraFrame f;
  f.camera_id("overhead");
  f.width_px(40);
  f.height_px(25);
  f.data(std::vector<std::uint8_t>(1000, 0xab));
  Codec<msg::CameraFrame> cf;
  cf.encode(f, bytes);
  const auto fb = cf.decode(bytes);
  EXPECT_EQ(fb.data().size(), 1000u);
  EXPECT_EQ(fb.data()[999], 0xab);
  EXPECT_EQ(fb.camera_id().to_string(), "overhead");
}

TEST(RecorderCodec, GarbageIsRejectedWithTheTypeName) {
  Codec<msg::PathStatus> c;
  try {
    c.decode({1, 2});
    ADD_FAILURE() << "decoded two bytes";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("tp::msg::PathStatus"), std::string::npos) << e.what();
  }
  msg::PathStatus s;
  s.reason("a long enough reason to make the payload longer than its cut");
  std::vector<std::uint8_t> bytes;
  c.encode(s, bytes);
  bytes.resize(bytes.size() / 2);
  EXPECT_THROW(c.decode(bytes), BagError);
}

TEST(RecorderTopics, EveryTopicTypeIsKnownAndSelectionChecksNames) {
  const auto& all = trackpilot_topics();
  EXPECT_EQ(all.size(), 17u);  // + tp/test_rig/drawbar_pull
  std::set<std::string> names;
  for (const auto& t : all) {
    names.insert(t.name);
    EXPECT_TRUE(visit_type(t.type, [](auto*) {})) << t.type;
    EXPECT_FALSE(t.qos_class.empty());
  }
  EXPECT_EQ(names.size(), all.size());
  EXPECT_EQ(select_topics({}).size(), all.size());
  EXPECT_EQ(select_topics({"tp/nav/state"}).at(0).type, "tp::msg::NavState");
  EXPECT_THROW(select_topics({"tp/nav/nope"}), std::invalid_argument);
  EXPECT_EQ(split_list(" a, b,,c "), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(RecorderCsv, ColumnsAreTheIdlFieldsOfEveryTopicType) {
  const auto idl = parse_idl();
  ASSERT_TRUE(idl.count("NavState")) << "IDL not found under " << source_dir() << "/idl";
  std::set<std::string> recorded;
  for (const auto& t : trackpilot_topics()) {
    const std::string name = t.type.substr(t.type.rfind(':') + 1);
    recorded.insert(name);
    ASSERT_TRUE(idl.count(name)) << name;
    std::vector<std::string> want;
    expected_columns(idl, name, "", want);
    EXPECT_EQ(CsvTable(t.type).columns(), want) << t.type;
  }
  // A new topic type (a struct with the common header) must be recorded too.
  for (const auto& [name, members] : idl) {
    const bool topic_type = std::any_of(members.begin(), members.end(), [](const IdlMember& m) {
      return m.type == "Header" && m.name == "hdr";
    });
    if (topic_type) {
      EXPECT_TRUE(recorded.count(name)) << name << " is not in the topic table";
    }
  }
  EXPECT_THROW(CsvTable("tp::msg::Nope"), BagError);
}

TEST(RecorderCsv, CellsReadBackExactly) {
  EXPECT_EQ(csv_number(0.7), "0.7");
  EXPECT_EQ(std::stod(csv_number(0.1 + 0.2)), 0.1 + 0.2);
  EXPECT_EQ(csv_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(csv_escape("plain"), "plain");
  EXPECT_EQ(csv_escape("a, \"b\""), "\"a, \"\"b\"\"\"");
  EXPECT_EQ(csv_escape(" pad"), "\" pad\"");
}

TEST(RecorderExport, OneCsvPerTopicWithARowPerMessage) {
  const auto dir = temp_dir("export");
  const std::string bag_path = (dir / "run.db").string();
  {
    BagWriter w(bag_path);
    const auto nav = w.add_topic("tp/nav/state", type_name_of<msg::NavState>(), "state");
    const auto st =
        w.add_topic("tp/guidance/path_status", type_name_of<msg::PathStatus>(), "state");
    const auto mi = w.add_topic("tp/mission/mission", type_name_of<msg::Mission>(), "mission");
    w.add_topic("tp/vision/frame", type_name_of<msg::CameraFrame>(), "frames");
    w.add_topic("tp/other/thing", "other::Type", "state");
    std::vector<Message> batch;
    for (int i = 0; i < 3; ++i) {
      msg::NavState n;
      n.vehicle_id("tp1");
      n.hdr().seq(i + 1);
      n.pose().x_m(1.25 + i);
      n.cov()[4] = 0.01;
      batch.push_back(sample_msg(nav, 100 + i, n));
    }
    msg::PathStatus s;
    s.reason("refused, \"bad\" way point");
    s.cross_track_m(-0.02);
    batch.push_back(sample_msg(st, 150, s));
    msg::Mission m;
    m.mission_id("m1");
    for (double x : {0.0, 1.0, 2.5}) {
      msg::Waypoint wp;
      wp.x_m(x);
      wp.speed_m_s(0.1);
      m.waypoints().push_back(wp);
    }
    batch.push_back(sample_msg(mi, 50, m));
    w.write(batch);
  }
  BagReader bag(bag_path);
  const auto files = export_csv(bag, (dir / "csv").string());
  std::map<std::string, std::int64_t> rows;
  for (const auto& f : files) rows[fs::path(f.path).filename().string()] = f.rows;
  EXPECT_EQ(rows.at("tp_nav_state.csv"), 3);
  EXPECT_EQ(rows.at("tp_guidance_path_status.csv"), 1);
  EXPECT_EQ(rows.at("tp_mission_mission.csv"), 1);
  EXPECT_EQ(rows.at("tp_mission_mission_waypoints.csv"), 3);
  EXPECT_EQ(rows.at("tp_vision_frame.csv"), 0);
  EXPECT_FALSE(rows.count("tp_other_thing.csv"));  // unknown type: listed, not exported

  const auto nav = read_csv(dir / "csv" / "tp_nav_state.csv");
  ASSERT_EQ(nav.size(), 4u);
  ASSERT_EQ(nav[0][0], "recv_ns");
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < nav[0].size(); ++i) col[nav[0][i]] = i;
  EXPECT_EQ(nav[1][col.at("recv_ns")], "100");
  EXPECT_EQ(nav[1][col.at("vehicle_id")], "tp1");
  EXPECT_EQ(nav[3][col.at("hdr.seq")], "3");
  EXPECT_EQ(nav[3][col.at("pose.x_m")], "3.25");
  EXPECT_EQ(nav[1][col.at("cov4")], "0.01");
  EXPECT_EQ(nav[1][col.at("valid")], "0");

  const auto st = read_csv(dir / "csv" / "tp_guidance_path_status.csv");
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[1].size(), st[0].size());  // the quoted comma did not split the cell
  std::map<std::string, std::size_t> st_col;
  for (std::size_t i = 0; i < st[0].size(); ++i) st_col[st[0][i]] = i;
  EXPECT_EQ(st[1][st_col.at("reason")], "refused, \"bad\" way point");
  const auto wp = read_csv(dir / "csv" / "tp_mission_mission_waypoints.csv");
  ASSERT_EQ(wp.size(), 4u);
  EXPECT_EQ(wp[3][3], "2");    // index
  EXPECT_EQ(wp[3][4], "2.5");  // x_m
  const auto index = read_csv(dir / "csv" / "index.csv");
  EXPECT_EQ(index.size(), 6u);
  EXPECT_THROW(export_csv(bag, (dir / "x").string(), {"tp/none"}), BagError);
  fs::remove_all(dir);
}

// A run as the bus would leave it: the mission, guidance's status through RUNNING to
// COMPLETED, truth before, during and after, and a second vehicle on the same bus.
TEST(RecorderRun, RebuildsTheMissionWindowFromTheRecording) {
  const auto dir = temp_dir("run");
  const std::string bag_path = (dir / "run.db").string();
  {
    BagWriter w(bag_path);
    std::map<std::string, std::int64_t> id;
    for (const auto& t : trackpilot_topics()) id[t.type] = w.add_topic(t.name, t.type, t.qos_class);
    std::vector<Message> b;
    msg::Mission m;
    m.vehicle_id("tp1");
    m.mission_id("m1");
    for (double x : {0.0, 2.0}) {
      msg::Waypoint wp;
      wp.x_m(x);
      wp.speed_m_s(0.1);
      m.waypoints().push_back(wp);
    }
    m.los_k(1.0);
    m.vehicle_length_m(0.9);
    m.accept_radius_m(0.05);
    m.link_loss_timeout_s(5);
    b.push_back(sample_msg(id[type_name_of<msg::Mission>()], 1, m));
    const std::pair<double, std::uint8_t> states[] = {{0.5, msg::MS_ARMED},
                                                      {1.0, msg::MS_RUNNING},
                                                      {2.0, msg::MS_RUNNING},
                                                      {3.0, msg::MS_COMPLETED},
                                                      {3.5, msg::MS_COMPLETED}};
    for (const auto& [t, state] : states) {
      msg::PathStatus s;
      s.vehicle_id("tp1");
      s.mission_id("m1");
      s.state(state);
      s.hdr().stamp_ns(ns(t));
      s.cross_track_m(0.01);
      b.push_back(sample_msg(id[type_name_of<msg::PathStatus>()], 10 + ns(t), s));
    }
    // Truth recorded in reverse receive order: the run must still come out in stamp order.
    for (int k = 7; k >= 1; --k) {
      const double t = 0.5 * k;
      for (const char* v : {"tp1", "tp2"}) {
        msg::PlantTruth p;
        p.vehicle_id(v);
        p.hdr().stamp_ns(ns(t));
        p.pose().x_m(v[2] == '1' ? 0.1 * t : 50.0);
        p.pose().y_m(0.01);
        p.vx_m_s(0.1);
        p.slip_left(0.03);
        b.push_back(sample_msg(id[type_name_of<msg::PlantTruth>()], 1000 - k, p));
      }
    }
    for (const auto& [t, heading] : {std::pair{1.0, 0.1}, std::pair{2.0, 0.2}}) {
      msg::GuidanceReference r;
      r.vehicle_id("tp1");
      r.hdr().stamp_ns(ns(t));
      r.heading_rad(heading);
      r.speed_m_s(0.1);
      b.push_back(sample_msg(id[type_name_of<msg::GuidanceReference>()], 20 + ns(t), r));
    }
    // One navigation estimate, at t = 1.0 s, 0.15 m ahead of the truth.
    msg::NavState nav;
    nav.vehicle_id("tp1");
    nav.hdr().stamp_ns(ns(1.0));
    nav.pose().x_m(0.25);
    nav.pose().y_m(0.01);
    nav.valid(true);
    b.push_back(sample_msg(id[type_name_of<msg::NavState>()], 30 + ns(1.0), nav));
    w.write(b);
  }
  BagReader bag(bag_path);
  const RunData run = load_run(bag);
  // The estimate is compared with the truth only within kNavPairing_s of its stamp.
  ASSERT_EQ(run.samples.size(), 5u);
  EXPECT_DOUBLE_EQ(run.samples[0].est_x_m, 0.25);  // t = 1.0 s
  EXPECT_DOUBLE_EQ(run.samples[1].est_x_m, 0.25);  // t = 1.5 s: 0.5 s later, still paired
  EXPECT_DOUBLE_EQ(run.samples[2].est_x_m, 0.2);   // t = 2.0 s: the truth, no estimate
  EXPECT_DOUBLE_EQ(run.samples[4].est_x_m, 0.3);   // t = 3.0 s
  EXPECT_EQ(run.mission.id, "m1");
  EXPECT_EQ(run.vehicle_id, "tp1");
  EXPECT_EQ(run.outcome, "completed");
  EXPECT_TRUE(run.truth);
  ASSERT_EQ(run.samples.size(), 5u);  // t = 1.0 .. 3.0 s of tp1 only
  EXPECT_DOUBLE_EQ(run.samples[0].t_s, 0.0);
  EXPECT_DOUBLE_EQ(run.samples[4].t_s, 2.0);
  EXPECT_DOUBLE_EQ(run.samples[1].x_m, 0.15);
  EXPECT_DOUBLE_EQ(run.samples[1].desired_heading_rad, 0.1);  // reference of t = 1.0 s
  EXPECT_DOUBLE_EQ(run.samples[2].desired_heading_rad, 0.2);  // stamp <= t: t = 2.0 s
  EXPECT_EQ(run.cross_track.t_s.size(), 3u);
  EXPECT_EQ(run.slip_true.a.size(), 5u);
  const auto files = write_run_plots(run, (dir / "plots").string());
  for (const char* f :
       {"summary.json", "trajectory.png", "history.png", "slip.png", "cross_track.png"}) {
    EXPECT_TRUE(std::find(files.begin(), files.end(), f) != files.end()) << f;
    EXPECT_GT(fs::file_size(dir / "plots" / f), 200u) << f;
  }
  EXPECT_THROW(load_run(bag, "not_there"), BagError);
  fs::remove_all(dir);
}

TEST(RecorderRun, ABagWithoutAMissionSaysSo) {
  const auto dir = temp_dir("nomission");
  const std::string p = (dir / "run.db").string();
  { BagWriter w(p); }
  BagReader bag(p);
  try {
    load_run(bag);
    ADD_FAILURE() << "no error";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("no Mission recorded"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

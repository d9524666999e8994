#include "recorder/export.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "recorder/codec.hpp"
#include "recorder/csv_fields.hpp"

namespace tp::recorder {
namespace {

std::unique_ptr<std::ofstream> open_csv(const std::string& path) {
  auto f = std::make_unique<std::ofstream>(path);
  if (!*f) throw std::runtime_error("cannot write " + path);
  return f;
}

void write_row(std::ostream& o, const std::string& first, const std::vector<std::string>& cells) {
  o << first;
  for (const auto& c : cells) o << ',' << c;
  o << '\n';
}

/// The way points of every recorded Mission, one row each.
struct WaypointFile {
  std::unique_ptr<std::ofstream> out;
  Codec<msg::Mission> codec;
  msg::Mission m;
  std::int64_t rows = 0;
  void add(const Message& msg) {
    codec.decode(msg.data, m);
    for (std::size_t i = 0; i < m.waypoints().size(); ++i) {
      const auto& w = m.waypoints()[i];
      *out << msg.recv_ns << ',' << m.hdr().seq() << ',' << csv_escape(m.mission_id().to_string())
           << ',' << i << ',' << csv_number(w.x_m()) << ',' << csv_number(w.y_m()) << ','
           << csv_number(w.speed_m_s()) << '\n';
      ++rows;
    }
  }
};

}  // namespace

std::vector<ExportedFile> export_csv(const BagReader& bag, const std::string& dir,
                                     const std::vector<std::string>& topics) {
  std::set<std::string> wanted(topics.begin(), topics.end());
  for (const auto& name : wanted) {
    if (!bag.topic(name)) throw BagError("topic '" + name + "' is not in " + bag.path());
  }
  std::filesystem::create_directories(dir);
  struct Out {
    ExportedFile file;
    std::unique_ptr<CsvTable> table;
    std::unique_ptr<std::ofstream> out;
    std::unique_ptr<WaypointFile> waypoints;
    ExportedFile waypoint_file;
  };
  std::map<std::int64_t, Out> outs;
  std::vector<std::int64_t> ids;
  const auto counts = bag.counts();
  auto index = open_csv(dir + "/index.csv");
  *index << "topic,type,qos_class,messages,file\n";
  for (const auto& t : bag.topics()) {
    if (!wanted.empty() && !wanted.count(t.name)) continue;
    std::unique_ptr<CsvTable> table;
    try {
      table = std::make_unique<CsvTable>(t.type);
    } catch (const BagError&) {
      *index << csv_escape(t.name) << ',' << csv_escape(t.type) << ',' << t.qos_class << ','
             << counts.at(t.id).messages << ",\n";
      continue;
    }
    const std::string stem = topic_file_stem(t.name);
    Out o;
    o.file = {t.name, dir + "/" + stem + ".csv", 0};
    o.out = open_csv(o.file.path);
    write_row(*o.out, "recv_ns", table->columns());
    o.table = std::move(table);
    if (t.type == type_name_of<msg::Mission>()) {
      o.waypoint_file = {t.name, dir + "/" + stem + "_waypoints.csv", 0};
      o.waypoints = std::make_unique<WaypointFile>();
      o.waypoints->out = open_csv(o.waypoint_file.path);
      *o.waypoints->out << "recv_ns,hdr.seq,mission_id,index,x_m,y_m,speed_m_s\n";
    }
    *index << csv_escape(t.name) << ',' << csv_escape(t.type) << ',' << t.qos_class << ','
           << counts.at(t.id).messages << ',' << stem << ".csv\n";
    ids.push_back(t.id);
    outs.emplace(t.id, std::move(o));
  }
  if (!ids.empty()) {
    // One pass over the file for all topics.
    bag.for_each(
        [&](const Message& m) {
          Out& o = outs.at(m.topic_id);
          try {
            write_row(*o.out, std::to_string(m.recv_ns), o.table->cells(m.data));
            if (o.waypoints) o.waypoints->add(m);
          } catch (const BagError& e) {
            throw BagError(bag.path() + ": " + o.file.topic + " message " +
                           std::to_string(o.file.rows + 1) + ": " + e.what());
          }
          ++o.file.rows;
          return true;
        },
        ids);
  }
  std::vector<ExportedFile> result;
  for (auto& [id, o] : outs) {
    o.out->flush();
    if (!*o.out) throw std::runtime_error("cannot write " + o.file.path);
    result.push_back(o.file);
    if (o.waypoints) {
      o.waypoint_file.rows = o.waypoints->rows;
      result.push_back(o.waypoint_file);
    }
  }
  return result;
}

}  // namespace tp::recorder

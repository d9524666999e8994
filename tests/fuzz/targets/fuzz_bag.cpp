// Fuzzes the run-file reader (tp::recorder::BagReader, SQLite) the way tp-replay, tp-export and
// tp-plot-run read a recording back: open it, list topics, metadata and counts, then visit every
// message and decode it by its topic's type into CSV cells. A damaged or foreign file may only
// be refused with an exception.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <string>

#include "recorder/bag.hpp"
#include "recorder/csv_fields.hpp"
#include "scratch_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static tp::fuzz::ScratchFile file(".tpbag");
  const std::string& path = file.write(data, size);
  try {
    const tp::recorder::BagReader bag(path);
    (void)bag.metadata();
    (void)bag.counts();
    (void)bag.message_count();
    // One table per known type for the whole process (the tools make one per file; building
    // them for every input would be a good part of the run). Unknown names are not kept.
    static std::map<std::string, std::unique_ptr<tp::recorder::CsvTable>> by_type;
    std::map<std::int64_t, tp::recorder::CsvTable*> tables;
    for (const auto& t : bag.topics()) {
      auto it = by_type.find(t.type);
      if (it == by_type.end()) {
        try {
          it = by_type.emplace(t.type, std::make_unique<tp::recorder::CsvTable>(t.type)).first;
        } catch (const tp::recorder::BagError&) {
          continue;  // a type this build does not know: its messages are skipped, as tp-export does
        }
      }
      tables[t.id] = it->second.get();
    }
    bag.for_each([&](const tp::recorder::Message& m) {
      try {
        (void)bag.topic_by_id(m.topic_id);
        const auto t = tables.find(m.topic_id);
        if (t != tables.end()) (void)t->second->cells(m.data);
      } catch (const tp::recorder::BagError&) {
        // one bad sample: the tools skip it and go on
      }
      return true;
    });
  } catch (const tp::recorder::BagError&) {
  }
  return 0;
}

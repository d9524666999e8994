#include "bus/bus.hpp"

#include <fastrtps/rtps/attributes/PropertyPolicy.h>
#include <msg/cameraTypeObject.h>
#include <msg/driveTypeObject.h>
#include <msg/headerTypeObject.h>
#include <msg/missionTypeObject.h>
#include <msg/navTypeObject.h>
#include <msg/systemTypeObject.h>
#include <msg/test_rigTypeObject.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/statistics/topic_names.hpp>

#include <algorithm>
#include <mutex>
#include <sstream>

namespace tp::bus {

void register_type_objects() {
  static std::once_flag once;
  std::call_once(once, [] {
    registerheaderTypes();
    registerdriveTypes();
    registernavTypes();
    registermissionTypes();
    registersystemTypes();
    registercameraTypes();
    registertest_rigTypes();
  });
}

namespace {
std::mutex g_profiles_mutex;
std::map<std::string, bool> g_loaded_profiles;

void load_profiles(const std::string& path) {
  std::lock_guard<std::mutex> lk(g_profiles_mutex);
  if (g_loaded_profiles.count(path)) return;
  auto* f = dds::DomainParticipantFactory::get_instance();
  if (f->load_XML_profiles_file(path) != ReturnCode_t::RETCODE_OK) {
    throw BusError("cannot load DDS profile file '" + path +
                   "' (missing or not valid Fast DDS XML; see the log above)");
  }
  g_loaded_profiles[path] = true;
}

/// Checks a ';'-separated list of Fast DDS statistics topics (aliases or full names) and
/// returns it without blanks; throws BusError naming the first unknown entry.
std::string checked_statistics(const std::string& list) {
  namespace st = eprosima::fastdds::statistics;
  static const std::map<std::string, const char*> known = {
      {"HISTORY_LATENCY_TOPIC", st::HISTORY_LATENCY_TOPIC},
      {"NETWORK_LATENCY_TOPIC", st::NETWORK_LATENCY_TOPIC},
      {"PUBLICATION_THROUGHPUT_TOPIC", st::PUBLICATION_THROUGHPUT_TOPIC},
      {"SUBSCRIPTION_THROUGHPUT_TOPIC", st::SUBSCRIPTION_THROUGHPUT_TOPIC},
      {"RTPS_SENT_TOPIC", st::RTPS_SENT_TOPIC},
      {"RTPS_LOST_TOPIC", st::RTPS_LOST_TOPIC},
      {"RESENT_DATAS_TOPIC", st::RESENT_DATAS_TOPIC},
      {"HEARTBEAT_COUNT_TOPIC", st::HEARTBEAT_COUNT_TOPIC},
      {"ACKNACK_COUNT_TOPIC", st::ACKNACK_COUNT_TOPIC},
      {"NACKFRAG_COUNT_TOPIC", st::NACKFRAG_COUNT_TOPIC},
      {"GAP_COUNT_TOPIC", st::GAP_COUNT_TOPIC},
      {"DATA_COUNT_TOPIC", st::DATA_COUNT_TOPIC},
      {"PDP_PACKETS_TOPIC", st::PDP_PACKETS_TOPIC},
      {"EDP_PACKETS_TOPIC", st::EDP_PACKETS_TOPIC},
      {"DISCOVERY_TOPIC", st::DISCOVERY_TOPIC},
      {"SAMPLE_DATAS_TOPIC", st::SAMPLE_DATAS_TOPIC},
      {"PHYSICAL_DATA_TOPIC", st::PHYSICAL_DATA_TOPIC}};
  std::string out, item;
  std::istringstream in(list);
  while (std::getline(in, item, ';')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item.empty()) continue;
    bool ok = known.count(item) > 0;
    for (const auto& [alias, name] : known) ok = ok || item == name;
    if (!ok) {
      throw BusError("unknown Fast DDS statistics topic '" + item +
                     "' in the statistics option (use e.g. PUBLICATION_THROUGHPUT_TOPIC; "
                     "the names are in fastdds/statistics/topic_names.hpp)");
    }
    out += (out.empty() ? "" : ";") + item;
  }
  return out;
}
}  // namespace

Bus::Bus(const BusOptions& options) : options_(options) {
  register_type_objects();
  auto* f = dds::DomainParticipantFactory::get_instance();
  if (!options_.profile_file.empty()) load_profiles(options_.profile_file);
  dds::DomainParticipantQos pqos;
  if (f->get_participant_qos_from_profile(options_.participant_profile, pqos) !=
      ReturnCode_t::RETCODE_OK) {
    throw BusError("participant profile '" + options_.participant_profile + "' not found in '" +
                   options_.profile_file + "'");
  }
  pqos.name(options_.name);
  const std::string statistics = checked_statistics(options_.statistics);
  if (!statistics.empty()) {
    // Added to any list the profile already sets ("fastdds.statistics" property).
    auto& props = pqos.properties().properties();
    bool merged = false;
    for (auto& p : props) {
      if (p.name() == "fastdds.statistics") {
        p.value() = p.value().empty() ? statistics : p.value() + ";" + statistics;
        merged = true;
      }
    }
    if (!merged) props.emplace_back("fastdds.statistics", statistics);
  }
  security_ = configure_security(options_.security, options_.name, pqos);
  // A listener only on a secured bus (discovery and authentication callbacks, which Fast DDS
  // calls whatever the mask); StatusMask::none(): with all() it would swallow on_data_available.
  if (security_.secured) participant_listener_ = make_security_listener(options_.name);
  if (security_.secured) SecurityEvents::instance().note_reason("");
  participant_ = f->create_participant(options_.domain_id, pqos, participant_listener_.get(),
                                       dds::StatusMask::none());
  if (!participant_) {
    std::string why;
    if (security_.secured) {
      const auto reason = SecurityEvents::instance().last_reason();
      why = ": DDS Security refused identity " + security_.identity +
            (reason.empty() ? " (its certificate, permissions or governance: check them with "
                              "tp-keys list)"
                            : " (" + reason + ")");
    }
    throw BusError("cannot create DDS participant on domain " + std::to_string(options_.domain_id) +
                   why);
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw BusError("cannot create DDS publisher/subscriber");
}

namespace {
template <class Qos>
void set_authority(Qos& q) {
  q.ownership().kind = dds::EXCLUSIVE_OWNERSHIP_QOS;
  q.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::Duration_t(authority::kLease_s);
  // Unused with MANUAL_BY_TOPIC (each write asserts); Fast DDS wants it below the lease.
  q.liveliness().announcement_period = eprosima::fastrtps::Duration_t(authority::kLease_s / 2);
}
}  // namespace

void apply_topic_qos(const std::string& topic_name, dds::DataWriterQos& qos,
                     int ownership_strength) {
  if (!authority::owned(topic_name)) return;
  set_authority(qos);
  qos.ownership_strength().value = static_cast<std::uint32_t>(std::max(ownership_strength, 0));
}

void apply_topic_qos(const std::string& topic_name, dds::DataReaderQos& qos) {
  if (authority::owned(topic_name)) set_authority(qos);
}

dds::Topic* Bus::topic(const std::string& name, dds::TopicDataType* (*make)()) {
  std::lock_guard<std::mutex> lk(m_);
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  dds::TypeSupport ts(make());
  // Discovery announces each type's complete TypeObject (PID 0x0072: name, members), so
  // generic tools discover the types (tests/system_monitor), and no XTypes TypeInformation
  // (PID 0x0075): Fast DDS 2.9 writes it in a pre-1.3 layout that Cyclone DDS 0.10 rejects
  // with the whole endpoint ("pid 75 (TYPE_INFORMATION) invalid"), and the TypeLookup it
  // serves returned tp::msg::PlantTruth without its Pose2D member (measured, Fast DDS 2.9.1).
  ts->auto_fill_type_information(false);
  ts->auto_fill_type_object(true);
  const std::string type_name = ts.get_type_name();
  if (participant_->find_type(type_name).empty() &&
      ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw BusError("cannot register type " + type_name);
  }
  dds::Topic* t = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (!t) throw BusError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

dds::DataWriter* Bus::create_writer(dds::Topic* t, const std::string& topic_name,
                                    const std::string& qos_class, int ownership_strength,
                                    dds::DataWriterListener* listener) {
  dds::DataWriterQos q;
  if (publisher_->get_datawriter_qos_from_profile(qos_class + ".writer", q) !=
      ReturnCode_t::RETCODE_OK)
    throw BusError("no DDS profile " + qos_class + ".writer for " + topic_name);
  apply_topic_qos(topic_name, q, ownership_strength);
  dds::DataWriter* w =
      publisher_->create_datawriter(t, q, listener, dds::StatusMask::publication_matched());
  if (!w)
    throw BusError("cannot create writer for " + topic_name + " (profile " + qos_class +
                   ".writer)" + not_permitted());
  return w;
}

dds::DataReader* Bus::create_reader(dds::Topic* t, const std::string& topic_name,
                                    const std::string& qos_class,
                                    dds::DataReaderListener* listener) {
  dds::DataReaderQos q;
  if (subscriber_->get_datareader_qos_from_profile(qos_class + ".reader", q) !=
      ReturnCode_t::RETCODE_OK)
    throw BusError("no DDS profile " + qos_class + ".reader for " + topic_name);
  apply_topic_qos(topic_name, q);
  dds::DataReader* r = subscriber_->create_datareader(
      t, q, listener, dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
  if (!r)
    throw BusError("cannot create reader for " + topic_name + " (profile " + qos_class +
                   ".reader)" + not_permitted());
  return r;
}

std::string Bus::not_permitted() const {
  return security_.secured
             ? ": does the permissions document of " + security_.identity + " allow it?"
             : "";
}

Bus::~Bus() {
  if (participant_) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

}  // namespace tp::bus

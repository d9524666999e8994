#include "bus/bus.hpp"

#include <msg/cameraTypeObject.h>
#include <msg/driveTypeObject.h>
#include <msg/headerTypeObject.h>
#include <msg/missionTypeObject.h>
#include <msg/navTypeObject.h>
#include <msg/systemTypeObject.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <mutex>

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
  // No participant listener: with StatusMask::all() it would swallow on_data_available.
  participant_ = f->create_participant(options_.domain_id, pqos, nullptr, dds::StatusMask::none());
  if (!participant_) {
    throw BusError("cannot create DDS participant on domain " + std::to_string(options_.domain_id));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw BusError("cannot create DDS publisher/subscriber");
}

Bus::~Bus() {
  if (participant_) {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

}  // namespace tp::bus

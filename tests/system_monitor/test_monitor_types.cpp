// Generic tools discover trackpilot's types from the bus alone: a Fast DDS participant that
// knows none of the topic types (no generated code registered in this program) gets each
// topic's type from the TypeObject a running tp-plant announces in discovery
// (on_type_discovery, "discovery-time data typing"): its name and its members.
//
// Known limit (Fast DDS 2.9.1, measured here): SEDP carries only the topic type's own
// TypeObject, so members whose type is another struct (hdr: Header, pose: Pose2D) are left out
// of the DynamicType built from it; fetching those needs the TypeLookup service, which starts
// from the TypeInformation trackpilot does not announce (common/bus/bus.hpp, Bus::topic). A
// tool that has the idl (Cyclone, tests/system_monitor/cyclone) or tshark needs neither.
#include <gtest/gtest.h>

#include <fastrtps/types/DynamicType.h>
#include <fastrtps/types/DynamicTypeMember.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <condition_variable>
#include <map>
#include <mutex>

#include "bus/topics.hpp"
#include "monitor_util.hpp"

using namespace std::chrono_literals;
using tp::systest::Process;
namespace fdds = eprosima::fastdds::dds;
namespace ftypes = eprosima::fastrtps::types;

namespace {

constexpr int kDomain = 225;

class TypeDiscovery : public fdds::DomainParticipantListener {
 public:
  void on_type_discovery(fdds::DomainParticipant*, const eprosima::fastrtps::rtps::SampleIdentity&,
                         const eprosima::fastrtps::string_255& topic, const ftypes::TypeIdentifier*,
                         const ftypes::TypeObject*, ftypes::DynamicType_ptr dyn_type) override {
    if (!dyn_type) return;
    {
      std::lock_guard<std::mutex> lk(m_);
      types_[topic.to_string()] = dyn_type;
    }
    cv_.notify_all();
  }
  ftypes::DynamicType_ptr wait(const std::string& topic, std::chrono::seconds limit) {
    std::unique_lock<std::mutex> lk(m_);
    cv_.wait_for(lk, limit, [&] { return types_.count(topic) > 0; });
    auto it = types_.find(topic);
    return it == types_.end() ? ftypes::DynamicType_ptr() : it->second;
  }
  std::vector<std::string> topics() {
    std::lock_guard<std::mutex> lk(m_);
    std::vector<std::string> out;
    for (const auto& [t, ty] : types_) out.push_back(t + " " + ty->get_name());
    return out;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::string, ftypes::DynamicType_ptr> types_;
};

std::vector<std::string> member_names(const ftypes::DynamicType_ptr& t) {
  std::map<std::string, ftypes::DynamicTypeMember*> members;
  t->get_all_members_by_name(members);
  std::vector<std::string> out;
  for (const auto& [name, m] : members) out.push_back(name);
  return out;
}

/// The generic tool: a participant with no topic type of its own.
struct Tool {
  Tool() {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    f->load_XML_profiles_file(tp::montest::profile_file());
    fdds::DomainParticipantQos q;
    f->get_participant_qos_from_profile("trackpilot", q);
    q.name("generic-tool");
    p = f->create_participant(kDomain, q, &listener);
  }
  ~Tool() {
    if (p) {
      p->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
    }
  }
  TypeDiscovery listener;
  fdds::DomainParticipant* p = nullptr;
};

}  // namespace

TEST(MonitorTypes, TypeObjectGivesTheTypeNameAndItsOwnMembers) {
  const std::string dir = tp::montest::test_dir("types");
  Tool tool;
  ASSERT_NE(tool.p, nullptr);
  Process plant("plant", tp::montest::plant_argv(kDomain, "trackpilot", "tptypes"),
                dir + "/plant.log");
  auto type = tool.listener.wait(tp::bus::topic::kPlantTruth, 15s);
  ASSERT_TRUE(type) << "no type discovered for " << tp::bus::topic::kPlantTruth << "\n"
                    << tp::systest::Stack::tail(plant.log());
  std::cout << "types discovered from TypeObjects (on_type_discovery):\n";
  for (const auto& t : tool.listener.topics()) std::cout << "  " << t << "\n";
  EXPECT_EQ(type->get_name(), "tp::msg::PlantTruth");
  const auto members = member_names(type);
  std::cout << "  tp::msg::PlantTruth members:";
  for (const auto& m : members) std::cout << " " << m;
  std::cout << "\n";
  for (const char* m : {"vehicle_id", "vx_m_s", "vy_m_s", "yaw_rate_rad_s", "left_rad_s",
                        "slip_left", "traction_right_n", "hose_fy_n"})
    EXPECT_NE(std::find(members.begin(), members.end(), m), members.end()) << "no member " << m;
  EXPECT_TRUE(plant.alive()) << tp::systest::Stack::tail(plant.log());
}

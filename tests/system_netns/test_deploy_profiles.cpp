// The two-host DDS profiles (deploy/dds/vehicle.xml, surface.xml) against the one-host profile
// (deploy/dds/trackpilot.xml): the same QoS per topic class, every class the code asks for, the
// durable classes a late station relies on, and the tether settings of each host.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "bus/topics.hpp"

namespace {

std::string source_dir() {
  const char* s = std::getenv("TP_SOURCE_DIR");
  return s ? s : ".";
}

std::string read(const std::string& name) {
  std::ifstream f(source_dir() + "/deploy/dds/" + name);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// What a writer/reader profile sets: reliability, durability, history kind and depth, memory.
struct Qos {
  std::string reliability, durability, history, depth, memory;
  bool operator==(const Qos& o) const {
    return reliability == o.reliability && durability == o.durability && history == o.history &&
           depth == o.depth && memory == o.memory;
  }
};

std::string first(const std::string& text, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(pattern)) ? m[1].str() : "";
}

/// profile name ("commands.writer") -> its QoS.
std::map<std::string, Qos> endpoint_profiles(const std::string& xml) {
  std::map<std::string, Qos> out;
  const std::regex block(
      R"re(<(data_writer|data_reader) profile_name="([^"]+)">([\s\S]*?)</\1>)re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), block); it != std::sregex_iterator();
       ++it) {
    const std::string body = (*it)[3];
    out[(*it)[2]] = Qos{first(body, R"re(<reliability><kind>(\w+)</kind>)re"),
                        first(body, R"re(<durability><kind>(\w+)</kind>)re"),
                        first(body, R"re(<historyQos>\s*<kind>(\w+)</kind>)re"),
                        first(body, R"re(<depth>(\d+)</depth>)re"),
                        first(body, R"re(<historyMemoryPolicy>(\w+)</historyMemoryPolicy>)re")};
  }
  return out;
}

std::string section(const std::string& xml, const std::string& tag) {
  return first(xml, "<" + tag + ">([\\s\\S]*?)</" + tag + ">");
}

}  // namespace

TEST(DeployProfiles, HostProfilesKeepTheQosOfEveryTopicClass) {
  const auto one_host = endpoint_profiles(read("trackpilot.xml"));
  ASSERT_FALSE(one_host.empty());
  for (const char* cls : {tp::bus::qos::kCommands, tp::bus::qos::kState, tp::bus::qos::kSensors,
                          tp::bus::qos::kMission, tp::bus::qos::kDiagnostics, tp::bus::qos::kClock,
                          tp::bus::qos::kFrames}) {
    for (const char* end : {".writer", ".reader"})
      EXPECT_TRUE(one_host.count(cls + std::string(end))) << "trackpilot.xml lacks " << cls << end;
  }
  for (const char* host : {"vehicle.xml", "surface.xml"}) {
    const auto p = endpoint_profiles(read(host));
    EXPECT_EQ(p.size(), one_host.size()) << host;
    for (const auto& [name, q] : one_host) {
      ASSERT_TRUE(p.count(name)) << host << " lacks " << name;
      EXPECT_TRUE(p.at(name) == q) << host << ": " << name << " differs from trackpilot.xml";
    }
  }
}

TEST(DeployProfiles, MissionAndDiagnosticsReachALateStation) {
  for (const char* host : {"trackpilot.xml", "vehicle.xml", "surface.xml"}) {
    const auto p = endpoint_profiles(read(host));
    for (const char* name :
         {"mission.writer", "mission.reader", "diagnostics.writer", "diagnostics.reader"}) {
      EXPECT_EQ(p.at(name).durability, "TRANSIENT_LOCAL") << host << " " << name;
      EXPECT_EQ(p.at(name).reliability, "RELIABLE") << host << " " << name;
    }
  }
}

TEST(DeployProfiles, EachHostAnnouncesItsTetherAddressAndFindsThePeerByUnicast) {
  struct Case {
    const char *file, *self, *peer;
  };
  for (const Case& c : {Case{"vehicle.xml", "10.77.0.1", "10.77.0.2"},
                        Case{"surface.xml", "10.77.0.2", "10.77.0.1"}}) {
    const std::string xml = read(c.file);
    const std::string meta = section(xml, "metatrafficUnicastLocatorList");
    const std::string peers = section(xml, "initialPeersList");
    const std::string white = section(xml, "interfaceWhiteList");
    EXPECT_NE(meta.find(std::string("<address>") + c.self + "<"), std::string::npos) << c.file;
    EXPECT_EQ(meta.find(c.peer), std::string::npos) << c.file;
    EXPECT_NE(peers.find(std::string("<address>") + c.peer + "<"), std::string::npos) << c.file;
    EXPECT_NE(peers.find("<address>127.0.0.1<"), std::string::npos) << c.file << ": local peers";
    EXPECT_NE(white.find(c.self), std::string::npos) << c.file;
    EXPECT_NE(white.find("127.0.0.1"), std::string::npos) << c.file;
    // No multicast anywhere: a tether link does not carry it.
    EXPECT_EQ(xml.find("MulticastLocatorList"), std::string::npos) << c.file;
    EXPECT_EQ(section(xml, "leaseDuration"), "<sec>20</sec>") << c.file;
    EXPECT_EQ(section(xml, "leaseAnnouncement"), "<sec>2</sec>") << c.file;
    EXPECT_NE(xml.find("<type>SHM</type>"), std::string::npos) << c.file;
  }
}

TEST(DeployProfiles, RenderedProfileCarriesOtherAddresses) {
  const std::string out = ::testing::TempDir() + "/rendered-vehicle.xml";
  const std::string cmd =
      source_dir() + "/deploy/hosts/render-profile.sh " + source_dir() +
      "/deploy/dds/vehicle.xml 10.77.0.1 192.168.50.2 10.77.0.2 192.168.50.1 > " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream f(out);
  std::stringstream s;
  s << f.rdbuf();
  const std::string xml = s.str();
  EXPECT_NE(section(xml, "metatrafficUnicastLocatorList").find("192.168.50.2"), std::string::npos);
  EXPECT_NE(section(xml, "initialPeersList").find("192.168.50.1"), std::string::npos);
  EXPECT_NE(section(xml, "interfaceWhiteList").find("192.168.50.2"), std::string::npos);
  EXPECT_EQ(xml.find("<address>10.77.0."), std::string::npos);
  // Not an address: refused.
  const std::string bad = source_dir() + "/deploy/hosts/render-profile.sh " + source_dir() +
                          "/deploy/dds/vehicle.xml 10.77.0.1 10.77.0.300 10.77.0.2 10.77.0.1 " +
                          "> /dev/null 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
}

// The two-host profiles are secure by default (README "DDS Security"); the one-host simulation
// profile is not (a keystore makes it secure: tests/security).
TEST(DeployProfiles, HostProfilesRequireDdsSecurityAsTheirHost) {
  for (const char* host : {"vehicle", "surface"}) {
    const std::string xml = read(std::string(host) + ".xml");
    EXPECT_NE(xml.find("<name>tp.security</name><value>required</value>"), std::string::npos)
        << host;
    EXPECT_NE(xml.find("<name>tp.security.host</name><value>" + std::string(host) + "</value>"),
              std::string::npos)
        << host;
  }
  EXPECT_EQ(read("trackpilot.xml").find("tp.security"), std::string::npos);
}

#include "security/documents.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bus/topics.hpp"
#include "security/pki.hpp"

namespace tp::security {

namespace {

[[noreturn]] void bad(const std::string& where, const std::string& why) {
  throw std::invalid_argument(where + ": " + why);
}

bool plain_name(const std::string& s) {
  return !s.empty() && s.size() <= 40 && std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

void domains_xml(std::ostringstream& o, const DomainSet& set, const char* indent) {
  o << indent << "<domains>\n";
  for (const auto& [lo, hi] : set.ranges) {
    if (lo == hi)
      o << indent << "  <id>" << lo << "</id>\n";
    else
      o << indent << "  <id_range><min>" << lo << "</min><max>" << hi << "</max></id_range>\n";
  }
  o << indent << "</domains>\n";
}

DomainSet union_of(const DomainSet& a, const DomainSet& b) {
  DomainSet u = a;
  u.ranges.insert(u.ranges.end(), b.ranges.begin(), b.ranges.end());
  std::sort(u.ranges.begin(), u.ranges.end());
  return u;
}

}  // namespace

bool DomainSet::contains(int domain) const {
  for (const auto& [lo, hi] : ranges)
    if (domain >= lo && domain <= hi) return true;
  return false;
}

std::string DomainSet::text() const {
  std::string out;
  for (const auto& [lo, hi] : ranges)
    out +=
        (out.empty() ? "" : ",") + std::to_string(lo) + (lo == hi ? "" : "-" + std::to_string(hi));
  return out;
}

DomainSet DomainSet::parse(const std::string& text) {
  DomainSet set;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    item.erase(std::remove(item.begin(), item.end(), ' '), item.end());
    if (item.empty()) continue;
    const auto dash = item.find('-');
    try {
      std::size_t used = 0;
      const int lo = std::stoi(item.substr(0, dash), &used);
      if (used != item.substr(0, dash).size()) throw std::invalid_argument(item);
      int hi = lo;
      if (dash != std::string::npos) {
        const std::string rest = item.substr(dash + 1);
        hi = std::stoi(rest, &used);
        if (used != rest.size()) throw std::invalid_argument(item);
      }
      if (lo < 0 || hi > 232 || hi < lo) throw std::invalid_argument(item);
      set.ranges.emplace_back(lo, hi);
    } catch (const std::exception&) {
      throw std::invalid_argument("bad domain range '" + item +
                                  "' (want N or N-M, 0 <= N <= M <= 232)");
    }
  }
  if (set.ranges.empty()) throw std::invalid_argument("no domain in '" + text + "'");
  return set;
}

const Identity* Deployment::find(const std::string& id) const {
  for (const auto& i : identities)
    if (i.id() == id) return &i;
  return nullptr;
}

void check_identity(const Identity& id) {
  if (!plain_name(id.host))
    throw std::invalid_argument("host '" + id.host + "': use a-z, 0-9 and _ (1-40 characters)");
  if (!plain_name(id.name))
    throw std::invalid_argument("identity '" + id.name + "': use a-z, 0-9 and _ (1-40 characters)");
  if (!bus::is_role(id.role)) {
    std::string known;
    for (const auto& r : bus::all_roles()) known += (known.empty() ? "" : ", ") + r;
    throw std::invalid_argument("identity " + id.id() + ": unknown role '" + id.role +
                                "' (known: " + known + ")");
  }
}

Deployment parse_deployment(const std::string& yaml_text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    bad(where, std::string("not YAML: ") + e.what());
  }
  if (!root.IsMap()) bad(where, "want a map with name, production_domains, hosts, ...");
  Deployment d;
  const std::set<std::string> keys = {"name",          "production_domains", "simulation_domains",
                                      "validity_days", "ca_validity_days",   "hosts"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (!keys.count(key)) bad(where, "unknown key '" + key + "'");
  }
  try {
    if (root["name"]) d.name = root["name"].as<std::string>();
    if (!plain_name(d.name)) bad(where, "name '" + d.name + "': use a-z, 0-9 and _");
    if (root["production_domains"])
      d.production = DomainSet::parse(root["production_domains"].as<std::string>());
    if (root["simulation_domains"])
      d.simulation = DomainSet::parse(root["simulation_domains"].as<std::string>());
    if (root["validity_days"]) d.validity_days = root["validity_days"].as<int>();
    if (root["ca_validity_days"]) d.ca_validity_days = root["ca_validity_days"].as<int>();
  } catch (const YAML::Exception& e) {
    bad(where, e.what());
  } catch (const std::invalid_argument& e) {
    bad(where, e.what());
  }
  if (d.validity_days < 1 || d.validity_days > 3650) bad(where, "validity_days: 1-3650");
  if (d.ca_validity_days < d.validity_days || d.ca_validity_days > 36500)
    bad(where, "ca_validity_days: at least validity_days, at most 36500");
  for (int dom = 0; dom <= 232; ++dom)
    if (d.production.contains(dom) && d.simulation.contains(dom))
      bad(where, "domain " + std::to_string(dom) + " is both a production and a simulation domain");
  const auto hosts = root["hosts"];
  if (!hosts || !hosts.IsMap()) bad(where, "hosts: want a map of host name to its identities");
  for (const auto& h : hosts) {
    const auto host = h.first.as<std::string>();
    if (!h.second.IsSequence()) bad(where, "hosts." + host + ": want a list of identities");
    for (const auto& e : h.second) {
      Identity id;
      id.host = host;
      try {
        if (e.IsScalar()) {
          id.name = id.role = e.as<std::string>();
        } else if (e.IsMap()) {
          for (const auto& kv : e) {
            const auto k = kv.first.as<std::string>();
            if (k != "name" && k != "role")
              bad(where, "hosts." + host + ": unknown key '" + k + "'");
          }
          id.name = e["name"] ? e["name"].as<std::string>() : "";
          id.role = e["role"] ? e["role"].as<std::string>() : id.name;
        } else {
          bad(where, "hosts." + host + ": an identity is a role name or {name, role}");
        }
        check_identity(id);
      } catch (const YAML::Exception& ex) {
        bad(where, "hosts." + host + ": " + ex.what());
      } catch (const std::invalid_argument& ex) {
        bad(where, ex.what());
      }
      if (d.find(id.id())) bad(where, "identity " + id.id() + " is listed twice");
      d.identities.push_back(id);
    }
  }
  if (d.identities.empty()) bad(where, "no identity in hosts");
  return d;
}

Deployment load_deployment(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument(path + ": cannot read");
  std::ostringstream s;
  s << f.rdbuf();
  return parse_deployment(s.str(), path);
}

std::string deployment_yaml(const Deployment& d) {
  std::ostringstream o;
  o << "# trackpilot deployment: the identities of this keystore (tp-keys keeps it up to date)\n"
    << "name: " << d.name << "\n"
    << "production_domains: \"" << d.production.text() << "\"\n"
    << "simulation_domains: \"" << d.simulation.text() << "\"\n"
    << "validity_days: " << d.validity_days << "\n"
    << "ca_validity_days: " << d.ca_validity_days << "\n"
    << "hosts:\n";
  std::vector<std::string> hosts;
  for (const auto& i : d.identities)
    if (std::find(hosts.begin(), hosts.end(), i.host) == hosts.end()) hosts.push_back(i.host);
  for (const auto& h : hosts) {
    o << "  " << h << ":\n";
    for (const auto& i : d.identities) {
      if (i.host != h) continue;
      if (i.name == i.role)
        o << "    - " << i.name << "\n";
      else
        o << "    - {name: " << i.name << ", role: " << i.role << "}\n";
    }
  }
  return o.str();
}

std::string identity_subject(const Deployment& d, const Identity& id) {
  return "CN=" + id.name + "." + id.host + ",O=" + d.name;
}

Protection protection_of(const std::string& qos_class) {
  namespace q = bus::qos;
  // metadata: the RTPS submessage, payload included; SIGN puts a GMAC over all of it, so a
  // signed submessage authenticates the sample. data: the payload alone; ENCRYPT is AES-GCM,
  // which hides and authenticates it. Not data SIGN: in Fast DDS 2.9.1 every payload-signed
  // sample fails to decode at the reader ("Error decoding encoded payload", measured on the
  // clock topic: no service ever got the time), while submessage signing works.
  if (qos_class == q::kCommands || qos_class == q::kMission)
    return {"SIGN", "ENCRYPT", "who may drive: confidential and authenticated"};
  if (qos_class == q::kState || qos_class == q::kDiagnostics)
    return {"SIGN", "ENCRYPT", "pose, mission progress and health: confidential and authenticated"};
  if (qos_class == q::kSensors)
    return {"SIGN", "ENCRYPT", "pose fixes and odometry give the vehicle's position away"};
  if (qos_class == q::kClock)
    return {"SIGN", "NONE", "simulation time: authenticated (signed submessage), nothing to hide"};
  if (qos_class == q::kFrames)
    return {"SIGN", "NONE",
            "camera frames: authenticated (signed submessage); images of the tag field hide no "
            "figure, and encrypting 1 MiB frames costs the most"};
  return {"SIGN", "ENCRYPT", "default"};
}

std::string governance_xml(const Deployment& d) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- trackpilot governance, written by tp-keys from the topic table "
       "(common/bus/topic_table.cpp): how each topic is protected. -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_governance.xsd\">\n"
    << "  <domain_access_rules>\n"
    << "    <domain_rule>\n";
  domains_xml(o, union_of(d.production, d.simulation), "      ");
  o << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    << "      <enable_join_access_control>true</enable_join_access_control>\n"
    << "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    << "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    << "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
    << "      <topic_access_rules>\n";
  auto rule = [&](const std::string& expr, const Protection& p) {
    o << "        <!-- " << p.why << " -->\n"
      << "        <topic_rule>\n"
      << "          <topic_expression>" << xml_escape(expr) << "</topic_expression>\n"
      << "          <enable_discovery_protection>true</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>true</enable_read_access_control>\n"
      << "          <enable_write_access_control>true</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << p.metadata << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << p.data << "</data_protection_kind>\n"
      << "        </topic_rule>\n";
  };
  for (const auto& t : bus::topic_table()) rule(t.name, protection_of(t.qos_class));
  // Everything else (Fast DDS's statistics topics): access-controlled and signed.
  rule("*", {"SIGN", "NONE", "any other topic (Fast DDS statistics): access-controlled, signed"});
  o << "      </topic_access_rules>\n"
    << "    </domain_rule>\n"
    << "  </domain_access_rules>\n"
    << "</dds>\n";
  return o.str();
}

std::string permissions_xml(const Deployment& d, const Identity& id, std::time_t not_before,
                            std::time_t not_after) {
  check_identity(id);
  const bool sim_role = bus::simulation_only_role(id.role);
  std::vector<std::string> pub_all, sub_all, pub_sim, sub_sim;
  for (const auto& t : bus::topic_table()) {
    const bool w = std::find(t.writers.begin(), t.writers.end(), id.role) != t.writers.end();
    const bool r = std::find(t.readers.begin(), t.readers.end(), id.role) != t.readers.end();
    if (w) (t.simulation_only || sim_role ? pub_sim : pub_all).push_back(t.name);
    // Reading a simulation topic is harmless (on a production domain nobody may write it), and
    // lets a service keep its readers whatever the domain.
    if (r) (sim_role ? sub_sim : sub_all).push_back(t.name);
  }
  // Every process may publish Fast DDS statistics (none does unless told to); the monitoring
  // roles read them.
  const bool writes_anything = !pub_all.empty() || !pub_sim.empty();
  if (writes_anything) (sim_role ? pub_sim : pub_all).push_back(bus::kStatisticsTopicPattern);
  if (id.role == bus::role::kObserver || id.role == bus::role::kRecorder)
    sub_all.push_back(bus::kStatisticsTopicPattern);

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!-- trackpilot permissions of " << id.id() << " (role " << id.role
    << "), written by tp-keys from the topic table (common/bus/topic_table.cpp). -->\n"
    << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
       "xsi:noNamespaceSchemaLocation=\"omg_shared_ca_permissions.xsd\">\n"
    << "  <permissions>\n"
    << "    <grant name=\"" << xml_escape(id.name + "." + id.host) << "\">\n"
    << "      <subject_name>" << xml_escape(identity_subject(d, id))
    << "</subject_name>\n"
    // Fast DDS 2.9 reads these dates as local time (mktime): a day either side keeps a host
    // in any time zone inside them while the certificate, which is checked too, is valid.
    << "      <validity>\n"
    << "        <not_before>" << iso_utc(not_before - 86400) << "</not_before>\n"
    << "        <not_after>" << iso_utc(not_after + 86400) << "</not_after>\n"
    << "      </validity>\n";
  auto allow = [&](const DomainSet& domains, const std::vector<std::string>& pub,
                   const std::vector<std::string>& sub) {
    if (pub.empty() && sub.empty()) return;
    o << "      <allow_rule>\n";
    domains_xml(o, domains, "        ");
    auto list = [&](const char* what, const std::vector<std::string>& topics) {
      if (topics.empty()) return;
      o << "        <" << what << ">\n          <topics>\n";
      for (const auto& t : topics) o << "            <topic>" << xml_escape(t) << "</topic>\n";
      o << "          </topics>\n        </" << what << ">\n";
    };
    list("publish", pub);
    list("subscribe", sub);
    o << "      </allow_rule>\n";
  };
  if (!sim_role) allow(union_of(d.production, d.simulation), pub_all, sub_all);
  allow(d.simulation, pub_sim, sub_sim);
  if (!sim_role && pub_all.empty() && sub_all.empty() && pub_sim.empty() && sub_sim.empty())
    throw std::invalid_argument("role " + id.role + " has no topic");
  o << "      <default>DENY</default>\n"
    << "    </grant>\n"
    << "  </permissions>\n"
    << "</dds>\n";
  return o.str();
}

}  // namespace tp::security

// A test's own participant on a Stack's bus: the stack's domain and profile, vehicle tp1.
#pragma once

#include <string>

#include "bus/bus.hpp"
#include "stack.hpp"

namespace tp::systest {

inline tp::bus::BusOptions bus_options(const Stack& s, const std::string& name) {
  tp::bus::BusOptions o;
  o.domain_id = s.domain();
  o.profile_file = source_dir() + "/deploy/dds/trackpilot.xml";
  o.vehicle_id = "tp1";
  o.name = name;
  return o;
}

}  // namespace tp::systest

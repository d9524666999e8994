// Maps each generated topic type to its Fast DDS type support.
#pragma once

#include <msg/camera.h>
#include <msg/cameraPubSubTypes.h>
#include <msg/drive.h>
#include <msg/drivePubSubTypes.h>
#include <msg/mission.h>
#include <msg/missionPubSubTypes.h>
#include <msg/nav.h>
#include <msg/navPubSubTypes.h>
#include <msg/system.h>
#include <msg/systemPubSubTypes.h>
#include <msg/test_rig.h>
#include <msg/test_rigPubSubTypes.h>

namespace tp::bus {

template <class T>
struct TypeSupportOf;

#define TP_BUS_TYPE(T)                   \
  template <>                            \
  struct TypeSupportOf<tp::msg::T> {     \
    using type = tp::msg::T##PubSubType; \
  }

TP_BUS_TYPE(TrackSpeedCommand);
TP_BUS_TYPE(TrackOdometry);
TP_BUS_TYPE(YawRate);
TP_BUS_TYPE(MotorDrive);
TP_BUS_TYPE(DriveFeedback);
TP_BUS_TYPE(GyroSample);
TP_BUS_TYPE(PoseFix);
TP_BUS_TYPE(NavState);
TP_BUS_TYPE(Mission);
TP_BUS_TYPE(MissionCommand);
TP_BUS_TYPE(GuidanceReference);
TP_BUS_TYPE(PathStatus);
TP_BUS_TYPE(Clock);
TP_BUS_TYPE(Health);
TP_BUS_TYPE(PlantTruth);
TP_BUS_TYPE(CameraFrame);
TP_BUS_TYPE(DrawbarPull);

#undef TP_BUS_TYPE

/// Registers the TypeObjects of every topic type so generic DDS tools can discover them.
void register_type_objects();

}  // namespace tp::bus

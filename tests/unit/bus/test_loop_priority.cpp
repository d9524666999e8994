// tp::bus::set_loop_priority: the drive loop's SCHED_FIFO request changes only the calling thread,
// and a refusal comes back as a reason instead of being lost.
#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <thread>

#include "bus/service.hpp"

namespace {

int policy_of_this_thread(int* priority) {
  int policy = -1;
  sched_param sp{};
  pthread_getschedparam(pthread_self(), &policy, &sp);
  *priority = sp.sched_priority;
  return policy;
}

}  // namespace

TEST(LoopPriority, ZeroLeavesTheThreadAlone) {
  std::thread([] {
    EXPECT_EQ(tp::bus::set_loop_priority(0), "");
    int prio = -1;
    EXPECT_EQ(policy_of_this_thread(&prio), SCHED_OTHER);
  }).join();
}

TEST(LoopPriority, FifoForThisThreadOnlyOrAReason) {
  int main_prio = -1;
  const int main_policy = policy_of_this_thread(&main_prio);
  std::thread([] {
    const std::string why = tp::bus::set_loop_priority(30);
    int prio = -1;
    const int policy = policy_of_this_thread(&prio);
    if (why.empty()) {
      EXPECT_EQ(policy, SCHED_FIFO);
      EXPECT_EQ(prio, 30);
    } else {
      // Without CAP_SYS_NICE or RLIMIT_RTPRIO: the reason says what was refused and how to grant
      // it.
      EXPECT_EQ(policy, SCHED_OTHER);
      EXPECT_NE(why.find("SCHED_FIFO 30 refused"), std::string::npos) << why;
      EXPECT_NE(why.find("LimitRTPRIO"), std::string::npos) << why;
      EXPECT_NE(geteuid(), 0u) << "root was refused: " << why;
    }
  }).join();
  int prio = -1;
  EXPECT_EQ(policy_of_this_thread(&prio), main_policy);
  EXPECT_EQ(prio, main_prio);
}

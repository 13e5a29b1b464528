// InputMailbox: inputs take effect at the first step after they arrive (the newest joint
// state, legs and gains; every stop request in arrival order, at most four a step); and
// dtr/admittance/inputs carries a step's CoreInputs both ways bit for bit, without
// allocating (the node writes it every step).
#include <gtest/gtest.h>

#include <cstring>

#include "dtr/admittance/input_mailbox.hpp"
#include "dtr/admittance/input_messages.hpp"
#include "dtr/common/message_validation.hpp"
#include "dtr/testing/malloc_counter.hpp"
#include "test_support.hpp"

namespace dtr::admittance {
namespace {

JointInput joints(double p, std::int64_t stamp) {
  JointInput j;
  j.present = true;
  j.stamp_ns = stamp;
  j.position.fill(p);
  j.velocity.fill(-p);
  return j;
}

TEST(InputMailbox, TheNewestArrivalOfEachTopicIsTakenAtTheNextStepWhateverItsStamp) {
  InputMailbox m;
  CoreInputs in;
  m.put_joints(joints(1.0, 50));
  m.put_joints(joints(2.0, 10));  // arrived later, stamped earlier: still the newest arrival
  LegsInput l;
  l.partner_position = {0.3, 0.1};
  m.put_legs(l);
  GainsInput g;
  g.kd.fill(100.0);
  m.put_gains(7, g);
  m.take(in);
  EXPECT_TRUE(in.joints.present);
  EXPECT_EQ(in.joints.position[0], 2.0);
  EXPECT_EQ(in.joints.stamp_ns, 10);
  EXPECT_TRUE(in.legs.fresh);
  EXPECT_EQ(in.legs.partner_position[0], 0.3);
  EXPECT_TRUE(in.gains.fresh);
  EXPECT_EQ(in.gains.kd[0], 100.0);
  EXPECT_EQ(m.counters().replaced, 1u);
  // Nothing new: the joint state stays, legs and gains are not fresh (their values stay).
  m.take(in);
  EXPECT_EQ(in.joints.position[0], 2.0);
  EXPECT_FALSE(in.legs.fresh);
  EXPECT_FALSE(in.gains.fresh);
  EXPECT_EQ(in.gains.kd[0], 100.0);
}

TEST(InputMailbox, RepublishedGainsAreNotANewInputAndTheRejectedFlagIsKept) {
  InputMailbox m;
  CoreInputs in;
  GainsInput g;
  m.put_gains(5, g);
  m.take(in);
  m.put_gains(5, g);  // the coach's republish on a reader match
  m.take(in);
  EXPECT_FALSE(in.gains.fresh);
  EXPECT_EQ(m.counters().repeated, 1u);
  in.joints.rejected = true;
  m.put_joints(joints(3.0, 1));
  m.take(in);
  EXPECT_TRUE(in.joints.rejected);  // the node sets it from its reader
}

TEST(InputMailbox, StopsComeOutInArrivalOrderAtMostFourPerStepAndALostOneIsReported) {
  InputMailbox m;
  CoreInputs in;
  for (int i = 0; i < 6; ++i) {
    m.put_stop(testing::stop_input(("s" + std::to_string(i)).c_str(), msg::STOP_CMD_STOP, msg::STOP_OPERATOR));
  }
  m.take(in);
  ASSERT_EQ(in.stop_count, 4u);
  EXPECT_STREQ(in.stops[0].source.data(), "s0");
  EXPECT_STREQ(in.stops[3].source.data(), "s3");
  EXPECT_FALSE(in.stops_lost);
  m.take(in);
  ASSERT_EQ(in.stop_count, 2u);
  EXPECT_STREQ(in.stops[1].source.data(), "s5");
  m.take(in);
  EXPECT_EQ(in.stop_count, 0u);
  for (std::size_t i = 0; i <= InputMailbox::kStopCapacity; ++i) {
    m.put_stop(testing::stop_input("x", msg::STOP_CMD_STOP, msg::STOP_OPERATOR));
  }
  EXPECT_EQ(m.counters().overflow, 1u);
  m.take(in);
  EXPECT_TRUE(in.stops_lost);
  m.take(in);
  EXPECT_FALSE(in.stops_lost);
}

CoreInputs sample_inputs(int k) {
  CoreInputs in;
  in.t_ns = 1'700'000'000'000'000'000LL + k;
  in.wrench.present = true;
  in.wrench.rejected = k % 2 == 0;
  in.wrench.stamp_ns = in.t_ns - 3;
  in.wrench.frame = k % 3 == 0 ? kNoFrame : 4;
  in.wrench.force = {0.1 * k, -1.0 / 3.0, 1e-300};
  in.wrench.torque = {-0.0, 2.5, 7.0};
  in.wrench.fault = k % 5 == 0;
  in.wrench.status = 0x80000000u;
  in.joints = joints(0.123456789 * k, in.t_ns - 20'000'000);
  in.joints.drive_state.fill(msg::DRIVE_OPERATION_ENABLED);
  in.gains.fresh = true;
  in.gains.kd = {123.75, 123.75, 93.75, 500, 20, 20, 20};
  in.gains.kf.fill(0.99);
  in.legs.fresh = k % 4 == 0;
  in.legs.partner_position = {0.35, -0.02};
  in.legs.partner_velocity = {0.1, 0.0};
  in.legs.confidence = 0.8;
  in.stop_count = static_cast<std::size_t>(k % 5);
  for (std::size_t i = 0; i < in.stop_count; ++i) {
    in.stops[i] = testing::stop_input("operator", msg::STOP_CMD_RESET, msg::STOP_OPERATOR, "a reset with detail");
  }
  in.stops_lost = k % 7 == 0;
  return in;
}

bool same(const CoreInputs& a, const CoreInputs& b) {
  bool ok = a.t_ns == b.t_ns && a.wrench.present == b.wrench.present && a.wrench.rejected == b.wrench.rejected &&
            a.wrench.stamp_ns == b.wrench.stamp_ns && a.wrench.frame == b.wrench.frame &&
            std::memcmp(a.wrench.force.data(), b.wrench.force.data(), sizeof a.wrench.force) == 0 &&
            std::memcmp(a.wrench.torque.data(), b.wrench.torque.data(), sizeof a.wrench.torque) == 0 &&
            a.wrench.fault == b.wrench.fault && a.wrench.status == b.wrench.status &&
            a.joints.present == b.joints.present && a.joints.rejected == b.joints.rejected &&
            a.joints.stamp_ns == b.joints.stamp_ns && a.joints.position == b.joints.position &&
            a.joints.velocity == b.joints.velocity && a.joints.drive_state == b.joints.drive_state &&
            a.gains.fresh == b.gains.fresh && a.gains.kd == b.gains.kd && a.gains.kf == b.gains.kf &&
            a.legs.fresh == b.legs.fresh && a.legs.partner_position == b.legs.partner_position &&
            a.legs.partner_velocity == b.legs.partner_velocity && a.legs.confidence == b.legs.confidence &&
            a.stop_count == b.stop_count && a.stops_lost == b.stops_lost;
  for (std::size_t i = 0; ok && i < a.stop_count; ++i) {
    ok = std::strcmp(a.stops[i].source.data(), b.stops[i].source.data()) == 0 &&
         a.stops[i].command == b.stops[i].command && a.stops[i].reason == b.stops[i].reason &&
         std::strcmp(a.stops[i].detail.data(), b.stops[i].detail.data()) == 0;
  }
  return ok;
}

TEST(StepInputsMessage, CarriesAStepsInputsBothWaysBitForBitWithoutAllocating) {
  msg::AdmittanceStepInputs m;
  std::size_t allocs = 0;
  for (int k = 0; k < 40; ++k) {
    const CoreInputs in = sample_inputs(k);
    {
      dtr::testing::MallocCounter c;
      step_inputs_message(in, m);
      allocs += c.count();
    }
    EXPECT_EQ(validate_message(m), nullptr) << k;
    CoreInputs back;
    ASSERT_TRUE(core_inputs(m, back));
    EXPECT_TRUE(same(in, back)) << "step " << k;
  }
  EXPECT_EQ(allocs, 0u);
  m.stop_count(CoreInputs::kMaxStops + 1);
  CoreInputs untouched;
  EXPECT_FALSE(core_inputs(m, untouched));
}

}  // namespace
}  // namespace dtr::admittance

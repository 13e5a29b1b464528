// The echo peer of the DDS exchange test, a separate process:
//   dds_peer DOMAIN COUNT QOS_FILE
// Echoes every sample of every DTR type back on test/echo/<topic>; prints one line per
// type "TOPIC distinct=N bad=B" and exits 0 when every type reached COUNT distinct samples.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dds_exchange.hpp"
#include "dtr/common/lifecycle.hpp"

using namespace dtr;
using namespace dtr::testing;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: dds_peer DOMAIN COUNT QOS_FILE\n");
    return 2;
  }
  StopSignal::install();
  DdsOptions o;
  o.domain = std::atoi(argv[1]);
  o.qos_file = argv[3];
  o.name = "dds_peer";
  const auto count = static_cast<std::size_t>(std::atoi(argv[2]));
  try {
    Participant p(o);
    EchoChannel<msg::Wrench> wrench(p, topics::kWrench);
    EchoChannel<msg::JointState> joint_state(p, topics::kJointState);
    EchoChannel<msg::JointCommand> joint_command(p, topics::kJointCommand);
    EchoChannel<msg::LaserScan> scan(p, topics::kLaserScan);
    EchoChannel<msg::LegTracks> legs(p, topics::kLegTracks);
    EchoChannel<msg::CoupleState> couple(p, topics::kCoupleState);
    EchoChannel<msg::FigureEvent> figure(p, topics::kFigureEvent);
    EchoChannel<msg::AdmittanceGains> gains(p, topics::kGains);
    EchoChannel<msg::CoachFeedback> feedback(p, topics::kFeedback);
    EchoChannel<msg::StopRequest> stop(p, topics::kStop);
    EchoChannel<msg::Health> health(p, topics::kHealth);
    EchoChannel<msg::SimGroundTruth> truth(p, topics::kSimTruth);
    EchoChannel<msg::AdmittanceStepInputs> adm_inputs(p, topics::kAdmittanceInputs);
    EchoChannel<msg::CoachStepInput> coach_inputs(p, topics::kCoachInputs);
    auto done = [&] {
      return wrench.distinct.size() >= count && joint_state.distinct.size() >= count &&
             joint_command.distinct.size() >= count && scan.distinct.size() >= count &&
             legs.distinct.size() >= count && couple.distinct.size() >= count &&
             figure.distinct.size() >= count && gains.distinct.size() >= count &&
             feedback.distinct.size() >= count && stop.distinct.size() >= count &&
             health.distinct.size() >= count && truth.distinct.size() >= count &&
             adm_inputs.distinct.size() >= count && coach_inputs.distinct.size() >= count;
    };
    ReadLoop loop;
    loop.on_data(wrench.reader, [&] { wrench.pump(); });
    loop.on_data(joint_state.reader, [&] { joint_state.pump(); });
    loop.on_data(joint_command.reader, [&] { joint_command.pump(); });
    loop.on_data(scan.reader, [&] { scan.pump(); });
    loop.on_data(legs.reader, [&] { legs.pump(); });
    loop.on_data(couple.reader, [&] { couple.pump(); });
    loop.on_data(figure.reader, [&] { figure.pump(); });
    loop.on_data(gains.reader, [&] { gains.pump(); });
    loop.on_data(feedback.reader, [&] { feedback.pump(); });
    loop.on_data(stop.reader, [&] { stop.pump(); });
    loop.on_data(health.reader, [&] { health.pump(); });
    loop.on_data(truth.reader, [&] { truth.pump(); });
    loop.on_data(adm_inputs.reader, [&] { adm_inputs.pump(); });
    loop.on_data(coach_inputs.reader, [&] { coach_inputs.pump(); });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    loop.run(std::chrono::milliseconds(20), [&] {
      return !StopSignal::requested() && std::chrono::steady_clock::now() < deadline;
    }, [&] {
      if (done()) {
        // Keep echoing briefly so the publisher's last confirmation arrives.
        static auto linger = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
        if (std::chrono::steady_clock::now() > linger) loop.request_stop();
      }
    });
    bool ok = true;
    auto report = [&](const auto& c) {
      std::printf("%s distinct=%zu bad=%u\n", c.name.c_str(), c.distinct.size(), c.bad);
      ok = ok && c.distinct.size() >= count && c.bad == 0;
    };
    report(wrench); report(joint_state); report(joint_command); report(scan); report(legs);
    report(couple); report(figure); report(gains); report(feedback); report(stop);
    report(health);
    report(truth);
    report(adm_inputs);
    report(coach_inputs);
    std::fflush(stdout);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_peer: error: %s\n", e.what());
    return 1;
  }
}

// cdpr_robot_emulator: what the coordinator meets instead of the machine (docs/realtime.md). The plant of the
// scenario (drums, cables, platform, sensors) and one host-compiled winch controller per cable (the simulation's
// WinchNode, firmware/winch unchanged) on the bus, stepped at the control rate against CLOCK_MONOTONIC: no
// lockstep, no knowledge of the coordinator. The platform starts at rest at the scenario's first pose, as a
// robot parked there. Every winch state change is printed as it happens; the end (a signal, or --duration)
// prints the tick timing and each winch's final state.
//   cdpr_robot_emulator [--bus URI] [--scenario S] [--robot FILE] [--trajectory CSV] [--feedback F] [--duration S]
#include <signal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "protocol/frames.h"
#include "realtime/scenario_options.h"
#include "realtime/wall_clock.h"
#include "sim/loopback_guard.h"
#include "sim/plant.h"
#include "sim/random.h"
#include "sim/winch_node.h"

namespace {

using cdpr::realtime::MonotonicNs;

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

constexpr const char* kHelp = R"(usage: cdpr_robot_emulator [options]
The scenario's plant and its winch controllers on the bus, at the control rate against the wall clock.
)";

constexpr const char* kMoreHelp = R"(  --duration S           stop after S s (default: run until SIGINT or SIGTERM)
  --rt-priority N        SCHED_FIFO priority 1..99 where permitted (default 40)
  --truth-log FILE       the platform's true centre of mass every 10 ms: monotonic_ns,x_m,y_m,z_m (CLOCK_MONOTONIC,
                         to be joined with cdpr_coordinator --target-log: the tracking error a laser tracker sees)
A stall longer than kMaxCatchUpS (1 s) is not caught up: the schedule restarts from the wake-up.
)";

int Usage(const std::string& message) {
  std::fprintf(stderr, "cdpr_robot_emulator: %s\n(see cdpr_robot_emulator --help)\n", message.c_str());
  return 2;
}

// A tick started later than this after its due time makes the loop run the missed ticks back to back;
// beyond kMaxCatchUpS it starts afresh (a stall that long is reported, not replayed).
constexpr double kMaxCatchUpS = 1.0;

}  // namespace

int main(int argc, char** argv) {
  cdpr::realtime::ScenarioOptions options;
  double duration_s = 0;
  int priority = 40;
  std::string truth_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string error;
    if (a == "--help" || a == "-h") {
      std::printf("%s%s%s", kHelp, cdpr::realtime::kScenarioOptionsHelp, kMoreHelp);
      return 0;
    }
    const int taken = cdpr::realtime::TakeScenarioOption(argc, argv, &i, &options, &error);
    if (taken < 0) return Usage(error);
    if (taken > 0) continue;
    if (a == "--truth-log" && i + 1 < argc) {
      truth_path = argv[++i];
      continue;
    }
    if ((a == "--duration" || a == "--rt-priority") && i + 1 < argc) {
      char* end = nullptr;
      const std::string v = argv[++i];
      const double d = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != 0 || !std::isfinite(d)) return Usage(a + " '" + v + "': expected a number");
      if (a == "--duration") {
        if (!(d > 0) || d > 86400) return Usage("--duration '" + v + "': expected (0, 86400] s");
        duration_s = d;
      } else {
        if (d < 1 || d > 99 || d != std::floor(d)) return Usage("--rt-priority '" + v + "': expected 1..99");
        priority = static_cast<int>(d);
      }
      continue;
    }
    return Usage("unknown option or missing value: '" + a + "'");
  }

  cdpr::realtime::RunPlan plan;
  std::string error;
  if (!cdpr::realtime::MakeRunPlan(options, &plan, &error)) return Usage(error);
  if (const std::string refused = cdpr::sim::RefuseUdpOutsidePrivateNamespace(
          options.bus, "run it through scripts/realtime_demo.sh, which creates a private namespace");
      !refused.empty()) {
    return Usage(refused);
  }
  const cdpr::sim::Scenario& s = plan.scenario;
  const int m = plan.robot.cable_count;

  cdpr::sim::Plant plant;
  double lengths0[cdpr::sim::kMaxWinches];
  for (int i = 0; i < m; ++i) lengths0[i] = plan.plan0.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  const cdpr::sim::PlantConfig plant_config =
      cdpr::sim::PlantConfigOf(s, plan.robot, plan.plant_robot, plan.motion.masses.At(0) + plan.unplanned_mass_kg);
  if (!plant.Init(plant_config, plan.plan0.pose, lengths0, &error)) return Usage(error);

  std::array<std::unique_ptr<cdpr::sim::WinchNode>, cdpr::sim::kMaxWinches> winches;
  for (int i = 0; i < m; ++i) {
    cdpr::winch::WinchConfig config;
    if (!plan.WinchConfigOf(i, plant.length_at_zero_m(i), &config, &error)) return Usage(error);
    winches[static_cast<std::size_t>(i)] = std::make_unique<cdpr::sim::WinchNode>();
    if (!winches[static_cast<std::size_t>(i)]->Open(options.bus, config, cdpr::sim::BusFaultSpec{},
                                                    cdpr::sim::StreamSeed(s.seed, static_cast<std::uint64_t>(i) + 1, 3),
                                                    &error)) {
      return Usage("--bus " + options.bus + ": " + error);
    }
  }
  std::FILE* truth = nullptr;
  if (!truth_path.empty()) {
    truth = std::fopen(truth_path.c_str(), "w");
    if (truth == nullptr) return Usage("--truth-log: cannot write '" + truth_path + "'");
    std::fprintf(truth, "monotonic_ns,x_m,y_m,z_m\n");
  }
  struct sigaction action {};
  action.sa_handler = OnSignal;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  for (const std::string& note : cdpr::realtime::EnterRealtime(priority)) {
    std::printf("emulator: %s\n", note.c_str());
  }
  if (!cdpr::realtime::SetTimeScale(options.time_scale)) return Usage("--time-scale: expected 1..100");
  if (options.time_scale != 1.0) std::printf("emulator: time scale %g\n", options.time_scale);

  const std::int64_t dt_ns = static_cast<std::int64_t>(std::llround(1e9 / s.control_rate_hz));
  const double dt_s = static_cast<double>(dt_ns) * 1e-9;
  const std::int64_t max_catch_up_ticks = static_cast<std::int64_t>(kMaxCatchUpS / dt_s);
  std::array<cdpr::sim::WinchIo, cdpr::sim::kMaxWinches> io{};
  std::array<cdpr::sim::WinchReport, cdpr::sim::kMaxWinches> reports{};
  std::array<int, cdpr::sim::kMaxWinches> last_state{};
  last_state.fill(-1);
  std::uint64_t late_ticks = 0, restarts = 0;
  std::int64_t worst_late_ns = 0;
  std::printf("emulator: %d winches on %s, control %.0f Hz, platform at rest at the scenario's start pose\n", m,
              options.bus.c_str(), s.control_rate_hz);
  std::fflush(stdout);
  std::int64_t anchor_ns = MonotonicNs();
  std::int64_t k = 0, anchor_k = 0;
  int rc = 0;
  while (!g_stop) {
    const std::int64_t t_ns = k * dt_ns;  // the robot's time: the plant's and the winches' clocks
    if (duration_s > 0 && static_cast<double>(t_ns) * 1e-9 >= duration_s) break;
    const std::int64_t due_ns = anchor_ns + (k - anchor_k) * dt_ns;
    std::int64_t now_ns = MonotonicNs();
    if (now_ns < due_ns) {
      cdpr::realtime::SleepUntilNs(due_ns);
      now_ns = MonotonicNs();
    }
    const std::int64_t late_ns = now_ns - due_ns;
    if (late_ns > dt_ns) {
      ++late_ticks;
      worst_late_ns = std::max(worst_late_ns, late_ns);
      if (late_ns / dt_ns > max_catch_up_ticks) {
        anchor_ns = now_ns;
        anchor_k = k;
        ++restarts;
      }
    }
    plant.Sense(t_ns, io.data());
    for (int i = 0; i < m; ++i) {
      const std::size_t n = static_cast<std::size_t>(i);
      winches[n]->StepNow(io[n].in, &io[n].out, &reports[n]);
      if (reports[n].state != last_state[n]) {
        std::printf("emulator: t %.3f s monotonic_ns %lld winch %d: %s (%s)\n", static_cast<double>(t_ns) * 1e-9,
                    static_cast<long long>(now_ns), i + 1,
                    cdpr::protocol::Name(static_cast<cdpr::protocol::WinchState>(reports[n].state)),
                    cdpr::protocol::Name(static_cast<cdpr::protocol::FaultCode>(reports[n].fault)));
        std::fflush(stdout);
        last_state[n] = reports[n].state;
      }
    }
    if (truth != nullptr && k % 10 == 0) {
      const cdpr::robot::Vector3 c = plant.center_of_mass_m();
      std::fprintf(truth, "%lld,%.6f,%.6f,%.6f\n", static_cast<long long>(now_ns), c.x(), c.y(), c.z());
    }
    if (!plant.Step(dt_s, io.data(), &error)) {
      std::printf("emulator: the plant stopped: %s\n", error.c_str());
      rc = 1;
      break;
    }
    ++k;
  }
  const cdpr::robot::Vector3 com = plant.center_of_mass_m();
  std::printf(
      "emulator: ran %.3f s, %lld ticks; ticks started over one period late: %llu (worst %.3f ms), "
      "schedule restarted after a stall: %llu\n",
      static_cast<double>(k * dt_ns) * 1e-9, static_cast<long long>(k), static_cast<unsigned long long>(late_ticks),
      static_cast<double>(worst_late_ns) * 1e-6, static_cast<unsigned long long>(restarts));
  std::printf("emulator: platform centre of mass at %.4f %.4f %.4f m\n", com.x(), com.y(), com.z());
  for (int i = 0; i < m; ++i) {
    const cdpr::sim::WinchReport& r = reports[static_cast<std::size_t>(i)];
    std::printf("emulator: final winch %d: %s (%s)\n", i + 1,
                cdpr::protocol::Name(static_cast<cdpr::protocol::WinchState>(r.state)),
                cdpr::protocol::Name(static_cast<cdpr::protocol::FaultCode>(r.fault)));
  }
  return rc;
}

// cdpr_sim: the whole 8-winch CoGiRo robot in lockstep simulation (docs/simulation.md).
//   cdpr_sim [--scenario NAME|FILE] [--model massless|elastic|1|2|3] [--feedback planned|measured|blend]
//            [--bus URI] [--processes|--in-process] [--rate HZ]
//            [--control-rate HZ] [--platform quasi-static|dynamic] [--plant-cables quasi-static|lumped]
//            [--platform-damping linear|air] [--seed N] [--out DIR] [--can-log FILE] [--json]
//            [--realtime] [--quiet] [--max-duration S] [--no-stiffness-calibration] [fault options, see --help]
// Exit: 0 completed without faults, 1 faults (summary says which), 2 bad arguments, a refused trajectory or a
// run that failed (nothing ran, or it could not go on), 3 completed without faults but degraded (the EA0
// calibration was refused and the run went on with the configured EA0; the summary's "calibration: REFUSED").
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include "hal/host/bus.h"
#include "pil/image_pool.h"
#include "sim/loopback_guard.h"
#include "sim/plant.h"
#include "sim/scenario.h"
#include "sim/simulation.h"

namespace {

using cdpr::sim::Scenario;

constexpr const char* kHelp = R"(usage: cdpr_sim [options]
  --scenario NAME|FILE   cogiro-trajectory (default), cogiro-table1, cogiro-payload-sweep, camera-robot,
                         camera-robot-dynamic, cogiro-orientation, the feedback comparison's feedback-main,
                         feedback-payload-450|550, feedback-ea0-minus-10|plus-10 (scripts/feedback_compare.sh),
                         cogiro-self-calibration and cogiro-tolerance-calibration (docs/calibration.md), or a
                         JSON file (waypoints, or trajectory_csv: your own poses)
  --model M              massless | elastic | 1 | 2 | 3 (default: the scenario's, 3)
  --feedback F           planned | measured | blend (default: the scenario's, measured)
)";
// The --bus lines come from the bus scheme table (hal/host/bus.h), then the rest.
constexpr const char* kHelpAfterBus =
    R"(  --processes            each winch its own process (default on buses that are not process-local)
  --in-process           the winch controllers in this process (default for inproc:)
  --rate HZ              setpoint/feedback exchange rate (default 250, the protocol's 4 ms cycle)
  --control-rate HZ      winch control rate (default 1000)
  --platform P           dynamic (default: the scenario's, dynamic) | quasi-static
  --plant-cables C       quasi-static (default: the scenario's) | lumped: the dynamic platform on lumped-mass
                         cables that move (docs/cable_dynamics.md "the plant on lumped cables")
  --platform-damping D   linear (the invented 2000 N s/m drag; default on quasi-static cables) | air (air drag
                         from the robot file's "damping"; default on lumped cables)
  --seed N               sensor noise and fault-injection seed, 0..2^64-1 (default 1)
  --tolerance-sample N   the plant is sample N (0..2^64-1) of the robot's tolerance envelope: each cable's
                         EA0, the carried mass, each sensor's errors, a winch restart, a failing gauge
                         (docs/robustness.md); the coordinator and the winches keep the nominal values
  --model-robot FILE     the robot file the coordinator and the winches use (say a self-calibration's
                         calibrated_robot.json: exit points, each cable's EA0, each drum's encoder zero); the
                         plant stays the scenario's robot and its truth
  --tolerances FILE      the envelope to draw from (default: the scenario's "tolerances", else
                         <robot>_tolerances.json beside the robot file)
  --max-duration S       refuse a run longer than S s of simulated time (default: the scenario's
                         max_duration_s, 600), checked before anything runs
  --no-stiffness-calibration  drop the scenario's stiffness_calibration (which planned feedback refuses)
  --out DIR              output folder (default out/sim/<scenario>)
  --can-log FILE         every frame on the bus, in candump -l format (simulated time, interface can0)
  --json                 print the summary as JSON
  --realtime             pace the run to the wall clock
  --winch-image PATH     the winches as this cross-compiled image (winch_pil_image.elf), one QEMU each
                         (docs/image_in_the_loop.md); --qemu PATH the qemu-system-arm to use
  --quiet                no progress line
faults (times in s of simulated time before the run's end, nodes 1..the robot's cable count):
  --loss PCT             random frame loss on every sender
  --burst T:LEN          every frame lost from T for LEN s
  --delay MS --jitter MS every frame delayed, plus uniform jitter
  --duplicate PCT        frames sent twice
  --fault-node N         apply the bus faults above to winch N's frames only
  --kill-winch N@T[:R]   winch N's process killed at T (restarted R s later)
  --bus-off N@T:D        winch N's CAN controller bus off at T for D s (then back; the coordinator restarts)
  --stop-coordinator T   the coordinator goes silent at T
  --sensor-stuck N:tension|slope@T, --sensor-nan N:tension|slope@T, --sensor-noisy N:tension|slope@T:SIGMA,
  --sensor-fault N:tension|slope@T (the sensor reports a fault),
  --sensor-drift N:tension|slope@T:RATE (an offset growing by RATE per second, N/s or rad/s, from T)
  --slack N@T            cable N slips 0.3 m on its drum from T (slack cable)
  --overload KG@T        KG more hang on the platform from T (over-tension)
  --link-fault K:N@T     with --winch-image: winch N's link tick at T broken (K: checksum, length, sequence,
                         silent = the tick not sent)
exit codes: 0 trajectory completed without faults; 1 faults (the summary says which); 2 bad arguments, a
  trajectory refused before the run (outside the frame, too fast for the winches, infeasible) or a run that
  could not go on; 3 completed without faults but degraded: the EA0 calibration was refused and the run went
  on with the configured EA0 (the summary's line "calibration: REFUSED", JSON "failures")
)";

// A finite decimal number: strtod also takes hexadecimal ("0x1p3"), "inf" and "nan", none of which a user
// means as a time or a rate.
bool ParseDouble(const std::string& s, double* out) {
  if (s.find_first_of("xX") != std::string::npos) return false;
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == 0 && std::isfinite(*out);
}

// A time in s of simulated time: >= 0 and below 1e6 s (max_duration_s is at most a day), so that it fits in
// the nanoseconds of the fault plan; whether it falls inside the run is checked once the run's duration is
// known (CheckFaultTimes).
bool ParseTime(const std::string& s, double* out) { return ParseDouble(s, out) && *out >= 0 && *out < 1e6; }

// A whole number 0..2^64-1 in decimal: strtoull alone wraps "-1" round and saturates on overflow.
bool ParseSeed(const std::string& s, std::uint64_t* out) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno == ERANGE || *end != 0) return false;
  *out = static_cast<std::uint64_t>(v);
  return true;
}

bool ParseInt(const char* s, int* out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != 0 || v < INT_MIN || v > INT_MAX) return false;
  *out = static_cast<int>(v);
  return true;
}

std::int64_t Ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// "N@T" or "N:channel@T[:X]"
bool ParseNodeAt(const std::string& v, int* node, std::string* channel, double* t, double* extra) {
  const std::size_t at = v.find('@');
  if (at == std::string::npos) return false;
  std::string head = v.substr(0, at), tail = v.substr(at + 1);
  const std::size_t colon = head.find(':');
  if (colon != std::string::npos) {
    if (channel == nullptr) return false;
    *channel = head.substr(colon + 1);
    head.resize(colon);
  }
  const std::size_t c2 = tail.find(':');
  if (c2 != std::string::npos) {
    if (extra == nullptr || !ParseDouble(tail.substr(c2 + 1), extra)) return false;
    tail.resize(c2);
  }
  double n;
  if (!ParseDouble(head, &n) || n < 1 || n > cdpr::sim::kMaxWinches || n != std::floor(n)) return false;
  *node = static_cast<int>(n);
  return ParseTime(tail, t);
}

int Usage(const std::string& message) {
  std::fprintf(stderr, "cdpr_sim: %s\n(see cdpr_sim --help)\n", message.c_str());
  return 2;
}

// Usage() where the result is a bool.
bool Refuse(const std::string& message) {
  Usage(message);
  return false;
}

// A fault-injection option `a` with its value `v`, into `faults`: 0 taken, 2 a bad value (usage printed), -1
// not a fault option.
int ParseFaultOption(const std::string& a, const std::string& v, cdpr::sim::FaultPlan& faults) {
  double d = 0, t = 0, x = 0;
  int node = 0;
  std::string channel;
  if (a == "--loss" || a == "--duplicate") {
    if (!ParseDouble(v, &d) || d < 0 || d > 100) return Usage(a + " '" + v + "': expected a percentage 0..100");
    (a == "--loss" ? faults.bus.loss_probability : faults.bus.duplicate_probability) = d / 100.0;
  } else if (a == "--burst") {
    const std::size_t c = v.find(':');
    if (c == std::string::npos || !ParseTime(v.substr(0, c), &t) || !ParseTime(v.substr(c + 1), &x) || x <= 0) {
      return Usage("--burst '" + v + "': expected T:LENGTH in s");
    }
    faults.bus.burst_from_ns = Ns(t);
    faults.bus.burst_length_ns = Ns(x);
  } else if (a == "--delay" || a == "--jitter") {
    if (!ParseDouble(v, &d) || d < 0 || d > 1000) return Usage(a + " '" + v + "': expected 0..1000 ms");
    (a == "--delay" ? faults.bus.delay_ns : faults.bus.jitter_ns) = Ns(d * 1e-3);
  } else if (a == "--fault-node") {
    if (!ParseDouble(v, &d) || d < 1 || d > cdpr::sim::kMaxWinches) {
      return Usage("--fault-node '" + v + "': expected 1.." + std::to_string(cdpr::sim::kMaxWinches));
    }
    faults.bus_node = static_cast<int>(d);
  } else if (a == "--kill-winch") {
    x = -1;
    if (!ParseNodeAt(v, &node, nullptr, &t, &x)) return Usage("--kill-winch '" + v + "': expected N@T or N@T:R");
    faults.kill_node = node;
    faults.kill_at_ns = Ns(t);
    faults.restart_after_ns = x >= 0 ? Ns(x) : -1;
  } else if (a == "--bus-off") {
    if (!ParseNodeAt(v, &node, nullptr, &t, &x) || !(x > 0))
      return Usage("--bus-off '" + v + "': expected N@T:D, D > 0 s");
    faults.bus_off_node = node;
    faults.bus_off_at_ns = Ns(t);
    faults.bus_off_length_ns = Ns(x);
  } else if (a == "--stop-coordinator") {
    if (!ParseTime(v, &t)) return Usage("--stop-coordinator '" + v + "': expected a time in s");
    faults.coordinator_stop_ns = Ns(t);
  } else if (a == "--sensor-stuck" || a == "--sensor-nan" || a == "--sensor-noisy" || a == "--sensor-fault" ||
             a == "--sensor-drift") {
    x = NAN;
    if (!ParseNodeAt(v, &node, &channel, &t, &x) || (channel != "tension" && channel != "slope") ||
        (a == "--sensor-noisy" && !(x > 0)) || (a == "--sensor-drift" && !(std::isfinite(x) && x != 0)) ||
        (a != "--sensor-noisy" && a != "--sensor-drift" && !std::isnan(x))) {
      return Usage(a + " '" + v + "': expected N:tension|slope@T" +
                   (a == "--sensor-noisy"   ? ":SIGMA (> 0)"
                    : a == "--sensor-drift" ? ":RATE (per second, N or rad, not 0)"
                                            : ""));
    }
    cdpr::sim::SensorFault f;
    f.node = node;
    f.channel =
        channel == "tension" ? cdpr::sim::SensorFault::Channel::kTension : cdpr::sim::SensorFault::Channel::kSlope;
    f.failure.from_ns = Ns(t);
    f.failure.kind = a == "--sensor-stuck"   ? cdpr::sim::SensorFailure::kStuck
                     : a == "--sensor-nan"   ? cdpr::sim::SensorFailure::kNotANumber
                     : a == "--sensor-noisy" ? cdpr::sim::SensorFailure::kNoisy
                     : a == "--sensor-drift" ? cdpr::sim::SensorFailure::kDrifting
                                             : cdpr::sim::SensorFailure::kReportsFault;
    if (a == "--sensor-noisy") f.failure.noisy_stddev = x;
    if (a == "--sensor-drift") f.failure.drift_per_s = x;
    faults.sensors.push_back(f);
  } else if (a == "--slack") {
    if (!ParseNodeAt(v, &node, nullptr, &t, nullptr)) return Usage("--slack '" + v + "': expected N@T");
    faults.slack_node = node;
    faults.slack_at_ns = Ns(t);
  } else if (a == "--overload") {
    const std::size_t at = v.find('@');
    if (at == std::string::npos || !ParseDouble(v.substr(0, at), &x) || !ParseTime(v.substr(at + 1), &t) || x <= 0) {
      return Usage("--overload '" + v + "': expected KG@T");
    }
    faults.overload_kg = x;
    faults.overload_at_ns = Ns(t);
  } else {
    return -1;
  }
  return 0;
}

struct CommandLine {
  std::string scenario_name = "cogiro-trajectory", model, feedback, bus = "inproc:sim", out, platform, can_log;
  int processes = -1;
  bool json = false, realtime = false, quiet = false, no_calibration = false, has_seed = false;
  double rate = 0, control_rate = 0, max_duration = 0;
  std::uint64_t seed = 0;
  std::string tolerances, plant_cables, platform_damping, model_robot;
  std::optional<std::uint64_t> tolerance_seed;
  cdpr::sim::FaultPlan faults;
  cdpr::pil::ImagePoolOptions image_pool;
};

// -1: run with `c`; otherwise the exit code (help printed: 0; a bad argument: 2, usage printed).
int ParseCommandLine(int argc, char** argv, CommandLine* c) {
  std::string &scenario_name = c->scenario_name, &model = c->model, &feedback = c->feedback, &bus = c->bus,
              &out = c->out, &platform = c->platform, &can_log = c->can_log;
  int& processes = c->processes;
  bool &json = c->json, &realtime = c->realtime, &quiet = c->quiet;
  double &rate = c->rate, &control_rate = c->control_rate;
  cdpr::sim::FaultPlan& faults = c->faults;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* v) {
      if (i + 1 >= argc) return false;
      *v = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      std::fputs("  --bus URI              the bus (default inproc:sim), one of:\n", stdout);
      std::fputs(cdpr::hal::host::BusSchemeHelp("                         ").c_str(), stdout);
      std::fputs(kHelpAfterBus, stdout);
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--realtime") {
      realtime = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--processes") {
      processes = 1;
    } else if (a == "--in-process") {
      processes = 0;
    } else if (a == "--no-stiffness-calibration") {
      c->no_calibration = true;
    } else if (!value(&v)) {
      return Usage("unknown option or missing value: '" + a + "'");
    } else if (a == "--scenario") {
      scenario_name = v;
    } else if (a == "--model") {
      model = v;
    } else if (a == "--feedback") {
      feedback = v;
    } else if (a == "--bus") {
      bus = v;
    } else if (a == "--out") {
      out = v;
    } else if (a == "--can-log") {
      can_log = v;
    } else if (a == "--platform") {
      platform = v;
    } else if (a == "--plant-cables") {
      c->plant_cables = v;
    } else if (a == "--platform-damping") {
      c->platform_damping = v;
    } else if (a == "--winch-image") {
      c->image_pool.qemu.image = v;
    } else if (a == "--qemu") {
      c->image_pool.qemu.qemu = v;
    } else if (a == "--link-fault") {
      std::string error;
      if (!cdpr::pil::ParseLinkFault(v, &c->image_pool.fault, &error)) return Usage(error);
    } else if (a == "--rate") {
      if (!ParseDouble(v, &rate) || rate <= 0 || rate > 1000) return Usage("--rate '" + v + "': expected 1..1000 Hz");
    } else if (a == "--control-rate") {
      if (!ParseDouble(v, &control_rate) || control_rate < 100 || control_rate > 10000) {
        return Usage("--control-rate '" + v + "': expected 100..10000 Hz");
      }
    } else if (a == "--seed") {
      if (!ParseSeed(v, &c->seed)) return Usage("--seed '" + v + "': expected a whole number 0..18446744073709551615");
      c->has_seed = true;
    } else if (a == "--tolerance-sample") {
      std::uint64_t t = 0;
      if (!ParseSeed(v, &t)) {
        return Usage("--tolerance-sample '" + v + "': expected a whole number 0..18446744073709551615");
      }
      c->tolerance_seed = t;
    } else if (a == "--tolerances") {
      c->tolerances = v;
    } else if (a == "--model-robot") {
      c->model_robot = v;
    } else if (a == "--max-duration") {
      if (!ParseDouble(v, &c->max_duration) || !(c->max_duration > 0) || c->max_duration > 86400) {
        return Usage("--max-duration '" + v + "': expected a simulated time in (0, 86400] s");
      }
    } else if (const int r = ParseFaultOption(a, v, faults); r >= 0) {
      if (r != 0) return r;
    } else {
      return Usage("unknown option '" + a + "'");
    }
  }
  return -1;
}

// The scenario named on the command line with the command line's overrides. false after printing why not.
bool ScenarioOf(const CommandLine& c, Scenario* out) {
  Scenario& scenario = *out;
  const std::string &scenario_name = c.scenario_name, &model = c.model, &feedback = c.feedback, &platform = c.platform;
  std::string error;
  std::string path = cdpr::sim::BuiltInScenarioPath(scenario_name);
  if (path.empty()) path = scenario_name;
  if (!cdpr::sim::LoadScenario(path, &scenario, &error)) {
    return Refuse("--scenario '" + scenario_name + "': not a built-in scenario, and as a file: " + error);
  }
  if (!model.empty() && !cdpr::coordinator::ParseLengthModel(model, &scenario.model)) {
    return Refuse("--model '" + model + "': expected massless, elastic, 1, 2 or 3");
  }
  if (!feedback.empty()) {
    if (feedback == "planned") scenario.feedback = cdpr::winch::FeedbackUse::kPlannedTension;
    else if (feedback == "measured") scenario.feedback = cdpr::winch::FeedbackUse::kMeasuredTension;
    else if (feedback == "blend") scenario.feedback = cdpr::winch::FeedbackUse::kBlend;
    else return Refuse("--feedback '" + feedback + "': expected planned, measured or blend");
  }
  if (!platform.empty()) {
    if (platform == "quasi-static") scenario.platform = cdpr::sim::PlatformModel::kQuasiStatic;
    else if (platform == "dynamic") scenario.platform = cdpr::sim::PlatformModel::kDynamic;
    else return Refuse("--platform '" + platform + "': expected quasi-static or dynamic");
  }
  if (!c.plant_cables.empty() && !cdpr::sim::ParsePlantCables(c.plant_cables, &scenario.plant_cables)) {
    return Refuse("--plant-cables '" + c.plant_cables + "': expected quasi-static or lumped");
  }
  if (!c.platform_damping.empty()) {
    cdpr::sim::PlatformDamping d{};
    if (!cdpr::sim::ParsePlatformDamping(c.platform_damping, &d)) {
      return Refuse("--platform-damping '" + c.platform_damping + "': expected linear or air");
    }
    scenario.platform_damping = d;
  }
  if (std::string bad = cdpr::sim::PlantCablesRefusal(scenario); !bad.empty()) return Refuse(bad);
  if (c.rate > 0) scenario.exchange_rate_hz = c.rate;
  if (c.control_rate > 0) scenario.control_rate_hz = c.control_rate;
  if (c.has_seed) scenario.seed = c.seed;
  if (!c.tolerances.empty()) scenario.tolerances_file = c.tolerances;
  if (!c.model_robot.empty()) scenario.model_robot_file = c.model_robot;
  if (c.tolerance_seed) scenario.tolerance_seed = c.tolerance_seed;
  if (c.max_duration > 0) scenario.max_duration_s = c.max_duration;
  if (c.no_calibration) scenario.stiffness_calibration.duration_s = 0;
  if (const std::string bad = cdpr::sim::CalibrationRefusal(scenario); !bad.empty()) {
    return Refuse("--feedback planned with --scenario '" + scenario_name + "': " + bad +
                  " (--no-stiffness-calibration runs it uncalibrated)");
  }
  scenario.faults = c.faults;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::strcmp(argv[1], "--winch-process") == 0) {
    int fd = 0, board_fd = 0, slot = 0;
    if (!ParseInt(argv[2], &fd) || !ParseInt(argv[3], &board_fd) || !ParseInt(argv[4], &slot)) {
      std::fprintf(stderr, "cdpr_sim --winch-process: '%s %s %s' are not three integers (fd, board fd, slot)\n",
                   argv[2], argv[3], argv[4]);
      return 2;
    }
    return cdpr::sim::RunWinchProcess(fd, board_fd, slot);
  }
  CommandLine c;
  if (const int rc = ParseCommandLine(argc, argv, &c); rc >= 0) return rc;
  Scenario scenario;
  if (!ScenarioOf(c, &scenario)) return 2;
  const std::string &bus = c.bus, &can_log = c.can_log;
  const bool json = c.json;

  cdpr::sim::RunOptions options;
  options.bus_uri = bus;
  const cdpr::hal::host::BusScheme* scheme = cdpr::hal::host::FindBusScheme(bus);
  options.winch_processes = c.processes >= 0 ? c.processes == 1 : scheme == nullptr || !scheme->process_local;
  options.realtime = c.realtime;
  options.progress = !c.quiet && !json;
  options.out_dir = c.out.empty() ? "out/sim/" + scenario.name : c.out;
  options.can_log_path = can_log;
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return Usage("cannot find this executable for the winch processes");
  exe[n] = 0;
  options.winch_executable = exe;
  if (!c.image_pool.qemu.image.empty()) {
    std::string error;
    if (!cdpr::pil::CheckArmImage(c.image_pool.qemu.image, &error)) return Usage("--winch-image: " + error);
    options.make_winch_pool = [image_pool = c.image_pool] { return cdpr::pil::MakeImagePool(image_pool); };
  } else if (c.image_pool.fault.kind != cdpr::pil::LinkFault::Kind::kNone) {
    return Usage("--link-fault needs --winch-image");
  }
  if (const std::string refused = cdpr::sim::RefuseUdpOutsidePrivateNamespace(
          bus, "run it through scripts/run_simulation.sh, which creates a private namespace");
      !refused.empty()) {
    return Usage(refused);
  }

  cdpr::sim::Summary summary;
  const int rc = cdpr::sim::RunSimulation(scenario, options, &summary);
  if (rc == 2 && summary.simulated_s == 0 && !json) {  // nothing ran: the reason alone
    std::fprintf(stderr, "cdpr_sim: %s\n", summary.error.c_str());
    return rc;
  }
  std::fputs((json ? cdpr::sim::SummaryJson(summary) + "\n" : cdpr::sim::SummaryText(summary)).c_str(), stdout);
  if (!json && summary.simulated_s > 0) std::printf("log: %s/log.csv\n", options.out_dir.c_str());
  if (!json && !can_log.empty()) {
    std::printf("CAN log: %s (%llu frames, candump format)\n", can_log.c_str(),
                static_cast<unsigned long long>(summary.can_log_frames));
  }
  return rc;
}

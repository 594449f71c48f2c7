// cdpr_coordinator: the coordinator as a real-time program on a Linux PC (docs/realtime.md). The same
// CoordinatorNode and SetpointStream as the lockstep simulation, driven by CLOCK_MONOTONIC: the protocol's
// exchange on absolute sleeps, SCHED_FIFO and mlockall where permitted, the bus read without ever waiting for a
// frame. Before motion: every winch present and its parameters read back against the robot file
// (realtime/preflight.h). SIGINT, SIGTERM or a typed `stop` brings every winch to hold and waits for each to
// confirm. Writes cdpr_sim's CSV log and summary (the platform estimated from the fed-back lengths,
// realtime/platform_estimate.h), plus the exchange timing.
//   cdpr_coordinator [--bus URI] [--scenario S] [--robot FILE] [--trajectory CSV] [--feedback F] [--out DIR]
// Exit: 0 completed without faults; 1 faults, or stopped before the end (the summary says which); 2 bad
// arguments, a refused trajectory or bus, a winch missing or a parameter mismatch before motion.
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "coordinator/coordinator_node.h"
#include "hal/host/bus.h"
#include "protocol/frames.h"
#include "realtime/bus_watch.h"
#include "realtime/exchange_timing.h"
#include "realtime/platform_estimate.h"
#include "realtime/preflight.h"
#include "realtime/scenario_options.h"
#include "realtime/wall_clock.h"
#include "sim/csv_log.h"
#include "sim/loopback_guard.h"
#include "sim/run_setup.h"
#include "sim/simulation.h"
#include "sim/tolerance_envelope.h"

namespace {

using cdpr::coordinator::CoordinatorPhase;
using cdpr::realtime::MonotonicNs;

volatile sig_atomic_t g_signal = 0;
void OnSignal(int signal) { g_signal = signal; }

constexpr const char* kHelp = R"(usage: cdpr_coordinator [options]
The coordinator on a real bus against the wall clock: checks every winch and its parameters, runs the
trajectory, stops on SIGINT, SIGTERM or a typed 'stop'.
)";

constexpr const char* kMoreHelp =
    R"(  --out DIR              log.csv and summary.txt there (default out/realtime/<scenario>)
  --json                 print the summary as JSON
  --target-log FILE      the target centre of mass at every exchange while the trajectory runs:
                         monotonic_ns,x_m,y_m,z_m (joined with cdpr_robot_emulator --truth-log)
  --estimate-log FILE    the coordinator's estimate of the centre of mass at each logged exchange while the
                         trajectory runs, at the instant its lengths were sampled (the Sync they answer), and
                         the static equilibrium of the same lengths beside it:
                         monotonic_ns,x_m,y_m,z_m,static_x_m,static_y_m,static_z_m
  --rt-priority N        SCHED_FIFO priority 1..99 where permitted (default 50)
  --feedback-timeout S   a winch whose feedback is missing this long stops the run (default 0.03, the
                         protocol's 7.5 exchanges; a machine whose scheduler stalls longer needs more)
  --quiet                no progress line
exit codes: 0 completed without faults; 1 faults, or stopped before the end (the summary says which);
  2 bad arguments, a refused trajectory or bus, a winch missing or a parameter mismatch before motion;
  3 completed without faults but degraded: a gauge the coordinator named fell back to planned tension
)";

int Usage(const std::string& message) {
  std::fprintf(stderr, "cdpr_coordinator: %s\n(see cdpr_coordinator --help)\n", message.c_str());
  return 2;
}

// After the trajectory ends, a fault or a stop: how long the winches have to confirm their hold.
constexpr std::int64_t kConfirmTimeoutNs = 1'000'000'000;
// The trajectory's end plus this is the run's limit (as cdpr_sim's).
constexpr double kRunLimitAfterTrajectoryS = 10.0;

// A line typed on stdin: true when it is `stop` (stdin is read without waiting; closed stdin is ignored).
class StopReader {
 public:
  bool StopTyped() {
    if (closed_) return false;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    while (::poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP)) != 0) {
      char c = 0;
      const ssize_t n = ::read(STDIN_FILENO, &c, 1);
      if (n <= 0) {
        closed_ = true;
        return false;
      }
      if (c != '\n') {
        line_ += c;
        continue;
      }
      const bool stop = line_ == "stop";
      line_.clear();
      if (stop) return true;
    }
    return false;
  }

 private:
  std::string line_;
  bool closed_ = false;
};

struct Options {
  cdpr::realtime::ScenarioOptions scenario;
  std::string out, target_log, estimate_log;
  bool json = false, quiet = false;
  int priority = 50;
  double feedback_timeout_s = 0;  // 0: CoordinatorConfig's
};

// -1: run; else the exit code.
int ParseCommandLine(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    std::string error;
    if (a == "--help" || a == "-h") {
      std::printf("%s%s%s", kHelp, cdpr::realtime::kScenarioOptionsHelp, kMoreHelp);
      return 0;
    }
    const int taken = cdpr::realtime::TakeScenarioOption(argc, argv, &i, &o->scenario, &error);
    if (taken < 0) return Usage(error);
    if (taken > 0) continue;
    if (a == "--json") {
      o->json = true;
    } else if (a == "--quiet") {
      o->quiet = true;
    } else if (a == "--target-log" && i + 1 < argc) {
      o->target_log = argv[++i];
    } else if (a == "--estimate-log" && i + 1 < argc) {
      o->estimate_log = argv[++i];
    } else if (a == "--out" && i + 1 < argc) {
      o->out = argv[++i];
    } else if (a == "--feedback-timeout" && i + 1 < argc) {
      const std::string v = argv[++i];
      char* end = nullptr;
      o->feedback_timeout_s = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != 0 || !(o->feedback_timeout_s >= 0.008) || o->feedback_timeout_s > 10) {
        return Usage("--feedback-timeout '" + v + "': expected 0.008..10 s (at least two exchanges)");
      }
    } else if (a == "--rt-priority" && i + 1 < argc) {
      const std::string v = argv[++i];
      char* end = nullptr;
      const long p = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != 0 || p < 1 || p > 99) return Usage("--rt-priority '" + v + "': expected 1..99");
      o->priority = static_cast<int>(p);
    } else {
      return Usage("unknown option or missing value: '" + a + "'");
    }
  }
  return -1;
}

// A wake-up this many periods after the previous one is a stall of this program (the scheduler, the machine):
// the winches went without setpoints meanwhile and need a while to catch up (their speed and acceleration
// limits), kAfterStallNs measured (docs/realtime.md).
constexpr std::int64_t kStallPeriods = 2;
constexpr std::int64_t kAfterStallNs = 1'000'000'000;

// The tracking error away from stalls: what the pair does when it keeps time.
struct InTimeTracking {
  double max_mm = 0, sq_sum = 0;
  std::int64_t count = 0, excluded = 0;
  int stalls = 0;
  double rms_mm() const { return count > 0 ? std::sqrt(sq_sum / static_cast<double>(count)) : 0; }
};

// The run's figures the coordinator measures itself, into cdpr_sim's Summary.
class RunRecord {
 public:
  RunRecord(cdpr::sim::Summary* s, int cables) : s_(*s), cables_(cables) {
    s_.cable_count = cables;
    s_.tension_min_n.assign(static_cast<std::size_t>(cables), 1e300);
    s_.tension_max_n.assign(static_cast<std::size_t>(cables), -1e300);
  }
  void Running(double error_m, const cdpr::coordinator::CoordinatorNode& node, bool after_stall) {
    if (after_stall) {
      ++in_time_.excluded;
    } else {
      in_time_.max_mm = std::max(in_time_.max_mm, error_m * 1e3);
      in_time_.sq_sum += error_m * error_m * 1e6;
      ++in_time_.count;
    }
    s_.tracking_max_mm = std::max(s_.tracking_max_mm, error_m * 1e3);
    sq_sum_ += error_m * error_m * 1e6;
    ++count_;
    for (int i = 0; i < cables_; ++i) {
      const double t = static_cast<double>(node.winch(i + 1).feedback.tension_n);
      s_.tension_min_n[static_cast<std::size_t>(i)] = std::min(s_.tension_min_n[static_cast<std::size_t>(i)], t);
      s_.tension_max_n[static_cast<std::size_t>(i)] = std::max(s_.tension_max_n[static_cast<std::size_t>(i)], t);
    }
  }
  void Stall() { ++in_time_.stalls; }
  const InTimeTracking& in_time() const { return in_time_; }
  void Finish() {
    s_.tracking_rms_mm = count_ > 0 ? std::sqrt(sq_sum_ / static_cast<double>(count_)) : 0;
    for (int i = 0; i < cables_; ++i) {
      if (s_.tension_min_n[static_cast<std::size_t>(i)] > s_.tension_max_n[static_cast<std::size_t>(i)]) {
        s_.tension_min_n[static_cast<std::size_t>(i)] = s_.tension_max_n[static_cast<std::size_t>(i)] = 0;
      }
    }
  }

 private:
  cdpr::sim::Summary& s_;
  int cables_;
  double sq_sum_ = 0;
  std::int64_t count_ = 0;
  InTimeTracking in_time_;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int rc = ParseCommandLine(argc, argv, &o); rc >= 0) return rc;
  cdpr::realtime::RunPlan plan;
  std::string error;
  if (!cdpr::realtime::MakeRunPlan(o.scenario, &plan, &error)) return Usage(error);
  if (const std::string refused = cdpr::sim::RefuseUdpOutsidePrivateNamespace(
          o.scenario.bus, "run it through scripts/realtime_demo.sh, which creates a private namespace");
      !refused.empty()) {
    return Usage(refused);
  }
  const cdpr::sim::Scenario& s = plan.scenario;
  const int m = plan.robot.cable_count;
  const std::string out = o.out.empty() ? "out/realtime/" + s.name : o.out;

  std::vector<cdpr::winch::WinchConfig> expected(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    if (!plan.WinchConfigOf(i, 0.0, &expected[static_cast<std::size_t>(i)], &error)) return Usage(error);
  }
  std::unique_ptr<cdpr::hal::host::HostCan> endpoint = cdpr::hal::host::OpenBus(o.scenario.bus, error);
  if (!endpoint) return Usage("--bus " + o.scenario.bus + ": " + error);
  cdpr::realtime::BusWatch bus(*endpoint);

  struct sigaction action {};
  action.sa_handler = OnSignal;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
  for (const std::string& note : cdpr::realtime::EnterRealtime(o.priority)) {
    std::fprintf(stderr, "cdpr_coordinator: %s\n", note.c_str());
  }
  if (!cdpr::realtime::SetTimeScale(o.scenario.time_scale)) return Usage("--time-scale: expected 1..100");
  if (o.scenario.time_scale != 1.0) {
    std::fprintf(stderr, "cdpr_coordinator: time scale %g: the 4 ms exchange is %g ms of wall time\n",
                 o.scenario.time_scale, 4.0 * o.scenario.time_scale);
  }

  const cdpr::realtime::PreflightResult pre = cdpr::realtime::RunPreflight(
      bus, expected, cdpr::realtime::PreflightOptions{}, MonotonicNs, cdpr::realtime::SleepUntilNs);
  std::fprintf(stderr, "cdpr_coordinator: before motion: %s", pre.Describe().c_str());
  if (!pre.ok || !pre.missing_nodes.empty()) {
    std::fprintf(stderr, "cdpr_coordinator: refusing to move: %s",
                 pre.missing_nodes.empty() ? "the winches' parameters differ from the robot file\n"
                                           : "not every winch is on the bus\n");
    return 2;
  }

  cdpr::coordinator::CoordinatorConfig cc = cdpr::sim::CoordinatorConfigOf(s, m, plan.shared_config);
  if (o.feedback_timeout_s > 0) cc.feedback_timeout_ns = std::llround(o.feedback_timeout_s * 1e9);
  cdpr::coordinator::CoordinatorNode node(cc, bus, plan.stream->AsSource(), plan.motion.trajectory.duration_s());
  plan.stream->AttachFeedback(&node);
  // The gauges cross-checked through the statics where a loop uses them, as in cdpr_sim.
  std::optional<cdpr::sim::ToleranceEnvelope> envelope;
  if (const std::string path = cdpr::sim::ToleranceEnvelopePath(s); !path.empty()) {
    std::string envelope_error;
    envelope.emplace();
    if (!cdpr::sim::LoadToleranceEnvelope(path, &*envelope, &envelope_error)) {
      std::fprintf(stderr, "cdpr_coordinator: %s\n", envelope_error.c_str());
      return 2;
    }
  }
  cdpr::coordinator::GaugeResidualMonitor gauge_residual(
      cdpr::sim::GaugeResidualConfigOf(s, envelope ? &*envelope : nullptr, plan.robot));
  if (s.feedback != cdpr::winch::FeedbackUse::kPlannedTension && s.gauge_cross_check) {
    plan.stream->AttachGaugeResidual(&gauge_residual);
    node.AttachGaugeCheck(plan.stream->AsGaugeCheck());
  }
  const cdpr::realtime::PlatformMotionModel platform_model{s.platform == cdpr::sim::PlatformModel::kDynamic,
                                                           s.linear_damping_n_s_per_m, s.angular_damping_n_m_s};
  cdpr::realtime::PlatformEstimate estimate(plan.robot, plan.plan0.pose, platform_model);
  // For the estimate log only: what the estimate would be without the motion's wrench.
  cdpr::realtime::PlatformEstimate static_estimate(plan.robot, plan.plan0.pose, cdpr::realtime::PlatformMotionModel{});

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  cdpr::sim::CsvLog log;
  const std::int64_t period_ns = cc.exchange_period_ns;
  const std::int64_t log_every = std::max<std::int64_t>(1, std::llround(s.log_period_s * 1e9) / period_ns);
  if (!log.Open(out + "/log.csv", m, log_every, static_cast<double>(period_ns) * 1e-9)) {
    return Usage("cannot write " + out + "/log.csv");
  }

  std::FILE* target_log = nullptr;
  std::FILE* estimate_log = nullptr;
  for (auto [path, file, option] : {std::make_tuple(&o.target_log, &target_log, "--target-log"),
                                    std::make_tuple(&o.estimate_log, &estimate_log, "--estimate-log")}) {
    if (path->empty()) continue;
    *file = std::fopen(path->c_str(), "w");
    if (*file == nullptr) return Usage(std::string(option) + ": cannot write '" + *path + "'");
    std::fprintf(*file, "monotonic_ns,x_m,y_m,z_m%s\n",
                 file == &estimate_log ? ",static_x_m,static_y_m,static_z_m" : "");
  }
  cdpr::sim::Summary summary;
  summary.scenario = s.name;
  summary.model = cdpr::coordinator::Name(s.model);
  summary.feedback = o.scenario.feedback.empty() ? (s.feedback == cdpr::winch::FeedbackUse::kPlannedTension ? "planned"
                                                    : s.feedback == cdpr::winch::FeedbackUse::kBlend        ? "blend"
                                                                                                     : "measured")
                                                 : o.scenario.feedback;
  summary.bus = o.scenario.bus;
  summary.mode = "real time (cdpr_coordinator)";
  summary.platform = s.platform == cdpr::sim::PlatformModel::kQuasiStatic ? "quasi-static" : "dynamic";
  summary.mass_kg = s.mass_kg;
  summary.tension_bound_min_n = plan.robot.cable.tension_min_n;
  summary.tension_bound_max_n = plan.robot.cable.tension_max_n;
  RunRecord record(&summary, m);
  cdpr::realtime::ExchangeTiming timing;
  StopReader stdin_stop;

  const double limit_s = plan.motion.trajectory.duration_s() + kRunLimitAfterTrajectoryS;
  const std::int64_t t0 = MonotonicNs();
  std::int64_t due = t0, end_since = -1, previous_wake = -1, last_stall = -1;
  std::string stop_reason;
  int last_progress = -1;
  cdpr::robot::Vector3 com = estimate.center_of_mass_m();
  bool estimate_failed = false;
  std::int64_t estimate_ns = 0;  // the instant `com` is of
  for (std::int64_t k = 0;; ++k) {
    cdpr::realtime::SleepUntilNs(due);
    const std::int64_t wake = MonotonicNs();
    const std::int64_t t = wake - t0;
    if (previous_wake >= 0 && wake - previous_wake > kStallPeriods * period_ns) {
      last_stall = t;
      record.Stall();
    }
    previous_wake = wake;
    if (g_signal != 0 && stop_reason.empty()) {
      stop_reason = g_signal == SIGINT ? "SIGINT" : "SIGTERM";
      node.RequestStop();
    }
    if (stdin_stop.StopTyped() && stop_reason.empty()) {
      stop_reason = "'stop' typed";
      node.RequestStop();
    }
    const std::uint64_t late_before = bus.late_frames();
    bus.SetNowNs(t);
    node.Step(t);
    for (std::uint64_t i = late_before; i < bus.late_frames(); ++i) timing.LateFrame();

    const double traj_t = node.trajectory_time_s(t);
    if (target_log != nullptr && node.phase() == CoordinatorPhase::kRunning) {
      const cdpr::robot::Vector3 p = plan.motion.trajectory.Sample(traj_t).position_m;
      std::fprintf(target_log, "%lld,%.6f,%.6f,%.6f\n", static_cast<long long>(wake), p.x(), p.y(), p.z());
    }
    if (k % log_every == 0) {
      double lengths[cdpr::coordinator::kMaxWinches];
      cdpr::sim::CableLogRow cables[cdpr::coordinator::kMaxWinches];
      bool fed_back = true;
      for (int i = 0; i < m; ++i) {
        const cdpr::coordinator::WinchView& w = node.winch(i + 1);
        fed_back = fed_back && w.feedback_count > 0;
        lengths[i] = static_cast<double>(w.feedback.unstrained_length_m);
        cables[i] = cdpr::sim::CableLogRow{node.commanded_length_m(i + 1), lengths[i], w.feedback.tension_n,
                                           w.feedback.slope_rad, w.heard ? static_cast<int>(w.state) : -1};
      }
      // The platform from lengths sampled at one Sync (every winch's feedback answers the same one), compared
      // with the target of that Sync's instant; when they answer different Syncs (a late frame), the last
      // estimate and its instant are kept.
      const std::uint8_t sequence = node.winch(1).feedback.sequence;
      for (int i = 2; i <= m; ++i) fed_back = fed_back && node.winch(i).feedback.sequence == sequence;
      const std::int64_t sampled_ns = bus.SyncSentNs(sequence);
      if (fed_back && sampled_ns >= 0 && !estimate_failed) {
        std::string why;
        const double sampled_traj_s = node.trajectory_time_s(sampled_ns);
        const double mass_kg = plan.motion.masses.At(sampled_traj_s);
        const cdpr::coordinator::TrajectorySample planned = plan.motion.trajectory.Sample(sampled_traj_s);
        if (estimate.Update(lengths, mass_kg, planned, &why)) {
          com = estimate.center_of_mass_m();
          estimate_ns = sampled_ns;
          if (estimate_log != nullptr && node.phase() == CoordinatorPhase::kRunning &&
              static_estimate.Update(lengths, mass_kg, planned, &why)) {
            const cdpr::robot::Vector3 q = static_estimate.center_of_mass_m();
            const std::int64_t sampled_monotonic_ns = t0 + sampled_ns;
            std::fprintf(estimate_log, "%lld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                         static_cast<long long>(sampled_monotonic_ns), com.x(), com.y(), com.z(), q.x(), q.y(), q.z());
          }
        } else {
          estimate_failed = true;
          summary.warnings.push_back("platform estimate stopped at t = " + std::to_string(t * 1e-9) + " s: " + why);
        }
      }
      const cdpr::coordinator::TrajectorySample target =
          plan.motion.trajectory.Sample(node.trajectory_time_s(estimate_ns));
      const double e = (com - target.position_m).norm();
      if (node.phase() == CoordinatorPhase::kRunning) {
        record.Running(e, node, last_stall >= 0 && t - last_stall < kAfterStallNs);
      }
      log.Row(k / log_every * log_every, t, target.position_m, com, e, bus.nominal_bits(), cables);
      if (!o.quiet && !o.json) {
        const int pct = static_cast<int>(100.0 * traj_t / plan.motion.trajectory.duration_s());
        if (pct != last_progress && pct % 5 == 0) {
          last_progress = pct;
          std::fprintf(stderr, "\r[%s] t = %6.2f s / %.1f s  %-9s  |e| = %6.2f mm", s.name.c_str(), traj_t,
                       plan.motion.trajectory.duration_s(), cdpr::coordinator::Name(node.phase()), e * 1e3);
        }
      }
    }

    const CoordinatorPhase phase = node.phase();
    const bool ended = phase == CoordinatorPhase::kFinished || phase == CoordinatorPhase::kFaulted ||
                       phase == CoordinatorPhase::kStopped;
    if (ended && end_since < 0) end_since = t;
    const std::int64_t done = MonotonicNs();
    due += period_ns;
    timing.Exchange(wake, done, due);
    // A wake-up later than a whole period: the missed exchanges are not sent late in a burst.
    while (due <= done) due += period_ns;
    // 0.2 s after the end, once every drum braked (a hold at rest settles first, about 0.1 s).
    if (ended && node.all_holding() && t - end_since >= 200'000'000) break;
    if (ended && t - end_since >= kConfirmTimeoutNs) break;
    if (static_cast<double>(t) * 1e-9 > limit_s) {
      summary.error = "the run did not finish within the trajectory's duration + 10 s";
      break;
    }
  }
  if (!o.quiet && !o.json) std::fprintf(stderr, "\n");
  if (target_log != nullptr) std::fclose(target_log);
  if (estimate_log != nullptr) std::fclose(estimate_log);
  const std::int64_t t_end = MonotonicNs() - t0;
  record.Finish();

  summary.simulated_s = static_cast<double>(t_end) * 1e-9;
  summary.wall_s = summary.simulated_s;
  summary.realtime_factor = 1.0;
  summary.completed = node.done();
  summary.has_orientation = plan.motion.trajectory.has_orientation();
  summary.final_dx_mm = (com - plan.motion.trajectory.waypoints().back()).norm() * 1e3;
  summary.nu_max = plan.stream->nu_max();
  summary.eta_max = plan.stream->eta_max();
  summary.bus_frames = bus.frames();
  summary.bus_load_percent = static_cast<double>(bus.nominal_bits()) / summary.simulated_s / 1e6 * 100.0;
  const cdpr::realtime::TimingFigures figures = timing.Figures();
  const InTimeTracking& in_time = record.in_time();
  char in_time_text[400];
  std::snprintf(in_time_text, sizeof in_time_text,
                "tracking error of Pc away from stalls: max %.3f mm, rms %.3f mm (%d stalls longer than %lld "
                "periods; %.1f s after each left out, %.1f %% of the samples)\n",
                in_time.max_mm, in_time.rms_mm(), in_time.stalls, static_cast<long long>(kStallPeriods),
                static_cast<double>(kAfterStallNs) * 1e-9,
                100.0 * static_cast<double>(in_time.excluded) /
                    static_cast<double>(std::max<std::int64_t>(1, in_time.excluded + in_time.count)));
  char in_time_json[300];
  std::snprintf(in_time_json, sizeof in_time_json,
                "{\"max_mm\": %.4f, \"rms_mm\": %.4f, \"stalls\": %d, \"samples\": %lld, \"left_out\": %lld}",
                in_time.max_mm, in_time.rms_mm(), in_time.stalls, static_cast<long long>(in_time.count),
                static_cast<long long>(in_time.excluded));
  summary.deadline_misses = figures.deadline_misses;
  // Its own deadline: a gap between exchanges longer than the winches' setpoint timeout has made them hold
  // on their own (the fault list then shows it); shorter ones are the stalls of the timing line.
  const double setpoint_timeout_ms = static_cast<double>(plan.shared_config.setpoint_timeout_s) * 1e3;
  if (figures.period_max_ms > setpoint_timeout_ms) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the coordinator's longest exchange period, %.1f ms, exceeded the winches' setpoint timeout "
                  "(%.1f ms): this machine cannot keep the protocol's time",
                  figures.period_max_ms, setpoint_timeout_ms);
    summary.warnings.push_back(text);
  }
  for (const cdpr::coordinator::FaultEvent& f : node.faults()) {
    cdpr::sim::FaultRecord r;
    r.time_s = static_cast<double>(f.time_ns) * 1e-9;
    r.node = f.node;
    r.code = cdpr::protocol::Name(f.code);
    r.winch_code = f.winch_code == cdpr::protocol::FaultCode::kNone ? "" : cdpr::protocol::Name(f.winch_code);
    r.detail = static_cast<double>(f.detail);
    summary.faults.push_back(r);
  }
  summary.gauge_fallbacks = cdpr::sim::GaugeFallbackRecordsOf(node);
  if (std::isfinite(plan.stream->fallback_mass_kg())) summary.fallback_mass_kg = plan.stream->fallback_mass_kg();
  for (int i = 0; i < m; ++i) {
    const cdpr::coordinator::WinchView& w = node.winch(i + 1);
    summary.final_winch_states.push_back(w.heard ? static_cast<int>(w.state) : -1);
    summary.final_winch_faults.push_back(cdpr::protocol::Name(w.fault_code));
  }
  const bool stopped = node.phase() == CoordinatorPhase::kStopped;
  const bool holding = node.all_holding();
  std::string ending;
  if (stopped) {
    ending = "stop: " + stop_reason + ", every winch " + (holding ? "confirmed hold" : "did NOT confirm hold") + "\n";
  } else if (node.phase() == CoordinatorPhase::kFaulted) {
    ending = std::string("stop: fault, every winch ") + (holding ? "confirmed hold" : "did NOT confirm hold") + "\n";
  }
  const double nominal_ms = static_cast<double>(period_ns) * 1e-6;
  // What its tracking error measures: the coordinator has no measurement of the platform, only its estimate.
  const std::string estimate_kind =
      platform_model.dynamic
          ? "forward statics on the fed-back lengths with the planned motion's inertia and the modelled drag"
          : "the static equilibrium of the fed-back lengths (forward statics)";
  std::string text = o.json ? cdpr::sim::SummaryJson(summary) : cdpr::sim::SummaryText(summary);
  if (o.json) {
    text.pop_back();  // the closing brace: the timing and the stop go in the same object
    text += ", \"timing\": " + cdpr::realtime::TimingJson(figures) +
            ", \"tracking_away_from_stalls\": " + in_time_json + ", \"t0_monotonic_ns\": " + std::to_string(t0) +
            ", \"stopped\": " + (stopped ? "\"" + stop_reason + "\"" : std::string("null")) +
            ", \"all_holding\": " + (holding ? "true" : "false") + ", \"platform_estimate\": \"" + estimate_kind +
            "\"}\n";
  } else {
    text += "the tracking error above is of the coordinator's estimate of Pc, not a measurement of the platform: " +
            estimate_kind + "\n" + cdpr::realtime::TimingText(figures, nominal_ms) + in_time_text + ending +
            "log: " + out + "/log.csv\n";
  }
  std::fputs(text.c_str(), stdout);
  if (std::FILE* f = std::fopen((out + "/summary.txt").c_str(), "w")) {
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  if (!summary.error.empty()) {
    std::fprintf(stderr, "cdpr_coordinator: %s\n", summary.error.c_str());
    return 1;
  }
  if (!summary.completed || !summary.faults.empty()) return 1;
  return summary.gauge_fallbacks.empty() ? 0 : 3;
}

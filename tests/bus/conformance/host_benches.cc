#include "host_benches.h"

#include "hal/testing/manual_clock.h"
#include "sim/fault_bus.h"
#include "sim/lockstep_can.h"

namespace cdpr::can_conformance {
namespace {

std::unique_ptr<hal::host::HostCan> MustOpen(const std::string& uri, const hal::host::BusOptions& options) {
  std::string error;
  auto bus = hal::host::OpenBus(uri, error, options);
  EXPECT_NE(bus, nullptr) << error;
  return bus;
}

bool ReceiveWithin(hal::Can& can, hal::CanFrame& frame, std::int64_t timeout_ns) {
  if (can.Poll(timeout_ns) != hal::Status::kOk) return false;
  return can.Receive(frame) == hal::Status::kOk;
}

// The node's endpoint, possibly wrapped in the simulator's layers; `node()` is the outermost.
class HostBench : public CanBench {
 public:
  HostBench(std::string uri, const hal::host::BusOptions& node_options)
      : uri_(std::move(uri)), endpoint_(MustOpen(uri_, node_options)), peer_(MustOpen(uri_, {})) {}
  bool ok() const { return endpoint_ != nullptr && peer_ != nullptr; }
  hal::Can& node() override { return *endpoint_; }
  bool PeerSend(const hal::CanFrame& frame) override { return peer_->Send(frame) == hal::Status::kOk; }
  bool PeerReceive(hal::CanFrame& frame, std::int64_t timeout_ns) override {
    return ReceiveWithin(*peer_, frame, timeout_ns);
  }
  std::unique_ptr<CanBench> OpenAnother() override {
    auto other = std::make_unique<HostBench>(uri_, hal::host::BusOptions{});
    return other->ok() ? std::move(other) : nullptr;
  }

 protected:
  std::string uri_;
  std::unique_ptr<hal::host::HostCan> endpoint_;
  std::unique_ptr<hal::host::HostCan> peer_;
};

// Lockstep: frames reach node() when the layer drains its endpoint (the simulation's SyncTo each tick); on
// the in-process bus everything sent is already there, so a drain without waiting takes it all.
class LockstepBench : public HostBench {
 public:
  explicit LockstepBench(const std::string& uri) : HostBench(uri, {}), lockstep_(*endpoint_, nullptr) {}
  hal::Can& node() override { return lockstep_; }
  void Settle(std::int64_t) override { (void)lockstep_.SyncTo(0, 0); }

 protected:
  sim::LockstepCan lockstep_;
};

class FaultLayerBench : public HostBench {
 public:
  explicit FaultLayerBench(const std::string& uri) : HostBench(uri, {}), faulty_(*endpoint_, clock_, {}, 1) {}
  hal::Can& node() override { return faulty_; }

 private:
  hal::testing::ManualClock clock_;
  sim::FaultyCan faulty_;
};

// As WinchNode stacks them: FaultyCan over LockstepCan over the endpoint.
class WinchStackBench : public LockstepBench {
 public:
  explicit WinchStackBench(const std::string& uri) : LockstepBench(uri), faulty_(lockstep_, clock_, {}, 1) {}
  hal::Can& node() override { return faulty_; }

 private:
  hal::testing::ManualClock clock_;
  sim::FaultyCan faulty_;
};

template <typename Bench>
std::unique_ptr<CanBench> Checked(std::unique_ptr<Bench> bench) {
  if (!bench->ok()) return nullptr;
  return bench;
}

}  // namespace

std::unique_ptr<CanBench> OpenHostBench(const std::string& uri, const hal::host::BusOptions& node_options) {
  return Checked(std::make_unique<HostBench>(uri, node_options));
}
std::unique_ptr<CanBench> OpenLockstepBench(const std::string& name) {
  return Checked(std::make_unique<LockstepBench>("inproc:" + name));
}
std::unique_ptr<CanBench> OpenFaultLayerBench(const std::string& name) {
  return Checked(std::make_unique<FaultLayerBench>("inproc:" + name));
}
std::unique_ptr<CanBench> OpenWinchStackBench(const std::string& name) {
  return Checked(std::make_unique<WinchStackBench>("inproc:" + name));
}

}  // namespace cdpr::can_conformance

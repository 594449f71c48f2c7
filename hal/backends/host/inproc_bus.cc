// In-process bus: every endpoint opened with the same name shares one hub. Send() copies the frame into
// every other endpoint's queue (and the sender's when receive_own) before it returns, in the order the
// endpoints were opened, so a single-threaded simulation is deterministic and a threaded one is as
// deterministic as the order of its Send() calls.
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <vector>

#include "backends.h"

namespace cdpr::hal::host {
namespace {

class InprocEndpoint;

struct Hub {
  std::mutex mutex;  // guards `endpoints`; each endpoint has its own lock for its queue
  std::vector<InprocEndpoint*> endpoints;
};

std::mutex registry_mutex;
std::map<std::string, std::weak_ptr<Hub>>& Registry() {
  static std::map<std::string, std::weak_ptr<Hub>> registry;
  return registry;
}

class InprocEndpoint final : public HostCan {
 public:
  InprocEndpoint(const std::string& uri, std::shared_ptr<Hub> hub, const BusOptions& options)
      : HostCan(uri), hub_(std::move(hub)), options_(options) {
    status_.state = CanBusState::kErrorActive;
    std::lock_guard<std::mutex> lock(hub_->mutex);
    hub_->endpoints.push_back(this);
  }
  ~InprocEndpoint() override {
    std::lock_guard<std::mutex> lock(hub_->mutex);
    auto& v = hub_->endpoints;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (*it == this) {
        v.erase(it);
        break;
      }
    }
  }
  int fd() const override { return -1; }

  void Deliver(const CanFrame& frame) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!FilterAccepts(filters_.data(), filters_.size(), frame)) return;
    if (queue_.size() >= options_.receive_queue_capacity) {
      queue_.pop_front();  // like a socket buffer: the newest frames win, the loss is counted
      ++status_.rx_overflow_count;
    }
    CanFrame stamped = frame;
    stamped.timestamp_ns = ReceiveTimeNs(options_);
    queue_.push_back(stamped);
    ready_.notify_all();
  }

 private:
  Status DoSend(const CanFrame& frame) override {
    std::lock_guard<std::mutex> lock(hub_->mutex);
    for (InprocEndpoint* e : hub_->endpoints) {
      if (e != this || options_.receive_own) e->Deliver(frame);
    }
    std::lock_guard<std::mutex> own(mutex_);
    ++status_.tx_frame_count;
    return Status::kOk;
  }
  Status DoReceive(CanFrame& frame) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return Status::kUnavailable;
    frame = queue_.front();
    queue_.pop_front();
    ++status_.rx_frame_count;
    return Status::kOk;
  }
  Status DoPoll(std::int64_t timeout_ns) override {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool any = ready_.wait_for(lock, std::chrono::nanoseconds(timeout_ns), [&] { return !queue_.empty(); });
    return any ? Status::kOk : Status::kDeadlineExceeded;
  }
  Status DoSetFilters(const CanFilter* filters, std::size_t count) override {
    std::lock_guard<std::mutex> lock(mutex_);
    filters_.assign(filters, filters + count);
    return Status::kOk;
  }
  CanBusStatus DoGetBusStatus() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return status_;
  }
  bool DoSupportsFd() const override { return true; }

  std::shared_ptr<Hub> hub_;
  BusOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<CanFrame> queue_;
  std::vector<CanFilter> filters_;
  CanBusStatus status_;
};

}  // namespace

std::unique_ptr<HostCan> OpenInproc(const std::string& uri, const std::string& name, const BusOptions& options) {
  std::shared_ptr<Hub> hub;
  {
    std::lock_guard<std::mutex> lock(registry_mutex);
    auto& slot = Registry()[name];
    hub = slot.lock();
    if (!hub) {
      hub = std::make_shared<Hub>();
      slot = hub;
    }
  }
  return std::make_unique<InprocEndpoint>(uri, std::move(hub), options);
}

}  // namespace cdpr::hal::host

// The winch's parameter service: the configuration loaded from parameter storage at boot, and the bus's
// read / write / commit requests answered against it. It holds the rules of a request (the checks, how a
// winch in fault is repaired one field at a time, what is stored), not the configuration nor which
// requests the winch's state allows: the controller owns both (ParameterAccess) and re-derives its cycle
// constants when `Handle` reports a change. Inline: the frame loop flattens it.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/parameter_storage.h"
#include "hal/status.h"
#include "protocol/frames.h"
#include "winch/config.h"

namespace cdpr::winch {

// What the winch's state allows one request (the controller decides: the key and the drum's condition
// matter). `write`: kOk, or the status a write is refused with. `repairing`: in fault, a write is
// range-checked alone (the reset command checks the whole), so a configuration that stopped the winch can
// be repaired over the bus whatever it breaks. `commit`: the staged writes may be made persistent now (one
// flash erase-write, which stalls the processor for longer than a control period: not while operational).
struct ParameterAccess {
  ParameterStatus write = ParameterStatus::kWrongState;
  bool repairing = false;
  bool commit = false;
};

class ParameterService {
 public:
  explicit ParameterService(hal::ParameterStorage& storage) : storage_(storage) {}

  // Every stored parameter over `config` (keys never written keep their default). False when a stored
  // copy could not be read (kDataLoss, ...): the configuration is then not to be trusted as a whole.
  // `bad_key`: the first stored value a typed field refused (kNone when none); ValidateConfig finds the
  // float fields' broken values in `config` itself.
  [[nodiscard]] bool Load(WinchConfig& config, ParameterKey& bad_key) const {
    bool storage_ok = true;
    std::size_t count = 0;
    const ParameterSpec* table = ParameterTable(count);
    for (std::size_t i = 0; i < count; ++i) {
      float value = 0.0f;
      const hal::Status s = storage_.Read(static_cast<std::uint16_t>(table[i].key), value);
      if (s == hal::Status::kOk) {
        // A typed field keeps its value when the stored one is not one it can hold; named in `bad_key`.
        if (WriteField(config, table[i], value) != ParameterStatus::kOk && bad_key == ParameterKey::kNone) {
          bad_key = table[i].key;
        }
      } else if (s != hal::Status::kNotFound) {
        storage_ok = false;
      }
    }
    return storage_ok;
  }

  // One request under what the controller's state allows it (`access`). `changed`: `config` took the
  // written value.
  protocol::ParameterResponse Handle(const protocol::ParameterRequest& request, const ParameterAccess& access,
                                     WinchConfig& config, bool& changed) {
    protocol::ParameterResponse response;
    response.command = request.command;
    response.sequence = request.sequence;
    response.key = request.key;
    response.value = __builtin_nanf("");
    changed = false;
    const bool writable = access.write == ParameterStatus::kOk;
    switch (request.command) {
      case protocol::ParameterCommand::kRead:
        response.status = GetParameter(config, request.key, response.value);
        break;
      case protocol::ParameterCommand::kWrite:
        response.status = writable ? Write(request, access.repairing, config) : access.write;
        changed = response.status == ParameterStatus::kOk;
        // The value now in force (the old one after a refusal); an unknown key leaves the NaN in place and
        // the status already says kUnknownKey.
        if (writable) (void)GetParameter(config, request.key, response.value);
        break;
      case protocol::ParameterCommand::kCommit:
        if (!access.commit) {
          response.status = ParameterStatus::kWrongState;
        } else {
          response.status =
              storage_.Commit() == hal::Status::kOk ? ParameterStatus::kOk : ParameterStatus::kStorageError;
        }
        break;
      default: response.status = ParameterStatus::kBadCommand; break;
    }
    return response;
  }

 private:
  // The node id takes effect at the next boot (kResetNode): it changes the frame ids and filters. The rest
  // applies at once.
  ParameterStatus Write(const protocol::ParameterRequest& request, bool repairing, WinchConfig& config) {
    WinchConfig candidate = config;
    ParameterStatus status = ParameterStatus::kOk;
    if (repairing) {
      status = ValidateParameter(request.key, request.value);
      if (status == ParameterStatus::kOk) status = WriteField(candidate, *FindParameter(request.key), request.value);
    } else {
      status = SetParameter(candidate, request.key, request.value);
    }
    if (status == ParameterStatus::kOk &&
        storage_.Write(static_cast<std::uint16_t>(request.key), request.value) != hal::Status::kOk) {
      status = ParameterStatus::kStorageError;
    }
    if (status == ParameterStatus::kOk) config = candidate;
    return status;
  }

  hal::ParameterStorage& storage_;
};

}  // namespace cdpr::winch

// The run's CSV log (out/<scenario>/log.csv, docs/simulation.md): one row every log period with the target
// and reached centre of mass, the tracking error, the bus load over the period, and per cable the commanded
// L0, the drum's L0, the tension and slope at the exit point and the winch's state (-1: no controller).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "robot/types.h"
#include "sim/plant.h"
#include "sim/winch_node.h"
#include "sim/winch_pool.h"

namespace cdpr::sim {

// One cable's columns of a row, from wherever they are known: the plant's truth in the simulation, the winches'
// feedback in the coordinator (host_sim/realtime).
struct CableLogRow {
  double l0_command_m = 0;
  double drum_length_m = 0;
  double tension_n = 0;
  double slope_rad = 0;
  int state = -1;  // protocol::WinchState, -1: no controller
};

class CsvLog {
 public:
  CsvLog() = default;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  ~CsvLog();

  // Creates `path` and writes the header for `cables` cables; a row every `log_every` ticks of `dt_s`.
  // false when the file cannot be written.
  bool Open(const std::string& path, int cables, std::int64_t log_every, double dt_s);

  // Tick `k` at `t_ns`: writes its row when one is due. `bus_bits` is every node's nominal bits on the bus
  // since the start (the load column is over the bits since the last row).
  void Tick(std::int64_t k, std::int64_t t_ns, const robot::Vector3& target_m, const robot::Vector3& reached_m,
            double error_m, std::uint64_t bus_bits, const Plant& plant, const WinchPool& pool,
            const WinchReport* reports);
  // The same row from its values: `cables` has one entry per cable.
  void Row(std::int64_t k, std::int64_t t_ns, const robot::Vector3& target_m, const robot::Vector3& reached_m,
           double error_m, std::uint64_t bus_bits, const CableLogRow* cables);

 private:
  std::FILE* f_ = nullptr;
  int cables_ = 0;
  std::int64_t log_every_ = 1;
  double dt_s_ = 0;
  std::uint64_t bits_last_row_ = 0;
};

}  // namespace cdpr::sim

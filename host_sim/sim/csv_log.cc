#include "sim/csv_log.h"

namespace cdpr::sim {

CsvLog::~CsvLog() {
  if (f_ != nullptr) std::fclose(f_);
}

bool CsvLog::Open(const std::string& path, int cables, std::int64_t log_every, double dt_s) {
  f_ = std::fopen(path.c_str(), "w");
  if (f_ == nullptr) return false;
  cables_ = cables;
  log_every_ = log_every;
  dt_s_ = dt_s;
  std::fprintf(f_,
               "time_s,target_x_m,target_y_m,target_z_m,reached_x_m,reached_y_m,reached_z_m,error_mm,bus_load_percent");
  for (int i = 1; i <= cables; ++i) {
    std::fprintf(f_, ",l0_command_%d_m,drum_length_%d_m,tension_%d_n,slope_%d_rad,state_%d", i, i, i, i, i);
  }
  std::fprintf(f_, "\n");
  return true;
}

void CsvLog::Tick(std::int64_t k, std::int64_t t_ns, const robot::Vector3& target_m, const robot::Vector3& reached_m,
                  double error_m, std::uint64_t bus_bits, const Plant& plant, const WinchPool& pool,
                  const WinchReport* reports) {
  if (f_ == nullptr || k % log_every_ != 0) return;
  CableLogRow cables[kMaxWinches];
  for (int i = 0; i < cables_; ++i) {
    const WinchReport& r = reports[i];
    cables[i] = CableLogRow{r.target_length_m, plant.drum(i).unstrained_length_m(), plant.cable(i).solution.tension_a_n,
                            plant.cable(i).slope_a_rad, pool.alive(i + 1) ? r.state : -1};
  }
  Row(k, t_ns, target_m, reached_m, error_m, bus_bits, cables);
}

void CsvLog::Row(std::int64_t k, std::int64_t t_ns, const robot::Vector3& target_m, const robot::Vector3& reached_m,
                 double error_m, std::uint64_t bus_bits, const CableLogRow* cables) {
  if (f_ == nullptr || k % log_every_ != 0) return;
  const double window_s = static_cast<double>(log_every_) * dt_s_;
  const double load = k == 0 ? 0.0 : static_cast<double>(bus_bits - bits_last_row_) / window_s / 1e6 * 100.0;
  bits_last_row_ = bus_bits;
  std::fprintf(f_, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.2f", static_cast<double>(t_ns) * 1e-9, target_m.x(),
               target_m.y(), target_m.z(), reached_m.x(), reached_m.y(), reached_m.z(), error_m * 1e3, load);
  for (int i = 0; i < cables_; ++i) {
    const CableLogRow& c = cables[i];
    std::fprintf(f_, ",%.6f,%.6f,%.2f,%.6f,%d", c.l0_command_m, c.drum_length_m, c.tension_n, c.slope_rad, c.state);
  }
  std::fprintf(f_, "\n");
}

}  // namespace cdpr::sim

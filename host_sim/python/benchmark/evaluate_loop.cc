// The C++ baseline of host_sim/python/benchmark/evaluate_benchmark.py: cable::Evaluate over the points the script
// wrote (raw arrays tbx, xb, zb, w, EA0 of N values each, in the scalar type, native byte order), in the plain
// loop a C++ caller would write, order 3, each result and status stored. Times the best of --repeat passes
// twice: into output buffers allocated once (reused, as a control loop would), and into buffers allocated in
// each pass (as the Python call does). Prints one JSON object; writes the statuses (uint8) and the lengths (T)
// of the last pass to --out, which the script compares with its Python call's.
//   cdpr_python_evaluate_loop --scalar float|double --n N --points FILE --out FILE [--repeat R]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cable/catenary.h"

namespace {

using cdpr::cable::CableEvaluation;
using cdpr::cable::Status;

int Fail(const std::string& why) {
  std::fprintf(stderr, "cdpr_python_evaluate_loop: %s\n", why.c_str());
  return 2;
}

template <typename T>
struct Inputs {
  const T* tbx;
  const T* xb;
  const T* zb;
  const T* w;
  const T* ea;
};

template <typename T>
void EvaluateAll(const Inputs<T>& in, std::size_t n, CableEvaluation<T>* out, std::uint8_t* status) {
  for (std::size_t i = 0; i < n; ++i) {
    const cdpr::cable::PlaneEndpoint<T> end{in.xb[i], in.zb[i]};
    const cdpr::cable::CableProperties<T> cable{in.w[i], in.ea[i]};
    status[i] = static_cast<std::uint8_t>(
        cdpr::cable::Evaluate(in.tbx[i], end, cable, cdpr::cable::SeriesOrder::kThirdOrder, &out[i]));
  }
}

template <typename T>
int Run(const char* scalar, const std::string& path, const std::string& out_path, std::size_t n, int repeat) {
  std::vector<T> v(5 * n);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return Fail("cannot read --points '" + path + "'");
  const std::size_t got = std::fread(v.data(), sizeof(T), v.size(), f);
  std::fclose(f);
  if (got != v.size()) return Fail("--points '" + path + "' has " + std::to_string(got) + " values, want 5 x --n");
  const Inputs<T> in{v.data(), v.data() + n, v.data() + 2 * n, v.data() + 3 * n, v.data() + 4 * n};
  using Clock = std::chrono::steady_clock;
  std::vector<CableEvaluation<T>> out(n);
  std::vector<std::uint8_t> status(n);
  double reused_s = 1e300, fresh_s = 1e300;
  for (int r = 0; r < repeat; ++r) {
    const auto start = Clock::now();
    EvaluateAll(in, n, out.data(), status.data());
    reused_s = std::min(reused_s, std::chrono::duration<double>(Clock::now() - start).count());
  }
  for (int r = 0; r < repeat; ++r) {
    const auto start = Clock::now();
    std::vector<CableEvaluation<T>> fresh(n);
    std::vector<std::uint8_t> fresh_status(n);
    EvaluateAll(in, n, fresh.data(), fresh_status.data());
    fresh_s = std::min(fresh_s, std::chrono::duration<double>(Clock::now() - start).count());
    if (fresh_status != status) return Fail("two passes over the same points disagree");
  }
  std::size_t failed = 0;
  std::vector<T> lengths(n);
  for (std::size_t i = 0; i < n; ++i) {
    failed += status[i] != static_cast<std::uint8_t>(Status::kOk);
    lengths[i] = out[i].unstrained_length_m;
  }
  std::FILE* o = std::fopen(out_path.c_str(), "wb");
  if (o == nullptr) return Fail("cannot write --out '" + out_path + "'");
  const bool written = std::fwrite(status.data(), 1, n, o) == n && std::fwrite(lengths.data(), sizeof(T), n, o) == n;
  if (std::fclose(o) != 0 || !written) return Fail("writing --out '" + out_path + "' failed");
  std::printf(
      "{\"scalar\":\"%s\",\"n\":%zu,\"repeat\":%d,\"reused_output_s\":%.9g,\"fresh_output_s\":%.9g,"
      "\"failed\":%zu}\n",
      scalar, n, repeat, reused_s, fresh_s, failed);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scalar = "double", path, out_path;
  long long n = 0;
  long long repeat = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    char* end = nullptr;
    if (flag == "--scalar") {
      scalar = value;
    } else if (flag == "--points") {
      path = value;
    } else if (flag == "--out") {
      out_path = value;
    } else if (flag == "--n") {
      n = std::strtoll(value.c_str(), &end, 10);
      if (*end != '\0' || n <= 0) return Fail("bad --n '" + value + "'");
    } else if (flag == "--repeat") {
      repeat = std::strtoll(value.c_str(), &end, 10);
      if (*end != '\0' || repeat <= 0 || repeat > 1000) return Fail("bad --repeat '" + value + "'");
    } else {
      return Fail("unknown argument '" + flag + "'");
    }
  }
  if (argc % 2 == 0) return Fail("every option takes one value");
  if (path.empty() || out_path.empty() || n == 0) return Fail("--points FILE, --out FILE and --n N are required");
  const auto count = static_cast<std::size_t>(n);
  if (scalar == "float") return Run<float>("float", path, out_path, count, static_cast<int>(repeat));
  if (scalar == "double") return Run<double>("double", path, out_path, count, static_cast<int>(repeat));
  return Fail("bad --scalar '" + scalar + "' (float or double)");
}

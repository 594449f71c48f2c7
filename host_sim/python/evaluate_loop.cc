// The C++ baseline of host_sim/python/evaluate_benchmark.py: cable::Evaluate over the points the script
// wrote (raw arrays tbx, xb, zb, w, EA0 of N values each, in the scalar type, native byte order), in the plain
// loop a C++ caller would write, order 3, each result and status stored. Prints one JSON object with the best
// of --repeat timed passes and the sum of the lengths (the script checks that its Python call got the same).
//   cdpr_python_evaluate_loop --scalar float|double --n N --points FILE [--repeat R]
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
int Run(const char* scalar, const std::string& path, std::size_t n, int repeat) {
  std::vector<T> v(5 * n);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return Fail("cannot read --points '" + path + "'");
  const std::size_t got = std::fread(v.data(), sizeof(T), v.size(), f);
  std::fclose(f);
  if (got != v.size()) return Fail("--points '" + path + "' has " + std::to_string(got) + " values, want 5 x --n");
  const T* tbx = v.data();
  const T* xb = tbx + n;
  const T* zb = xb + n;
  const T* w = zb + n;
  const T* ea = w + n;
  std::vector<CableEvaluation<T>> out(n);
  std::vector<std::uint8_t> status(n);
  double best_s = 1e300;
  for (int r = 0; r < repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) {
      status[i] = static_cast<std::uint8_t>(cdpr::cable::Evaluate(
          tbx[i], cdpr::cable::PlaneEndpoint<T>{xb[i], zb[i]}, cdpr::cable::CableProperties<T>{w[i], ea[i]},
          cdpr::cable::SeriesOrder::kThirdOrder, &out[i]));
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (s < best_s) best_s = s;
  }
  double sum_length = 0;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (status[i] == static_cast<std::uint8_t>(Status::kOk)) {
      sum_length += static_cast<double>(out[i].unstrained_length_m);
    } else {
      ++failed;
    }
  }
  std::printf("{\"scalar\":\"%s\",\"n\":%zu,\"repeat\":%d,\"best_s\":%.9g,\"ns_per_point\":%.4g,"
              "\"failed\":%zu,\"sum_length\":%.17g}\n",
              scalar, n, repeat, best_s, best_s * 1e9 / static_cast<double>(n), failed, sum_length);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scalar = "double", path;
  long long n = 0;
  long long repeat = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i], value = argv[i + 1];
    char* end = nullptr;
    if (flag == "--scalar") {
      scalar = value;
    } else if (flag == "--points") {
      path = value;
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
  if (path.empty() || n == 0) return Fail("--points FILE and --n N are required");
  if (scalar == "float") return Run<float>("float", path, static_cast<std::size_t>(n), static_cast<int>(repeat));
  if (scalar == "double") return Run<double>("double", path, static_cast<std::size_t>(n), static_cast<int>(repeat));
  return Fail("bad --scalar '" + scalar + "' (float or double)");
}

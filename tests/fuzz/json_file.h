// The loaders under test read files: each input is written to one scratch file per process, rewritten in
// place for every run (no file per input, nothing left in the source tree).
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

namespace cdpr::fuzz {

inline const std::string& WriteScratchFile(const std::uint8_t* data, std::size_t size) {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir != nullptr ? dir : "/tmp") + "/cdpr_fuzz_" + std::to_string(getpid()) + ".json";
  }();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
  return path;
}

}  // namespace cdpr::fuzz

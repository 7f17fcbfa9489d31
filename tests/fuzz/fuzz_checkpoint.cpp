// libFuzzer target: the checkpoint reader's checks (core/CheckpointFile.hpp). Any file must be
// accepted or refused with a std::runtime_error; nothing else may happen. The inputs are not
// resealed: a file that passes the seal (length and 64-bit hash of everything after the user
// block) is one Repose wrote, and behind the seal Debian's HDF5 1.10.8 is not robust against
// arbitrary bytes (this target, resealing mutated files, found a leak, absurd allocations and on
// 2026-12-17 a heap-buffer overflow inside H5Aopen_by_name), which no check of Repose's can
// prevent. ctest runs it with -use_cmp=0 so that libFuzzer cannot copy the expected hash from
// the comparison into the header (CMakeLists.txt). The layers behind the seal are tested on files
// Repose wrote (test_checkpoint) and on the stored case sealed-huge-dataset-claim, a sealed file
// whose dataset claims 2^29 values (4 GiB).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "core/CheckpointFile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/repose_fuzz_checkpoint." + std::to_string(::getpid());
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    repose::verify_checkpoint(path);
  } catch (const std::runtime_error&) {
  }
  std::remove(path.c_str());
  return 0;
}

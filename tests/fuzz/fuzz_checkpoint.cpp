// libFuzzer target: the checkpoint reader's checks (core/CheckpointFile.hpp). Any file must be
// accepted or refused with a std::runtime_error; nothing else may happen. Inputs of 512 bytes or
// more have their seal recomputed half of the time, so that the fuzzer also reaches the HDF5
// layer behind it (which, for a file that passed the seal, is a file Repose itself wrote).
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
  if (size > repose::checkpoint_userblock && (data[size - 1] & 1)) repose::seal_checkpoint(path);
  try {
    repose::verify_checkpoint(path);
  } catch (const std::runtime_error&) {
  }
  std::remove(path.c_str());
  return 0;
}

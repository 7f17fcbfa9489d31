#pragma once
// The outer seal of a checkpoint: the HDF5 file carries a 512-byte user block (which HDF5
// ignores) holding a magic line, the length and an FNV-1a 64 hash of everything after the block.
// The seal is checked before HDF5 sees the file, so a truncated or corrupted checkpoint is
// refused with a message and never reaches the HDF5 parser (which may crash on malformed files).
// No Kokkos here: the fuzz target (tests/fuzz) builds it alone.
#include <cstdint>
#include <string>

namespace repose {

constexpr std::uint64_t checkpoint_userblock = 512;
constexpr const char* checkpoint_format = "repose-checkpoint-1";  // the root's `format` attribute

std::string hex64(std::uint64_t h);  // 16 lower-case hex digits

// Writes the seal into the user block of the closed file `path`.
void seal_checkpoint(const std::string& path);
// Throws std::runtime_error naming `path` unless the seal matches the file; then opens it with
// HDF5 and checks the format attribute and the content hash over every dataset.
void verify_checkpoint(const std::string& path);

}  // namespace repose

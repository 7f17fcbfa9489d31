#include "core/CheckpointFile.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/Hdf5File.hpp"
#include "core/Hdf5Reader.hpp"

namespace repose {

namespace {

constexpr const char* magic = "REPOSE-CHECKPOINT-1";

// Length and hash of everything after the user block.
std::pair<std::uint64_t, std::uint64_t> body_hash(std::istream& in) {
  in.seekg(std::streamoff(checkpoint_userblock));
  std::uint64_t h = 1469598103934665603ull, n = 0;
  std::vector<char> buf(1 << 16);
  while (in.read(buf.data(), std::streamsize(buf.size())) || in.gcount() > 0) {
    for (std::streamsize k = 0; k < in.gcount(); ++k) h = (h ^ static_cast<unsigned char>(buf[k])) * 1099511628211ull;
    n += std::uint64_t(in.gcount());
  }
  return {n, h};
}

}  // namespace

std::string hex64(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void seal_checkpoint(const std::string& path) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot reopen the checkpoint to seal it");
  const auto [n, h] = body_hash(f);
  f.clear();
  std::ostringstream seal;
  seal << magic << "\n" << n << "\n" << hex64(h) << "\n";
  std::string block = seal.str();
  block.resize(checkpoint_userblock, '\0');
  f.seekp(0);
  f.write(block.data(), std::streamsize(block.size()));
  if (!f) throw std::runtime_error(path + ": cannot write the checkpoint's seal");
}

void verify_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error(path + ": cannot open the checkpoint");
  std::string block(checkpoint_userblock, '\0');
  if (!f.read(block.data(), std::streamsize(block.size())))
    throw std::runtime_error(path + ": not a Repose checkpoint (shorter than its header)");
  std::istringstream seal(block);
  std::string m, hash;
  std::uint64_t length = 0;
  if (!std::getline(seal, m) || m != magic || !(seal >> length >> hash))
    throw std::runtime_error(path + ": not a Repose checkpoint (no '" + magic + "' header)");
  const auto [n, h] = body_hash(f);
  if (n != length)
    throw std::runtime_error(path + ": checkpoint is truncated or extended (" + std::to_string(n) + " bytes after the header, sealed with " +
                             std::to_string(length) + ")");
  if (hex64(h) != hash) throw std::runtime_error(path + ": checkpoint is corrupt (hash " + hex64(h) + ", sealed with " + hash + ")");
  const Hdf5Reader in(path);
  std::string format;
  try { format = in.attribute("/", "format"); } catch (const std::exception&) {}
  if (format != checkpoint_format)
    throw std::runtime_error(path + ": not a Repose checkpoint (format '" + format + "', expected '" + checkpoint_format + "')");
  const std::string expected = in.attribute("/", "content_hash"), found = hex64(in.content_hash());
  if (expected != found) throw std::runtime_error(path + ": checkpoint is corrupt (content hash " + found + ", written as " + expected + ")");
}

}  // namespace repose

#include "core/OutputPaths.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "core/ConfigReader.hpp"

namespace repose {

namespace {

namespace fs = std::filesystem;

// The directory that would hold `path`: itself if it exists, else its nearest existing ancestor.
fs::path nearest_existing(fs::path dir) {
  std::error_code ec;
  while (!fs::exists(dir, ec)) {
    const fs::path up = dir.parent_path();
    if (up.empty()) return ".";  // a relative path: its first part would be made in the working directory
    if (up == dir) return dir;
    dir = up;
  }
  return dir;
}

void prepare(const RunConfig& c, const char* key, const std::string& path, bool create) {
  const auto fail = [&](const std::string& why) {
    throw ConfigError(c.source + ": key '" + key + "' is '" + path + "': " + why);
  };
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (create) {
    fs::create_directories(dir, ec);
    if (ec) fail("cannot create the directory '" + dir.string() + "' (" + ec.message() + ")");
  }
  const fs::path existing = create ? dir : nearest_existing(dir);
  if (!fs::is_directory(existing, ec)) fail("'" + existing.string() + "' is not a directory");
  if (::access(existing.c_str(), W_OK | X_OK) != 0) fail("the directory '" + existing.string() + "' is not writable");
  if (fs::is_directory(path, ec)) fail("that is a directory; give a file name");
}

}  // namespace

void prepare_output_paths(const RunConfig& c, bool create) {
  prepare(c, "output.file", c.output, create);
  prepare(c, "output.checkpoint", c.checkpoint, create);
}

}  // namespace repose

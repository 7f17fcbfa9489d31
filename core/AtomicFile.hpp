#pragma once
// Writes a file so that readers never see it half-written: write to PATH.tmp.PID, fsync, rename.
#include <functional>
#include <string>

namespace repose {

// `write` receives the temporary path; on any exception the temporary is removed and the old
// file (if any) is left untouched.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

}  // namespace repose

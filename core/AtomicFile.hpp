#pragma once
// Writes a file so that readers never see it half-written: write to PATH.tmp.PID, fsync, rename.
#include <functional>
#include <string>

namespace repose {

// `write` receives the temporary path; on any exception the temporary is removed and the old
// file (if any) is left untouched. Temporaries of the same path left by writers that no longer
// run (a killed run: SIGKILL leaves no chance to clean up) are removed first.
void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write);

}  // namespace repose

#pragma once
// A run finds out that it cannot write its output or its checkpoint before it spends any time,
// not when it first writes them (a checkpoint is first written at the end of a run).
#include "core/RunConfig.hpp"

namespace repose {

// The directories of output.file and output.checkpoint must accept files; missing ones are
// created when `create` (a run), only checked otherwise (--check). Throws ConfigError naming the
// key, the path and the reason.
void prepare_output_paths(const RunConfig& c, bool create);

}  // namespace repose

// Command-line flags for the FE solver's policy (fem::SolverOptions), shared
// by every command that runs the FE solver. They override what the problem
// or experiment file says.
#pragma once

#include <string>

#include "cli/commands.h"
#include "fem/solver_options.h"

namespace cosim::cli {

// If args[*i] is a solver flag, applies it (consuming its value: *i moves on)
// and returns true; throws std::invalid_argument naming the flag for a
// missing or bad value. Returns false for any other argument.
bool ParseSolverFlag(const Args& args, size_t* i, fem::SolverOptions* options);

// True if `arg` names a solver flag (which takes one value).
bool IsSolverFlag(const std::string& arg);
// Applies pairs (flag, value) in order to *options, then validates them;
// throws std::invalid_argument naming the flag or the field.
void ApplySolverFlags(const Args& pairs, fem::SolverOptions* options);

// The flags' help text (one per line, indented by two spaces).
const char* SolverFlagsHelp();

}  // namespace cosim::cli

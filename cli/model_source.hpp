// SPDX-License-Identifier: MIT
// The `<model>` argument of the frep commands: a .frep file, a built-in sample or part, or a
// part file on the library path, with its `-p name=value` overrides; and `frep parts`.
#pragma once

#include <string>
#include <vector>

#include "commands.hpp"
#include "frep/exchange/frep_reader.hpp"

namespace frep::cli {

/// Resolves `arg`, in this order: a path to a .frep file (it ends in .frep or names a file), a
/// built-in part (the samples among them, see 'frep parts'), a part file NAME.frep on the
/// library path. `overrides` are "name=value" texts (the value may be a constant expression).
/// Throws UsageError for an unknown model, a malformed override or one naming an unknown
/// parameter (the message lists the valid ones); frep::Error for a file that does not read or
/// parse, or a value out of its range. Nothing is built when it throws.
exchange::FrepFile resolve_model(const std::string& arg, const std::vector<std::string>& overrides);

/// `frep parts [--json]`: the built-in parts and the user's part files with their parameters.
int run_parts(Args& args);

}  // namespace frep::cli

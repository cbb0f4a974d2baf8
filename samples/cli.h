// patchlight's command line: one function per subcommand, registered on the CLI11 app.
//
// Error contract for every subcommand: bad user input prints one line on stderr naming the
// file, the line and what was expected, and the command returns 1 (2 for usage errors, which
// CLI11 reports); nothing is written to an output file that was not complete.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace patchlight {

/// A subcommand's body, run after parsing; returns the process exit status.
using CommandRunner = std::function<int()>;

CommandRunner AddRenderCommand(CLI::App& app);
CommandRunner AddEvalCommand(CLI::App& app);
CommandRunner AddInfoCommand(CLI::App& app);
CommandRunner AddStudyCommand(CLI::App& app);
CommandRunner AddMergeCommand(CLI::App& app);

/// Prints "patchlight: <message>" on stderr and returns 1.
int Fail(const std::string& message);

}  // namespace patchlight

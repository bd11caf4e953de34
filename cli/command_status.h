#pragma once
// The one place where a subfdc command's errors become its exit status and message.

#include <functional>
#include <ostream>
#include <string>

namespace subfdc::cli {

/// Runs `body`, one subfdc command (it returns the exit status of work that ran to its end),
/// and turns what it throws into an exit status and a message on `err` that begins
/// "subfdc <command>: ":
///   flags::UsageError, a bad flag or flag value: 2, with a hint to `subfdc <command> --help`;
///   api::RequestError, a request document or flags that break the API's rules: 2, its problems;
///   CsvError, an input table that cannot be read: 2;
///   std::invalid_argument, a rule of the libraries (a scenario, a detector, a campaign): 2;
///   any other std::exception, work that failed: 1, "failed: <what>".
/// subfdc (cli/main.cpp) and subfdc-mpi (cluster/) run every command through it.
int RunCommand(const std::string& command, std::ostream& err, const std::function<int()>& body);

}  // namespace subfdc::cli

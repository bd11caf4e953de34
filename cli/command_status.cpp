#include "cli/command_status.h"

#include <stdexcept>

#include "api/problem.h"
#include "cli/csv_table.h"
#include "flags/flag_reader.h"

namespace subfdc::cli {

int RunCommand(const std::string& command, std::ostream& err, const std::function<int()>& body) {
  const std::string name = "subfdc " + command;
  // flags::UsageError is an std::invalid_argument: it must come first to get its hint.
  try {
    return body();
  } catch (const flags::UsageError& e) {
    err << name << ": " << e.what() << "\n(see " << name << " --help)\n";
  } catch (const api::RequestError& e) {
    err << name << ": " << api::Describe(e.problems()) << '\n';
  } catch (const CsvError& e) {
    err << name << ": " << e.what() << '\n';
  } catch (const std::invalid_argument& e) {
    err << name << ": " << e.what() << '\n';
  } catch (const std::exception& e) {
    err << name << ": failed: " << e.what() << '\n';
    return 1;
  }
  return 2;
}

}  // namespace subfdc::cli

#include "sim/lapack_argument_error.h"

#include <cstddef>
#include <string_view>

namespace subfdc::sim::internal {
namespace {
thread_local std::optional<std::string> last_lapack_argument_error;
}  // namespace

std::optional<std::string> TakeLapackArgumentError() {
  std::optional<std::string> report;
  report.swap(last_lapack_argument_error);
  return report;
}

}  // namespace subfdc::sim::internal

// Fortran-callable XERBLA(SRNAME, INFO): SRNAME is blank-padded, its length is the hidden trailing
// argument. Returning (instead of STOP) is allowed: every caller sets INFO < 0 and returns next.
extern "C" void xerbla_(const char* routine_name, const int* argument_index,
                        std::size_t routine_name_length) {
  std::string_view name(routine_name, routine_name_length);
  while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
  subfdc::sim::internal::last_lapack_argument_error =
      "routine " + std::string(name) + ": argument " + std::to_string(*argument_index) +
      " has an illegal value";
}

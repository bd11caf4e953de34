#pragma once
// LAPACK / SLICOT report an illegal argument by calling XERBLA, whose reference version prints and
// STOPs the process, with exit status 0 (docs/design-notes.md#slicot). sim/ replaces it
// (lapack_argument_error.cpp) with one that records the report for the calling thread and returns,
// so the routine returns with INFO < 0 and the C++ caller throws. The replacement is process-wide:
// it also serves any other LAPACK user in the program.

#include <optional>
#include <string>

namespace subfdc::sim::internal {

/// The last XERBLA report on this thread ("routine SB02OD: argument 35 illegal"), and clears it.
std::optional<std::string> TakeLapackArgumentError();

}  // namespace subfdc::sim::internal

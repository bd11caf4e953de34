#pragma once
// Writing figures from the command line: size flags and PNG files.

#include <string>

#include "flags/flag_reader.h"
#include "render/figure_data.h"

namespace subfdc::cli {

/// If the current flag is --width-px, --height-px or --pixel-density, applies it and returns true.
bool ApplyRenderFlag(flags::FlagReader& reader, render::RenderOptions& options);
std::string RenderFlagsUsage();

}  // namespace subfdc::cli

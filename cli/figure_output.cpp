#include "cli/figure_output.h"

#include "experiment/csv_text.h"

namespace subfdc::cli {

bool ApplyRenderFlag(flags::FlagReader& r, render::RenderOptions& options) {
  if (r.flag() == "--width-px") {
    options.width_px = flags::ParseNumber<int>(r.flag(), r.Value());
  } else if (r.flag() == "--height-px") {
    options.height_px = flags::ParseNumber<int>(r.flag(), r.Value());
  } else if (r.flag() == "--pixel-density") {
    options.pixel_density = flags::ParseNumber<double>(r.flag(), r.Value());
  } else {
    return false;
  }
  return true;
}

std::string RenderFlagsUsage() {
  const render::RenderOptions defaults;
  return "Figures:\n  --width-px W --height-px H       image size (default " +
         std::to_string(defaults.width_px) + " x " + std::to_string(defaults.height_px) +
         ")\n  --pixel-density D                scale of text and lines (default " +
         experiment::FormatNumber(defaults.pixel_density) + "; 2 for high-DPI)\n";
}

}  // namespace subfdc::cli

#include "cli/figure_output.h"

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
  return R"(Figures:
  --width-px W --height-px H       image size (default 1200 x 800)
  --pixel-density D                scale of text and lines (default 1; 2 for high-DPI)
)";
}

}  // namespace subfdc::cli

#include "cli/render_flags.hpp"

namespace lasyn {

void add_render_overrides(CLI::App& command, RenderOverrides& o) {
  command.add_option("--width", o.width, "Picture width in pixels (even; default: the scene's)");
  command.add_option("--height", o.height, "Picture height in pixels (even)");
  command.add_option("--fps", o.fps, "Video frame rate")->check(CLI::Range(1.0, 240.0));
  command.add_option("--spp", o.spp, "Samples per pixel")->check(CLI::Range(1, 65536));
}

}  // namespace lasyn

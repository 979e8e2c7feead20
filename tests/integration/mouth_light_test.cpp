// Light in the open mouth: the default head with its jaw opened 1.5 cm through the rig, seen
// close up, rendered with today's direct light and ambient occlusion (0 bounces), with the
// default's one diffuse bounce on the mouth's materials, and as a many-bounce reference of the
// same frame by lasyn itself (8 bounces on every material, many samples, no denoiser). Over
// the pixels the region AOV calls the mouth, the bounce must bring the mean luminance and the
// picture much closer to the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "render/film/denoiser.hpp"
#include "render/film/tone_map.hpp"
#include "render/raytracer/renderer.hpp"
#include "rendering/avatar_animation.hpp"
#include "rendering/scene_setup.hpp"
#include "tests/integration/open_mouth_frame.hpp"

namespace lasyn {
namespace {

using namespace mouth_light;

constexpr int kReferenceSpp = 256;

class MouthLight : public ::testing::Test {
 protected:
  struct Finished {
    FrameBuffers buffers;
    Image8 image;
  };

  static void SetUpTestSuite() {
    const SceneDescription scene = parse_scene("{}", "the built-in scene", ".");
    avatar_ =
        new std::shared_ptr<const RiggedAvatar>(rig_scene_avatar(scene, "the built-in scene"));
    options_ = new RendererOptions(renderer_options(scene));
    // From the default camera's place, narrowed onto the mouth: 10 pixels per cm there.
    options_->camera.look_at = {0.0, -6.0, 10.0};
    options_->camera.vertical_fov_deg = 8.0;
    options_->width = 128;
    options_->height = 96;
    positions_ = new std::vector<Eigen::Vector3f>();
    (*avatar_)->rig.deform(jaw_open_frame(1.5), *positions_);
    reference_ = new Finished(render({8, IndirectMaterials::All}, kReferenceSpp, false));
    const AvatarMesh& mesh = (*avatar_)->mesh;
    region_ = new std::vector<bool>(mouth_pixels(reference_->buffers));
    inside_ = new std::vector<bool>(mouth_pixels(
        render({0, IndirectMaterials::Mouth}, 16, false, mouth_inside_regions(mesh)).buffers));
  }
  static void TearDownTestSuite() {
    delete inside_;
    delete region_;
    delete reference_;
    delete positions_;
    delete options_;
    delete avatar_;
  }

  // The open-mouth frame with `indirect`, denoised as the default settings do when `denoised`,
  // then tone mapped; its region AOV from `regions` (empty: the rig's).
  static Finished render(IndirectLight indirect, int spp, bool denoised,
                         std::vector<std::int8_t> regions = {}) {
    RendererOptions options = *options_;
    options.indirect = indirect;
    if (regions.empty()) regions = (*avatar_)->rig.vertex_regions();
    Renderer renderer(options, (*avatar_)->mesh, std::move(regions));
    renderer.set_positions(*positions_);
    Finished out{renderer.render(spp, 0).buffers, {}};
    if (denoised) out.buffers.beauty = denoise(out.buffers);
    out.image = tone_map(out.buffers.beauty, out.buffers.width, out.buffers.height, 0.0);
    return out;
  }

  // What a setting at the default 4 spp, denoised, gives over `mask`: mean luminance and PSNR
  // against the reference.
  struct Figures {
    double luminance, psnr;
  };
  static Figures figures(const Finished& frame, const std::vector<bool>& mask) {
    return {mean_luminance(frame.buffers, mask), masked_psnr(frame.image, reference_->image, mask)};
  }

  static std::shared_ptr<const RiggedAvatar>* avatar_;
  static RendererOptions* options_;
  static std::vector<Eigen::Vector3f>* positions_;
  static Finished* reference_;
  static std::vector<bool>* region_;  // the rig's mouth region: lips, skin around, inside
  static std::vector<bool>* inside_;  // teeth, gums, tongue, cavity
};
std::shared_ptr<const RiggedAvatar>* MouthLight::avatar_ = nullptr;
RendererOptions* MouthLight::options_ = nullptr;
std::vector<Eigen::Vector3f>* MouthLight::positions_ = nullptr;
MouthLight::Finished* MouthLight::reference_ = nullptr;
std::vector<bool>* MouthLight::region_ = nullptr;
std::vector<bool>* MouthLight::inside_ = nullptr;

TEST_F(MouthLight, OneBounceBringsTheMouthCloseToTheManyBounceReference) {
  const std::size_t region_pixels = std::count(region_->begin(), region_->end(), true);
  const std::size_t inside_pixels = std::count(inside_->begin(), inside_->end(), true);
  ASSERT_GT(inside_pixels, 300u);
  const Finished today = render({0, IndirectMaterials::Mouth}, 4, true);
  const Finished bounce = render({1, IndirectMaterials::Mouth}, 4, true);
  const double reference = mean_luminance(reference_->buffers, *inside_);
  const Figures dark = figures(today, *inside_), lit = figures(bounce, *inside_);
  const Figures dark_region = figures(today, *region_), lit_region = figures(bounce, *region_);
  std::printf(
      "inside the mouth (%zu pixels): mean luminance %.4f, %.4f with one bounce, %.4f in the "
      "reference; PSNR %.2f dB, %.2f dB with one bounce\n"
      "the mouth region (%zu pixels): mean luminance %.4f, %.4f, %.4f; PSNR %.2f dB, %.2f dB\n",
      inside_pixels, dark.luminance, lit.luminance, reference, dark.psnr, lit.psnr, region_pixels,
      dark_region.luminance, lit_region.luminance, mean_luminance(reference_->buffers, *region_),
      dark_region.psnr, lit_region.psnr);
  // Without bounces the inside of the mouth misses light the reference has...
  EXPECT_LT(dark.luminance, 0.95 * reference);
  // ... and one bounce makes up most of it.
  EXPECT_LT(std::abs(lit.luminance - reference), 0.5 * std::abs(dark.luminance - reference));
  EXPECT_GT(lit.psnr, dark.psnr + 0.5);
  EXPECT_GT(lit_region.psnr, dark_region.psnr + 0.5);
}

}  // namespace
}  // namespace lasyn

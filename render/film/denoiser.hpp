#pragma once

// Edge-avoiding à-trous denoiser for a frame rendered with few samples per pixel, guided by the
// first-hit albedo, normal and depth (Dammertz et al. 2010; the spatial filter of SVGF, Schied et
// al. 2017, without its temporal part).
//
// 1. Demodulate: irradiance E = beauty / max(albedo, albedo_floor) per channel, so that texture
//    is not blurred: it comes back untouched in step 4.
// 2. Estimate each pixel's noise variance of luminance l = 0.2126 R + 0.7152 G + 0.0722 B of E
//    from its (2 variance_radius + 1)^2 neighbourhood, weighted by the geometric stopping terms
//    below, so that the estimate does not mix surfaces.
// 3. `iterations` passes of the 5 x 5 B3-spline kernel h = (1, 4, 6, 4, 1) / 16 in each axis,
//    with holes: pass i takes the taps 2^i pixels apart. A tap q of pixel p weighs
//      h(q) * max(0, n_p . n_q)^sigma_normal
//           * exp(-|z_p - z_q| / (sigma_depth |grad z_p . (q - p)| + 1e-3 z_p)
//                 -|l_p - l_q| / (sigma_luminance sqrt(G3x3 * var_p) + 1e-10)),
//    where grad z is the screen-space depth gradient (per axis the smaller one-sided difference,
//    so a silhouette does not inflate it) and G3x3 a 3 x 3 binomial blur. The variance goes
//    through each pass as that of a weighted mean, var' = sum w^2 var_q / (sum w)^2, so later
//    (wider) passes stop at smaller luminance differences.
// 4. Remodulate by the same max(albedo, albedo_floor).
// Background pixels (depth +inf) are neither filtered nor used; they are returned as they are.
//
// Every pass reads the previous pass's buffers only and each pixel sums its taps in a fixed
// order, so the result is bit-identical for any thread count.
//
// Speed (640 x 480 in about 0.1 s on one core): the work covers only the rectangle around the
// foreground and, within each row, the span between its first and last foreground pixel; the
// guide data are float planes computed once; each tap runs over a whole row so that the compiler
// vectorises it, with exp and ln (for the normal term, exp(sigma_normal ln cos)) by short
// polynomials accurate to a few 1e-7, and each calling thread keeps its working buffers (about
// 70 bytes per pixel of that rectangle) for its next call, because faulting in fresh pages costs
// as much as the filtering.
//
// The noise estimate of step 2 sees gradients and texture of the irradiance as noise too; a
// per-pixel sample variance from the renderer would replace it.
#include <Eigen/Core>
#include <vector>

#include "render/film/frame_buffers.hpp"

namespace lasyn {

struct DenoiserOptions {
  int iterations = 5;          // à-trous passes, 0..10 (0: no filtering)
  float sigma_normal = 128;    // exponent on the normals' cosine
  float sigma_depth = 1;       // depth tolerance, in units of the locally predicted change
  float sigma_luminance = 4;   // luminance tolerance, in noise standard deviations
  int variance_radius = 3;     // half-width of the noise estimate's window, 1..8
  float albedo_floor = 0.01f;  // demodulation divides by max(albedo, albedo_floor)
  unsigned threads = 0;        // 0: one per core
};

// The denoised beauty, width * height pixels. Throws Error when a buffer's size is not
// width * height, a foreground pixel's beauty, albedo or normal is not finite, a depth is NaN or
// not positive, or a setting is out of range.
std::vector<Eigen::Vector3f> denoise(const FrameBuffers& frame,
                                     const DenoiserOptions& settings = {});

}  // namespace lasyn

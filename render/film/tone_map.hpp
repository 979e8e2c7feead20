#pragma once

// Tone mapping: linear radiance -> 8-bit sRGB picture.
//
// Each channel c of a pixel is scaled by the exposure, 2^exposure_stops, passed through a filmic
// curve and then through the sRGB transfer function, and rounded to the nearest of 0..255:
//
//   filmic(x)      = clamp(x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), 0, 1)
//                    (Narkowicz 2015's fit of the ACES RRT + sRGB ODT, without its optional 0.6
//                    pre-exposure: exposure_stops is the single knob; negative x counts as 0;
//                    it reaches 1, white, at x = 7.24)
//   srgb_encode(v) = 12.92 v                   for v <= 0.0031308
//                    1.055 v^(1/2.4) - 0.055   otherwise             (IEC 61966-2-1)
//   byte           = floor(255 srgb_encode(filmic(2^stops c)) + 0.5)
//
// The curve is applied per channel (not to luminance), so very bright colours desaturate
// towards white as film does. All arithmetic is in double on each value alone, so the result is
// deterministic and independent of the image around a pixel.
#include <Eigen/Core>
#include <vector>

#include "render/film/frame_buffers.hpp"

namespace lasyn {

double filmic(double linear);
double srgb_encode(double linear);   // [0, 1] -> [0, 1]; the sRGB OETF
double srgb_decode(double encoded);  // its inverse, [0, 1] -> [0, 1]

// `linear` holds width * height pixels, row-major from the top-left. Throws Error when the
// sizes disagree, a pixel is not finite or the exposure is not finite.
Image8 tone_map(const std::vector<Eigen::Vector3f>& linear, int width, int height,
                double exposure_stops);

}  // namespace lasyn

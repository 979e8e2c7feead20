#pragma once

// Full-reference quality of an 8-bit picture against a reference of the same size.
//
// PSNR over all 3 * width * height samples, peak 255:
//   MSE = mean((a - b)^2),  PSNR = 10 log10(255^2 / MSE) dB,  +inf when the pictures are equal.
//
// SSIM after Wang, Bovik, Sheikh & Simoncelli 2004, computed on each of R, G and B separately
// and averaged over the three channels (so chroma errors count too). In each channel, with
// Gaussian-weighted local statistics (11 x 11 window, sigma 1.5, weights summing to 1; no Bessel
// correction, as in the authors' reference code):
//   SSIM(x, y) = (2 mu_x mu_y + C1)(2 sigma_xy + C2) / ((mu_x^2 + mu_y^2 + C1)(sigma_x^2 +
//                sigma_y^2 + C2)),   C1 = (0.01 * 255)^2,  C2 = (0.03 * 255)^2,
// averaged over the window positions that lie wholly inside the picture ("valid" filtering,
// no padding), on the sample values 0..255 as they are (no down-sampling). 1 when equal.
#include "render/film/frame_buffers.hpp"

namespace lasyn {

// Both throw Error when the sizes differ or a buffer does not hold 3 * width * height bytes;
// ssim also when the picture is smaller than the 11 x 11 window.
double psnr(const Image8& image, const Image8& reference);
double ssim(const Image8& image, const Image8& reference);

}  // namespace lasyn

#pragma once

namespace lasyn {

// The pixel reconstruction filter: a separable Blackman-Harris window of radius 1.5 pixels,
//   w(d) = a0 - a1 cos(2 pi t) + a2 cos(4 pi t) - a3 cos(6 pi t),  t = d / (2 r) + 1/2,
// (a0, a1, a2, a3) = (0.35875, 0.48829, 0.14128, 0.01168), for |d| < r and 0 beyond; the
// weight of a sample at offset (dx, dy) from a pixel centre is w(dx) w(dy). It is close to a
// Gaussian of sigma ~0.4 px but reaches (almost) zero at the radius, so it does not blur like a
// wide Gaussian and has no negative lobes to ring at silhouettes.
inline constexpr float kFilterRadius = 1.5f;
float filter_weight(float offset);

}  // namespace lasyn

// How far one image is from another: the mean absolute 8-bit difference, the RMS difference
// with a reference's own noise taken out, and SSIM (Wang et al. 2004).
#pragma once

#include <array>
#include <span>

#include "render/render.h"

namespace radmesh {

/// Mean over pixels and channels of |a − b| in 8-bit levels. Throws std::invalid_argument if
/// the sizes differ.
double meanAbsoluteDifference(const Image& a, const Image& b);

/// The RMS difference of `image` from the true image that `reference` estimates, in 8-bit
/// levels: sqrt(max(0, mean((image − reference)² − σ²))) over pixels and channels, σ the
/// reference's per-pixel noise (pixelNoiseLevels). Why: E[(m − t)²] = (m − truth)² + σ² for a
/// reference t with independent noise σ, so the raw difference of a good mesh from a noisy
/// reference is mostly the reference's noise; this removes it on average. noise has one entry
/// per pixel. Throws std::invalid_argument on mismatched sizes.
double noiseCorrectedRmsDifference(const Image& image, const Image& reference, std::span<const std::array<double, 3>> noise);

/// The mean structural similarity of the two images' luma (Rec. 709 weights of the 8-bit sRGB
/// values, as SSIM is usually computed on encoded values): Wang, Bovik, Sheikh & Simoncelli
/// 2004, an 11 × 11 Gaussian window of σ = 1.5 pixels, C1 = (0.01·255)², C2 = (0.03·255)²,
/// averaged over the window positions that fit in the image. 1 for identical images; for two
/// constant images of luma x and y, (2xy + C1)/(x² + y² + C1). Throws std::invalid_argument if
/// the sizes differ or the image is smaller than the window.
double ssim(const Image& a, const Image& b);

}  // namespace radmesh

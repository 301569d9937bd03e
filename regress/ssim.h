// The structural similarity index (Wang, Bovik, Sheikh and Simoncelli, "Image quality
// assessment: from error visibility to structural similarity", IEEE TIP 13(4), 2004): a
// perceptual metric beside compare's per-channel errors. A moved sprite rim costs little SSIM;
// a lost texture or a changed contrast costs much, where the mean error cannot tell them apart.
#pragma once

#include "media/image.h"

namespace flurry::regress {

// Mean SSIM of the luma (BT.601) of a and b, which must have the same size: 1 for identical
// images, lower as structure differs (negative for inverted structure). 11x11 Gaussian windows
// (sigma 1.5) over every window that fits; an image under 11 px a side uses windows of its
// smaller side.
double ssim(const media::Image& a, const media::Image& b);

}  // namespace flurry::regress

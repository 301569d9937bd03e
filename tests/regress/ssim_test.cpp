// SSIM against values known in closed form.
#include "regress/ssim.h"

#include <gtest/gtest.h>

namespace flurry::regress {
namespace {

media::Image uniform(int w, int h, std::uint8_t v) {
  media::Image image(w, h);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = i % 4 == 3 ? 255 : v;
  return image;
}

media::Image checker(int w, int h, bool inverted) {
  media::Image image = uniform(w, h, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t v = ((x + y) % 2 == 0) != inverted ? 255 : 0;
      image.pixel(x, y)[0] = image.pixel(x, y)[1] = image.pixel(x, y)[2] = v;
    }
  return image;
}

// Rounding of 1e-12: the sums run over 121 weights of a window in doubles.
constexpr double kSumTolerance = 1e-12;

TEST(Ssim, IdenticalImagesAreOne) {
  const media::Image a = checker(40, 30, false);
  EXPECT_NEAR(ssim(a, a), 1.0, kSumTolerance);
}

// Two flat images have no variance: SSIM is the luminance term alone, (2 ab + C1) / (a^2 + b^2
// + C1) with C1 = (0.01 * 255)^2 = 6.5025; for 100 and 110 that is 22006.5025 / 22106.5025.
TEST(Ssim, FlatImagesGiveTheLuminanceTerm) {
  const double expected = (2 * 100.0 * 110 + 6.5025) / (100.0 * 100 + 110.0 * 110 + 6.5025);
  EXPECT_NEAR(ssim(uniform(32, 32, 100), uniform(32, 32, 110)), expected, kSumTolerance);
  EXPECT_NEAR(expected, 0.995476, 1e-6);
}

// A flat image against one of the same mean with contrast: luminance 1, structure C2 / (var +
// C2). A 0/255 checker has windowed variance ~127.5^2, so SSIM ~ 58.5225 / 16314.8, ~0.0036.
TEST(Ssim, LostContrastCostsNearlyEverything) {
  const double s = ssim(checker(32, 32, false), uniform(32, 32, 128));
  EXPECT_GT(s, 0);
  EXPECT_LT(s, 0.01);
}

// Inverted structure: the covariance is minus the variance, so SSIM is close to -1.
TEST(Ssim, InvertedStructureIsNearMinusOne) {
  EXPECT_LT(ssim(checker(32, 32, false), checker(32, 32, true)), -0.99);
}

TEST(Ssim, ImagesSmallerThanAWindowStillCompare) {
  EXPECT_NEAR(ssim(checker(4, 6, false), checker(4, 6, false)), 1.0, kSumTolerance);
  EXPECT_LT(ssim(checker(4, 6, false), checker(4, 6, true)), 0);
}

}  // namespace
}  // namespace flurry::regress

// The text, colour bar and heads-up line drawn on frames (annotation.hpp), on images made here.

#include "softplan/render/annotation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace softplan::render {
namespace {

Image blank(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  image.rgba.assign(static_cast<std::size_t>(width) * height * 4, 200);
  return image;
}

bool unchanged(const Image& image, int x, int y) {
  const Rgba8 p = image.at(x, y);
  return p.r == 200 && p.g == 200 && p.b == 200;
}

// Every pixel `draw` touched lies in its line's box: [x, x + advance] by
// [baseline - ascent, baseline + descent], with a pixel of slack for glyph overhang.
TEST(TextFace, TextStaysInItsBox) {
  Result<TextFace> face = TextFace::load(16);
  ASSERT_TRUE(face.ok()) << face.diagnostics().front().to_string();
  EXPECT_GT(face->advance("V/V0 0.916"), face->advance("V/V0"));
  EXPECT_GT(face->advance("a"), 0);
  EXPECT_GT(face->ascent(), 8);
  Image image = blank(200, 60);
  const int x = 20;
  const int baseline = 35;
  const std::string text = "t 3.90 s \u2192";
  face->draw(image, x, baseline, text, Rgb{0, 0, 0});
  int touched = 0;
  for (int py = 0; py < image.height; ++py) {
    for (int px = 0; px < image.width; ++px) {
      if (unchanged(image, px, py)) continue;
      ++touched;
      EXPECT_GE(px, x - 1);
      EXPECT_LE(px, x + face->advance(text) + 1);
      EXPECT_GE(py, baseline - face->ascent() - 1);
      EXPECT_LE(py, baseline + face->descent() + 1);
    }
  }
  EXPECT_GT(touched, 40) << "the glyphs were drawn";
  // Off the image: clipped, not written out of bounds (ASan would say).
  face->draw(image, 190, 5, "clipped at both edges", Rgb{0, 0, 0});
  face->draw(image, -50, 200, "below", Rgb{0, 0, 0});
}

TEST(TextFace, AMissingFontIsALocatedError) {
  const Result<TextFace> face = TextFace::load(16, "/nonexistent/font.ttf");
  ASSERT_FALSE(face.ok());
  EXPECT_EQ(face.diagnostics().front().where.file, "/nonexistent/font.ttf");
  EXPECT_NE(face.diagnostics().front().message.find("fonts-dejavu-core"), std::string::npos);
}

// The bar runs from the rest colour at its bottom to the limit colour at its top, and a dark
// notch marks the current strain at its height.
TEST(ColourBar, ScaleRunsFromRestToTheLimitAndMarksTheStrain) {
  Image image = blank(640, 480);
  const double limit = 0.5;
  draw_colour_bar(image, limit, 0.125, nullptr);
  const ColourBarBox box = colour_bar_box(640, 480);
  const int x = box.x + box.width - 2;  // right of where the notch is drawn
  const auto near = [](const Rgba8& p, const Rgb& c) {
    return std::abs(p.r - c.r * 255.0F) <= 2.0F && std::abs(p.g - c.g * 255.0F) <= 2.0F &&
           std::abs(p.b - c.b * 255.0F) <= 2.0F;
  };
  EXPECT_TRUE(near(image.at(x, box.y_top), strain_colour(limit, limit)));
  EXPECT_TRUE(near(image.at(x, box.y_top + box.height - 1), strain_colour(0.0, limit)));
  const int middle = box.y_top + box.height / 2;
  EXPECT_TRUE(near(image.at(x, middle), strain_colour(0.5 * limit, limit)) ||
              near(image.at(x, middle - 1), strain_colour(0.5 * limit, limit)));
  // 0.125 of 0.5 is a quarter of the way up.
  const int notch =
      box.y_top + box.height - 1 - static_cast<int>(std::lround(0.25 * (box.height - 1)));
  const Rgba8 mark = image.at(box.x - 2, notch);
  EXPECT_LT(mark.r + mark.g + mark.b, 150) << "a dark notch left of the bar";
  EXPECT_TRUE(unchanged(image, box.x - 2, notch - 10));
}

TEST(Hud, SaysWhatIsKnownAndLeavesOutTheRest) {
  FrameStatus planning;
  planning.volume_ratio = 0.9157;
  planning.max_strain = 0.0753;
  planning.replans = 1;
  planning.segment_from = 3;
  planning.segment_to = 4;
  EXPECT_EQ(hud_text(3.9, planning, 0.5),
            "t 3.90 s   V/V0 0.916   strain 0.075 / 0.5   replans 1   segment 3 \u2192 4");
  planning.returning = true;
  EXPECT_NE(hud_text(3.9, planning, 0.5).find("returning 3 \u2192 4"), std::string::npos);
  FrameStatus free_run;
  free_run.volume_ratio = 1.0;
  free_run.max_strain = 0.2;
  EXPECT_EQ(hud_text(0.0, free_run, 0.4), "t 0.00 s   V/V0 1.000   strain 0.200 / 0.4");
  EXPECT_EQ(hud_text(1.25, FrameStatus{}, 0.4), "t 1.25 s");
  // A volumetric body's line names its measure.
  EXPECT_EQ(hud_text(0.0, free_run, 0.4, StrainMeasure::kPrincipal),
            "t 0.00 s   V/V0 1.000   principal strain 0.200 / 0.4");
  EXPECT_STREQ(strain_title(StrainMeasure::kPrincipal), "principal strain");
  EXPECT_STREQ(strain_title(StrainMeasure::kSpring), "strain");
}

TEST(FrameAnnotator, WithoutAFontTheBarIsStillDrawnAndTheNoteSaysWhy) {
  const FrameAnnotator without(0.5, 480, "/nonexistent/font.ttf");
  EXPECT_NE(without.note().find("frames have no text"), std::string::npos) << without.note();
  Image image = blank(640, 480);
  without.annotate(image, 1.0, FrameStatus{});
  const ColourBarBox box = colour_bar_box(640, 480);
  EXPECT_FALSE(unchanged(image, box.x + 1, box.y_top + 5));
  EXPECT_TRUE(unchanged(image, 5, 5)) << "no heads-up band without a font";
  const FrameAnnotator with(0.5, 480);
  EXPECT_TRUE(with.note().empty()) << with.note();
  Image annotated = blank(640, 480);
  with.annotate(annotated, 1.0, FrameStatus{});
  EXPECT_FALSE(unchanged(annotated, 5, 5)) << "the heads-up band";
}

}  // namespace
}  // namespace softplan::render

#pragma once
// What a frame says besides the picture ("readable frames"): a strain colour bar with
// its scale — fixed to the scene's strain limit, so that 0.09 of a 0.5 limit reads as low — and
// a marker at the body's largest strain; and a heads-up line: simulated time, V/V0, max strain,
// replans, the segment being followed. Drawn on the CPU into the finished Image (after GL), text
// through FreeType with a TrueType font (Debian's fonts-dejavu-core by default).

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include "softplan/base/result.hpp"
#include "softplan/render/colormap.hpp"
#include "softplan/render/image.hpp"

namespace softplan::render {

// The state of the run at a frame, beyond its time and body; NaN / -1 where unknown (a free
// run has no replans or segment; a frame log written before these were logged has none).
struct FrameStatus {
  double volume_ratio = std::numeric_limits<double>::quiet_NaN();  // V / V0
  double max_strain = std::numeric_limits<double>::quiet_NaN();    // max (L − L0) / L0
  int replans = -1;
  int segment_from = -1;  // milestone ids of the segment being followed
  int segment_to = -1;
  bool returning = false;  // driving back to a milestone after a broken segment
  // s, the simulator's clock (where moving obstacles are: Renderer::set_time); < 0: unknown,
  // the frame's run-clock time is used.
  double world_time = -1.0;

  bool operator==(const FrameStatus&) const = default;
};

// A TrueType face at one pixel size. Move-only; not thread-safe (one per thread that draws).
class TextFace {
 public:
  // `path` empty: default_font_path(). Errors name the file and FreeType's reason.
  static Result<TextFace> load(int pixel_height, const std::string& path = {});
  TextFace(TextFace&&) noexcept;
  TextFace& operator=(TextFace&&) noexcept;
  TextFace(const TextFace&) = delete;
  TextFace& operator=(const TextFace&) = delete;
  ~TextFace();

  // Width in pixels of `utf8` drawn on one line.
  [[nodiscard]] int advance(std::string_view utf8) const;
  [[nodiscard]] int ascent() const;   // pixels above the baseline
  [[nodiscard]] int descent() const;  // pixels below it (positive)
  // Draws `utf8` with its baseline at row `baseline`, starting at column `x`, blending the glyphs'
  // coverage over what is there; clipped to the image.
  void draw(Image& image, int x, int baseline, std::string_view utf8, Rgb colour) const;

 private:
  struct Impl;
  explicit TextFace(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// $SOFTPLAN_FONT when set, else DejaVu Sans from fonts-dejavu-core.
[[nodiscard]] std::string default_font_path();

// Where the bar goes: a column at the right edge, the middle 60 % of the height.
struct ColourBarBox {
  int x = 0;
  int y_top = 0;
  int width = 0;
  int height = 0;
};
[[nodiscard]] ColourBarBox colour_bar_box(int image_width, int image_height);

// The bar, bottom (rest) to top (the limit), its ticks at 0, limit/2 and the limit with labels
// (when `text` is given), and a marker at `current_strain` (skipped when NaN).
// The title says what is measured: "strain", or "principal strain" for a volumetric body.
void draw_colour_bar(Image& image, double strain_limit, double current_strain, const TextFace* text,
                     StrainMeasure measure = StrainMeasure::kSpring);

// "t 3.90 s   V/V0 0.916   strain 0.075 / 0.5   replans 0   segment 3 → 4" on a light band at
// the top of the image ("principal strain 0.075 / 0.5" for a volumetric body); the parts that are
// unknown are left out.
[[nodiscard]] std::string hud_text(double time, const FrameStatus& status, double strain_limit,
                                   StrainMeasure measure = StrainMeasure::kSpring);
void draw_hud(Image& image, double time, const FrameStatus& status, double strain_limit,
              const TextFace& text, StrainMeasure measure = StrainMeasure::kSpring);

// Both, with a font sized to the image (a line is about 1/32 of its height, at least 11 px).
// Made once per recording; annotate() is what the recorder's worker calls on every frame.
class FrameAnnotator {
 public:
  // The font may fail to load: then only the bar (without labels) is drawn, and note() says why.
  FrameAnnotator(double strain_limit, int image_height, const std::string& font_path = {},
                 StrainMeasure measure = StrainMeasure::kSpring);
  void annotate(Image& image, double time, const FrameStatus& status) const;
  [[nodiscard]] const std::string& note() const { return note_; }

 private:
  double strain_limit_;
  StrainMeasure measure_ = StrainMeasure::kSpring;
  std::unique_ptr<TextFace> text_;
  std::string note_;
};

}  // namespace softplan::render

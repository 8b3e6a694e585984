// Colour bar, heads-up line and their text (annotation.hpp). FreeType renders each glyph to an
// 8-bit coverage bitmap, blended over the frame: no GL involved, so both GL backends and the
// log replay annotate alike.

#include "softplan/render/annotation.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace softplan::render {
namespace {

// Code points of a UTF-8 string; a malformed byte stands for itself (never a crash).
std::vector<char32_t> code_points(std::string_view utf8) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < utf8.size();) {
    const auto c = static_cast<unsigned char>(utf8[i]);
    const int length = c < 0x80           ? 1
                       : (c >> 5) == 0x6  ? 2
                       : (c >> 4) == 0xE  ? 3
                       : (c >> 3) == 0x1E ? 4
                                          : 1;
    if (length == 1 || i + length > utf8.size()) {
      out.push_back(c);
      ++i;
      continue;
    }
    char32_t cp = c & (0xFF >> (length + 1));
    for (int k = 1; k < length; ++k)
      cp = (cp << 6) | (static_cast<unsigned char>(utf8[i + k]) & 0x3F);
    out.push_back(cp);
    i += static_cast<std::size_t>(length);
  }
  return out;
}

void blend(Image& image, int x, int y, Rgb colour, float alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || alpha <= 0.0F) return;
  std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(y) * image.width + x) * 4];
  const float a = std::min(alpha, 1.0F);
  const auto mix = [a](std::uint8_t under, float over) {
    return static_cast<std::uint8_t>(std::lround(under * (1.0F - a) + over * 255.0F * a));
  };
  p[0] = mix(p[0], colour.r);
  p[1] = mix(p[1], colour.g);
  p[2] = mix(p[2], colour.b);
}

void fill(Image& image, int x0, int y0, int x1, int y1, Rgb colour, float alpha) {
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x)
      blend(image, x, y, colour, alpha);
}

// `value` with `decimals` after the point ("%.*f"), or in the shortest of 3 significant digits.
std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}
std::string short_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

constexpr Rgb kInk{0.12F, 0.12F, 0.14F};
constexpr Rgb kPaper{1.0F, 1.0F, 1.0F};

}  // namespace

struct TextFace::Impl {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Impl() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

TextFace::TextFace(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TextFace::TextFace(TextFace&&) noexcept = default;
TextFace& TextFace::operator=(TextFace&&) noexcept = default;
TextFace::~TextFace() = default;

std::string default_font_path() {
  if (const char* env = std::getenv("SOFTPLAN_FONT"); env != nullptr && *env != '\0') return env;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

Result<TextFace> TextFace::load(int pixel_height, const std::string& path) {
  const std::string file = path.empty() ? default_font_path() : path;
  const SourceLocation where{file, 0, 0};
  auto impl = std::make_unique<Impl>();
  if (FT_Init_FreeType(&impl->library) != 0) return make_error(where, "", "FreeType did not start");
  if (FT_New_Face(impl->library, file.c_str(), 0, &impl->face) != 0)
    return make_error(where, "",
                      "cannot load the font (Debian: apt-get install fonts-dejavu-core, or set "
                      "SOFTPLAN_FONT to a .ttf file)");
  if (FT_Set_Pixel_Sizes(impl->face, 0, static_cast<FT_UInt>(std::clamp(pixel_height, 4, 512))) !=
      0)
    return make_error(where, "", "the font has no size of " + std::to_string(pixel_height) + " px");
  return TextFace(std::move(impl));
}

int TextFace::ascent() const { return static_cast<int>(impl_->face->size->metrics.ascender >> 6); }
int TextFace::descent() const {
  return static_cast<int>(-(impl_->face->size->metrics.descender >> 6));
}

int TextFace::advance(std::string_view utf8) const {
  long total = 0;
  for (const char32_t cp : code_points(utf8)) {
    if (FT_Load_Char(impl_->face, cp, FT_LOAD_DEFAULT) == 0) total += impl_->face->glyph->advance.x;
  }
  return static_cast<int>(total >> 6);
}

void TextFace::draw(Image& image, int x, int baseline, std::string_view utf8, Rgb colour) const {
  long pen = static_cast<long>(x) << 6;
  for (const char32_t cp : code_points(utf8)) {
    // Outlines rendered to 8-bit coverage only: embedded 1-bit or colour bitmaps have other
    // layouts (a 1-bit row is width/8 bytes), and reading them as grey would read past the row.
    if (FT_Load_Char(impl_->face, cp, FT_LOAD_RENDER | FT_LOAD_NO_BITMAP | FT_LOAD_TARGET_NORMAL) !=
        0)
      continue;
    const FT_GlyphSlot glyph = impl_->face->glyph;
    const FT_Bitmap& bitmap = glyph->bitmap;
    if (bitmap.pixel_mode != FT_PIXEL_MODE_GRAY || bitmap.buffer == nullptr) {
      pen += glyph->advance.x;
      continue;
    }
    const auto pitch = static_cast<unsigned>(std::abs(bitmap.pitch));
    const int left = static_cast<int>(pen >> 6) + glyph->bitmap_left;
    const int top = baseline - glyph->bitmap_top;
    for (unsigned row = 0; row < bitmap.rows; ++row) {
      // A negative pitch stores the rows bottom-up.
      const unsigned stored = bitmap.pitch < 0 ? bitmap.rows - 1 - row : row;
      for (unsigned column = 0; column < bitmap.width; ++column) {
        const std::uint8_t coverage = bitmap.buffer[stored * pitch + column];
        blend(image, left + static_cast<int>(column), top + static_cast<int>(row), colour,
              static_cast<float>(coverage) / 255.0F);
      }
    }
    pen += glyph->advance.x;
  }
}

ColourBarBox colour_bar_box(int image_width, int image_height) {
  ColourBarBox box;
  box.width = std::max(4, image_width / 48);
  box.height = std::max(8, image_height * 6 / 10);
  box.x = image_width - box.width - std::max(4, image_width / 12);
  box.y_top = (image_height - box.height) / 2;
  return box;
}

void draw_colour_bar(Image& image, double strain_limit, double current_strain, const TextFace* text,
                     StrainMeasure measure) {
  const ColourBarBox box = colour_bar_box(image.width, image.height);
  const int bottom = box.y_top + box.height;  // one past the last row
  // A white border so the bar reads on any background.
  fill(image, box.x - 1, box.y_top - 1, box.x + box.width + 1, bottom + 1, kPaper, 1.0F);
  for (int y = box.y_top; y < bottom; ++y) {
    // Row `bottom - 1` is strain 0, row `box.y_top` the limit.
    const double s = static_cast<double>(bottom - 1 - y) / std::max(1, box.height - 1);
    fill(image, box.x, y, box.x + box.width, y + 1, strain_colour(s * strain_limit, strain_limit),
         1.0F);
  }
  if (std::isfinite(current_strain)) {
    const double s = std::clamp(current_strain / strain_limit, 0.0, 1.0);
    const int y = bottom - 1 - static_cast<int>(std::lround(s * (box.height - 1)));
    // A dark notch through the bar and a little past its left side: where the body is now.
    fill(image, box.x - box.width / 2 - 2, y - 1, box.x + box.width + 1, y + 2, kInk, 1.0F);
  }
  if (text == nullptr) return;
  const int label_x = box.x + box.width + 3;
  const auto tick = [&](double fraction, const std::string& label) {
    const int y = bottom - 1 - static_cast<int>(std::lround(fraction * (box.height - 1)));
    fill(image, box.x + box.width, y, box.x + box.width + 2, y + 1, kInk, 1.0F);
    text->draw(image, label_x, y + text->ascent() / 2, label, kInk);
  };
  tick(0.0, "0");
  tick(0.5, short_number(0.5 * strain_limit));
  tick(1.0, short_number(strain_limit));
  const std::string title = strain_title(measure);
  text->draw(image, box.x + box.width / 2 - text->advance(title) / 2,
             box.y_top - text->descent() - 4, title, kInk);
}

std::string hud_text(double time, const FrameStatus& status, double strain_limit,
                     StrainMeasure measure) {
  std::string line = "t " + fixed(time, 2) + " s";
  if (std::isfinite(status.volume_ratio)) line += "   V/V0 " + fixed(status.volume_ratio, 3);
  if (std::isfinite(status.max_strain))
    line += std::string("   ") + strain_title(measure) + " " + fixed(status.max_strain, 3) + " / " +
            short_number(strain_limit);
  if (status.replans >= 0) line += "   replans " + std::to_string(status.replans);
  if (status.segment_from >= 0 && status.segment_to >= 0)
    line += std::string(status.returning ? "   returning " : "   segment ") +
            std::to_string(status.segment_from) + " \u2192 " + std::to_string(status.segment_to);
  return line;
}

void draw_hud(Image& image, double time, const FrameStatus& status, double strain_limit,
              const TextFace& text, StrainMeasure measure) {
  const std::string line = hud_text(time, status, strain_limit, measure);
  const int margin = std::max(3, text.ascent() / 3);
  const int band = text.ascent() + text.descent() + 2 * margin;
  fill(image, 0, 0, std::min(image.width, text.advance(line) + 3 * margin), band, kPaper, 0.75F);
  text.draw(image, margin, margin + text.ascent(), line, kInk);
}

FrameAnnotator::FrameAnnotator(double strain_limit, int image_height, const std::string& font_path,
                               StrainMeasure measure)
    : strain_limit_(strain_limit > 0.0 ? strain_limit : 1.0), measure_(measure) {
  Result<TextFace> face = TextFace::load(std::max(11, image_height / 32), font_path);
  if (face.ok()) {
    text_ = std::make_unique<TextFace>(std::move(face).value());
  } else {
    note_ = "frames have no text: " + face.diagnostics().front().to_string();
  }
}

void FrameAnnotator::annotate(Image& image, double time, const FrameStatus& status) const {
  draw_colour_bar(image, strain_limit_, status.max_strain, text_.get(), measure_);
  if (text_) draw_hud(image, time, status, strain_limit_, *text_, measure_);
}

}  // namespace softplan::render

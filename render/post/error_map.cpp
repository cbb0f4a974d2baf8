// The error heat map: angles to turbo colours (render/post/turbo_table.h), and the labelled colour
// bar in its strip, whose text OpenImageIO draws through patchlight's module
// (render/io/oiio_module.h).
#include "render/post/error_map.h"

#include "render/io/oiio_module.h"
#include "render/post/turbo_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace patchlight {
namespace {

constexpr int kTableSize = 256;
constexpr const char* kFont = "DejaVuSans";
// Text is shrunk down to this size to stay inside the strip; a line still too wide is left out.
constexpr int kMinFont = 6;

// sRGB decoding (IEC 61966-2-1): c ≤ 0.04045 ? c/12.92 : ((c + 0.055)/1.055)^2.4.
float SrgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// Google's turbo at t = i/255 (render/post/turbo_table.h, sRGB-encoded), decoded to linear.
// Built once, on first use (thread-safe static initialization).
const std::array<glm::vec3, kTableSize>& TurboTable() {
  static_assert(detail::kTurboEntries == kTableSize);
  static const std::array<glm::vec3, kTableSize> table = [] {
    std::array<glm::vec3, kTableSize> t{};
    for (int i = 0; i < kTableSize; ++i) {
      const auto& rgb = detail::kTurboSrgb[size_t(i)];
      t[i] = glm::vec3(SrgbToLinear(rgb[0]), SrgbToLinear(rgb[1]), SrgbToLinear(rgb[2]));
    }
    return t;
  }();
  return table;
}

// Fills the rectangle [x0,x1)×[y0,y1) (clipped) with a premultiplied colour "over" the image.
void FillOver(Image& image, int x0, int y0, int x1, int y1, glm::vec3 colour, float alpha) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width), y1 = std::min(y1, image.height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      float* p = image.Pixel(x, y);
      for (int c = 0; c < 3; ++c) p[c] = alpha * colour[c] + (1.0f - alpha) * p[c];
      p[3] = alpha + (1.0f - alpha) * p[3];
    }
  }
}

// Where the colour bar's parts go in a width × height image: a function of the size and the
// number of caption lines only, so the panel's rectangle is known without measuring any text.
// Across the strip, from the right edge: [pad | pad bar tick pad/2 labels pad] = the panel.
struct BarLayout {
  int font = 0, captionFont = 0, pad = 0, barW = 0, barH = 0, tickLen = 0;
  int strip = 0;  // 0: no bar
  PixelRect panel;
  int barX0 = 0, barX1 = 0, barY0 = 0, barY1 = 0;
};

BarLayout LayoutBar(int w, int h, size_t captionLines) {
  BarLayout b;
  if (w < 32 || h < 32) return b;  // no room for a legible bar
  b.font = std::clamp(h / 34, 9, 24);
  b.pad = std::max(3, b.font / 3);
  b.barW = std::max(6, b.font * 3 / 4);
  b.barH = std::max(16, h * 2 / 5);
  b.tickLen = std::max(3, b.barW / 2);
  b.captionFont = std::max(8, b.font * 4 / 5);
  // Tick labels get 4 em: "0.025", "1e+03" and "180" are 2.9–3.4 em in DejaVuSans.
  const int labelBudget = 4 * b.font;
  const int strip = 2 * b.pad + b.barW + b.tickLen + b.pad / 2 + labelBudget + b.pad;
  if (3 * strip > w) return b;  // the model would get less than the middle third
  b.strip = strip;
  const int lines = int(captionLines);
  const int captionH = lines > 0 ? lines * b.captionFont + (lines - 1) * (b.pad / 2) + b.pad : 0;
  // Title, room for the top label's half height, the bar, the bottom label's half, caption.
  const int panelH =
      b.pad + b.font + 2 * b.pad + b.font / 2 + b.barH + b.font / 2 + captionH + b.pad;
  b.panel.x0 = w - strip;
  b.panel.x1 = w - b.pad;
  b.panel.y1 = h - b.pad;
  b.panel.y0 = std::max(0, b.panel.y1 - panelH);
  b.barX1 = b.panel.x1 - b.pad;
  b.barX0 = b.barX1 - b.barW;
  b.barY0 = b.panel.y0 + b.pad + b.font + 2 * b.pad + b.font / 2;
  b.barY1 = std::min(b.barY0 + b.barH, b.panel.y1 - b.pad);
  return b;
}

}  // namespace

int ErrorColorBarStripWidth(int width, int height) {
  return LayoutBar(width, height, 0).strip;
}

PixelRect ErrorColorBarPanel(int width, int height, size_t captionLines) {
  return LayoutBar(width, height, captionLines).panel;
}

std::vector<std::string> ErrorCaption(const RenderOptions& options) {
  for (const auto& external : options.externalMeshes)
    if (external) return {"normal error:", external->Label()};
  return {"normal error:", std::string(NormalMethodName(options.meshNormals)) + ", level " +
                               std::to_string(options.meshLevel)};
}

ErrorScale MakeErrorScale(double maxVisible, double fixedMax, bool log) {
  ErrorScale s;
  s.log = log;
  s.maxDegrees = fixedMax > 0.0                                    ? fixedMax
                 : (maxVisible > 0.0 && std::isfinite(maxVisible)) ? maxVisible
                                                                   : 1.0;
  s.minDegrees = log ? s.maxDegrees / std::pow(10.0, kLogDecades) : 0.0;
  return s;
}

double ErrorScalePosition(const ErrorScale& s, double degrees) {
  if (!(degrees > 0.0)) return 0.0;  // also NaN
  double t = 0.0;
  if (s.log) {
    if (degrees <= s.minDegrees) return 0.0;
    t = std::log10(degrees / s.minDegrees) / std::log10(s.maxDegrees / s.minDegrees);
  } else {
    t = degrees / s.maxDegrees;
  }
  return std::clamp(t, 0.0, 1.0);
}

glm::vec3 ErrorColour(double t) {
  const auto& table = TurboTable();
  const double x = std::clamp(t, 0.0, 1.0) * (kTableSize - 1);
  const int i = std::min(int(x), kTableSize - 2);
  const float f = float(x - i);
  return table[i] + f * (table[i + 1] - table[i]);
}

void ApplyErrorMap(Image& image, const ErrorScale& scale) {
  for (size_t p = 0; p < image.rgba.size(); p += 4) {
    const float alpha = image.rgba[p + 3];
    if (!(alpha > 0.0f)) {
      image.rgba[p] = image.rgba[p + 1] = image.rgba[p + 2] = 0.0f;
      continue;
    }
    // The film filtered angle·coverage: un-premultiply to get the angle back.
    const double degrees = image.rgba[p] / alpha;
    const glm::vec3 c = ErrorColour(ErrorScalePosition(scale, degrees));
    for (int k = 0; k < 3; ++k) image.rgba[p + k] = c[k] * alpha;
  }
}

std::vector<double> ErrorScaleTicks(const ErrorScale& s) {
  std::vector<double> ticks;
  if (s.log) {
    // Decades, plus an end whose label would not crowd a decade's (1/8 of the bar apart).
    const double span = std::log10(s.maxDegrees / s.minDegrees);
    auto apart = [&](double a, double b) { return std::abs(std::log10(a / b)) > span / 8; };
    std::vector<double> decades;
    for (double e = std::ceil(std::log10(s.minDegrees) - 1e-9);
         std::pow(10.0, e) <= s.maxDegrees * (1 + 1e-9); ++e)
      decades.push_back(std::pow(10.0, e));
    if (decades.empty() || apart(decades.front(), s.minDegrees)) ticks.push_back(s.minDegrees);
    ticks.insert(ticks.end(), decades.begin(), decades.end());
    if (decades.empty() || apart(decades.back(), s.maxDegrees)) ticks.push_back(s.maxDegrees);
    return ticks;
  }
  // A round step giving 4 to 7 ticks: the largest of 1, 2, 5 × 10^k with max/step ≥ 4.
  const double raw = s.maxDegrees / 4.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  double step = decade;
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * decade <= raw) {
      step = m * decade;
      break;
    }
  }
  for (int k = 0; k * step <= s.maxDegrees * (1 + 1e-9); ++k) ticks.push_back(k * step);
  return ticks;
}

std::string FormatDegrees(double degrees, double step) {
  char text[32];
  if (degrees == 0.0) return "0";
  if (step > 0.0) {
    // A linear tick: step = m·10^k (m = 1, 2, 5) needs max(0, −k) decimals (0.25 → 2, 5 → 0).
    const int digits = std::clamp(-int(std::floor(std::log10(step) + 1e-9)), 0, 6);
    std::snprintf(text, sizeof text, "%.*f", digits, degrees);
  } else {
    std::snprintf(text, sizeof text, "%.3g", degrees);  // a log tick: 3 significant digits
  }
  return text;
}

bool DrawErrorColorBar(Image& image, const ErrorScale& scale, std::span<const std::string> caption,
                       std::string* error) {
  const BarLayout b = LayoutBar(image.width, image.height, caption.size());
  if (b.strip == 0) return true;  // no room for a legible bar: leave the heat map alone

  // The text needs OpenImageIO: load its module first, so a failure leaves the image alone.
  std::string why;
  const OiioModule* oiio = LoadOiioModule(&why);
  if (!oiio) {
    if (error) *error = "colour bar: its text needs " + why;
    return false;
  }
  bool fontOk = true;
  auto textWidth = [&](const std::string& s, int size) {
    int width = 0, height = 0;
    if (!oiio->TextSize(s, size, kFont, &width, &height)) fontOk = false;
    return width;
  };
  // The largest size ≤ `size` at which `s` is at most `room` wide; 0 if none down to kMinFont.
  auto fit = [&](const std::string& s, int size, int room) {
    for (; size >= kMinFont; --size)
      if (textWidth(s, size) <= room) return size;
    return 0;
  };
  // Tick labels, one size for all, fitted to the room left of the ticks.
  const std::vector<double> ticks = ErrorScaleTicks(scale);
  const double step = scale.log ? 0.0 : (ticks.size() > 1 ? ticks[1] - ticks[0] : 0.0);
  std::vector<std::string> labels;
  for (double t : ticks) labels.push_back(FormatDegrees(t, step));
  const int labelRight = b.barX0 - b.tickLen - b.pad / 2;
  const int labelRoom = labelRight - (b.panel.x0 + b.pad);
  int labelFont = b.font;
  for (; labelFont >= kMinFont; --labelFont) {
    int widest = 0;
    for (const std::string& l : labels) widest = std::max(widest, textWidth(l, labelFont));
    if (widest <= labelRoom) break;
  }
  // Degrees in words: DejaVuSans has "°", but OpenImageIO 2.4 draws it like a zero.
  const std::string title = scale.log ? "error, deg (log)" : "error, deg";
  const int textRoom = b.barX1 - (b.panel.x0 + b.pad);
  const int titleFont = fit(title, b.font, textRoom);
  std::vector<int> captionFonts;
  for (const std::string& line : caption)
    captionFonts.push_back(fit(line, b.captionFont, textRoom));
  if (!fontOk) {
    if (error)
      *error =
          std::string("colour bar: cannot load the font ") + kFont + " (install fonts-dejavu-core)";
    return false;
  }

  const PixelRect& p = b.panel;
  FillOver(image, p.x0, p.y0, p.x1, p.y1, glm::vec3(0.04f), 0.8f);
  // The gradient, top = the maximum; every row is the colour of its position along the map.
  const int barH = b.barY1 - b.barY0;
  for (int y = b.barY0; y < b.barY1; ++y) {
    const double t = 1.0 - (y + 0.5 - b.barY0) / barH;
    FillOver(image, b.barX0, y, b.barX1, y + 1, ErrorColour(t), 1.0f);
  }

  const float white[4] = {0.92f, 0.92f, 0.92f, 1.0f};
  bool ok = true;
  std::string textError;
  auto text = [&](int x, int y, const std::string& s, int size, TextAlignX ax, TextAlignY ay) {
    if (size == 0) return;  // does not fit the strip at any legible size
    std::string e;
    if (!oiio->DrawText(image, x, y, s, size, kFont, white, ax, ay, &e)) {
      ok = false;
      if (textError.empty()) textError = e;
    }
  };
  using AX = TextAlignX;
  using AY = TextAlignY;
  text(b.barX1, p.y0 + b.pad, title, titleFont, AX::Right, AY::Top);
  for (size_t i = 0; i < ticks.size(); ++i) {
    const double t = ErrorScalePosition(scale, ticks[i]);
    const int y = std::clamp(int(std::lround(b.barY1 - t * barH)), b.barY0, b.barY1 - 1);
    FillOver(image, b.barX0 - b.tickLen, y, b.barX0, y + 1, glm::vec3(0.92f), 1.0f);
    text(labelRight, y, labels[i], labelFont >= kMinFont ? labelFont : 0, AX::Right, AY::Center);
  }
  int y = b.barY1 + b.font / 2 + b.pad;
  for (size_t i = 0; i < caption.size(); ++i) {
    text(b.barX1, y, caption[i], captionFonts[i], AX::Right, AY::Top);
    y += b.captionFont + b.pad / 2;
  }
  if (!ok && error) *error = "colour bar: " + textError;
  return ok;
}

bool ColourErrorRender(const RenderOptions& options, RenderResult* result, std::string* error) {
  const ErrorScale scale =
      MakeErrorScale(result->stats.maxErrorDegrees, options.maxErrorDegrees, options.errorLogScale);
  ApplyErrorMap(result->image, scale);
  if (!options.errorColorBar) return true;
  return DrawErrorColorBar(result->image, scale, ErrorCaption(options), error);
}

}  // namespace patchlight

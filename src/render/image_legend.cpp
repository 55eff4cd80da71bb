// ImageLegend: the key of a picture (see the header).
#include "pcl_vote3deep/render/image_legend.h"

#include <algorithm>

namespace pcl_vote3deep {

void drawLegend(RgbImage& image, const std::vector<LegendEntry>& entries, int scale) {
  if (entries.empty()) return;
  scale = std::max(scale, 1);
  const int line_h = 10 * scale, pad = 4 * scale, sample_w = 12 * scale;
  std::size_t longest = 0;
  for (const LegendEntry& e : entries) longest = std::max(longest, e.text.size());
  const int box_w = pad * 3 + sample_w + static_cast<int>(longest) * 6 * scale;
  const int box_h = pad * 2 + line_h * static_cast<int>(entries.size());
  const int x0 = 0, y0 = std::max(0, image.height() - box_h);
  image.fillRect(x0, y0, x0 + box_w - 1, image.height() - 1, Rgb{20, 20, 20});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const int top = y0 + pad + static_cast<int>(i) * line_h;
    const int sx = x0 + pad, mid = top + 3 * scale;
    switch (e.style) {
      case LegendEntry::Style::kSwatch:
        image.fillRect(sx, top, sx + sample_w - 1, top + 7 * scale - 1, e.colour);
        break;
      case LegendEntry::Style::kThinLine:
        image.drawLine(sx, mid, sx + sample_w - 1, mid, e.colour, 1);
        break;
      case LegendEntry::Style::kThickLine:
        image.drawLine(sx, mid, sx + sample_w - 1, mid, e.colour, 3);
        break;
      case LegendEntry::Style::kOutline:
        image.drawLine(sx, top, sx + sample_w - 1, top, e.colour, 1);
        image.drawLine(sx + sample_w - 1, top, sx + sample_w - 1, top + 7 * scale - 1, e.colour, 1);
        image.drawLine(sx + sample_w - 1, top + 7 * scale - 1, sx, top + 7 * scale - 1, e.colour,
                       1);
        image.drawLine(sx, top + 7 * scale - 1, sx, top, e.colour, 1);
        break;
    }
    image.drawText(sx + sample_w + pad, top, e.text, Rgb{235, 235, 235}, scale);
  }
}

}  // namespace pcl_vote3deep

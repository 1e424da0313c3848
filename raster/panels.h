// Labelled panels: several images of the same size side by side in one image, each with a caption
// in its top-left corner (stb_easy_font's bitmap font). Used by `--compare-shading` and the
// shading example to put modes next to each other.
#pragma once

#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "raster/image.h"

namespace baryon::raster {

// Draws `text` with its top-left corner at (x, y), each font pixel `scale` image pixels wide,
// on a dark backing box so that it reads over any picture. Clipped to the image.
void draw_label(Image& image, int x, int y, const std::string& text, int scale = 2,
                const glm::vec3& color = glm::vec3(1.0f));

// Panels (all the same size) in rows of `columns`, separated by a `gap`-pixel border of
// `border` colour, with labels[i] drawn on panels[i] (an empty label draws nothing; when one is
// too long for its panel at the usual size, all are drawn at half the size).
// Throws baryon::Error when the panels differ in size or there are none.
Image compose_panels(const std::vector<Image>& panels, const std::vector<std::string>& labels,
                     int columns, int gap = 2, const glm::vec3& border = glm::vec3(0.0f));

}  // namespace baryon::raster

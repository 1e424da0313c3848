// Surface description shared by every shading mode: the base colour (multiplied by per-vertex
// colours) and the Blinn-Phong specular term.
#pragma once

#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <vector>

#include "raster/texture.h"

namespace baryon::raster {

struct Material {
    std::string name = "default";
    glm::vec3 base_color{0.8f, 0.8f, 0.8f};
    float specular = 0.25f;   // strength of the white Blinn-Phong highlight
    float shininess = 32.0f;  // Blinn-Phong exponent
    // Drawn as base colour x vertex colour in every lit mode, never lit (helper geometry).
    bool unlit = false;
    // Multiplies base colour x vertex colour, sampled at the triangle's texture coordinates.
    TextureBinding base_color_texture;
};

// Values a user forces onto every material of a scene (the CLI's --color, --specular,
// --shininess).
struct MaterialOverrides {
    std::optional<glm::vec3> base_color;
    std::optional<float> specular, shininess;

    void apply(std::vector<Material>& materials) const {
        if (materials.empty() && (base_color || specular || shininess)) materials.emplace_back();
        for (Material& m : materials) {
            if (base_color) m.base_color = *base_color;
            if (specular) m.specular = *specular;
            if (shininess) m.shininess = *shininess;
        }
    }
};

}  // namespace baryon::raster

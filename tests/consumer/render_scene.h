// What the consumer projects render, through Baryon's public API only: the default scene (the
// robot arm among shapes), Phong shaded at 256x192, as Baryon's golden/default_phong.png holds it.
#pragma once

#include "raster/image.h"
#include "raster/rasterizer.h"
#include "raster/render_options.h"
#include "scenegraph/default_scene.h"
#include "scenegraph/flatten.h"

inline baryon::raster::Image render_default_scene() {
    const baryon::scene::Scene scene = baryon::scene::make_default_scene();
    baryon::raster::RenderOptions options;
    options.width = 256;
    options.height = 192;
    options.shading = baryon::raster::ShadingMode::phong;
    baryon::raster::Renderer renderer;
    baryon::raster::Image image;
    renderer.render(baryon::scene::flatten(scene).soup, *scene.camera, *scene.lighting, options,
                    image);
    return image;
}

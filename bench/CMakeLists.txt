# baryon_texture_sampling_bench: the cost of one scalar and one eight-wide texture sample.
add_executable(baryon_texture_sampling_bench texture_sampling_bench.cpp)
target_link_libraries(baryon_texture_sampling_bench PRIVATE baryon_raster)
baryon_target_flags(baryon_texture_sampling_bench)

# baryon_sample_rgb_bench: sample8_rgb() and sample_rgb_lanes() on the textured quad's and the
# textured sphere's cases, in ns per group of eight.
add_executable(baryon_sample_rgb_bench sample_rgb_bench.cpp)
target_link_libraries(baryon_sample_rgb_bench PRIVATE baryon_raster)
baryon_target_flags(baryon_sample_rgb_bench)

# baryon_osmesa_bench: the same scenes and camera as `baryon bench`, drawn by Mesa's llvmpipe
# through OSMesa, for a side-by-side comparison (bench/README.md). Optional: built only where
# OSMesa is installed (Debian: libosmesa6-dev, which brings GL/gl.h and GL/glext.h).
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()

if(OSMESA_FOUND)
  add_executable(baryon_osmesa_bench osmesa_bench.cpp gl_framebuffer.cpp)
  target_link_libraries(baryon_osmesa_bench PRIVATE baryon_scenegraph PkgConfig::OSMESA
                        nlohmann_json::nlohmann_json)
  baryon_target_flags(baryon_osmesa_bench)
else()
  message(STATUS "OSMesa not found (pkg-config osmesa): baryon_osmesa_bench is not built "
                 "(apt-get install libosmesa6-dev to build it)")
endif()

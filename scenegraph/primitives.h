// Procedural meshes in model space, centred on the origin, counter-clockwise seen from outside.
// Curved surfaces carry smooth (analytic) normals; flat sides and caps carry their face normal.
// Pass a result through faceted() (scenegraph/mesh.h) to see the triangles. Closed meshes are
// watertight by position. No colours, material 0, `name` set to the shape ("cube", "sphere", ...).
// Texture coordinates (Mesh::uvs, glTF's convention: v down) cover 0..1: around the Y axis u grows
// counter-clockwise seen from +Y from 0 at -X (three.js's SphereGeometry), with a seam column of
// vertices repeated at u = 1; along a side v runs from 0 at the top to 1 at the bottom (the
// sphere's from the north pole, the torus's once around the tube, falling as the tube angle rises
// from the outer equator, with its first ring repeated at v = 0); caps, the plane and each cube
// face carry the whole image, upright seen from outside. No triangle's image is mirrored.
// Every function throws baryon::Error, naming itself and the argument, for a size that is not
// positive and finite, a count below its minimum, or more than 2^24 triangles.
#pragma once

#include "scenegraph/mesh.h"

namespace baryon::scene {

// Axis-aligned cube with edge length `size`; each face has its own four vertices: 12 triangles.
Mesh make_cube(float size = 1.0f);

// UV sphere: `segments` around the Y axis (>= 3), `rings` from pole to pole (>= 2). A fan of one
// triangle per segment at each pole, each with its own copy of the pole (the u of the segment's
// middle): 2*segments*(rings-1) triangles.
Mesh make_uv_sphere(float radius = 1.0f, int segments = 32, int rings = 16);

// Cylinder along Y from -height/2 to +height/2, with flat caps: 4*segments triangles.
Mesh make_cylinder(float radius = 1.0f, float height = 2.0f, int segments = 32);

// Cone along Y: base disc at -height/2, apex at +height/2: 2*segments triangles. The apex has one
// vertex per segment, carrying the side normal at the middle of that segment.
Mesh make_cone(float radius = 1.0f, float height = 2.0f, int segments = 32);

// Plane in XZ facing +Y, `size` along each side, split into `subdivisions`^2 quads (>= 1).
Mesh make_plane(float size = 1.0f, int subdivisions = 1);

// Torus around the Y axis: `major_radius` to the tube centre, `minor_radius` of the tube, which
// must be smaller (a thicker tube would cross the axis). `segments` around Y (>= 3), `rings` around
// the tube (>= 3): 2*segments*rings triangles.
Mesh make_torus(float major_radius = 1.0f, float minor_radius = 0.25f, int segments = 48,
                int rings = 24);

}  // namespace baryon::scene

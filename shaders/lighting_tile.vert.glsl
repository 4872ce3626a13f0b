#version 460
// The lighting pass's tiles (shaders/lighting_tiles.comp.glsl): one instance per tile, drawn as a
// point of the tile's size (an 8 x 8 square with no diagonal to shade twice). Depth 0, in front of
// every surface (reversed Z), as the fullscreen triangle's.
layout(location = 0) in vec4 tile;  // (centre in normalised device coordinates, size in pixels, its one mesh)
layout(location = 0) flat out int tileMesh;  // (read by the variant with LIGHTING_VARIANT_ONE_MESH)
void main() {
  tileMesh = int(tile.w);
  gl_Position = vec4(tile.xy, 0.0, 1.0);
  gl_PointSize = tile.z;
}

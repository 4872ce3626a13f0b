#version 460
// The window's picture: the frame's 8-bit output scaled to the window, bilinear, drawn first in the
// UI's render pass: one pass over the window's pixels, where a blit and the pass's load of its
// result took two. (The upscale and the UI: 2.45 ms against the blit's 2.65 at 1280x720 on
// llvmpipe; an oversized triangle reading gl_FragCoord took 2.65 too.)
layout(set = 0, binding = 0) uniform sampler2D frameImage;
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;

void main() { color = texture(frameImage, uv); }

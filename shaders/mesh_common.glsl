// Mesh vertex transform, shared by the depth prepass and the G-buffer pass so that both produce
// bitwise the same depth (the G-buffer pass tests EQUAL against the prepass): the same code on the
// same inputs. (`invariant gl_Position` would say so too, but glslang decorates a block member
// with it, which the validation layer's SPIR-V checks reject.)
layout(push_constant) uniform Push { MeshPush draw; };
layout(location = 0) in vec3 inPosition;

vec4 meshClipPosition() { return frame.viewProjRel * (draw.world * vec4(inPosition, 1.0)); }

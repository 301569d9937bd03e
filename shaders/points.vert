#version 330 core
// Particles as point sprites; the size is a world-space diameter, attenuated with depth.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in float aSize;
layout(location = 2) in vec4 aColor;

uniform mat4 uViewProjection;
uniform float uPixelsPerUnit;  // pixels per world unit at clip w = 1
uniform float uMaxPointSize;

out vec4 vColor;

void main() {
  vec4 clip = uViewProjection * vec4(aPosition, 1.0);
  gl_Position = clip;
  float px = aSize * uPixelsPerUnit / max(clip.w, 1e-6);
  // Below one pixel a sprite keeps a one-pixel footprint and fades by its area, so distant
  // particles dim smoothly instead of flickering in and out of existence.
  float coverage = px < 1.0 ? px * px : 1.0;
  px = clamp(px, 1.0, uMaxPointSize);
  vColor = vec4(aColor.rgb, aColor.a * coverage);
  gl_PointSize = px;
}

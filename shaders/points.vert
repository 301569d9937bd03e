#version 330 core
// Particles as round sprites; the size is a world-space diameter, attenuated with depth.
// Drawn as GL's plain (non-sprite) points of a compatibility context: a square of whole pixels
// around the pixel holding the centre, which llvmpipe rasterises as a rectangle (~25% cheaper a
// point than the sprite quad of a core context). The disc is cut from it in points.frag, from
// the window-space centre and radius passed here.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in float aSize;
layout(location = 2) in vec4 aColor;

uniform mat4 uViewProjection;
uniform float uPixelsPerUnit;  // pixels per world unit at clip w = 1
uniform float uMaxPointSize;   // the largest square GL draws, px
uniform vec2 uViewportSize;    // px
uniform bool uSprite;          // drawn as point sprites, px wide about the centre (sprites.frag)

flat out vec4 vColor;
flat out vec4 vDisc;  // centre in window coordinates (px), rim start (px), 1 / rim width

void main() {
  vec4 clip = uViewProjection * vec4(aPosition, 1.0);
  gl_Position = clip;
  float w = max(clip.w, 1e-6);
  float px = aSize * uPixelsPerUnit / w;
  // Below one pixel a sprite keeps a one-pixel footprint and fades by its area, so distant
  // particles dim smoothly instead of flickering in and out of existence.
  float coverage = px < 1.0 ? px * px : 1.0;
  px = clamp(px, 1.0, uMaxPointSize - 1.0);
  vColor = vec4(aColor.rgb, aColor.a * coverage);
  vec2 centre = (clip.xy / w * 0.5 + 0.5) * uViewportSize;
  float radius = 0.5 * px;
  float rim = max(0.0, radius - 1.5);
  vDisc = vec4(centre, rim, 1.0 / (radius - rim));
  if (uSprite) {
    gl_PointSize = px;
    return;
  }
  // The smallest whole-pixel square that holds every pixel centre nearer than the radius. GL
  // centres an odd width w = 2m + 1 on the centre's pixel and an even one w = 2m on the pixel
  // corner nearest the centre; the first pixel centre left out on each side must be at least
  // the radius away (1/128 px more, for llvmpipe's 1/256 px snapping of the centre).
  float r = radius + 1.0 / 128.0;
  vec2 f = fract(centre), g = fract(centre + 0.5);
  vec2 odd = max(r - 0.5 - f, r - 1.5 + f), even = max(r - g, r - 1.0 + g);
  float mOdd = max(0.0, ceil(max(odd.x, odd.y))), mEven = max(1.0, ceil(max(even.x, even.y)));
  gl_PointSize = min(2.0 * mOdd + 1.0, 2.0 * mEven);
}

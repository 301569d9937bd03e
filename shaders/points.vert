#version 330 core
// Particles as round sprites; the size is a world-space diameter, attenuated with depth.
// Drawn as GL's plain (non-sprite) points of a compatibility context: a square of whole pixels
// around the pixel holding the centre, which llvmpipe rasterises as a rectangle (~25% cheaper a
// point than the sprite quad of a core context). The fragment shader cuts the disc or the tent
// from it, from the window-space centre passed here.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in float aSize;
layout(location = 2) in vec4 aColorGiven;

uniform mat4 uViewProjection;
uniform float uPixelsPerUnit;  // pixels per world unit at clip w = 1
uniform float uMaxPointSize;   // the largest square GL draws, px
uniform vec2 uViewportSize;    // px
// 0: a disc (points.frag); 1: a tent (tent.frag), for points at most 2 px across, which the
// renderer draws apart; into a multisampled target (sprites.frag): 2, a point sprite px wide
// about the centre, and 3, a small point as a 2 px sprite of constant alpha.
uniform int uKind;
uniform vec2 uSpriteShift;  // px, added to a sprite's window position (Renderer::measureSpriteShift)
uniform vec3 uEye;          // the camera's position
uniform float uFog;         // m; > 0: points on a plane fade as it does (Scenery::fog)
uniform int uFogPlaneCount;
uniform vec4 uFogPlane[4];  // unit normal, offset: n.x + w = 0 on the plane

flat out vec4 vColor;
// Disc: centre in window coordinates (px; a sprite's x is its half side instead), rim start
// (px), 1 / rim width. Tent: centre, the energy the tent spreads (its weights sum to 1), unused.
flat out vec4 vDisc;

void main() {
  bool onPlane = false;
  for (int i = 0; i < uFogPlaneCount; ++i)
    onPlane = onPlane || abs(dot(uFogPlane[i].xyz, aPosition) + uFogPlane[i].w) < 1e-3;
  float u = onPlane ? min(distance(aPosition, uEye) / uFog, 1.0) : 0.0;
  vec4 aColor = vec4(aColorGiven.rgb, aColorGiven.a * (1.0 - u) * (1.0 - u));
  vec4 clip = uViewProjection * vec4(aPosition, 1.0);
  gl_Position = clip;
  float w = max(clip.w, 1e-6);
  float px = aSize * uPixelsPerUnit / w;
  vec2 centre = (clip.xy / w * 0.5 + 0.5) * uViewportSize;
  if (uKind >= 2) gl_Position.xy += uSpriteShift * 2.0 / uViewportSize * clip.w;
  // A disc px across with points.frag's falloff (1 - smoothstep(0, R, d), R = px / 2, all rim
  // below 3 px) holds 0.3 pi R^2 = 0.0750 pi px^2 of energy, whatever its size below 3 px.
  float energy = 0.0750 * 3.14159265 * px * px;
  if (uKind == 3) {
    // Multisampled, the samples a 2 px square covers in each pixel make the tent themselves
    // (the overlap of two unit boxes is the tent, here counted in 4 samples a pixel), and the
    // square covers 4 px^2: alpha a quarter of the energy gives that energy.
    vColor = vec4(aColor.rgb, aColor.a * 0.25 * energy);
    vDisc = vec4(centre, 0.0, 0.0);  // no falloff
    gl_PointSize = 2.0;
    return;
  }
  if (uKind == 1) {
    // The tent spreads the energy over the 2x2 pixels nearest the centre: GL centres an
    // even-width square on the pixel corner nearest the point, and those four pixel centres are
    // the ones less than a pixel away on both axes. So a small point keeps its brightness at any
    // subpixel position and fades with its area, instead of a disc sampled at one or two pixel
    // centres, which flickers between 0 and 1 as it moves (what the disc did below ~1.5 px).
    vColor = aColor;
    vDisc = vec4(centre, energy, 0.0);
    gl_PointSize = 2.0;
    return;
  }
  // A disc under 3 px keeps the falloff of a 3 px one, 1 - smoothstep(0, 1.5, d), dimmed by its
  // area, (px / 3)^2: sampled at pixel centres that profile's light varies by under 5% with the
  // centre's sub-pixel position, where the narrower cone of a 2-2.5 px disc varied by 13-18%.
  // The light is the same, 0.075 pi px^2, and meets the tent's at 2 px.
  // (Not sprites, multisampled: their squares' sample coverage would cut into the wider profile
  // unless given a margin, which costs MSAA frames of 10^5 small points ~20%.)
  float least = uKind == 2 ? 1.0 : 3.0;
  float dim = px < least ? px * px / (least * least) : 1.0;
  px = clamp(px, least, uMaxPointSize - 1.0);
  vColor = vec4(aColor.rgb, aColor.a * dim);
  float radius = 0.5 * px;
  float rim = max(0.0, radius - 1.5);
  vDisc = vec4(centre, rim, 1.0 / (radius - rim));
  if (uKind == 2) {
    vDisc.x = radius;  // sprites.frag scales gl_PointCoord by the half side, the radius here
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

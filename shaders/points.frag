#version 330 core
// A round sprite whose alpha falls off over its outer ~1.5 pixels.
in vec4 vColor;
out vec4 fragColor;

void main() {
  float r = length(gl_PointCoord * 2.0 - 1.0);  // 0 at the centre, 1 at the rim
  // gl_PointCoord.x runs 0..1 across the sprite, so its step per pixel is 1 / size in pixels
  // (no varying for the size: one less per sprite for llvmpipe to set up).
  float edge = min(1.0, 3.0 * abs(dFdx(gl_PointCoord.x)));  // 1.5 px in units of the radius
  float a = 1.0 - smoothstep(1.0 - edge, 1.0, r);
  if (a <= 0.0) discard;
  fragColor = vec4(vColor.rgb, vColor.a * a);
}

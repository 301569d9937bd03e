#version 330 core
// A round sprite whose alpha falls off over its outer ~1.5 pixels.
in vec4 vColor;
in float vPixelSize;
out vec4 fragColor;

void main() {
  float r = length(gl_PointCoord * 2.0 - 1.0);  // 0 at the centre, 1 at the rim
  float edge = min(1.0, 3.0 / vPixelSize);      // 1.5 px in units of the radius
  float a = 1.0 - smoothstep(1.0 - edge, 1.0, r);
  if (a <= 0.0) discard;
  fragColor = vec4(vColor.rgb, vColor.a * a);
}

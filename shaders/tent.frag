#version 330 core
// A small point (at most 2 px across) as a bilinear tent over the 2x2 pixels nearest its centre:
// weights (1 - |dx|)(1 - |dy|), which sum to 1 wherever the centre is, times the energy of the
// point's disc (points.vert).
flat in vec4 vColor;
flat in vec4 vDisc;  // centre in window pixels, energy
out vec4 fragColor;

void main() {
  vec2 o = abs(gl_FragCoord.xy - vDisc.xy);  // from this pixel's centre
  float a = vDisc.z * max(0.0, 1.0 - o.x) * max(0.0, 1.0 - o.y);
  if (a <= 0.0) discard;
  fragColor = vec4(vColor.rgb, vColor.a * a);
}

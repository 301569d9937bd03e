#version 330 core
// A round sprite whose alpha falls off over its outer ~1.5 pixels (all of it below 3 px).
flat in vec4 vColor;
flat in vec4 vDisc;  // centre in window pixels, rim start (px), 1 / rim width
out vec4 fragColor;

void main() {
  float d = length(gl_FragCoord.xy - vDisc.xy);  // from this pixel's centre
  float t = clamp((d - vDisc.z) * vDisc.w, 0.0, 1.0);
  float a = 1.0 - t * t * (3.0 - 2.0 * t);  // 1 - smoothstep(rim, radius, d)
  if (a <= 0.0) discard;
  fragColor = vec4(vColor.rgb, vColor.a * a);
}

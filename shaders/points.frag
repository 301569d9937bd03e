#version 330 core
// A round sprite whose alpha falls off over its outer ~1.5 pixels (all of it below 3 px).
flat in vec4 vColor;
flat in vec3 vDisc;  // centre and radius in window pixels
out vec4 fragColor;

void main() {
  float radius = vDisc.z;
  float d = length(gl_FragCoord.xy - vDisc.xy);  // from this pixel's centre
  float a = 1.0 - smoothstep(max(0.0, radius - 1.5), radius, d);
  if (a <= 0.0) discard;
  fragColor = vec4(vColor.rgb, vColor.a * a);
}

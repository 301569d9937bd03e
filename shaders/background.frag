#version 330 core
// A vertical gradient, dithered: triangular noise of up to one 8-bit step either way (the sum of
// two uniform ones; 0.41 of a step RMS), from a hash of the pixel's position, so every frame and
// every run gets the same pattern. It turns the 8-bit bands of a dark gradient into a fine grain
// the eye averages, in the PNG and after the encoder. Triangular, not uniform: the noise's
// power then does not depend on the value, and no 8-bit level keeps a pixel with a probability
// above 3/4 (uniform noise of one step leaves a value that falls on a level there every time,
// so its band survives as a run).
uniform vec3 uTop;
uniform vec3 uBottom;
in float vHeight;
out vec4 fragColor;

// An integer hash of the pixel (lowbias32, Chris Wellons' constants), to [0, 1).
float noise(uvec2 p) {
  uint h = p.x * 0x9e3779b9u ^ p.y * 0x85ebca6bu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return float(h >> 8) / 16777216.0;
}

void main() {
  vec3 c = mix(uBottom, uTop, clamp(vHeight, 0.0, 1.0));
  uvec2 p = uvec2(gl_FragCoord.xy);
  c += (noise(p) + noise(p + uvec2(0u, 65536u)) - 1.0) / 255.0;
  fragColor = vec4(c, 1.0);
}

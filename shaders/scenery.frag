#version 330 core
// The colliders under everything (drawn instead of the plain background): each plane as the
// solid half-space behind it, a floor with a grid that fades out before its cells get smaller
// than the pixels (no moiré) and into the background colour with distance (so it reaches the
// horizon without an edge); each ball lit (Lambert and ambient) with an anti-aliased silhouette
// and a soft shadow on the planes. One ray per pixel from the inverse view-projection, so it
// serves perspective and orthographic cameras alike. Dithered as background.frag.
const int kMaxPlanes = 4;
const int kMaxBalls = 8;
uniform vec3 uTop;
uniform vec3 uBottom;
uniform mat4 uInverseViewProjection;
uniform vec2 uViewport;
uniform int uPlaneCount;
uniform vec3 uPlanePoint[kMaxPlanes];
uniform vec3 uPlaneNormal[kMaxPlanes];  // unit, pointing to the free side
uniform int uBallCount;
uniform vec4 uBall[kMaxBalls];  // centre, radius
uniform vec3 uPlaneColor;
uniform vec3 uGridColor;
uniform float uGridSpacing;  // m; 0: no grid
uniform float uFade;         // m: a plane is the background colour from here on
uniform float uFog;          // m; > 0: the fog's curve in place of uFade's (Scenery::fog)
uniform vec3 uBallColor;
uniform vec3 uLight;  // unit, towards the light
in float vHeight;
out vec4 fragColor;

float noise(uvec2 p) {
  uint h = p.x * 0x9e3779b9u ^ p.y * 0x85ebca6bu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return float(h >> 8) / 16777216.0;
}

// Distance along the ray (o, d) to the surface of plane i where the ray meets it from the free
// side with the point on the free side of every other plane; 0 when the ray starts in the solid
// (an orthographic 2D view of the ground); -1 when it misses.
float planeHit(int i, vec3 o, vec3 d) {
  float s = dot(o - uPlanePoint[i], uPlaneNormal[i]);
  float dn = dot(d, uPlaneNormal[i]);
  if (s < 0.0) return 0.0;
  if (dn >= 0.0) return -1.0;
  float t = -s / dn;
  vec3 x = o + t * d;
  for (int j = 0; j < uPlaneCount; ++j)
    if (j != i && dot(x - uPlanePoint[j], uPlaneNormal[j]) < -1e-4 * t) return -1.0;
  return t;
}

// How much of ball b's light the plane point x gets: 0.55 in its shadow, soft at the edge.
float shadow(vec3 x) {
  float lit = 1.0;
  for (int b = 0; b < uBallCount; ++b) {
    vec3 oc = uBall[b].xyz - x;
    float along = dot(oc, uLight);
    float miss = length(oc - along * uLight);
    float r = uBall[b].w;
    if (along > 0.0) lit = min(lit, mix(0.55, 1.0, smoothstep(0.8 * r, 1.2 * r, miss)));
  }
  return lit;
}

void main() {
  vec3 sky = mix(uBottom, uTop, clamp(vHeight, 0.0, 1.0));
  vec2 ndc = 2.0 * gl_FragCoord.xy / uViewport - 1.0;
  vec4 a = uInverseViewProjection * vec4(ndc, -1.0, 1.0);
  vec4 b = uInverseViewProjection * vec4(ndc, 1.0, 1.0);
  vec3 o = a.xyz / a.w;
  vec3 d = normalize(b.xyz / b.w - o);

  float tPlane = 1e30;
  int plane = -1;
  for (int i = 0; i < uPlaneCount; ++i) {
    float t = planeHit(i, o, d);
    if (t >= 0.0 && t < tPlane) tPlane = t, plane = i;
  }
  vec3 c = sky;
  if (plane >= 0) {
    vec3 n = uPlaneNormal[plane];
    vec3 x = o + tPlane * d;
    vec3 u = normalize(cross(n, abs(n.y) < 0.9 ? vec3(0, 1, 0) : vec3(1, 0, 0)));
    vec2 uv = vec2(dot(x - uPlanePoint[plane], u), dot(x - uPlanePoint[plane], cross(n, u)));
    vec3 ground = uPlaneColor;
    if (tPlane == 0.0) {  // looking along the plane (2D): solid, its surface as a line
      float depth = -dot(o - uPlanePoint[plane], n);
      ground = mix(uGridColor, ground, clamp(depth / max(fwidth(depth), 1e-6) - 1.0, 0.0, 1.0));
    } else if (uGridSpacing > 0.0) {
      uv /= uGridSpacing;
      vec2 w = max(fwidth(uv), vec2(1e-6));  // cells per pixel
      vec2 g = abs(fract(uv - 0.5) - 0.5) / w;
      float line = 1.0 - clamp(min(g.x, g.y), 0.0, 1.0);
      line *= 1.0 - smoothstep(0.05, 0.25, max(w.x, w.y));  // gone before cells reach 4 px
      ground = mix(ground, uGridColor, line);
    }
    ground *= shadow(x);
    float f = clamp(tPlane / (uFog > 0.0 ? uFog : uFade), 0.0, 1.0);
    c = mix(ground, sky, uFog > 0.0 ? 1.0 - (1.0 - f) * (1.0 - f) : f * f * (3.0 - 2.0 * f));
  }
  for (int k = 0; k < uBallCount; ++k) {
    vec3 oc = o - uBall[k].xyz;
    float r = uBall[k].w;
    float along = -dot(oc, d);  // distance to the ray's closest approach to the centre
    float miss = sqrt(max(0.0, dot(oc, oc) - along * along));
    float cover = clamp((r - miss) / max(fwidth(miss), 1e-6) + 0.5, 0.0, 1.0);
    float t = along - sqrt(max(0.0, r * r - miss * miss));
    if (cover <= 0.0 || t <= 0.0 || t > tPlane) continue;
    vec3 n = normalize(o + t * d - uBall[k].xyz);
    vec3 lit = uBallColor * (0.3 + 0.7 * max(0.0, dot(n, uLight)));
    c = mix(c, lit, cover);
  }
  uvec2 p = uvec2(gl_FragCoord.xy);
  c += (noise(p) + noise(p + uvec2(0u, 65536u)) - 1.0) / 255.0;
  fragColor = vec4(c, 1.0);
}

#version 330 core
// points.frag's disc for multisampled targets, drawn as point sprites: a square px wide about
// the point's centre, with gl_PointCoord running 0..1 across it (there llvmpipe's gl_FragCoord
// is not the pixel centre that points.frag needs). The same falloff over the outer ~1.5 px;
// small points are 2 px squares of constant alpha (points.vert).
flat in vec4 vColor;
flat in vec4 vDisc;  // half the square's side (px), unused, rim start (px), 1 / rim width (0: no falloff)
out vec4 fragColor;

void main() {
  if (vDisc.w == 0.0) {  // a small point's 2 px square (points.vert, uKind 3)
    fragColor = vColor;
    return;
  }
  float d = vDisc.x * length(gl_PointCoord * 2.0 - 1.0);  // px from the centre (x: half side)
  float t = clamp((d - vDisc.z) * vDisc.w, 0.0, 1.0);
  float a = 1.0 - t * t * (3.0 - 2.0 * t);  // 1 - smoothstep(rim, radius, d), as points.frag
  if (a <= 0.0) discard;
  fragColor = vec4(vColor.rgb, vColor.a * a);
}

#version 330 core
// Wide lines: core profiles drop glLineWidth > 1, so each segment becomes a screen-aligned quad
// uLineWidth pixels wide.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 uViewport;    // pixels
uniform float uLineWidth;  // pixels
in vec4 vColor[];
out vec4 gColor;

void main() {
  vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
  if (a.w <= 0.0 || b.w <= 0.0) return;  // behind the camera: dropped, not clipped
  vec2 half_viewport = 0.5 * uViewport;
  vec2 d = (b.xy / b.w - a.xy / a.w) * half_viewport;
  float len = length(d);
  vec2 dir = len > 0.0 ? d / len : vec2(1.0, 0.0);
  vec2 offset = vec2(-dir.y, dir.x) * (0.5 * uLineWidth) / half_viewport;  // NDC
  gColor = vColor[0];
  gl_Position = vec4(a.xy + offset * a.w, a.zw);
  EmitVertex();
  gl_Position = vec4(a.xy - offset * a.w, a.zw);
  EmitVertex();
  gColor = vColor[1];
  gl_Position = vec4(b.xy + offset * b.w, b.zw);
  EmitVertex();
  gl_Position = vec4(b.xy - offset * b.w, b.zw);
  EmitVertex();
  EndPrimitive();
}

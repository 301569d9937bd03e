#version 330 core
// Wide lines without a geometry shader (core profiles drop glLineWidth > 1, and llvmpipe's
// geometry stage is slow): each segment is one instance of a 4-vertex triangle strip, a
// screen-aligned quad uLineWidth pixels wide, expanded here from the segment's two endpoints.
layout(location = 0) in vec3 aPositionA;
layout(location = 1) in vec4 aColorA;
layout(location = 2) in vec3 aPositionB;
layout(location = 3) in vec4 aColorB;
uniform mat4 uViewProjection;
uniform vec2 uViewport;    // pixels
uniform float uLineWidth;  // pixels
out vec4 vColor;

void main() {
  vec4 a = uViewProjection * vec4(aPositionA, 1.0);
  vec4 b = uViewProjection * vec4(aPositionB, 1.0);
  bool atB = gl_VertexID >= 2;
  vColor = atB ? aColorB : aColorA;
  // A line thinner than a pixel is drawn 1 px wide with its alpha scaled by its width (its
  // coverage of the pixels it crosses): a 0.4 px quad would cover 0, 1 or 2 of the 4 MSAA samples
  // by where it falls, so a moving sheet of them shimmers.
  float width = max(uLineWidth, 1.0);
  vColor.a *= min(uLineWidth, 1.0);
  if (a.w <= 0.0 || b.w <= 0.0) {  // behind the camera: dropped, not clipped
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
  }
  vec2 halfViewport = 0.5 * uViewport;
  vec2 d = (b.xy / b.w - a.xy / a.w) * halfViewport;
  float len = length(d);
  vec2 dir = len > 0.0 ? d / len : vec2(1.0, 0.0);
  vec2 offset = vec2(-dir.y, dir.x) * (0.5 * width) / halfViewport;  // NDC
  float side = (gl_VertexID % 2 == 0) ? 1.0 : -1.0;
  vec4 p = atB ? b : a;
  gl_Position = vec4(p.xy + side * offset * p.w, p.zw);
}

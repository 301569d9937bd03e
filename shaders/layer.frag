#version 330 core
// The settled layer at its epoch's end, texel for texel, blended over the layer at the start
// with alpha uMix, the frame's place in the epoch.
uniform sampler2D uLayer;
uniform float uMix;
out vec4 fragColor;
void main() { fragColor = vec4(texelFetch(uLayer, ivec2(gl_FragCoord.xy), 0).rgb, uMix); }

//VTK::System::Dec
// The tet drawn by this vertex, from the order (a buffer texture indexed by gl_VertexID).
uniform isamplerBuffer orderTexture;
flat out int tetIdVS;
void main()
{
  tetIdVS = texelFetch(orderTexture, gl_VertexID).r;
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}

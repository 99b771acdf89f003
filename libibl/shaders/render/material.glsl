// A mesh's material as the scene passes read it (blinn_phong.vert's outputs, the Material's
// uniforms and textures, which the Renderer sets per mesh) and the colours and shading normal it
// gives: included by the G-buffer pass (gbuffer.frag), the MSAA samples' pass (lit_samples.frag)
// and the transparent pass (transparent.frag).

in VertexData {
    vec3 position;
    vec3 normal;
    vec2 uv;
    vec4 tangent;
    vec3 colour;  // the mesh's vertex colour (white without)
    vec3 indirect;  // irradiance the scene's surfaces reflect onto this one (0 without a bake)
} vertex;

uniform vec3 diffuse_colour;
uniform vec3 specular_colour;
uniform float shininess;
uniform float opacity;  // 1 opaque; below, the mesh is drawn blended (transparent.frag)
uniform vec3 emission;
uniform float bump_scale;
// The maps a material has come as defines, one program variant each (src/render/
// material_programs.hpp): IBL_DIFFUSE_MAP, IBL_SPECULAR_MAP, IBL_BUMP_MAP, IBL_NORMAL_MAP.
uniform sampler2D diffuse_map;
uniform sampler2D specular_map;
uniform sampler2D bump_map;  // the bump map's height gradient (∂h/∂u, ∂h/∂v): upload_height_gradient
uniform sampler2D normal_map;
// Which mesh is drawn (its index + 1): the G-buffer keeps it, so that an MSAA sample takes the
// lighting of a pixel that saw its own surface, also where two meshes meet at equal depth.
uniform int mesh_id;

// The shading normal: the interpolated normal, turned by the normal map and the bump map's height
// gradient in tangent space. Tangent-space normal from the height h(u, v) (Blinn, "Simulation of
// Wrinkled Surfaces", SIGGRAPH 1978): (-s ∂h/∂u, -s ∂h/∂v, 1), s = bump_scale; a normal map and a
// bump map combine by adding their surface gradients (Mikkelsen, "Surface Gradient-Based Bump
// Mapping Framework", JCGT 2020).
vec3 shading_normal(vec3 n, bool front) {
#if !defined(IBL_BUMP_MAP) && !defined(IBL_NORMAL_MAP)
    return front ? n : -n;
#else
    vec3 t = normalize(vertex.tangent.xyz - n * dot(n, vertex.tangent.xyz));
    vec3 b = cross(n, t) * vertex.tangent.w;
    vec3 nt = vec3(0.0, 0.0, 1.0);
#ifdef IBL_NORMAL_MAP
    nt = texture(normal_map, vertex.uv).xyz * 2.0 - 1.0;
    nt.z = max(nt.z, 1e-3);
    nt = vec3(nt.xy / nt.z, 1.0);
#endif
#ifdef IBL_BUMP_MAP
    nt.xy -= bump_scale * texture(bump_map, vertex.uv).rg;
#endif
    vec3 perturbed = normalize(t * nt.x + b * nt.y + n * nt.z);
    return front ? perturbed : -perturbed;
#endif
}

// The diffuse albedo and the specular colour at the fragment: the material's, times its maps (and
// the albedo times the vertex colour).
vec3 surface_albedo() {
    vec3 albedo = diffuse_colour * vertex.colour;
#ifdef IBL_DIFFUSE_MAP
    albedo *= texture(diffuse_map, vertex.uv).rgb;
#endif
    return albedo;
}
vec3 surface_specular() {
#ifdef IBL_SPECULAR_MAP
    return specular_colour * texture(specular_map, vertex.uv).rgb;
#else
    return specular_colour;
#endif
}

// The shading normal on the side the fragment is seen from (meshes are lit on both faces: CAD
// models are often open or wound inconsistently) and the geometric normal on that side.
void surface_normals(out vec3 n, out vec3 ng) {
    n = shading_normal(normalize(vertex.normal), gl_FrontFacing);
    vec3 p = vertex.position;
    ng = normalize(cross(dFdx(p), dFdy(p)));
    if (dot(ng, n) < 0.0) ng = -ng;
}

// The built-in demo scene: a cloister. A square courtyard of lawns and paths with a well in the
// middle, ringed by four arcades of columns and round arches; behind them a walkway, raised on a
// stone platform, under a lean-to roof of barrel tiles that rises to the outer walls.
//
// Each of the four ranges (south, east, north, west) is the same range built along local +x at
// local z = +arcade and turned about +Y by 0°, 90°, 180°, 270°. Parts that run round the ring
// (platform, walls, roof) are built so that each range owns the corner at its start (local -x),
// which tiles the ring with no overlap and no gap.
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "demo_geometry.hpp"
#include "ibl/demo_scene.hpp"
#include "procedural_textures.hpp"

namespace ibl {

namespace {

using demo::MeshBuilder;
using demo::ProfilePoint;
using demo::ProfileRun;
using glm::vec3;
constexpr float pi = std::numbers::pi_v<float>;

// The plan (metres, distances from the centre along a range's outward axis).
constexpr float arcade = 10.0f;             // Centre line of the columns and arches.
constexpr float arcade_half_thickness = 0.25f;
constexpr float platform_edge = 9.6f;       // The stone step up from the courtyard to the walkway.
constexpr float walkway_floor = 0.4f;
constexpr float outer_wall_inner = 13.0f, outer_wall_outer = 13.6f, outer_wall_height = 7.5f;
constexpr float surroundings = 20.0f;       // The ground outside reaches this far.
constexpr float path_half_width = 1.0f;     // The paths crossing the courtyard.
constexpr float lawn_edge = 8.6f;           // Where the lawns end and the path round them begins.

// The elevation of the arcade.
constexpr int bays = 8;
constexpr float bay = 2.0f * arcade / bays;
constexpr float abacus_half = 0.28f;
constexpr float springing = 3.30f;          // Top of the capitals' abaci.
constexpr float arch_radius = 0.5f * bay - arcade_half_thickness;
constexpr float arcade_top = 4.8f;

// The lean-to roof: its underside rests on the arcade's top and rises at 22° to the outer wall.
const float roof_slope = std::tan(22.0f * pi / 180.0f);
constexpr float roof_eave = 9.3f;           // It overhangs the arcade into the courtyard.
constexpr float roof_thickness = 0.2f;
float roof_underside(float d) { return arcade_top + (d - arcade) * roof_slope; }
float roof_top(float d) { return roof_underside(d) + roof_thickness * std::sqrt(1.0f + roof_slope * roof_slope); }

constexpr int column_segments = 18;
constexpr int arch_segments = 16;

const vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);

// Materials, in the order make_materials builds them.
enum MaterialId { Stone, Ashlar, Plaster, RoofTiles, Paving, Grass, Timber, Water };

// A horizontal quad over the part of a ring band inner..outer (local z) that a range owns:
// local x from -outer (its start corner) to +inner.
void ring_top(MeshBuilder& b, float inner, float outer, float y) {
    b.quad({-outer, y, inner}, {inner, y, inner}, {inner, y, outer}, {-outer, y, outer}, Y, X, Z);
}

// A ring band's vertical faces between heights y0 and y1: the face toward the courtyard, the face
// away from it, and the end of the start corner (which faces along the neighbouring range).
void ring_sides(MeshBuilder& b, float inner, float outer, float y0, float y1, bool toward_courtyard, bool away) {
    if (toward_courtyard) b.quad({-inner, y0, inner}, {inner, y0, inner}, {inner, y1, inner}, {-inner, y1, inner}, -Z, -X, Y);
    if (away) {
        b.quad({-outer, y0, outer}, {inner, y0, outer}, {inner, y1, outer}, {-outer, y1, outer}, Z, X, Y);
        b.quad({-outer, y0, inner}, {-outer, y0, outer}, {-outer, y1, outer}, {-outer, y1, inner}, -X, Z, Y);
    }
}

// A column standing on the walkway's platform: square plinth, torus, a shaft with entasis, an
// astragal, a bell-shaped capital and a square abacus whose top is the arches' springing.
void column(MeshBuilder& b, const vec3& foot) {
    const float y0 = foot.y;
    b.box(foot + vec3(-abacus_half, 0.0f, -abacus_half), foot + vec3(abacus_half, 0.12f, abacus_half),
          MeshBuilder::AllFaces & ~MeshBuilder::NegY);
    auto half_torus = [](float r, float y, float radius, int steps) {
        ProfileRun run;
        for (int i = 0; i <= steps; ++i) {
            const float a = -0.5f * pi + pi * float(i) / float(steps);
            run.push_back({r + radius * std::cos(a), y + radius * std::sin(a)});
        }
        return run;
    };
    const float torus_top = y0 + 0.22f, neck = springing - 0.46f, bell_top = springing - 0.12f;
    ProfileRun shaft, bell;
    for (int i = 0; i <= 6; ++i) {
        const float t = float(i) / 6.0f;  // Entasis: the shaft narrows faster toward its top.
        shaft.push_back({0.19f - 0.03f * t * t, torus_top + t * (neck - torus_top)});
    }
    for (int i = 0; i <= 5; ++i) {
        const float t = float(i) / 5.0f;
        bell.push_back({0.16f + 0.11f * t * t, neck + 0.06f + t * (bell_top - neck - 0.06f)});
    }
    b.lathe(vec3(foot.x, 0.0f, foot.z),
            {half_torus(0.205f, y0 + 0.17f, 0.05f, 8), {{0.205f, torus_top}, {0.19f, torus_top}}, shaft,
             half_torus(0.16f, neck + 0.03f, 0.03f, 5), bell},
            column_segments);
    b.box(vec3(foot.x - abacus_half, bell_top, foot.z - abacus_half), vec3(foot.x + abacus_half, springing, foot.z + abacus_half));
}

// The square pier at a range's start corner, where two arcades meet.
void corner_pier(MeshBuilder& b, const vec3& foot) {
    const float h = arcade_half_thickness + 0.03f;
    b.box(foot + vec3(-h - 0.04f, 0.0f, -h - 0.04f), foot + vec3(h + 0.04f, 0.2f, h + 0.04f),
          MeshBuilder::AllFaces & ~MeshBuilder::NegY);
    b.box(foot + vec3(-h, 0.2f, -h), vec3(foot.x + h, springing - 0.12f, foot.z + h),
          MeshBuilder::AllFaces & ~(MeshBuilder::NegY | MeshBuilder::PosY));
    b.box(vec3(foot.x - h - 0.04f, springing - 0.12f, foot.z - h - 0.04f), vec3(foot.x + h + 0.04f, springing, foot.z + h + 0.04f));
}

// The arcade wall above the columns: eight arched bays, the piece over the start corner, and the
// wall's top (under the roof).
void arcade_wall(MeshBuilder& b) {
    const float z0 = arcade - arcade_half_thickness, z1 = arcade + arcade_half_thickness;
    for (int i = 0; i < bays; ++i)
        b.arch_bay(-arcade + bay * float(i), -arcade + bay * float(i + 1), z0, z1, springing, arcade_top, arch_radius,
                   arch_segments);
    b.box(vec3(-z1, springing, z0), vec3(-arcade, arcade_top, z1), MeshBuilder::NegX | MeshBuilder::PosZ);
    ring_top(b, z0, z1, arcade_top);
}

// The lean-to roof: tiles on top, boarded ceiling underneath, a fascia at the eave. Each range's
// part is a trapezoid whose ends lie on the diagonals, where the neighbours' planes meet it.
void roof(MeshBuilder& tiles, MeshBuilder& ceiling) {
    const float e = roof_eave, o = outer_wall_inner;
    const vec3 up_slope = glm::normalize(vec3(0.0f, roof_slope, 1.0f));
    const vec3 normal = glm::normalize(vec3(0.0f, 1.0f, -roof_slope));
    tiles.quad({-e, roof_top(e), e}, {e, roof_top(e), e}, {o, roof_top(o), o}, {-o, roof_top(o), o}, normal, X, up_slope);
    tiles.quad({-e, roof_underside(e), e}, {e, roof_underside(e), e}, {e, roof_top(e), e}, {-e, roof_top(e), e}, -Z, -X, Y);
    ceiling.quad({-e, roof_underside(e), e}, {e, roof_underside(e), e}, {o, roof_underside(o), o},
                 {-o, roof_underside(o), o}, -normal, X, up_slope);
}

// The courtyard's share that belongs to one range: its quadrant of lawn (the one to the range's
// left), the path arm from the centre toward it, and its stretch of the path round the lawns.
void courtyard(MeshBuilder& lawn, MeshBuilder& paths) {
    const float a = path_half_width, l = lawn_edge;
    lawn.quad({-l, 0.0f, a}, {-a, 0.0f, a}, {-a, 0.0f, l}, {-l, 0.0f, l}, Y, X, Z);
    paths.quad({-a, 0.0f, a}, {a, 0.0f, a}, {a, 0.0f, l}, {-a, 0.0f, l}, Y, X, Z);
    ring_top(paths, l, platform_edge, 0.0f);
}

// The well at the centre: a round stone curb with a lip, water inside, two timber posts with a
// beam, and a small gabled roof of tiles.
void well(MeshBuilder& stone, MeshBuilder& water, MeshBuilder& timber, MeshBuilder& tiles) {
    const float r_out = 0.9f, r_lip = 0.97f, r_in = 0.7f, lip_low = 0.78f, lip_top = 0.92f, water_level = 0.5f;
    stone.lathe(vec3(0.0f),
                {{{r_out, 0.0f}, {r_out, lip_low}}, {{r_out, lip_low}, {r_lip, lip_low}}, {{r_lip, lip_low}, {r_lip, lip_top}},
                 {{r_lip, lip_top}, {r_in, lip_top}}, {{r_in, lip_top}, {r_in, water_level}}},
                48);
    water.lathe(vec3(0.0f), {{{r_in, water_level}, {0.0f, water_level}}}, 48);
    const float post = 0.07f, beam_y = 2.25f;
    for (const float x : {-0.87f, 0.87f})
        timber.box(vec3(x - post, lip_top, -post), vec3(x + post, beam_y + 0.5f, post), MeshBuilder::AllFaces & ~MeshBuilder::NegY);
    timber.box(vec3(-0.8f, beam_y, -0.06f), vec3(0.8f, beam_y + 0.12f, 0.06f), MeshBuilder::AllFaces & ~(MeshBuilder::NegX | MeshBuilder::PosX));
    // Two tiled slabs meeting at a ridge above the beam.
    for (const float side : {-1.0f, 1.0f}) {
        const glm::mat4 slab = glm::rotate(glm::translate(glm::mat4(1.0f), vec3(0.0f, beam_y + 0.5f, 0.0f)),
                                           -side * 35.0f * pi / 180.0f, X);
        tiles.set_transform(slab);
        tiles.box(vec3(-1.15f, 0.0f, side < 0 ? 0.0f : -1.25f), vec3(1.15f, 0.06f, side < 0 ? 1.25f : 0.0f));
    }
    tiles.set_transform(glm::mat4(1.0f));
}

Material textured_material(Scene& scene, std::string name, const demo::SurfaceTextures& surface,
                           const vec3& specular, float shininess) {
    Material m;
    m.name = std::move(name);
    m.diffuse = vec3(1.0f);  // The renderer multiplies the colour map by it.
    m.specular = specular;
    m.shininess = shininess;
    m.diffuse_texture = int(scene.textures.size());
    scene.textures.push_back({{}, TextureKind::Color, surface.color});
    m.bump_texture = int(scene.textures.size());
    scene.textures.push_back({{}, TextureKind::Height, surface.height});
    // uvs are metres: one texture repeat a period. The bump map's height 1 is `relief` metres,
    // which in texture units (the renderer's ∂h/∂u is per texture unit) is relief / period.
    m.bump_scale = surface.relief / surface.period;
    m.uv_transform = glm::mat3(1.0f / surface.period, 0, 0, 0, 1.0f / surface.period, 0, 0, 0, 1);
    return m;
}

void make_materials(Scene& scene) {
    constexpr int size = 512;
    scene.materials.push_back(textured_material(scene, "stone", demo::limestone(size), vec3(0.04f), 16.0f));
    scene.materials.push_back(textured_material(scene, "ashlar", demo::ashlar(size), vec3(0.04f), 16.0f));
    scene.materials.push_back(textured_material(scene, "plaster", demo::plaster(size), vec3(0.03f), 8.0f));
    scene.materials.push_back(textured_material(scene, "roof tiles", demo::roof_tiles(size), vec3(0.06f), 24.0f));
    scene.materials.push_back(textured_material(scene, "paving", demo::paving(size), vec3(0.05f), 24.0f));
    scene.materials.push_back(textured_material(scene, "grass", demo::grass(size), vec3(0.02f), 8.0f));
    scene.materials.push_back(textured_material(scene, "timber", demo::timber(size), vec3(0.04f), 20.0f));
    Material water;
    water.name = "water";
    water.diffuse = vec3(0.02f, 0.035f, 0.04f);
    water.specular = vec3(0.5f);
    water.shininess = 400.0f;
    scene.materials.push_back(water);
}

int add_node(Scene& scene, std::string name, int parent) {
    SceneNode node;
    node.name = std::move(name);
    node.parent = parent;
    scene.nodes.push_back(std::move(node));
    return int(scene.nodes.size() - 1);
}

void add_mesh(Scene& scene, const MeshBuilder& b, std::string name, int material, int node) {
    scene.nodes[std::size_t(node)].meshes.push_back(int(scene.meshes.size()));
    scene.meshes.push_back(b.finish(std::move(name), material, node));
}

}  // namespace

Scene make_demo_scene() {
    Scene scene;
    scene.name = "cloister";
    make_materials(scene);
    const int root = add_node(scene, "cloister", -1);

    MeshBuilder lawn, paths, ground;
    const std::array<const char*, 4> ranges = {"south", "east", "north", "west"};
    for (int k = 0; k < 4; ++k) {
        const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), float(k) * 0.5f * pi, Y);
        const std::string name = ranges[std::size_t(k)];
        const int node = add_node(scene, name + " range", root);
        MeshBuilder columns, arches, floor, step, tiles, ceiling, wall;
        for (MeshBuilder* b : {&columns, &arches, &floor, &step, &tiles, &ceiling, &wall, &lawn, &paths, &ground})
            b->set_transform(turn);

        corner_pier(columns, vec3(-arcade, walkway_floor, arcade));
        for (int i = 1; i < bays; ++i) column(columns, vec3(-arcade + bay * float(i), walkway_floor, arcade));
        arcade_wall(arches);
        ring_top(floor, platform_edge, outer_wall_inner, walkway_floor);
        ring_sides(step, platform_edge, outer_wall_inner, 0.0f, walkway_floor, true, false);
        roof(tiles, ceiling);
        ring_sides(wall, outer_wall_inner, outer_wall_outer, 0.0f, outer_wall_height, false, true);
        wall.quad({-outer_wall_inner, walkway_floor, outer_wall_inner}, {outer_wall_inner, walkway_floor, outer_wall_inner},
                  {outer_wall_inner, outer_wall_height, outer_wall_inner}, {-outer_wall_inner, outer_wall_height, outer_wall_inner},
                  -Z, -X, Y);
        ring_top(wall, outer_wall_inner, outer_wall_outer, outer_wall_height);
        courtyard(lawn, paths);
        ring_top(ground, outer_wall_outer, surroundings, 0.0f);

        add_mesh(scene, columns, name + " columns", Stone, node);
        add_mesh(scene, arches, name + " arcade", Ashlar, node);
        add_mesh(scene, floor, name + " walkway floor", Paving, node);
        add_mesh(scene, step, name + " walkway step", Stone, node);
        add_mesh(scene, tiles, name + " roof", RoofTiles, node);
        add_mesh(scene, ceiling, name + " ceiling", Timber, node);
        add_mesh(scene, wall, name + " outer wall", Plaster, node);
    }
    const int court = add_node(scene, "courtyard", root);
    paths.set_transform(glm::mat4(1.0f));
    paths.quad({-path_half_width, 0.0f, -path_half_width}, {path_half_width, 0.0f, -path_half_width},
               {path_half_width, 0.0f, path_half_width}, {-path_half_width, 0.0f, path_half_width}, Y, X, Z);
    add_mesh(scene, lawn, "courtyard lawn", Grass, court);
    add_mesh(scene, paths, "courtyard paths", Paving, court);
    add_mesh(scene, ground, "surroundings", Grass, add_node(scene, "surroundings", root));

    const int well_node = add_node(scene, "well", root);
    MeshBuilder stone, water, timber, tiles;
    well(stone, water, timber, tiles);
    add_mesh(scene, stone, "well curb", Stone, well_node);
    add_mesh(scene, water, "well water", Water, well_node);
    add_mesh(scene, timber, "well frame", Timber, well_node);
    add_mesh(scene, tiles, "well roof", RoofTiles, well_node);

    // A view over the outer wall from the south-west, the afternoon sun of the default sky behind
    // the viewer's left shoulder, and one standing in the courtyard.
    Camera overview;
    overview.name = "overview";
    overview.position = {-21.0, 15.0, 21.0};
    overview.target = {0.0, 1.5, 0.0};
    overview.vertical_fov_degrees = 45.0;
    Camera standing;
    standing.name = "courtyard";
    standing.position = {-7.5, 1.7, 7.5};
    standing.target = {4.0, 3.0, -4.0};
    standing.vertical_fov_degrees = 60.0;
    scene.cameras = {overview, standing};
    return scene;
}

}  // namespace ibl

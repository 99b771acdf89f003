// The demo's textures. Everything is built from one periodic value noise (random values on an
// integer lattice, smoothly interpolated) summed over octaves, and from a running-bond cell
// pattern for blocks, flagstones, tiles and boards. Periods are whole numbers of lattice cells and
// of pattern cells, so every texture tiles without a seam.
#include "procedural_textures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>

#include <glm/common.hpp>
#include <glm/vec3.hpp>

#include "ibl/color.hpp"
#include "core/parallel_for.hpp"

namespace ibl::demo {

namespace {

// A 32-bit integer hash of a lattice point (the "lowbias32" finaliser of C. Wellons' hash
// prospector), good enough that neighbouring cells look unrelated.
std::uint32_t hash(int x, int y, std::uint32_t seed) noexcept {
    std::uint32_t h = std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u ^ seed * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}
float random01(int x, int y, std::uint32_t seed) noexcept { return float(hash(x, y, seed) >> 8) / 16777216.0f; }

int wrap(int i, int period) noexcept { return ((i % period) + period) % period; }

// Value noise at (x, y) in lattice cells, repeating every px by py cells; quintic interpolation
// so the gradient (which the bump map shows) is continuous too.
float value_noise(float x, float y, int px, int py, std::uint32_t seed) noexcept {
    const float fx = std::floor(x), fy = std::floor(y);
    const int ix = int(fx), iy = int(fy);
    auto fade = [](float t) { return t * t * t * (t * (t * 6.0f - 15.0f) + 10.0f); };
    const float tx = fade(x - fx), ty = fade(y - fy);
    auto at = [&](int dx, int dy) { return random01(wrap(ix + dx, px), wrap(iy + dy, py), seed); };
    const float bottom = at(0, 0) + (at(1, 0) - at(0, 0)) * tx;
    const float top = at(0, 1) + (at(1, 1) - at(0, 1)) * tx;
    return bottom + (top - bottom) * ty;
}

// Fractal sum of value noise over texture coordinates u, v in [0,1): octave k has 2^k times the
// cells and half the amplitude of octave k-1. Result in [0,1].
float fbm(float u, float v, int cells_u, int cells_v, int octaves, std::uint32_t seed) noexcept {
    float sum = 0.0f, amplitude = 1.0f, total = 0.0f;
    for (int k = 0; k < octaves; ++k) {
        const int cu = cells_u << k, cv = cells_v << k;
        sum += amplitude * value_noise(u * float(cu), v * float(cv), cu, cv, seed + std::uint32_t(k) * 101u);
        total += amplitude;
        amplitude *= 0.5f;
    }
    return sum / total;
}

// Where (u, v) falls in a pattern of `columns` x `rows` cells whose rows are shifted sideways by
// a fraction of a cell each (running bond): the cell, the position inside it, and the distance
// to its nearest edge in metres for a texture `period` metres wide.
struct Cell {
    int column, row;
    float x, y;        // Inside the cell, 0..1.
    float edge_metres;
};
Cell running_bond(float u, float v, int columns, int rows, float period, const std::function<float(int)>& row_shift) {
    Cell c{};
    const float fy = v * float(rows);
    c.row = wrap(int(std::floor(fy)), rows);
    c.y = fy - std::floor(fy);
    const float fx = u * float(columns) + row_shift(c.row);
    c.column = wrap(int(std::floor(fx)), columns);
    c.x = fx - std::floor(fx);
    const float width = period / float(columns), height = period / float(rows);
    c.edge_metres = std::min(std::min(c.x, 1.0f - c.x) * width, std::min(c.y, 1.0f - c.y) * height);
    return c;
}

glm::vec3 srgb(float r, float g, float b) noexcept {
    return {float(srgb_to_linear(r)), float(srgb_to_linear(g)), float(srgb_to_linear(b))};
}

float smoothstep(float e0, float e1, float x) noexcept {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

struct Texel {
    glm::vec3 color;
    float height;
};

// Fills both maps from a function of the texel centre's (u, v).
SurfaceTextures make(int size, float period, float relief, const std::function<Texel(float, float)>& texel) {
    SurfaceTextures t;
    t.color = Image(size, size, 3);
    t.height = Image(size, size, 1);
    t.period = period;
    t.relief = relief;
    detail::parallel_for(size, [&](std::int64_t begin, std::int64_t end) {
        for (auto y = int(begin); y < int(end); ++y)
            for (int x = 0; x < size; ++x) {
                // Row 0 is the top of the image, where v = 1.
                const Texel s = texel((float(x) + 0.5f) / float(size), 1.0f - (float(y) + 0.5f) / float(size));
                float* c = t.color.pixel(x, y);
                for (int k = 0; k < 3; ++k) c[k] = std::max(s.color[k], 0.0f);
                *t.height.pixel(x, y) = std::clamp(s.height, 0.0f, 1.0f);
            }
    }, 16);
    return t;
}

auto no_shift = [](int) { return 0.0f; };
auto half_shift = [](int row) { return row % 2 ? 0.5f : 0.0f; };

}  // namespace

SurfaceTextures limestone(int size) {
    const glm::vec3 base = srgb(0.80f, 0.76f, 0.67f);
    return make(size, 2.0f, 0.003f, [&](float u, float v) {
        const float n = fbm(u, v, 4, 4, 6, 11u);
        const float grain = fbm(u, v, 96, 96, 2, 12u);
        const float pores = grain > 0.72f ? 0.82f : 1.0f;
        return Texel{base * (0.82f + 0.32f * n) * pores, 0.6f * n + 0.4f * grain * pores};
    });
}

SurfaceTextures ashlar(int size) {
    // Blocks 0.6 m x 0.3 m, half-bond; joints 12 mm wide, recessed.
    const glm::vec3 stone = srgb(0.79f, 0.74f, 0.64f), mortar = srgb(0.62f, 0.60f, 0.55f);
    const float period = 2.4f;
    return make(size, period, 0.02f, [&](float u, float v) {
        const Cell c = running_bond(u, v, 4, 8, period, half_shift);
        const float n = fbm(u, v, 6, 6, 5, 21u);
        const float tint = 0.88f + 0.24f * random01(c.column, c.row, 22u);
        const float face = smoothstep(0.006f, 0.02f, c.edge_metres);
        const glm::vec3 colour = glm::mix(mortar * (0.9f + 0.2f * n), stone * tint * (0.85f + 0.3f * n), face);
        return Texel{colour, face * (0.85f + 0.15f * n)};
    });
}

SurfaceTextures plaster(int size) {
    const glm::vec3 lime = srgb(0.88f, 0.80f, 0.64f), stain = srgb(0.70f, 0.63f, 0.52f);
    return make(size, 4.0f, 0.002f, [&](float u, float v) {
        const float blotch = smoothstep(0.55f, 0.8f, fbm(u, v, 3, 3, 5, 31u));
        const float fine = fbm(u, v, 48, 48, 3, 32u);
        return Texel{glm::mix(lime, stain, 0.6f * blotch) * (0.93f + 0.1f * fine), fine};
    });
}

SurfaceTextures roof_tiles(int size) {
    // Courses of barrel tiles 0.2 m wide and 0.33 m long; each tile's lower end (small v) laps
    // over the top of the tile below, so height falls along the tile and steps up at its foot.
    const glm::vec3 clay = srgb(0.72f, 0.36f, 0.22f), lichen = srgb(0.55f, 0.52f, 0.38f);
    return make(size, 2.0f, 0.05f, [&](float u, float v) {
        const Cell c = running_bond(u, v, 10, 6, 2.0f, no_shift);
        const float barrel = std::sqrt(std::max(std::sin(std::numbers::pi_v<float> * c.x), 0.0f));
        const float lap = 1.0f - c.y;
        const float tint = 0.8f + 0.35f * random01(c.column, c.row, 41u);
        const float moss = smoothstep(0.62f, 0.8f, fbm(u, v, 5, 5, 5, 42u));
        const glm::vec3 colour = glm::mix(clay * tint, lichen, 0.5f * moss) * (0.45f + 0.55f * barrel);
        return Texel{colour, 0.75f * barrel + 0.25f * lap};
    });
}

SurfaceTextures paving(int size) {
    // Courses 0.6 m deep of flagstones 0.75 m long, each course shifted at random; 15 mm joints.
    const glm::vec3 stone = srgb(0.63f, 0.60f, 0.55f), joint = srgb(0.33f, 0.31f, 0.28f);
    const float period = 3.0f;
    return make(size, period, 0.01f, [&](float u, float v) {
        const Cell c = running_bond(u, v, 4, 5, period, [](int row) { return random01(row, 0, 51u); });
        const float n = fbm(u, v, 6, 6, 6, 52u);
        const float tint = 0.85f + 0.3f * random01(c.column, c.row, 53u);
        const float face = smoothstep(0.004f, 0.012f, c.edge_metres);
        return Texel{glm::mix(joint, stone * tint * (0.85f + 0.3f * n), face), face * (0.8f + 0.2f * n)};
    });
}

SurfaceTextures grass(int size) {
    const glm::vec3 dark = srgb(0.22f, 0.36f, 0.11f), light = srgb(0.45f, 0.55f, 0.20f);
    return make(size, 2.0f, 0.015f, [&](float u, float v) {
        const float patches = fbm(u, v, 6, 6, 5, 61u);
        const float blades = fbm(u, v, 128, 128, 2, 62u);
        return Texel{glm::mix(dark, light, patches) * (0.7f + 0.6f * blades), blades};
    });
}

SurfaceTextures timber(int size) {
    // Boards 0.2 m wide along u, with 6 mm gaps; the grain is noise stretched along the boards.
    const glm::vec3 wood = srgb(0.50f, 0.34f, 0.20f);
    const float period = 2.0f;
    return make(size, period, 0.004f, [&](float u, float v) {
        const Cell c = running_bond(v, u, 10, 1, period, no_shift);  // Cells across v: one board each.
        const float grain = fbm(u, v, 3, 60, 3, 71u);
        const float streaks = 0.5f + 0.5f * std::sin(40.0f * grain + 6.0f * random01(c.column, 0, 72u));
        const float tint = 0.8f + 0.35f * random01(c.column, 0, 73u);
        const float face = smoothstep(0.002f, 0.004f, c.edge_metres);
        return Texel{wood * tint * (0.75f + 0.3f * streaks) * (0.3f + 0.7f * face), face * (0.9f + 0.1f * streaks)};
    });
}

}  // namespace ibl::demo

// A clear-sky light probe: the analytic daylight model of Preetham, Shirley & Smits, "A Practical
// Analytic Model for Daylight", SIGGRAPH 1999 (below "PSS99"), with a sun disc and a ground.
//
// Units. Radiance is linear Rec.709 RGB scaled so that its luminance (color.hpp) is the
// photometric luminance in kcd/m² — the unit PSS99 gives its zenith luminance in. The clear sky
// then reads about 2 to 15, the sun about 10^6, and a probe's Σ L dω is an illuminance in klx
// (a summer noon: roughly 100 klx from the sun, 15-25 klx from the sky). The sky and the sun
// are in the same units, so their ratio is physical; scale the probe (or expose the render)
// by about 1/30 to bring a sunlit white wall near 1.
//
// Sun. PSS99 gives the sun's spectral radiance as the extraterrestrial spectrum times the
// transmittances of its appendix. We keep the two that shape the visible sunlight — Rayleigh
// scattering and Ångström aerosol extinction with the paper's turbidity-dependent β — and leave
// out ozone, water vapour and mixed gases, whose absorption bands take only a few per cent of the
// visible light (ozone's Chappuis band the most, around 600 nm). Instead of integrating spectra we
// evaluate each transmittance at one wavelength per Rec.709 primary (near the primaries' dominant
// wavelengths) and apply it to that channel of the extraterrestrial sun. That keeps the sun's
// brightness and its reddening near the horizon within a few per cent of the spectral result
// for a fraction of the code, and it needs no tables typed in by hand.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "ibl/sky.hpp"
#include "ibl/error.hpp"
#include "core/parallel_for.hpp"

namespace ibl {

namespace {

using glm::dvec3;
using std::numbers::pi;

constexpr double radians(double degrees) noexcept { return degrees * pi / 180.0; }
constexpr double degrees(double radians) noexcept { return radians * 180.0 / pi; }

// The sun's angular diameter seen from the Earth, 0.53° (it varies ±1.7% over the year).
constexpr double sun_angular_radius = 0.5 * 0.53 * pi / 180.0;

// The luminous solar constant: the sun's illuminance at normal incidence outside the atmosphere,
// at the mean Earth-Sun distance. Published values lie between 128 and 134 klx; we take 133 klx.
constexpr double extraterrestrial_sun_illuminance_klx = 133.0;

// The sun outside the atmosphere has about the colour of a 5778 K black body; its CIE 1931
// chromaticity (Planck's law integrated against the CIE colour-matching functions).
constexpr double sun_chromaticity_x = 0.3264, sun_chromaticity_y = 0.3358;

// One wavelength (µm) for each Rec.709 primary, near its dominant wavelength, at which the
// atmosphere's transmittance stands for the whole channel.
constexpr std::array<double, 3> channel_wavelength_um = {0.611, 0.549, 0.464};

// PSS99, section 3 (the Perez et al. 1993 all-weather model): the sky's relative distribution
//   F(θ, γ) = (1 + A e^{B / cos θ}) (1 + C e^{D γ} + E cos²γ),
// θ the view direction's angle from the zenith, γ its angle from the sun.
struct PerezCoefficients {
    double A, B, C, D, E;

    double operator()(double cos_theta, double gamma) const noexcept {
        const double cos_gamma = std::cos(gamma);
        return (1.0 + A * std::exp(B / cos_theta)) * (1.0 + C * std::exp(D * gamma) + E * cos_gamma * cos_gamma);
    }
};

// PSS99, appendix: the distribution coefficients as linear functions of the turbidity T, for the
// luminance Y and the chromaticities x and y.
PerezCoefficients luminance_coefficients(double T) noexcept {
    return {0.1787 * T - 1.4630, -0.3554 * T + 0.4275, -0.0227 * T + 5.3251, 0.1206 * T - 2.5771,
            -0.0670 * T + 0.3703};
}
PerezCoefficients x_coefficients(double T) noexcept {
    return {-0.0193 * T - 0.2592, -0.0665 * T + 0.0008, -0.0004 * T + 0.2125, -0.0641 * T - 0.8989,
            -0.0033 * T + 0.0452};
}
PerezCoefficients y_coefficients(double T) noexcept {
    return {-0.0167 * T - 0.2608, -0.0950 * T + 0.0092, -0.0079 * T + 0.2102, -0.0441 * T - 1.6537,
            -0.0109 * T + 0.0529};
}

// PSS99, appendix: zenith luminance (kcd/m²),
//   χ = (4/9 − T/120)(π − 2θs),  Y_z = (4.0453 T − 4.9710) tan χ − 0.2155 T + 2.4192.
double zenith_luminance(double T, double theta_s) noexcept {
    const double chi = (4.0 / 9.0 - T / 120.0) * (pi - 2.0 * theta_s);
    return (4.0453 * T - 4.9710) * std::tan(chi) - 0.2155 * T + 2.4192;
}

// PSS99, appendix: zenith chromaticity as [T² T 1] M [θs³ θs² θs 1]ᵀ.
double zenith_chromaticity(const double (&M)[3][4], double T, double theta_s) noexcept {
    const double t[3] = {T * T, T, 1.0};
    const double s[4] = {theta_s * theta_s * theta_s, theta_s * theta_s, theta_s, 1.0};
    double sum = 0.0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 4; ++j) sum += t[i] * M[i][j] * s[j];
    return sum;
}
constexpr double zenith_x_matrix[3][4] = {{0.00166, -0.00375, 0.00209, 0.0},
                                          {-0.02903, 0.06377, -0.03202, 0.00394},
                                          {0.11693, -0.21196, 0.06052, 0.25886}};
constexpr double zenith_y_matrix[3][4] = {{0.00275, -0.00610, 0.00317, 0.0},
                                          {-0.04214, 0.08970, -0.04153, 0.00516},
                                          {0.15346, -0.26756, 0.06670, 0.26688}};

// CIE xyY -> XYZ -> linear Rec.709 (the inverse of the Rec.709/sRGB RGB->XYZ matrix, D65 white).
// Chromaticities outside the Rec.709 gamut would give negative channels; they are clipped to 0.
dvec3 xyY_to_rec709(double x, double y, double Y) noexcept {
    const double X = x * Y / y;
    const double Z = (1.0 - x - y) * Y / y;
    const dvec3 rgb(3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z,
                    -0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z,
                    0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z);
    return glm::max(rgb, dvec3(0.0));
}

// The clear sky of PSS99 for one sun position and turbidity: Y, x and y each follow
//   value = value_z F(θ, γ) / F(0, θs)   (PSS99, section 3 and appendix).
class PreethamSky {
public:
    PreethamSky(double turbidity, const dvec3& sun)
        : sun_(sun), theta_s_(std::acos(std::clamp(sun.y, 0.0, 1.0))),
          Y_(luminance_coefficients(turbidity)), x_(x_coefficients(turbidity)), y_(y_coefficients(turbidity)),
          Y_zenith_(zenith_luminance(turbidity, theta_s_)),
          x_zenith_(zenith_chromaticity(zenith_x_matrix, turbidity, theta_s_)),
          y_zenith_(zenith_chromaticity(zenith_y_matrix, turbidity, theta_s_)),
          Y_norm_(Y_(1.0, theta_s_)), x_norm_(x_(1.0, theta_s_)), y_norm_(y_(1.0, theta_s_)) {}

    // Sky radiance (no sun) seen in direction d, d.y >= 0.
    dvec3 radiance(const dvec3& d) const noexcept {
        // The e^{B / cos θ} term is 0 in the limit at the horizon; a floor on cos θ reaches it
        // without dividing by zero.
        const double cos_theta = std::max(d.y, 1e-4);
        const double gamma = std::acos(std::clamp(glm::dot(d, sun_), -1.0, 1.0));
        const double Y = Y_zenith_ * Y_(cos_theta, gamma) / Y_norm_;
        const double x = x_zenith_ * x_(cos_theta, gamma) / x_norm_;
        const double y = y_zenith_ * y_(cos_theta, gamma) / y_norm_;
        return xyY_to_rec709(x, y, Y);
    }

private:
    dvec3 sun_;
    double theta_s_;
    PerezCoefficients Y_, x_, y_;
    double Y_zenith_, x_zenith_, y_zenith_;
    double Y_norm_, x_norm_, y_norm_;
};

// The sun's disc radiance at the ground (RGB, luminance in kcd/m²); see the file comment.
dvec3 sun_radiance(double turbidity, double theta_s) noexcept {
    // PSS99, appendix (after Kasten 1966): the relative optical mass of the air along the sun's ray,
    //   m = 1 / (cos θs + 0.15 (93.885 − θs[°])^−1.253).
    const double m = 1.0 / (std::cos(theta_s) + 0.15 * std::pow(93.885 - degrees(theta_s), -1.253));
    // PSS99, appendix: Ångström's turbidity coefficient from the turbidity, with α = 1.3.
    const double beta = 0.04608 * turbidity - 0.04586;
    const double alpha = 1.3;

    const double solid_angle = 2.0 * pi * (1.0 - std::cos(sun_angular_radius));
    const dvec3 outside = xyY_to_rec709(sun_chromaticity_x, sun_chromaticity_y,
                                        extraterrestrial_sun_illuminance_klx / solid_angle);
    dvec3 through;
    for (int c = 0; c < 3; ++c) {
        const double lambda = channel_wavelength_um[std::size_t(c)];
        // PSS99, appendix: Rayleigh scattering τ_R = exp(−0.008735 λ^−4.08 m) and aerosol
        // extinction τ_a = exp(−β λ^−α m), λ in µm.
        const double rayleigh = std::exp(-0.008735 * std::pow(lambda, -4.08) * m);
        const double aerosol = std::exp(-beta * std::pow(lambda, -alpha) * m);
        through[c] = outside[c] * rayleigh * aerosol;
    }
    return through;
}

// Lat-long geometry (DESIGN.md): u = 0.5 + atan2(d.x, −d.z) / 2π, v = acos(d.y) / π.
dvec3 latlong_direction(double u, double v) noexcept {
    const double phi = (u - 0.5) * 2.0 * pi, theta = v * pi;
    return {std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi)};
}

double row_solid_angle(int y, int width, int height) noexcept {
    return 2.0 * pi / width * (std::cos(pi * y / height) - std::cos(pi * (y + 1) / height));
}

// Adds the sun's disc to the sky rows of a lat-long image. Each pixel near the disc gets the sun's
// radiance times the fraction of its area the disc covers, found on a grid of sub-samples fine
// enough that a disc smaller than a pixel still meets several. The fractions are then scaled so
// that the disc's Σ L dω is exactly the sun's radiance times its solid angle, the figure a light
// extracted from it must carry. Sub-samples below the horizon are hidden by the ground.
void add_sun_disc(Image& image, const dvec3& sun, const dvec3& radiance) {
    const int width = image.width(), height = image.height();
    const double pixel_angle = pi / height;
    const int subsamples = std::max(8, int(std::ceil(4.0 * pixel_angle / sun_angular_radius)));
    const double cos_radius = std::cos(sun_angular_radius);

    const double theta_s = std::acos(std::clamp(sun.y, -1.0, 1.0));
    const int y0 = std::max(0, int(std::floor((theta_s - sun_angular_radius) / pixel_angle)) - 1);
    const int y1 = std::min(height / 2 - 1, int(std::floor((theta_s + sun_angular_radius) / pixel_angle)) + 1);
    // Columns: the disc spans sun_angular_radius / sin θ of longitude; near the zenith, all of it.
    const double closest_to_pole = std::max(theta_s - sun_angular_radius - pixel_angle, 1e-6);
    const double half_span_u = std::min(0.5, sun_angular_radius / std::sin(closest_to_pole) / (2.0 * pi));
    const double u_sun = 0.5 + std::atan2(sun.x, -sun.z) / (2.0 * pi);
    const int x_half = std::min(width / 2, int(std::ceil(half_span_u * width)) + 1);
    const int x_centre = int(std::floor(u_sun * width));

    struct Covered {
        int x, y;
        double fraction;
    };
    std::vector<Covered> covered;
    double covered_solid_angle = 0.0;  // Σ fraction · dω over every sub-sample, hidden ones too.
    for (int y = y0; y <= y1; ++y)
        for (int dx = -x_half; dx <= x_half; ++dx) {
            const int x = ((x_centre + dx) % width + width) % width;
            int inside = 0;
            for (int j = 0; j < subsamples; ++j)
                for (int i = 0; i < subsamples; ++i) {
                    const dvec3 d = latlong_direction((x + (i + 0.5) / subsamples) / width,
                                                      (y + (j + 0.5) / subsamples) / height);
                    if (glm::dot(d, sun) >= cos_radius) ++inside;
                }
            if (inside == 0) continue;
            const double fraction = double(inside) / double(subsamples * subsamples);
            covered.push_back({x, y, fraction});
            covered_solid_angle += fraction * row_solid_angle(y, width, height);
        }
    const double sun_solid_angle = 2.0 * pi * (1.0 - cos_radius);
    for (const Covered& c : covered) {
        float* p = image.pixel(c.x, c.y);
        const double weight = c.fraction * sun_solid_angle / covered_solid_angle;
        for (int k = 0; k < 3; ++k) p[k] += float(radiance[k] * weight);
    }
}

void check_sky_options(const SkyOptions& o) {
    if (!(o.turbidity >= 2.0 && o.turbidity <= 10.0))
        throw Error("sky: turbidity must be between 2 (very clear) and 10 (hazy), the range the Preetham model "
                    "was fitted on; got " + std::to_string(o.turbidity));
    if (!(o.ground_albedo >= 0.0 && o.ground_albedo <= 1.0))
        throw Error("sky: ground albedo must be between 0 and 1, got " + std::to_string(o.ground_albedo));
    if (o.width < 16 || o.width > 16384 || o.width % 2 != 0)
        throw Error("sky: probe width must be even and between 16 and 16384 pixels, got " + std::to_string(o.width));
}

std::string sky_name(const SkyOptions& o) {
    std::ostringstream name;
    name << "Preetham sky (T=" << o.turbidity << ", " << o.year << "-" << o.month << "-" << o.day << " " << o.hour_utc
         << "h UTC, lat " << o.latitude_degrees << ", lon " << o.longitude_degrees << ")";
    return name.str();
}

}  // namespace

Probe make_sky_probe(const SkyOptions& options) {
    check_sky_options(options);
    const dvec3 sun = sun_direction(options);
    if (sun.y < 0.0) {
        std::ostringstream message;
        message << sky_name(options) << ": the sun is " << -degrees(std::asin(sun.y))
                << " degrees below the horizon; the model describes daylight only, pick a time between sunrise "
                   "and sunset";
        throw Error(message.str());
    }
    const PreethamSky sky(options.turbidity, sun);
    const int width = options.width, height = options.width / 2;
    Image image(width, height, 3);

    // The upper half holds the sky; the horizon is the boundary between rows height/2 − 1 and height/2.
    detail::parallel_for(height / 2, [&](std::int64_t begin, std::int64_t end) {
        for (auto y = int(begin); y < int(end); ++y)
            for (int x = 0; x < width; ++x) {
                const dvec3 L = sky.radiance(latlong_direction((x + 0.5) / width, (y + 0.5) / height));
                float* p = image.pixel(x, y);
                for (int c = 0; c < 3; ++c) p[c] = float(L[c]);
            }
    }, 8);
    add_sun_disc(image, sun, sun_radiance(options.turbidity, std::acos(sun.y)));

    // The ground: a uniform Lambertian plane of the given albedo lit by the sky and the sun,
    // L = ρ E / π, with E the irradiance of a horizontal plane summed over the sky's pixels.
    dvec3 irradiance(0.0);
    for (int y = 0; y < height / 2; ++y) {
        const double cos_theta = std::cos(pi * (y + 0.5) / height);
        const double weight = cos_theta * row_solid_angle(y, width, height);
        for (int x = 0; x < width; ++x) {
            const float* p = image.pixel(x, y);
            for (int c = 0; c < 3; ++c) irradiance[c] += p[c] * weight;
        }
    }
    const dvec3 ground = options.ground_albedo * irradiance / pi;
    for (int y = height / 2; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            float* p = image.pixel(x, y);
            for (int c = 0; c < 3; ++c) p[c] = float(ground[c]);
        }
    return Probe(std::move(image), ProbeLayout::LatLong, 0.0, sky_name(options));
}

}  // namespace ibl

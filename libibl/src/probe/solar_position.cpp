// The sun's direction for a place and a UTC time.
//
// Declination and the equation of time come from the NOAA Global Monitoring Laboratory's
// "General Solar Position Calculations" (gml.noaa.gov/grad/solcalc/solareqns.PDF), which are
// Spencer's Fourier series (J. W. Spencer, "Fourier series representation of the position of the
// sun", Search 2(5), 1971). They are good to about 0.1° in declination and a minute in time,
// far finer than a sky probe's pixel. Refraction is ignored: the geometric sun is returned.
//
// World frame (DESIGN.md): +Y up, north is -Z, east is +X.
#include <cmath>
#include <numbers>
#include <string>

#include <glm/geometric.hpp>

#include "ibl/sky.hpp"
#include "ibl/error.hpp"

namespace ibl {

namespace {

using std::numbers::pi;

constexpr double radians(double degrees) noexcept { return degrees * pi / 180.0; }

bool is_leap_year(int year) noexcept { return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0; }

int days_in_month(int year, int month) noexcept {
    constexpr int days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    return month == 2 && is_leap_year(year) ? 29 : days[month - 1];
}

// Day of the year, 1 on the 1st of January.
int day_of_year(int year, int month, int day) noexcept {
    int n = day;
    for (int m = 1; m < month; ++m) n += days_in_month(year, m);
    return n;
}

void check_place_and_time(const SkyOptions& o) {
    if (!(o.latitude_degrees >= -90.0 && o.latitude_degrees <= 90.0))
        throw Error("sky: latitude must be between -90 and 90 degrees, got " + std::to_string(o.latitude_degrees));
    if (!std::isfinite(o.longitude_degrees))
        throw Error("sky: longitude must be a finite number of degrees");
    if (o.month < 1 || o.month > 12) throw Error("sky: month must be 1 to 12, got " + std::to_string(o.month));
    if (o.day < 1 || o.day > days_in_month(o.year, o.month))
        throw Error("sky: " + std::to_string(o.year) + "-" + std::to_string(o.month) + " has no day " +
                    std::to_string(o.day));
    if (!(o.hour_utc >= 0.0 && o.hour_utc <= 24.0))
        throw Error("sky: hour_utc must be between 0 and 24, got " + std::to_string(o.hour_utc));
}

}  // namespace

glm::dvec3 sun_direction(const SkyOptions& options) {
    check_place_and_time(options);
    const int days_in_year = is_leap_year(options.year) ? 366 : 365;

    // NOAA: fractional year γ in radians.
    const double gamma = 2.0 * pi / days_in_year *
                         (day_of_year(options.year, options.month, options.day) - 1 + (options.hour_utc - 12.0) / 24.0);
    // NOAA: equation of time (minutes) and solar declination (radians), Spencer's series.
    const double equation_of_time =
        229.18 * (0.000075 + 0.001868 * std::cos(gamma) - 0.032077 * std::sin(gamma) -
                  0.014615 * std::cos(2.0 * gamma) - 0.040849 * std::sin(2.0 * gamma));
    const double declination = 0.006918 - 0.399912 * std::cos(gamma) + 0.070257 * std::sin(gamma) -
                               0.006758 * std::cos(2.0 * gamma) + 0.000907 * std::sin(2.0 * gamma) -
                               0.002697 * std::cos(3.0 * gamma) + 0.00148 * std::sin(3.0 * gamma);
    // NOAA: true solar time (minutes) with the time zone at UTC, and the hour angle (degrees,
    // positive in the afternoon, when the sun stands west of the meridian).
    const double true_solar_minutes = options.hour_utc * 60.0 + equation_of_time + 4.0 * options.longitude_degrees;
    const double hour_angle = radians(true_solar_minutes / 4.0 - 180.0);

    // Equatorial (hour angle, declination) to horizon coordinates, written as the unit vector's
    // components on the local up, east and north axes (the rotation by the colatitude about the
    // east-west axis; e.g. Meeus, "Astronomical Algorithms", 2nd ed., eq. 13.5-13.6).
    const double phi = radians(options.latitude_degrees);
    const double up = std::sin(phi) * std::sin(declination) + std::cos(phi) * std::cos(declination) * std::cos(hour_angle);
    const double east = -std::cos(declination) * std::sin(hour_angle);
    const double north =
        std::cos(phi) * std::sin(declination) - std::sin(phi) * std::cos(declination) * std::cos(hour_angle);
    return glm::normalize(glm::dvec3(east, up, -north));
}

}  // namespace ibl

// The local camera from 2D–3D point pairs: linear starts (normalised DLT, plane homography), then
// Levenberg–Marquardt on the reprojection error in pixels. The model is the compositor's: square
// pixels, principal point at the image centre, so 7 unknowns (rotation 3, centre 3, focal 1).
#include "ibl/camera_calibration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <glm/geometric.hpp>

#include "ibl/error.hpp"
#include "pixel_camera.hpp"

namespace ibl {
namespace {

using glm::dvec2;
using glm::dvec3;

constexpr std::size_t min_pairs = 6;

std::string point_field(std::size_t i) { return "points[" + std::to_string(i) + "]"; }

std::string format_pixel(const dvec2& p) {
    std::ostringstream s;
    s << "(" << p.x << ", " << p.y << ")";
    return s.str();
}

/// The local image's pinhole camera (pixel_camera.hpp) in the axes of the computer-vision
/// literature (H&Z §6.1), the form the refinement steps: camera coordinates are
/// (right, down, forward) · (X − centre), and pixel = principal + focal (x, y) / z.
struct Pose {
    dvec3 right, down, forward, centre;
    double focal = 1.0;  // pixels
};

Pose pose_of(const Camera& camera, glm::ivec2 size) {
    const detail::PixelCamera view(camera, size);
    Pose p;
    p.forward = view.forward();
    p.right = view.right();
    p.down = -view.up();
    p.centre = view.origin();
    p.focal = detail::focal_length_px(camera.vertical_fov_degrees, size.y);
    return p;
}

Camera camera_of(const Pose& p, glm::ivec2 size, double target_distance) {
    Camera c;
    c.position = p.centre;
    c.target = p.centre + p.forward * target_distance;
    c.up = -p.down;
    c.vertical_fov_degrees = detail::vertical_fov_for_focal_length(p.focal, size.y);
    return c;
}

/// Gram–Schmidt on (forward, right): keeps the axes a rotation however the estimate drifted.
void orthonormalise(Pose& p) {
    p.forward = glm::normalize(p.forward);
    p.right = glm::normalize(p.right - glm::dot(p.right, p.forward) * p.forward);
    p.down = glm::cross(p.forward, p.right);  // right × down = forward: a proper rotation
}

double depth(const Pose& p, const dvec3& world) { return glm::dot(world - p.centre, p.forward); }

// --- small dense linear algebra (row-major), enough for 12 unknowns ----------------------------

/// Eigen-decomposition of a symmetric n×n matrix by the cyclic Jacobi method (Golub & Van Loan,
/// "Matrix Computations", 4th ed., Alg. 8.5.3). Returns the eigenvalues ascending and the
/// matching unit eigenvectors as the columns of `vectors`.
struct SymmetricEigen {
    std::vector<double> values, vectors;
    int n = 0;
    std::vector<double> vector(int k) const {
        std::vector<double> v(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) v[std::size_t(i)] = vectors[std::size_t(i * n + k)];
        return v;
    }
};

SymmetricEigen symmetric_eigen(std::vector<double> a, int n) {
    std::vector<double> v(std::size_t(n * n), 0.0);
    for (int i = 0; i < n; ++i) v[std::size_t(i * n + i)] = 1.0;
    auto at = [n](std::vector<double>& m, int r, int c) -> double& { return m[std::size_t(r * n + c)]; };
    double norm = 0.0;
    for (double x : a) norm += x * x;
    for (int sweep = 0; sweep < 100; ++sweep) {
        double off = 0.0;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) off += at(a, p, q) * at(a, p, q);
        if (off <= 1e-30 * norm) break;
        for (int p = 0; p < n; ++p)
            for (int q = p + 1; q < n; ++q) {
                const double apq = at(a, p, q);
                if (apq == 0.0) continue;
                const double tau = (at(a, q, q) - at(a, p, p)) / (2.0 * apq);
                const double t = (tau >= 0.0 ? 1.0 : -1.0) / (std::abs(tau) + std::sqrt(1.0 + tau * tau));
                const double c = 1.0 / std::sqrt(1.0 + t * t), s = t * c;
                for (int k = 0; k < n; ++k) {  // A J
                    const double kp = at(a, k, p), kq = at(a, k, q);
                    at(a, k, p) = c * kp - s * kq;
                    at(a, k, q) = s * kp + c * kq;
                }
                for (int k = 0; k < n; ++k) {  // Jᵀ (A J)
                    const double pk = at(a, p, k), qk = at(a, q, k);
                    at(a, p, k) = c * pk - s * qk;
                    at(a, q, k) = s * pk + c * qk;
                }
                for (int k = 0; k < n; ++k) {  // V J
                    const double kp = at(v, k, p), kq = at(v, k, q);
                    at(v, k, p) = c * kp - s * kq;
                    at(v, k, q) = s * kp + c * kq;
                }
            }
    }
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) order[std::size_t(i)] = i;
    std::sort(order.begin(), order.end(), [&](int x, int y) { return at(a, x, x) < at(a, y, y); });
    SymmetricEigen e;
    e.n = n;
    e.values.resize(std::size_t(n));
    e.vectors.resize(std::size_t(n * n));
    for (int k = 0; k < n; ++k) {
        e.values[std::size_t(k)] = at(a, order[std::size_t(k)], order[std::size_t(k)]);
        for (int i = 0; i < n; ++i) e.vectors[std::size_t(i * n + k)] = at(v, i, order[std::size_t(k)]);
    }
    return e;
}

/// Solves A x = b (n×n, row-major) by Gaussian elimination with partial pivoting; false when A is
/// singular to working precision.
bool solve_linear(std::vector<double> a, std::vector<double>& b, int n) {
    auto at = [&](int r, int c) -> double& { return a[std::size_t(r * n + c)]; };
    for (int col = 0; col < n; ++col) {
        int pivot = col;
        for (int r = col + 1; r < n; ++r)
            if (std::abs(at(r, col)) > std::abs(at(pivot, col))) pivot = r;
        if (!(std::abs(at(pivot, col)) > 1e-300)) return false;
        if (pivot != col) {
            for (int c = 0; c < n; ++c) std::swap(at(col, c), at(pivot, c));
            std::swap(b[std::size_t(col)], b[std::size_t(pivot)]);
        }
        for (int r = col + 1; r < n; ++r) {
            const double m = at(r, col) / at(col, col);
            for (int c = col; c < n; ++c) at(r, c) -= m * at(col, c);
            b[std::size_t(r)] -= m * b[std::size_t(col)];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        double sum = b[std::size_t(r)];
        for (int c = r + 1; c < n; ++c) sum -= at(r, c) * b[std::size_t(c)];
        b[std::size_t(r)] = sum / at(r, r);
    }
    return std::all_of(b.begin(), b.end(), [](double x) { return std::isfinite(x); });
}

/// The unit vector x minimising |A x| for the rows given, i.e. the eigenvector of AᵀA with the
/// smallest eigenvalue (the right singular vector H&Z's DLT takes).
std::vector<double> null_vector(const std::vector<std::vector<double>>& rows) {
    const int n = int(rows.front().size());
    std::vector<double> ata(std::size_t(n * n), 0.0);
    for (const auto& r : rows)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) ata[std::size_t(i * n + j)] += r[std::size_t(i)] * r[std::size_t(j)];
    return symmetric_eigen(std::move(ata), n).vector(0);
}

/// H&Z §4.4.4 normalisation: moves the points' centroid to the origin and scales them so their
/// mean distance from it is √dimension, which makes the DLT's equations well conditioned.
template <int N>
struct Normalisation {
    glm::vec<N, double> centroid{0.0};
    double scale = 1.0;

    explicit Normalisation(const std::vector<glm::vec<N, double>>& points) {
        for (const auto& p : points) centroid += p;
        centroid /= double(points.size());
        double mean = 0.0;
        for (const auto& p : points) mean += glm::length(p - centroid);
        mean /= double(points.size());
        scale = mean > 0.0 ? std::sqrt(double(N)) / mean : 1.0;
    }
    glm::vec<N, double> operator()(const glm::vec<N, double>& p) const { return (p - centroid) * scale; }
};

using Mat34 = std::array<std::array<double, 4>, 3>;
using Mat33 = std::array<std::array<double, 3>, 3>;

/// Principal component analysis of the world points: eigenvalues of their covariance ascending.
SymmetricEigen world_spread(const std::vector<dvec3>& points, dvec3& centroid) {
    centroid = dvec3(0.0);
    for (const auto& p : points) centroid += p;
    centroid /= double(points.size());
    std::vector<double> cov(9, 0.0);
    for (const auto& p : points) {
        const dvec3 d = p - centroid;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) cov[std::size_t(i * 3 + j)] += d[i] * d[j] / double(points.size());
    }
    return symmetric_eigen(std::move(cov), 3);
}

// --- linear starts ---------------------------------------------------------------------------

/// Normalised DLT for the 3×4 camera matrix P (H&Z Alg. 7.1), then the pose read off it: the
/// centre is P's null vector C = −M⁻¹p₄, and with K = diag(f, f, 1) the rows of M = λKR are
/// λf·right, λf·down, λ·forward (the principal point was subtracted from the pixels first).
/// Needs points spanning space; for other sets it returns some camera, which the refinement and
/// the choice of the best start then judge.
std::optional<Pose> dlt_start(const std::vector<dvec2>& q, const std::vector<dvec3>& world) {
    const Normalisation<2> t(q);
    const Normalisation<3> u(world);
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < q.size(); ++i) {
        const dvec3 x = u(world[i]);
        const dvec2 p = t(q[i]);
        const double X[4] = {x.x, x.y, x.z, 1.0};
        std::vector<double> r1(12, 0.0), r2(12, 0.0);
        for (int k = 0; k < 4; ++k) {
            r1[std::size_t(4 + k)] = -X[k];
            r1[std::size_t(8 + k)] = p.y * X[k];
            r2[std::size_t(k)] = X[k];
            r2[std::size_t(8 + k)] = -p.x * X[k];
        }
        rows.push_back(std::move(r1));
        rows.push_back(std::move(r2));
    }
    const std::vector<double> h = null_vector(rows);
    // Undo the normalisations: P = T⁻¹ P̃ U.
    Mat34 pn{}, p{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) pn[r][c] = h[std::size_t(4 * r + c)];
    Mat34 pu{};  // P̃ U, with U = [S·I | −S·centroid]
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) pu[r][c] = pn[r][c] * u.scale;
        pu[r][3] = pn[r][3] - u.scale * (pn[r][0] * u.centroid.x + pn[r][1] * u.centroid.y + pn[r][2] * u.centroid.z);
    }
    for (int c = 0; c < 4; ++c) {  // T⁻¹ = [I/s | centroid]
        p[0][c] = pu[0][c] / t.scale + t.centroid.x * pu[2][c];
        p[1][c] = pu[1][c] / t.scale + t.centroid.y * pu[2][c];
        p[2][c] = pu[2][c];
    }
    std::vector<double> m(9), centre = {-p[0][3], -p[1][3], -p[2][3]};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m[std::size_t(3 * r + c)] = p[r][c];
    if (!solve_linear(m, centre, 3)) return std::nullopt;
    const dvec3 m1(p[0][0], p[0][1], p[0][2]), m2(p[1][0], p[1][1], p[1][2]), m3(p[2][0], p[2][1], p[2][2]);
    const double n3 = glm::length(m3);
    if (!(n3 > 0.0)) return std::nullopt;
    Pose pose;
    pose.centre = dvec3(centre[0], centre[1], centre[2]);
    // λ's sign is free: take the one that puts most points in front.
    int in_front = 0;
    for (const dvec3& x : world) in_front += glm::dot(m3, x - pose.centre) > 0.0 ? 1 : -1;
    const double sign = in_front >= 0 ? 1.0 : -1.0;
    pose.forward = sign * m3 / n3;
    pose.right = sign * m1 / glm::length(m1);
    pose.focal = 0.5 * (glm::length(m1) + glm::length(m2)) / n3;
    orthonormalise(pose);
    return pose;
}

/// The pose from the homography H between a world plane (origin O, axes e1, e2, normal n = e1 × e2)
/// and the image (H&Z Alg. 4.2, normalised DLT). With K = diag(f, f, 1), H = λK[r1 r2 t] where
/// r1, r2 are the plane axes in camera coordinates; r1 ⊥ r2 and |r1| = |r2| give two equations in
/// ω = 1/f² (the image of the absolute conic, Zhang 2000, "A Flexible New Technique for Camera
/// Calibration", §3.1), solved by least squares. Empty when they give no positive ω: the plane is
/// seen (nearly) face-on, where focal length and distance trade off.
std::optional<Pose> plane_start(const std::vector<dvec2>& q, const std::vector<dvec3>& world, const dvec3& origin,
                                const dvec3& e1, const dvec3& e2) {
    std::vector<dvec2> uv;
    for (const auto& x : world) uv.push_back({glm::dot(x - origin, e1), glm::dot(x - origin, e2)});
    const Normalisation<2> tq(q), tp(uv);
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < q.size(); ++i) {
        const dvec2 a = tp(uv[i]), b = tq(q[i]);
        rows.push_back({0, 0, 0, -a.x, -a.y, -1, b.y * a.x, b.y * a.y, b.y});
        rows.push_back({a.x, a.y, 1, 0, 0, 0, -b.x * a.x, -b.x * a.y, -b.x});
    }
    const std::vector<double> h = null_vector(rows);
    Mat33 hn{}, hp{}, H{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) hn[r][c] = h[std::size_t(3 * r + c)];
    for (int r = 0; r < 3; ++r) {  // H̃ Tp, with Tp = [s·I | −s·centroid]
        hp[r][0] = hn[r][0] * tp.scale;
        hp[r][1] = hn[r][1] * tp.scale;
        hp[r][2] = hn[r][2] - tp.scale * (hn[r][0] * tp.centroid.x + hn[r][1] * tp.centroid.y);
    }
    for (int c = 0; c < 3; ++c) {  // Tq⁻¹ (H̃ Tp)
        H[0][c] = hp[0][c] / tq.scale + tq.centroid.x * hp[2][c];
        H[1][c] = hp[1][c] / tq.scale + tq.centroid.y * hp[2][c];
        H[2][c] = hp[2][c];
    }
    const double a1 = H[0][0] * H[0][1] + H[1][0] * H[1][1], b1 = H[2][0] * H[2][1];
    const double a2 = H[0][0] * H[0][0] + H[1][0] * H[1][0] - H[0][1] * H[0][1] - H[1][1] * H[1][1];
    const double b2 = H[2][0] * H[2][0] - H[2][1] * H[2][1];
    const double omega = -(a1 * b1 + a2 * b2) / (a1 * a1 + a2 * a2);
    if (!(omega > 0.0) || !std::isfinite(omega)) return std::nullopt;
    const double f = 1.0 / std::sqrt(omega);
    const dvec3 k1(H[0][0] / f, H[1][0] / f, H[2][0]), k2(H[0][1] / f, H[1][1] / f, H[2][1]),
        k3(H[0][2] / f, H[1][2] / f, H[2][2]);  // K⁻¹ h1, K⁻¹ h2, K⁻¹ h3
    // The plane's origin (the points' centroid) is in front: t.z = λ h33 > 0.
    const double lambda = (H[2][2] >= 0.0 ? 2.0 : -2.0) / (glm::length(k1) + glm::length(k2));
    const dvec3 r1 = glm::normalize(lambda * k1);
    const dvec3 r2 = glm::normalize(lambda * k2 - glm::dot(lambda * k2, r1) * r1);
    const dvec3 r3 = glm::cross(r1, r2);
    const dvec3 t = lambda * k3;
    // R = [r1 r2 r3] [e1 e2 n]ᵀ maps world directions to camera ones; its rows are the axes.
    const dvec3 n = glm::cross(e1, e2);
    Pose pose;
    pose.right = r1.x * e1 + r2.x * e2 + r3.x * n;
    pose.down = r1.y * e1 + r2.y * e2 + r3.y * n;
    pose.forward = r1.z * e1 + r2.z * e2 + r3.z * n;
    pose.centre = origin - (t.x * pose.right + t.y * pose.down + t.z * pose.forward);
    pose.focal = f;
    orthonormalise(pose);
    return pose;
}

/// Cameras round the points' centroid looking at it from the 14 directions of a cube's faces and
/// corners (up +Y, or +Z looking along Y), for lenses of 15° to 100°, each at the distance at
/// which the points' world extent spans their pixel extent.
std::vector<Pose> surrounding_starts(const std::vector<dvec2>& q, const std::vector<dvec3>& world, const dvec3& centroid,
                                     glm::ivec2 size) {
    dvec2 pixel_centroid(0.0);
    for (const auto& p : q) pixel_centroid += p / double(q.size());
    double pixel_extent = 0.0;
    for (const auto& p : q) pixel_extent = std::max(pixel_extent, glm::length(p - pixel_centroid));
    double world_extent = 0.0;
    for (const auto& w : world) world_extent = std::max(world_extent, glm::length(w - centroid));
    if (!(pixel_extent > 0.0) || !(world_extent > 0.0)) return {};
    std::vector<dvec3> directions;
    for (int axis = 0; axis < 3; ++axis)
        for (const double sign : {-1.0, 1.0}) {
            dvec3 d(0.0);
            d[axis] = sign;
            directions.push_back(d);
        }
    for (const double x : {-1.0, 1.0})
        for (const double y : {-1.0, 1.0})
            for (const double z : {-1.0, 1.0}) directions.push_back(glm::normalize(dvec3(x, y, z)));
    std::vector<Pose> starts;
    for (const double fov : {15.0, 25.0, 35.0, 50.0, 65.0, 80.0, 100.0}) {
        Camera camera;
        camera.vertical_fov_degrees = fov;
        const double distance = world_extent * detail::focal_length_px(fov, size.y) / pixel_extent;
        for (const dvec3& d : directions) {
            camera.position = centroid + d * distance;
            camera.target = centroid;
            camera.up = std::abs(d.y) > 0.99 ? dvec3(0.0, 0.0, -d.y) : dvec3(0.0, 1.0, 0.0);
            starts.push_back(pose_of(camera, size));
        }
    }
    return starts;
}

/// The largest subset of at least four world points on one plane (within `tolerance`), found by
/// trying the planes through every triple of the first points: floor markers are usually most of
/// a user's pairs. Empty when no four points are coplanar.
struct Plane {
    std::vector<std::size_t> members;
    dvec3 origin, e1, e2;
};

std::optional<Plane> largest_plane(const std::vector<dvec3>& world, double tolerance) {
    const std::size_t tried = std::min<std::size_t>(world.size(), 40);
    std::vector<std::size_t> best;
    for (std::size_t i = 0; i < tried; ++i)
        for (std::size_t j = i + 1; j < tried; ++j)
            for (std::size_t k = j + 1; k < tried; ++k) {
                const dvec3 normal = glm::cross(world[j] - world[i], world[k] - world[i]);
                const double length = glm::length(normal);
                if (!(length > 1e-6 * tolerance * tolerance)) continue;  // a line, not a plane
                std::vector<std::size_t> members;
                for (std::size_t m = 0; m < world.size(); ++m)
                    if (std::abs(glm::dot(world[m] - world[i], normal / length)) <= tolerance) members.push_back(m);
                if (members.size() > best.size()) best = std::move(members);
            }
    if (best.size() < 4) return std::nullopt;
    std::vector<dvec3> points;
    for (std::size_t m : best) points.push_back(world[m]);
    Plane plane;
    plane.members = std::move(best);
    const SymmetricEigen spread = world_spread(points, plane.origin);
    const auto axis = [&](int k) {
        const auto v = spread.vector(k);
        return dvec3(v[0], v[1], v[2]);
    };
    plane.e1 = axis(2);
    plane.e2 = axis(1);
    return plane;
}

// --- refinement ------------------------------------------------------------------------------

constexpr int parameter_count = 7;  // rotation 3, centre 3, log focal 1

/// Pixel residuals of every pair, false when a point is not in front of the camera.
bool residuals(const Pose& pose, const std::vector<dvec2>& q, const std::vector<dvec3>& world, std::vector<double>& r) {
    r.resize(2 * q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
        const dvec3 d = world[i] - pose.centre;
        const double z = glm::dot(d, pose.forward);
        if (!(z > 0.0)) return false;
        r[2 * i] = pose.focal * glm::dot(d, pose.right) / z - q[i].x;
        r[2 * i + 1] = pose.focal * glm::dot(d, pose.down) / z - q[i].y;
    }
    return true;
}

/// The squared pixel error with points behind the camera projected through it as a projective
/// camera matrix would (x/z of either sign): how well a start fits apart from that.
double projective_cost(const Pose& pose, const std::vector<dvec2>& q, const std::vector<dvec3>& world) {
    double cost = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        const dvec3 d = world[i] - pose.centre;
        const double z = glm::dot(d, pose.forward);
        if (z == 0.0) return std::numeric_limits<double>::infinity();
        const dvec2 e(pose.focal * glm::dot(d, pose.right) / z - q[i].x, pose.focal * glm::dot(d, pose.down) / z - q[i].y);
        cost += glm::dot(e, e);
    }
    return cost;
}

double sum_of_squares(const std::vector<double>& r) {
    double s = 0.0;
    for (double x : r) s += x * x;
    return s;
}

/// Rodrigues' formula: v turned by |w| radians about w.
dvec3 rotate(const dvec3& v, const dvec3& w) {
    const double angle = glm::length(w);
    if (angle < 1e-300) return v;
    const dvec3 k = w / angle;
    return v * std::cos(angle) + glm::cross(k, v) * std::sin(angle) + k * glm::dot(k, v) * (1.0 - std::cos(angle));
}

/// The pose moved by a parameter step: a small rotation of the axes (world frame), the centre in
/// units of `scale` (the scene's size, so all steps are of like magnitude), the focal length by a
/// factor e^δ (it stays positive).
Pose step(const Pose& p, const double* delta, double scale) {
    const dvec3 w(delta[0], delta[1], delta[2]);
    Pose out = p;
    out.right = rotate(p.right, w);
    out.forward = rotate(p.forward, w);
    out.centre = p.centre + scale * dvec3(delta[3], delta[4], delta[5]);
    out.focal = p.focal * std::exp(delta[6]);
    orthonormalise(out);
    return out;
}

/// Levenberg–Marquardt (Levenberg 1944; Marquardt 1963, "An Algorithm for Least-Squares Estimation
/// of Nonlinear Parameters", with his scaling of the damping by the diagonal of JᵀJ) on the pixel
/// residuals; the Jacobian by central differences. Steps that put a point behind the camera are
/// refused like steps that raise the error.
Pose refine(Pose pose, const std::vector<dvec2>& q, const std::vector<dvec3>& world, double scale) {
    constexpr double h = 1e-7;
    const std::size_t m = 2 * q.size();
    std::vector<double> r, plus, minus, trial;
    if (!residuals(pose, q, world, r)) return pose;
    double cost = sum_of_squares(r), damping = 1e-3;
    std::vector<double> jacobian(m * parameter_count);
    for (int iteration = 0; iteration < 200; ++iteration) {
        for (int k = 0; k < parameter_count; ++k) {
            double delta[parameter_count] = {};
            delta[k] = h;
            const bool a = residuals(step(pose, delta, scale), q, world, plus);
            delta[k] = -h;
            const bool b = residuals(step(pose, delta, scale), q, world, minus);
            if (!a || !b) return pose;  // at the edge of the valid poses: stop where it is valid
            for (std::size_t i = 0; i < m; ++i) jacobian[i * parameter_count + std::size_t(k)] = (plus[i] - minus[i]) / (2.0 * h);
        }
        std::vector<double> jtj(parameter_count * parameter_count, 0.0), jtr(parameter_count, 0.0);
        for (std::size_t i = 0; i < m; ++i)
            for (int a = 0; a < parameter_count; ++a) {
                const double ja = jacobian[i * parameter_count + std::size_t(a)];
                jtr[std::size_t(a)] += ja * r[i];
                for (int b = 0; b < parameter_count; ++b)
                    jtj[std::size_t(a * parameter_count + b)] += ja * jacobian[i * parameter_count + std::size_t(b)];
            }
        bool improved = false;
        while (!improved && damping < 1e12) {
            std::vector<double> a = jtj, delta(parameter_count);
            for (int k = 0; k < parameter_count; ++k) {
                const double diagonal = std::max(jtj[std::size_t(k * parameter_count + k)], 1e-12);
                a[std::size_t(k * parameter_count + k)] += damping * diagonal;
                delta[std::size_t(k)] = -jtr[std::size_t(k)];
            }
            if (solve_linear(a, delta, parameter_count)) {
                const Pose candidate = step(pose, delta.data(), scale);
                if (residuals(candidate, q, world, trial) && sum_of_squares(trial) < cost) {
                    const double gain = cost - sum_of_squares(trial);
                    pose = candidate;
                    r = trial;
                    cost = sum_of_squares(trial);
                    damping = std::max(damping * 0.1, 1e-12);
                    improved = true;
                    if (gain <= 1e-14 * std::max(cost, 1e-300) || cost < 1e-24) return pose;
                    continue;
                }
            }
            damping *= 10.0;
        }
        if (!improved) return pose;  // no step lowers the error: a minimum
    }
    return pose;
}

void check_input(const std::vector<PointPair>& pairs, glm::ivec2 size) {
    if (size.x < 1 || size.y < 1)
        throw Error("points: the image size " + std::to_string(size.x) + "x" + std::to_string(size.y) + " must be positive");
    if (pairs.size() < min_pairs)
        throw Error("points: " + std::to_string(pairs.size()) + " point pairs given; solving a camera needs at least " +
                    std::to_string(min_pairs));
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const PointPair& p = pairs[i];
        if (!std::isfinite(p.pixel.x) || !std::isfinite(p.pixel.y)) throw Error(point_field(i) + ".pixel: not a finite number");
        if (!std::isfinite(p.world.x) || !std::isfinite(p.world.y) || !std::isfinite(p.world.z))
            throw Error(point_field(i) + ".world: not a finite number");
        if (p.pixel.x < 0.0 || p.pixel.y < 0.0 || p.pixel.x > size.x || p.pixel.y > size.y)
            throw Error(point_field(i) + ".pixel: " + format_pixel(p.pixel) + " lies outside the " + std::to_string(size.x) +
                        "x" + std::to_string(size.y) + " image");
    }
}

}  // namespace

std::optional<glm::dvec2> project_to_pixel(const Camera& camera, glm::ivec2 size, const glm::dvec3& world) {
    return detail::PixelCamera(camera, size).project(world);
}

CameraFit evaluate_camera(const Camera& camera, const std::vector<PointPair>& pairs, glm::ivec2 size) {
    CameraFit fit;
    fit.camera = camera;
    fit.pairs = pairs;
    double sum = 0.0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto pixel = project_to_pixel(camera, size, pairs[i].world);
        if (!pixel) throw Error(point_field(i) + ".world: lies behind the camera");
        const double e = glm::length(*pixel - pairs[i].pixel);
        fit.errors_px.push_back(e);
        sum += e * e;
        if (e > fit.worst_px) {
            fit.worst_px = e;
            fit.worst = i;
        }
    }
    fit.rms_px = pairs.empty() ? 0.0 : std::sqrt(sum / double(pairs.size()));
    return fit;
}

CameraFit solve_camera(const std::vector<PointPair>& pairs, glm::ivec2 size, const std::optional<Camera>& start) {
    check_input(pairs, size);
    const dvec2 principal = 0.5 * dvec2(size);
    std::vector<dvec2> q;
    std::vector<dvec3> world;
    for (const PointPair& p : pairs) {
        q.push_back(p.pixel - principal);
        world.push_back(p.world);
    }

    dvec3 centroid;
    const SymmetricEigen spread = world_spread(world, centroid);
    const double extent = std::sqrt(std::max(spread.values[2], 0.0));
    if (!(extent > 0.0) || std::sqrt(std::max(spread.values[1], 0.0)) < 1e-6 * extent)
        throw Error("points: the world points lie on one line; a camera needs them spread over a plane or in space");
    {
        const Normalisation<2> n(q);
        double sxx = 0.0, syy = 0.0, sxy = 0.0;
        for (const auto& p : q) {
            const dvec2 d = p - n.centroid;
            sxx += d.x * d.x;
            syy += d.y * d.y;
            sxy += d.x * d.y;
        }
        const double mean = 0.5 * (sxx + syy), radius = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
        if (!(mean > 0.0) || std::sqrt(std::max(mean - radius, 0.0)) < 1e-6 * std::sqrt(mean + radius))
            throw Error("points: the pixels lie on one line; click points spread over the image");
    }

    std::vector<Pose> starts;
    // A plane seen face-on (its homography gives no focal length) is fitted as well by any lens at
    // a matching distance: an error when the pairs fit a camera at all, unless a start gives the lens.
    bool focal_unknown = false;
    auto face_on = [] {
        return Error("points: the world points all lie on one plane seen (nearly) face-on, where the focal length "
                     "cannot be told from the distance; add points off the plane or give vertical_fov_degrees");
    };
    const std::optional<Plane> plane = largest_plane(world, 1e-3 * extent);
    const bool coplanar = plane && plane->members.size() == pairs.size();
    if (plane) {
        std::vector<dvec2> pq;
        std::vector<dvec3> pw;
        for (std::size_t m : plane->members) {
            pq.push_back(q[m]);
            pw.push_back(world[m]);
        }
        if (auto pose = plane_start(pq, pw, plane->origin, plane->e1, plane->e2)) starts.push_back(*pose);
        else focal_unknown = coplanar;
    }
    if (!coplanar)
        if (auto pose = dlt_start(q, world)) starts.push_back(*pose);
    if (start) starts.push_back(pose_of(*start, size));

    std::optional<Pose> best;
    double best_cost = std::numeric_limits<double>::infinity();
    // Of the starts that see some point behind them, the one that fits the pixels best when
    // "behind" is allowed (the projective fit the DLT makes) names the culprit.
    std::optional<std::size_t> behind;
    double behind_cost = std::numeric_limits<double>::infinity();
    std::vector<double> r;
    auto consider = [&](const Pose& s) {
        if (!residuals(s, q, world, r)) {
            const double cost = projective_cost(s, q, world);
            if (cost < behind_cost) {
                behind_cost = cost;
                for (std::size_t i = world.size(); i-- > 0;)
                    if (!(depth(s, world[i]) > 0.0)) behind = i;
            }
            return;
        }
        const Pose refined = refine(s, q, world, extent);
        if (residuals(refined, q, world, r) && sum_of_squares(r) < best_cost) {
            best_cost = sum_of_squares(r);
            best = refined;
        }
    };
    for (const Pose& s : starts) consider(s);
    // Few, noisy or nearly coplanar points give poor linear estimates, and refinement from a poor
    // start can settle in a telephoto minimum. Once a linear start has fitted all points in front
    // of the camera (else its point behind is the error to report), or where the plane gave no
    // lens, cameras looking at the points from around them, for a range of lenses, start
    // refinements too.
    if (best || focal_unknown)
        for (const Pose& s : surrounding_starts(q, world, centroid, size)) consider(s);
    if (!best) {
        if (behind)
            throw Error(point_field(*behind) + ".world: lies behind the camera that fits the points best (a pixel "
                        "paired with the wrong world point?)");
        throw Error("points: no camera fits these pairs; check that each pixel shows its world point");
    }
    double mean_depth = 0.0;
    for (const auto& w : world) mean_depth += depth(*best, w);
    const CameraFit fit = evaluate_camera(camera_of(*best, size, mean_depth / double(world.size())), pairs, size);
    // A fit off by a twentieth of the image is no camera of these points: some pixel is paired
    // with the wrong world point, or the world points are wrong.
    if (!(fit.rms_px <= 0.05 * glm::length(dvec2(size)))) {
        std::ostringstream problem;
        problem << "no pinhole camera fits these pairs (RMS " << fit.rms_px << " px); the worst is " << point_field(fit.worst)
                << ": check that each pixel shows its world point";
        throw Error("points: " + problem.str());
    }
    if (focal_unknown && !start) throw face_on();
    return fit;
}

}  // namespace ibl

#pragma once
// Internal: exact nearest-site search on the unit sphere for Lloyd relaxation (Kollig & Keller
// 2003), whose every step assigns each working-grid cell to its nearest site. Header-only so the
// tests check the very code the library runs against a linear scan.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace ibl::detail {

/// Index of the site nearest to d (largest dot product; the lowest index among equals) by
/// testing every site.
inline int nearest_site_linear(const glm::dvec3& d, const std::vector<glm::dvec3>& sites) noexcept {
    int best = 0;
    double best_dot = -2.0;
    for (int s = 0; s < int(sites.size()); ++s) {
        const double c = glm::dot(d, sites[s]);
        if (c > best_dot) best_dot = c, best = s;
    }
    return best;
}

/// The same answer as nearest_site_linear, found from a guess (a nearby direction's nearest site,
/// or this cell's from the previous Lloyd step) by testing only the sites the triangle inequality
/// leaves in play. With chords |a - b| (a metric on the sphere): a site s at chord C from the
/// guess g is at least C - |d - g| from d, so once C > |d - g| + |d - best| + margin it cannot beat
/// the best site so far, nor can any site farther from g. Each site keeps its nearest neighbours
/// sorted by chord, and the search walks g's list until that bound; the margin (1e-6, far above
/// the rounding of chords from dot products, ~3e-8) leaves every pruned site's dot product
/// below the best one's by more than its rounding, so ties and near ties come out as the
/// linear scan has them. The sites must not be empty.
class NearestSite {
public:
    explicit NearestSite(const std::vector<glm::dvec3>& sites)
        : sites_(sites), list_length_(std::min<int>(int(sites.size()), max_list_length)) {
        const int n = int(sites.size());
        neighbours_.resize(std::size_t(n) * list_length_);
        std::vector<Neighbour> all(n);
        for (int g = 0; g < n; ++g) {
            for (int s = 0; s < n; ++s) {
                const glm::dvec3 e = sites[s] - sites[g];
                all[s] = {sites[s], glm::dot(e, e), s};
            }
            // g itself first (chord 0, and the lowest index among coincident sites second).
            const auto closer = [g](const Neighbour& a, const Neighbour& b) {
                if ((a.site == g) != (b.site == g)) return a.site == g;
                return a.chord2 < b.chord2 || (a.chord2 == b.chord2 && a.site < b.site);
            };
            std::nth_element(all.begin(), all.begin() + list_length_, all.end(), closer);
            std::sort(all.begin(), all.begin() + list_length_, closer);
            std::copy_n(all.begin(), list_length_, neighbours_.begin() + std::ptrdiff_t(g) * list_length_);
        }
    }

    int operator()(const glm::dvec3& d, int guess) const noexcept {
        const Neighbour* list = neighbours_.data() + std::size_t(guess) * list_length_;
        int best = guess;
        double best_dot = glm::dot(d, list[0].direction);
        // Squared chords: a square root's latency would be the search's largest cost, so only an
        // improvement on the guess, rare from a good one, takes one. While the guess is the best,
        // the bound (2 |d - g| + margin)² is at most 4 |d - g|² + 9 margin, as |d - g| <= 2.
        const double to_guess2 = std::max(0.0, 2.0 - 2.0 * best_dot);
        double reach2 = 4.0 * to_guess2 + 9.0 * margin;
        for (int j = 1; j < list_length_; ++j) {
            const Neighbour& n = list[j];
            if (n.chord2 > reach2) return best;
            const double c = glm::dot(d, n.direction);
            if (c > best_dot || (c == best_dot && n.site < best)) {
                best_dot = c, best = n.site;
                const double reach = std::sqrt(to_guess2) + std::sqrt(std::max(0.0, 2.0 - 2.0 * c)) + margin;
                reach2 = reach * reach;
            }
        }
        // The bound reaches past g's list (many sites, or a poor guess): test them all.
        return list_length_ == int(sites_.size()) ? best : nearest_site_linear(d, sites_);
    }

private:
    static constexpr int max_list_length = 64;
    static constexpr double margin = 1e-6;

    struct Neighbour {
        glm::dvec3 direction;
        double chord2;  // |direction - the list's own site|²
        int site;
    };

    std::vector<glm::dvec3> sites_;
    int list_length_;
    std::vector<Neighbour> neighbours_;  // site g's list at g * list_length_
};

}  // namespace ibl::detail

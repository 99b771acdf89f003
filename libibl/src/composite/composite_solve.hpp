#pragma once
// The composite's radiosity solves (calibration, with and without the objects) and its progress
// over them and the shading.
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "ibl/compositor.hpp"
#include "ibl/radiosity.hpp"

namespace ibl::detail {

/// The composite's progress as a share of the whole: each stage an equal, fixed share (the solves
/// and the shading take comparable times on the scenes of docs/compositing.md). Reports never go
/// back, and come at most every thousandth, so a Python callback is not called for every step.
class StageProgress {
public:
    StageProgress(const CompositeProgress& callback, std::size_t stages) : callback_(callback), stages_(stages) {}

    /// Starts the next stage.
    void begin(const std::string& name) {
        ++current_;
        name_ = name;
        report(0.0);
    }
    /// The current stage's own share done, in [0, 1].
    void report(double fraction) {
        if (!callback_) return;
        const double overall = std::max(last_, (double(current_) + std::clamp(fraction, 0.0, 1.0)) / double(stages_));
        if (name_ == reported_name_ && overall < last_ + 1e-3) return;
        last_ = overall;
        reported_name_ = name_;
        callback_(name_, overall);
    }
    void finish() {
        if (callback_) callback_("done", 1.0);
    }

private:
    const CompositeProgress& callback_;
    std::size_t stages_;
    std::size_t current_ = std::size_t(-1);
    std::string name_, reported_name_;
    double last_ = 0.0;
};

/// Solves `model` with the `exclude`d groups left out, as stage "<what> solve"; warns naming the
/// job when it stops above radiosity.threshold.
RadiositySolution solve(const CompositeJob& job, const RadiosityModel& model, std::vector<SurfaceGroup> exclude, const char* what,
                        StageProgress& progress);

}  // namespace ibl::detail

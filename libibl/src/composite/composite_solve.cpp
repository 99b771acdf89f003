#include "composite_solve.hpp"

#include <sstream>
#include <utility>

#include "ibl/log.hpp"

namespace ibl::detail {

RadiositySolution solve(const CompositeJob& job, const RadiosityModel& model, std::vector<SurfaceGroup> exclude, const char* what,
                        StageProgress& progress) {
    progress.begin(std::string(what) + " solve");
    RadiositySolveOptions options;
    options.threshold = job.threshold;
    options.refine_levels = job.refine_levels;
    options.refine_tolerance = job.refine_tolerance;
    options.exclude = std::move(exclude);
    options.progress = [&progress](double fraction) { progress.report(fraction); };
    RadiositySolution solution = model.solve(options);
    if (!solution.report().converged) {
        std::ostringstream message;
        message << job.name << ": the " << what << " radiosity solve stopped at unshot share "
                << solution.report().unshot_share << " above radiosity.threshold " << job.threshold;
        warn(message.str());
    }
    return solution;
}

}  // namespace ibl::detail

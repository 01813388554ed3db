#include "bench_plot.h"
namespace bvxtool {
bvx::Status writePlots(const PlotRequest&, const bvx::BuilderDesc&, Progress&, PlotData&) {
    return bvx::Status(bvx::ErrorCode::InvalidArgument, "--plot: not yet");
}
}  // namespace bvxtool

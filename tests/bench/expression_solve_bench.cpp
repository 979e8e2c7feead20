// What the shape rig's solve costs per frame of motion, everything included: the bounded least
// squares, the opposing pairs, the trust and the cross-validation against the marker rig (a
// held-out update per marker, a masked solve where that leaves the box). On a head of 33
// vertices carrying the first 53 ARKit shapes with correlated displacements
// (tests/support/blendshape_problems.hpp), the default settings, and a 100 Hz sequence of
// weights in [0, 1] with the corpus's 0.03 cm marker noise. The reference in the same run is
// one bare warm-started BoundedLeastSquares solve of the same 53 shapes, the solve's ridge, L1
// and temporal terms, none held at 0 (the solve holds the 10 eyeLook and eyeBlink ones): the
// ratio is what everything around it costs. The marker interpolant's kernel is the identity;
// its values do not change the work. One thread.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "face/arkit_shapes.hpp"
#include "render/rig/expression_solve.hpp"
#include "tests/bench/bench_markdown.hpp"
#include "tests/bench/per_iteration_reporter.hpp"
#include "tests/support/blendshape_problems.hpp"

namespace {

using Eigen::VectorXd;

constexpr int kShapes = 53, kFrames = 400;

struct Setup {
  lasyn::AvatarMesh mesh;
  std::unique_ptr<lasyn::ExpressionBlend> blend;
  std::unique_ptr<lasyn::ExpressionSolve> solve;
  std::unique_ptr<lasyn::BoundedLeastSquares> bare;
  std::vector<Eigen::Matrix3Xd> frames;
};

lasyn::AvatarMesh shaped_head(const Eigen::MatrixXd& a) {
  lasyn::AvatarMesh mesh;
  for (int m = 0; m < lasyn::kMarkerCount; ++m) {
    mesh.positions.emplace_back(static_cast<float>(m), 0, 0);
    mesh.marker_vertices[m] = m;
  }
  for (int k = 0; k < kShapes; ++k) {
    lasyn::ExpressionShape shape{std::string(lasyn::shape_name(lasyn::arkit_shapes()[k])), {}, {}};
    for (int m = 0; m < lasyn::kMarkerCount; ++m) {
      shape.vertices.push_back(m);
      shape.deltas.push_back(a.block<3, 1>(3 * m, k).cast<float>());
    }
    mesh.expressions.push_back(shape);
  }
  return mesh;
}

const Setup& setup() {
  static Setup s;
  if (s.solve) return s;
  lasyn::Rng rng(19);
  const Eigen::MatrixXd a =
      lasyn::testing_support::correlated_shapes(3 * lasyn::kMarkerCount, kShapes, rng);
  s.mesh = shaped_head(a);
  s.blend = std::make_unique<lasyn::ExpressionBlend>(s.mesh);
  const lasyn::SceneRig settings;
  s.solve = std::make_unique<lasyn::ExpressionSolve>(
      s.mesh, *s.blend, Eigen::MatrixXd::Identity(lasyn::kMarkerCount, lasyn::kMarkerCount),
      settings);
  lasyn::BoundedLeastSquaresProblem p;
  p.a = s.blend->at_markers();
  const double scale = p.a.colwise().squaredNorm().mean();
  p.r = settings.ridge * scale * Eigen::MatrixXd::Identity(kShapes, kShapes);
  p.mu = settings.l1 * scale;
  p.tau = settings.temporal * scale;
  p.lo = VectorXd::Zero(kShapes);
  p.hi = VectorXd::Ones(kShapes);
  s.bare = std::make_unique<lasyn::BoundedLeastSquares>(p);
  const lasyn::Rng weights(20);
  for (int t = 0; t < kFrames; ++t) {
    const VectorXd w =
        lasyn::testing_support::sequence_weights(kShapes, t, weights).cwiseMax(0.0).cwiseMin(1.0);
    const VectorXd b = lasyn::testing_support::observe(p.a, w, 0.03, rng);
    s.frames.emplace_back(Eigen::Map<const Eigen::Matrix3Xd>(b.data(), 3, lasyn::kMarkerCount));
  }
  return s;
}

// Frame indices 0, 1, ..., kFrames - 1, kFrames - 1, ..., 0, 0, 1, ...
int frame_at(long step) {
  const long t = step % (2 * kFrames);
  return static_cast<int>(t < kFrames ? t : 2 * kFrames - 1 - t);
}

void BM_ExpressionSolve(benchmark::State& state) {
  const Setup& s = setup();
  VectorXd w = VectorXd::Zero(kShapes);
  long step = 0;
  for (auto _ : state) {
    w = s.solve->solve(s.frames[frame_at(step++)], w);
    benchmark::DoNotOptimize(w.data());
  }
}

void BM_BareSolve(benchmark::State& state) {
  const Setup& s = setup();
  VectorXd w = VectorXd::Zero(kShapes);
  long step = 0;
  for (auto _ : state) {
    const Eigen::Matrix3Xd& frame = s.frames[frame_at(step++)];
    const VectorXd b = Eigen::Map<const VectorXd>(frame.data(), frame.size());
    w = s.bare->solve(b, w, w).x;
    benchmark::DoNotOptimize(w.data());
  }
}

BENCHMARK(BM_ExpressionSolve)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareSolve)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  lasyn::bench::PerIterationReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const lasyn::bench::PerIterationReporter::Figures whole = reporter.figures("BM_ExpressionSolve");
  const lasyn::bench::PerIterationReporter::Figures bare = reporter.figures("BM_BareSolve");
  std::printf("expression solve: %.1f us/frame (%.1f us CPU); one bare solve %.1f us; ratio %.1f\n",
              1e6 * whole.seconds, 1e6 * whole.cpu_seconds, 1e6 * bare.seconds,
              whole.seconds / bare.seconds);
  lasyn::bench::MarkdownTable table({"solve", "µs / frame", "CPU µs / frame", "× one bare solve"});
  table.row({"ExpressionSolve::solve (with cross-validation)",
             fmt::format("{:.1f}", 1e6 * whole.seconds),
             fmt::format("{:.1f}", 1e6 * whole.cpu_seconds),
             fmt::format("{:.1f}", whole.seconds / bare.seconds)});
  table.row({"one bare warm-started solve", fmt::format("{:.1f}", 1e6 * bare.seconds),
             fmt::format("{:.1f}", 1e6 * bare.cpu_seconds), "1.0"});
  lasyn::bench::write_markdown_section(
      "## expression_solve_bench: the shape rig's solve per frame\n\n" +
      fmt::format("{} shapes on 33 markers, default settings, {} frames of a 100 Hz sequence "
                  "with 0.03 cm noise walked back and forth; one thread.\n\n",
                  kShapes, kFrames) +
      table.str());
  benchmark::Shutdown();
  return 0;
}

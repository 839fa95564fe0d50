// Building the closed blocky mesh of a heightfield (done once per terrain for the mesh
// backends) and the heavy procedural mesh used by the backend benchmarks.
#include <benchmark/benchmark.h>

#include "geometry/heightfield_mesh.h"
#include "geometry/procedural_terrain.h"

namespace motionopt {
namespace {

void BM_HeightfieldToMesh(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Heightfield hf = boxes_heightfield(HeightfieldGrid{n, n, 0.1, Eigen::Vector2d::Zero()},
                                           n * n / 100, 0.1, 1.5, 12, 1);
  size_t triangles = 0;
  for (auto _ : state) {
    const TriangleMesh m = heightfield_to_mesh(hf, 1.0);
    triangles = m.triangles.size();
    benchmark::DoNotOptimize(m.vertices.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n * n);  // cells
}
BENCHMARK(BM_HeightfieldToMesh)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_BumpyTerrainMesh(benchmark::State& state) {
  for (auto _ : state) {
    const TriangleMesh m =
        bumpy_terrain_mesh(50.0, static_cast<size_t>(state.range(0)), 1.0, 5.0, 1);
    benchmark::DoNotOptimize(m.vertices.data());
  }
}
BENCHMARK(BM_BumpyTerrainMesh)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace motionopt

BENCHMARK_MAIN();

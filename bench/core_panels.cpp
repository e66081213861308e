// Benchmark of panel schedules (facet/core/panels.h): flattening, smallest rectangles, fold
// angles, the shelf layout and the DXF writer, on generated quad tori of growing size and on the
// largest architectural design in ../shared/data. Prints a table; run through `make bench`.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "facet/core/generators.h"
#include "facet/core/io.h"
#include "facet/core/panels.h"
#include "facet/core/report.h"

using namespace facet;

namespace {
void row(const std::string& name, const PolyMesh& mesh) {
  Stopwatch clock;
  const PanelSchedule s = panel_schedule(mesh);
  const double t_schedule = clock.seconds();
  clock.restart();
  const OutlineLayout l = layout_outlines(s, 0.0);
  const double t_layout = clock.seconds();
  clock.restart();
  std::ostringstream dxf;
  write_outlines_dxf(dxf, s, l);
  const double t_dxf = clock.seconds();
  std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.1f |\n", name.c_str(), mesh.n_faces(), t_schedule, t_layout,
              t_dxf, dxf.str().size() / 1048576.0);
}
}  // namespace

int main(int argc, char** argv) {
  std::printf("| mesh | faces | schedule (s) | layout (s) | DXF (s) | DXF (MiB) |\n|---|---|---|---|---|---|\n");
  for (int n : {32, 64, 128, 256})
    row("torus quads " + std::to_string(2 * n) + " x " + std::to_string(n), generate::torus(2 * n, n, 1.0, 0.4, true));
  const std::filesystem::path data = argc > 1 ? argv[1] : FACET_DEFAULT_DATA_DIR;
  const auto tent = data / "arch" / "gdl_Tent.ply";
  if (std::filesystem::exists(tent)) row("arch/gdl_Tent.ply", read_mesh(tent));
  else std::printf("arch/gdl_Tent.ply: skipped (%s absent)\n", data.c_str());
  return 0;
}

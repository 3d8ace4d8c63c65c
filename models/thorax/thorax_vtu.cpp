// thorax_vtu — writes the thorax of male50Anatomy() at t = 0 as VTU (developer tool for the
// README picture; the body owner writes the whole body).
//   thorax_vtu OUT_DIR [coarse|standard]
#include <cstdio>
#include <string>

#include "deformable/io/vtu.h"
#include "deformable/solver.h"
#include "models/thorax/thoracic_wall.h"

int main(int argc, char** argv) {
  const char* usage = "usage: thorax_vtu OUT_DIR [coarse|standard]\n";
  if (argc >= 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) {
    std::printf("%s", usage);
    return 0;
  }
  // No options: an argument that starts with '-' is a typo, not a folder name.
  for (int i = 1; i < argc; ++i)
    if (argv[i][0] == '-') {
      std::fprintf(stderr, "thorax_vtu: unknown option `%s`\n%s", argv[i], usage);
      return 2;
    }
  if (argc < 2) {
    std::fprintf(stderr, "%s", usage);
    return 2;
  }
  try {
    costa::fe::MeshBuilder mb;
    costa::models::ThoraxOptions o;
    if (argc > 2) o.resolution = argv[2];
    const auto th = costa::models::buildThorax(mb, costa::models::male50Anatomy(), o);
    const costa::fe::Mesh mesh = mb.build();
    costa::fe::ExplicitSolver solver(mesh, costa::fe::LoadCase{});
    const costa::fe::State s = solver.initialState();
    costa::fe::io::VtuSeries vtu(argv[1], "thorax", mesh);
    vtu.write(s);
    for (std::size_t p = 0; p < mesh.parts.size(); ++p)
      std::printf("part_id %zu %s\n", p + 1, mesh.parts[p].name.c_str());
    std::printf("%s: %d hexes, %d beams, depth %.1f mm, width %.1f mm\n", vtu.framePath(0).c_str(),
                th.hexCount, th.beamCount, 1e3 * th.chestDepth, 1e3 * th.chestWidth);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "thorax_vtu: %s\n", e.what());
    return 2;
  }
  return 0;
}

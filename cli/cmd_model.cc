// `cosim model build MODEL.xml --out DIR [--resolution NAME]`: builds an FE
// model (meshes, fibres, sets, problem file, quality report, picture) from
// segmented surfaces and a skeleton (meshing/model_builder.h).
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "cli/commands.h"
#include "meshing/model_builder.h"
#include "meshing/model_config.h"

namespace cosim::cli {
namespace {

const char* kModelUsage = R"(usage:
  cosim model build MODEL.xml --out DIR [--resolution NAME] [--no-render] [--quiet]

Builds the FE model described by MODEL.xml (format: models/shoulder/README.md):
repairs and rebuilds each bone and muscle surface, resolves muscle-bone
interpenetration with a gap, remeshes, tetrahedralises with TetGen (quality
bounds from the resolution), upgrades to Tet10, registers the bones to the
skeleton (.osim) and finds q_ref by IK, computes attachment sets, Laplacian
fibres, belly/tendon regions and contact facet sets, and writes into DIR:
  shoulder_<res>.vtu/.pvd   mesh (compressed VTU: regions, fibres, potential)
  shoulder_<res>.xml        cosim problem file (cosim run) with all sets
  bones/*.obj, bones/*.vtp  remeshed bone surfaces (FE frame, mm)
  quality.txt, quality.csv  counts, quality, volumes, lines of action
  registration.csv          landmarks and residuals [mm]; frames.txt: X_GF, X_GB(q_ref)
  lines_of_action.csv, model.png, NOTICE.md

  --resolution NAME   a <resolution> of MODEL.xml (default: default)
  --no-render         skip model.png
  --quiet             no progress output

Exit status: 0 built, 1 error (the message names the surface, file or
landmark and what is wrong), 2 usage error.
)";

}  // namespace

int ModelCommand(const Args& args) {
  if (args.empty() || WantsHelp(args)) {
    std::printf("%s", kModelUsage);
    return args.empty() ? 2 : 0;
  }
  if (args[0] != "build") {
    std::fprintf(stderr, "cosim model: unknown sub-command '%s'\n%s", args[0].c_str(), kModelUsage);
    return 2;
  }
  std::string model, out;
  meshing::BuildOptions opt;
  bool quiet = false;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= args.size()) throw std::invalid_argument(std::string(flag) + " needs a value");
      return args[++i];
    };
    try {
      if (a == "--out") out = value("--out");
      else if (a == "--resolution") opt.resolution = value("--resolution");
      else if (a == "--no-render") opt.render = false;
      else if (a == "--quiet") quiet = true;
      else if (!a.empty() && a[0] == '-') {
        std::fprintf(stderr, "cosim model build: unknown option '%s'\n", a.c_str());
        return 2;
      } else if (model.empty()) model = a;
      else {
        std::fprintf(stderr, "cosim model build: unexpected argument '%s'\n", a.c_str());
        return 2;
      }
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "cosim model build: %s\n", e.what());
      return 2;
    }
  }
  if (model.empty() || out.empty()) {
    std::fprintf(stderr, "cosim model build: needs MODEL.xml and --out DIR\n");
    return 2;
  }
  opt.out_dir = out;
  opt.log = quiet ? nullptr : &std::cout;
  try {
    const meshing::ModelConfig config = meshing::ReadModelConfig(model);
    const meshing::BuildResult r = meshing::BuildModel(config, opt);
    std::printf("cosim model build: %s (%s): %d Tet10 elements, %d nodes, %d dofs, min dihedral %.2f deg, "
                "built in %.1f s; see %s/quality.txt\n",
                config.name.c_str(), opt.resolution.c_str(), r.mesh.NumElements(), r.mesh.NumNodes(), r.dofs,
                r.min_dihedral_deg, r.seconds, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosim model build: %s\n", e.what());
    return 1;
  }
}

}  // namespace cosim::cli

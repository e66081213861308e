// `facet zome approx` pipeline (see approx.h).
#include "facet/zome_approx/approx.h"

#include <cmath>
#include <optional>
#include <utility>
#include <sstream>

#include "facet/core/errors.h"
#include "facet/core/report.h"
#include "facet/core/stats.h"

namespace facet::zome_approx {
namespace {

/// S mapped into the Zome frame: zome = R^T (world - t) / scale.
PolyMesh to_zome_frame(const PolyMesh& input, const zome::Similarity& T) {
  PolyMesh m = input;
  const auto& R = T.rotation;
  for (auto v : m.vertices()) {
    const auto p = m.point(v);
    const double d[3] = {p[0] - T.translation[0], p[1] - T.translation[1], p[2] - T.translation[2]};
    OpenMesh::Vec3d q;
    for (int i = 0; i < 3; ++i) q[i] = (R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2]) / T.scale;
    m.set_point(v, q);
  }
  return m;
}

void require_closed_manifold(const PolyMesh& input) {
  const MeshStats st = compute_mesh_stats(input);
  if (st.faces == 0) throw TopologyError("the mesh has no faces");
  if (!st.closed)
    throw TopologyError("the mesh is open (" + std::to_string(st.boundary_loops) +
                        " boundary loops); zome approx needs a closed surface (for open patches "
                        "see `facet zome panel`)");
  if (!st.manifold)
    throw TopologyError("the mesh is not 2-manifold (" + std::to_string(st.nonmanifold_vertices) +
                        " non-manifold vertices)");
  if (st.components != 1)
    throw TopologyError("the mesh has " + std::to_string(st.components) +
                        " components; zome approx needs one closed surface");
  if (st.genus < 0) throw TopologyError("the mesh's genus is undefined");
}

/// Node count beyond which the search for a finer working scale stops.
constexpr int kFinestNodes = 300000;

/// The largest b1 below `from` (steps of x0.9) whose voxelization is manifold with `genus`, and
/// its node count; none once the estimated node count (1.5 area / b1^2) passes kFinestNodes.
std::optional<std::pair<double, int>> largest_finer_b1(const PolyMesh& input, double from, int genus) {
  const double area = compute_mesh_stats(input).area;
  for (double b1 = from * 0.9; 1.5 * area / (b1 * b1) <= kFinestNodes; b1 *= 0.9) {
    VoxelOptions vo;
    vo.b1 = b1;
    try {
      const Voxelization w = voxelize(input, vo);
      if (w.manifold && w.genus == genus) return std::make_pair(b1, int(w.model.nodes.size()));
    } catch (const InputError&) {  // grid too large
      break;
    }
  }
  return std::nullopt;
}

Voxelization voxel_start(const PolyMesh& input, double b1, int genus, Progress& progress) {
  VoxelOptions vo;
  vo.b1 = b1;
  progress("voxelize", -1, "b1 = " + std::to_string(b1));
  Voxelization v = voxelize(input, vo);
  if (v.manifold && v.genus == genus) return v;
  std::ostringstream s;
  s.precision(4);
  s << "no valid voxelization at b1 = " << b1 << ": ";
  if (!v.manifold) s << v.nonmanifold_left << " non-manifold vertices left";
  else s << "genus " << v.genus << " (" << v.components << " components), the input has genus " << genus;
  std::vector<double> good;
  for (double f : {0.9, 1.1, 0.8, 1.25, 0.7, 1.4}) {
    vo.b1 = b1 * f;
    const Voxelization w = voxelize(input, vo);
    if (w.manifold && w.genus == genus) good.push_back(vo.b1);
  }
  if (good.empty()) {
    s << "; none of b1 x 0.7 .. 1.4 works either";
    const auto finer = largest_finer_b1(input, b1 * 0.7, genus);
    if (finer) {
      s << "; the largest smaller b1 that keeps genus " << genus << " is " << finer->first << " ("
        << finer->second << " initial nodes): a hole or handle of S is narrower than about two cells";
    } else {
      s << " (nor any b1 down to " << kFinestNodes << " initial nodes)";
    }
  } else {
    s << "; b1 values that work:";
    for (double g : good) s << " " << g;
  }
  throw SolverError(s.str());
}

/// Section 9.6's 3-step strategy (ApproxOptions::three_step); r.anneal gets the merged runs.
void three_step(ZomeMesh& mesh, const SurfaceField& field, const ApproxOptions& o, Progress& progress,
                ApproxResult& r) {
  AnnealOptions ao = o.anneal;
  if (ao.time_limit > 0) ao.time_limit /= 3;
  if (ao.max_proposals > 0) ao.max_proposals = std::max<std::uint64_t>(1, ao.max_proposals / 3);
  double n_target = o.weights.n_target > 0 ? o.weights.n_target : double(mesh.node_count());
  double offset = 0;
  for (int step = 0; step < 3; ++step) {
    EnergyWeights w = o.weights;
    w.w_orientation *= o.three_step_orientation[step];
    w.outer.f_max *= o.three_step_outer_fmax[step];
    w.n_target = n_target;
    Energy energy(field, w);
    ao.seed = o.anneal.seed + std::uint64_t(step);
    AnnealResult a = anneal(mesh, energy, ao, progress);
    mesh = a.best;
    StepReport sr;
    sr.weights = w;
    sr.start = a.start;
    sr.end = a.end;
    sr.nodes = mesh.node_count();
    sr.proposals = a.proposals;
    sr.accepted = a.accepted;
    sr.seconds = a.seconds;
    sr.status = a.status;
    r.steps.push_back(sr);
    n_target = double(sr.nodes);
    if (step == 0) {
      r.anneal = a;
      r.anneal.series.clear();
    } else {
      r.anneal.proposals += a.proposals;
      r.anneal.accepted += a.accepted;
      for (int k = 0; k < kOperatorCount; ++k) {
        r.anneal.operators[k].proposed += a.operators[k].proposed;
        r.anneal.operators[k].valid += a.operators[k].valid;
        r.anneal.operators[k].accepted += a.operators[k].accepted;
        r.anneal.operators[k].intersecting += a.operators[k].intersecting;
      }
      r.anneal.drift = std::max(r.anneal.drift, a.drift);
    }
    for (SeriesPoint p : a.series) {
      p.seconds += offset;
      r.anneal.series.push_back(p);
    }
    offset += a.seconds;
    r.anneal.seconds = offset;
    r.anneal.t_final = a.t_final;
    r.anneal.status = a.status;
    r.anneal.best = a.best;
    if (a.status == "interrupted") break;
  }
  // Start and end under the given weights (N_target = N0 unless given), as a single run reports.
  EnergyWeights w = o.weights;
  if (w.n_target <= 0) w.n_target = double(r.initial.nodes.size());
  const Energy base(field, w);
  r.anneal.start = base.terms(base.full(ZomeMesh::from_model(r.initial)));
  r.anneal.end = base.terms(base.full(r.anneal.best));
}

}  // namespace

int model_components(const zome::ZomeModel& m) {
  std::vector<int> parent(m.nodes.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& s : m.struts) parent[find(s.a)] = find(s.b);
  int comps = 0;
  for (std::size_t i = 0; i < parent.size(); ++i) comps += find(int(i)) == int(i);
  return comps;
}

int model_genus(const zome::ZomeModel& m) {
  const long chi = long(m.nodes.size()) - long(m.struts.size()) + long(m.faces.size());
  return (model_components(m) == 1 && (2 - chi) % 2 == 0) ? int((2 - chi) / 2) : -1;
}

ApproxResult approximate(const PolyMesh& input, const ApproxOptions& o, Progress& progress) {
  require_closed_manifold(input);
  ApproxResult r;
  r.input_genus = int(compute_mesh_stats(input).genus);
  Stopwatch clock;
  if (o.init) {
    r.initial = *o.init;
    zome::ZomeModel copy = r.initial;
    const zome::CheckResult c = zome::check_model(copy);
    if (!c.valid || !c.closed || !c.faces_checked)
      throw InputError("initial model is not a valid closed Zome mesh" +
                       (c.issues.empty() ? std::string() : ": " + c.issues[0].message));
    r.b1 = r.initial.transform.scale * zome::kPhi;
  } else {
    if (o.b1 > 0) r.b1 = o.b1;
    else if (o.nodes > 0) {
      progress("scale", -1, "choosing b1 for about " + std::to_string(o.nodes) + " nodes");
      r.b1 = b1_for_nodes(input, o.nodes, r.input_genus);
    } else {
      throw InputError("give the scale: --b1 L or --nodes N");
    }
    r.voxels = voxel_start(input, r.b1, r.input_genus, progress);
    r.initial = r.voxels->model;
  }
  r.initial_genus = model_genus(r.initial);
  if (r.initial_genus != r.input_genus)
    throw SolverError("the initial model has genus " + std::to_string(r.initial_genus) +
                      ", the input " + std::to_string(r.input_genus));
  r.seconds_init = clock.seconds();
  clock.restart();

  const PolyMesh surface_z = to_zome_frame(input, r.initial.transform);
  const SurfaceField field(surface_z);
  ZomeMesh mesh = ZomeMesh::from_model(r.initial);
  if (o.three_step) {
    three_step(mesh, field, o, progress, r);
  } else {
    Energy energy(field, o.weights);
    r.anneal = anneal(mesh, energy, o.anneal, progress);
  }
  r.model = r.anneal.best.to_model(r.initial.transform);
  r.anneal.best = ZomeMesh();
  r.seconds_anneal = clock.seconds();
  clock.restart();

  progress("verify", -1, "check, intersections, distances");
  r.check = zome::check_model(r.model);
  r.output_genus = model_genus(r.model);
  r.intersections = count_intersections(r.model);
  r.distance_initial = model_distance(r.initial, input, o.strut_samples);
  r.distance_final = model_distance(r.model, input, o.strut_samples);
  r.seconds_verify = clock.seconds();
  return r;
}

}  // namespace facet::zome_approx

// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/extract/filter.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

double Lens::distance(const Vec3& p) const {
  if (shape == Shape::sphere) return std::max(0.0, hpdsmt::distance(p, center) - sphere_radius);
  const Vec3 q = component_max(box_min, component_min(p, box_max));  // closest point of the box
  return hpdsmt::distance(p, q);
}

Vec3 Lens::bounds_min() const {
  return shape == Shape::sphere ? center - Vec3{sphere_radius, sphere_radius, sphere_radius} : box_min;
}

Vec3 Lens::bounds_max() const {
  return shape == Shape::sphere ? center + Vec3{sphere_radius, sphere_radius, sphere_radius} : box_max;
}

double demanded_radius(const ExtractionFilter& filter, const MtGraph& graph, std::uint32_t node) {
  double demand = filter.uniform_radius;
  const Vec3& p = graph.position(node);
  if (filter.lens && filter.lens->distance(p) <= graph.radius(node))
    demand = std::min(demand, filter.lens->radius);
  if (filter.sample_radius) demand = std::min(demand, (*filter.sample_radius)[graph.mt().nodes[node].sample]);
  if (filter.view) {
    const ViewFilter& v = *filter.view;
    demand = std::min(demand, std::max(v.min_radius, v.radius_per_distance * distance(p, v.camera)));
  }
  return demand;
}

void validate_filter(const ExtractionFilter& filter, const MultiTriangulation& mt) {
  const auto positive = [](double r) { return !std::isnan(r) && r > 0.0; };
  if (!positive(filter.uniform_radius)) {
    throw InvalidArgument(
        "extraction filter: the uniform radius must be positive (infinity: no demand), got " +
        std::to_string(filter.uniform_radius));
  }
  if (filter.lens) {
    const Lens& l = *filter.lens;
    if (!positive(l.radius) || !std::isfinite(l.radius)) {
      throw InvalidArgument("extraction filter: the lens radius must be positive and finite");
    }
    if (l.shape == Lens::Shape::box) {
      if (!is_finite(l.box_min) || !is_finite(l.box_max))
        throw InvalidArgument("extraction filter: the lens box is not finite");
      if (!(l.box_min.x <= l.box_max.x && l.box_min.y <= l.box_max.y && l.box_min.z <= l.box_max.z)) {
        throw InvalidArgument("extraction filter: the lens box has a minimum above its maximum");
      }
    } else if (!is_finite(l.center) || !std::isfinite(l.sphere_radius) || !(l.sphere_radius >= 0.0)) {
      throw InvalidArgument("extraction filter: the lens sphere needs a finite centre and a radius >= 0");
    }
  }
  if (filter.sample_radius) {
    if (filter.sample_radius->size() != mt.samples.size()) {
      throw InvalidArgument("extraction filter: " + std::to_string(filter.sample_radius->size()) +
                            " per-sample radii for " + std::to_string(mt.samples.size()) + " samples");
    }
    if (!std::all_of(filter.sample_radius->begin(), filter.sample_radius->end(), positive)) {
      throw InvalidArgument("extraction filter: a per-sample radius is not positive");
    }
  }
  if (filter.view) {
    const ViewFilter& v = *filter.view;
    if (!is_finite(v.camera)) throw InvalidArgument("extraction filter: the camera position is not finite");
    if (!positive(v.radius_per_distance) || !std::isfinite(v.radius_per_distance)) {
      throw InvalidArgument("extraction filter: the view radius per distance must be positive and finite");
    }
    if (!(v.min_radius >= 0.0) || !std::isfinite(v.min_radius)) {
      throw InvalidArgument("extraction filter: the view minimum radius must be finite and >= 0");
    }
  }
}

std::vector<UniformFront> uniform_fronts(const MtGraph& graph) {
  const std::uint32_t finest = graph.finest_level();
  std::vector<UniformFront> out(finest + 1);
  std::vector<std::uint8_t> applied(graph.n_nodes(), 0);
  for (std::uint32_t w = 0; w <= finest; ++w) {
    const double radius = w == 0 ? std::numeric_limits<double>::infinity() : graph.level_radii()[w];
    // One coarsening pass from the root, as extract_static does for a uniform radius.
    applied[0] = 1;
    std::size_t triangles = graph.created(0).size();
    for (std::uint32_t j = 1; j < graph.drain(); ++j) {
      bool ok = graph.radius(j) < radius * (1.0 - radius_tolerance);
      for (std::uint32_t p : graph.predecessors(j)) ok = ok && applied[p] != 0;
      applied[j] = ok ? 1 : 0;
      if (ok) triangles = triangles + graph.created(j).size() - graph.floor(j).size();
    }
    out[w] = {w, radius, triangles};
  }
  return out;
}

UniformFront uniform_front_for_budget(const MtGraph& graph, std::size_t triangles) {
  const std::vector<UniformFront> fronts = uniform_fronts(graph);
  UniformFront best = fronts.front();
  for (const UniformFront& f : fronts) {
    const auto gap = [&](const UniformFront& u) {
      return u.triangles > triangles ? u.triangles - triangles : triangles - u.triangles;
    };
    // Coarse to fine. Equal counts mean the same front (fronts of finer levels contain those
    // of coarser ones), reported with its coarsest level; an equal gap to a different count
    // goes to the finer front.
    if (gap(f) < gap(best) || (gap(f) == gap(best) && f.triangles != best.triangles)) best = f;
  }
  return best;
}

}  // namespace hpdsmt

// SPDX-License-Identifier: GPL-3.0-or-later
#include "hpdsmt/metrics/hausdorff.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include "hpdsmt/geometry/aabb.h"
#include "hpdsmt/mesh/exceptions.h"

namespace hpdsmt {

namespace {

/// Samples per chunk of work: enough to amortise the scheduling, small enough to balance.
constexpr std::size_t chunk_samples = 4096;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Independent seed for (user seed, direction, chunk).
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t chunk) {
  return splitmix64(splitmix64(splitmix64(seed) ^ stream) + chunk);
}

/// Uniform in [0, 1) from the top 53 bits (the same on every standard library, unlike
/// std::uniform_real_distribution).
double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Welford accumulator, mergeable in a fixed order (Chan et al.).
struct Accumulator {
  std::size_t count = 0;
  double mean = 0.0;
  double m2 = 0.0;
  double max = -std::numeric_limits<double>::infinity();
  Vec3 argmax;

  void add(double d, const Vec3& p) {
    ++count;
    const double delta = d - mean;
    mean += delta / static_cast<double>(count);
    m2 += delta * (d - mean);
    if (d > max) {
      max = d;
      argmax = p;
    }
  }
  void merge(const Accumulator& o) {
    if (o.count == 0) return;
    if (count == 0) {
      *this = o;
      return;
    }
    const auto n = static_cast<double>(count + o.count);
    const double delta = o.mean - mean;
    mean += delta * static_cast<double>(o.count) / n;
    m2 += o.m2 + delta * delta * static_cast<double>(count) * static_cast<double>(o.count) / n;
    count += o.count;
    if (o.max > max) {
      max = o.max;
      argmax = o.argmax;
    }
  }
  [[nodiscard]] double sd() const {
    return count > 0 ? std::sqrt(std::max(m2, 0.0) / static_cast<double>(count)) : 0.0;
  }
};

void validate(const TriangleSoup& soup, const char* role) {
  if (soup.triangles.empty())
    throw InvalidArgument(std::string("hausdorff_distance: ") + role + " has no triangles");
  for (std::size_t f = 0; f < soup.triangles.size(); ++f) {
    for (const std::uint32_t v : soup.triangles[f]) {
      if (v >= soup.points.size()) {
        std::ostringstream msg;
        msg << "hausdorff_distance: triangle " << f << " of " << role << " refers to point " << v
            << " but there are only " << soup.points.size() << " points";
        throw InvalidArgument(msg.str());
      }
      if (!is_finite(soup.points[v])) {
        std::ostringstream msg;
        msg << "hausdorff_distance: point " << v << " of " << role << " has a non-finite coordinate";
        throw InvalidArgument(msg.str());
      }
    }
  }
}

double triangle_area(const TriangleSoup& s, const Triangle& t) {
  return 0.5 * norm(cross(s.points[t[1]] - s.points[t[0]], s.points[t[2]] - s.points[t[0]]));
}

struct Sampled {
  Accumulator area;    // area samples: max, mean, sd
  Accumulator vertex;  // vertex samples: max only
  Accumulator edge;    // edge samples: max only
};

/// The samples of `from` measured against `to`; `stream` separates the two directions.
Sampled sample_distances(const TriangleSoup& from, const TriangleAabbTree& to,
                         const HausdorffOptions& options, std::uint64_t stream, const char* role) {
  validate(from, role);
  if (to.empty()) throw InvalidArgument("hausdorff_distance: the surface measured against has no triangles");
  if (!(options.samples_per_unit_area >= 0.0) || !std::isfinite(options.samples_per_unit_area)) {
    throw InvalidArgument("hausdorff_distance: samples_per_unit_area must be finite and >= 0");
  }
  const std::size_t nt = from.triangles.size();

  // Cumulative areas, summed in index order.
  std::vector<double> cumulative(nt + 1, 0.0);
  for (std::size_t f = 0; f < nt; ++f)
    cumulative[f + 1] = cumulative[f] + triangle_area(from, from.triangles[f]);
  const double area = cumulative[nt];
  if (!(area > 0.0) || !std::isfinite(area)) {
    throw InvalidArgument(std::string("hausdorff_distance: ") + role + " has zero total area");
  }
  const double wanted = std::ceil(options.samples_per_unit_area * area);
  if (wanted > 1e12)
    throw InvalidArgument("hausdorff_distance: samples_per_unit_area asks for over 1e12 samples");
  const std::size_t total = std::max(static_cast<std::size_t>(wanted), options.min_samples);
  if (total == 0)
    throw InvalidArgument("hausdorff_distance: min_samples and samples_per_unit_area are both 0");

  // Systematic allocation: triangle f gets floor(C_f + u) - floor(C_{f-1} + u) samples,
  // C_f = total * cumulative area / area, so every triangle gets the floor or the ceiling of
  // its expected share and the total is exactly `total`.
  std::mt19937_64 offset_rng(stream_seed(options.seed, stream, std::numeric_limits<std::uint64_t>::max()));
  const double offset = unit(offset_rng);
  const auto n_total = static_cast<double>(total);
  std::vector<std::size_t> first_sample(nt + 1, 0);  // prefix sum of per-triangle counts
  for (std::size_t f = 1; f < nt; ++f) {
    const double c = std::min(n_total * (cumulative[f] / area), n_total);
    first_sample[f] = std::max(first_sample[f - 1], static_cast<std::size_t>(std::floor(c + offset)));
  }
  first_sample[nt] = total;  // floor(total + u) - floor(0 + u) = total for u in [0, 1)

  // Chunks of consecutive triangles holding about chunk_samples samples each.
  std::vector<std::size_t> chunk_begin{0};
  for (std::size_t f = 0; f < nt; ++f) {
    if (first_sample[f + 1] - first_sample[chunk_begin.back()] >= chunk_samples && f + 1 < nt) {
      chunk_begin.push_back(f + 1);
    }
  }
  chunk_begin.push_back(nt);
  const std::size_t n_chunks = chunk_begin.size() - 1;

  // Vertices used by a triangle, in index order, in chunks of their own.
  std::vector<std::uint32_t> vertices;
  if (options.include_vertices) {
    std::vector<bool> used(from.points.size(), false);
    for (const Triangle& t : from.triangles) {
      for (const std::uint32_t v : t) used[v] = true;
    }
    for (std::uint32_t v = 0; v < used.size(); ++v) {
      if (used[v]) vertices.push_back(v);
    }
  }
  const std::size_t n_vertex_chunks = (vertices.size() + chunk_samples - 1) / chunk_samples;

  // Unique edges, sorted; each gets ceil(length * sqrt(density)) stratified samples (the
  // spacing of the area samples), at least one.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  std::vector<std::size_t> first_edge_sample{0};
  std::vector<std::size_t> edge_chunk_begin{0};
  if (options.include_edges) {
    edges.reserve(3 * nt);
    for (const Triangle& t : from.triangles) {
      for (unsigned e = 0; e < 3; ++e) {
        if (t[e] != t[(e + 1) % 3]) edges.push_back(std::minmax(t[e], t[(e + 1) % 3]));
      }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    const double per_length = std::sqrt(n_total / area);
    first_edge_sample.reserve(edges.size() + 1);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const double len = distance(from.points[edges[e].first], from.points[edges[e].second]);
      const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len * per_length)));
      first_edge_sample.push_back(first_edge_sample.back() + n);
      if (first_edge_sample.back() - first_edge_sample[edge_chunk_begin.back()] >= chunk_samples &&
          e + 1 < edges.size()) {
        edge_chunk_begin.push_back(e + 1);
      }
    }
  }
  edge_chunk_begin.push_back(edges.size());
  const std::size_t n_edge_chunks = edges.empty() ? 0 : edge_chunk_begin.size() - 1;

  // Chunks [0, n_chunks): area; then vertices; then edges.
  const std::size_t vertex_chunk0 = n_chunks;
  const std::size_t edge_chunk0 = n_chunks + n_vertex_chunks;
  std::vector<Accumulator> results(n_chunks + n_vertex_chunks + n_edge_chunks);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, results.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t chunk = r.begin(); chunk != r.end(); ++chunk) {
          Accumulator acc;
          std::uint32_t hint = ClosestHit::no_face;
          auto measure = [&](const Vec3& p) {
            const ClosestHit h = to.closest_point(p, {.hint_face = hint});
            hint = h.face;
            acc.add(std::sqrt(h.squared_distance), p);
          };
          std::mt19937_64 rng(stream_seed(options.seed, stream, chunk));
          if (chunk < vertex_chunk0) {
            for (std::size_t f = chunk_begin[chunk]; f < chunk_begin[chunk + 1]; ++f) {
              const Triangle& t = from.triangles[f];
              const Vec3& a = from.points[t[0]];
              const Vec3& b = from.points[t[1]];
              const Vec3& c = from.points[t[2]];
              for (std::size_t k = first_sample[f]; k < first_sample[f + 1]; ++k) {
                const double s = std::sqrt(unit(rng));
                const double w = unit(rng);
                measure(a * (1.0 - s) + b * (s * (1.0 - w)) + c * (s * w));
              }
            }
          } else if (chunk < edge_chunk0) {
            const std::size_t begin = (chunk - vertex_chunk0) * chunk_samples;
            const std::size_t end = std::min(vertices.size(), begin + chunk_samples);
            for (std::size_t i = begin; i < end; ++i) measure(from.points[vertices[i]]);
          } else {
            const std::size_t ec = chunk - edge_chunk0;
            for (std::size_t e = edge_chunk_begin[ec]; e < edge_chunk_begin[ec + 1]; ++e) {
              const Vec3& a = from.points[edges[e].first];
              const Vec3& b = from.points[edges[e].second];
              const std::size_t n = first_edge_sample[e + 1] - first_edge_sample[e];
              const double offset_along = unit(rng);
              for (std::size_t k = 0; k < n; ++k) {
                const double t = (static_cast<double>(k) + offset_along) / static_cast<double>(n);
                measure(a + (b - a) * t);
              }
            }
          }
          results[chunk] = acc;
        }
      });

  Sampled out;
  for (std::size_t i = 0; i < vertex_chunk0; ++i) out.area.merge(results[i]);
  for (std::size_t i = vertex_chunk0; i < edge_chunk0; ++i) out.vertex.merge(results[i]);
  for (std::size_t i = edge_chunk0; i < results.size(); ++i) out.edge.merge(results[i]);
  return out;
}

OneSidedDistance summarize(const Sampled& s) {
  OneSidedDistance d;
  d.samples = s.area.count;
  d.vertex_samples = s.vertex.count;
  d.mean = s.area.mean;
  d.sd = s.area.sd();
  d.edge_samples = s.edge.count;
  d.max = s.area.max;
  d.max_location = s.area.argmax;
  for (const Accumulator* other : {&s.vertex, &s.edge}) {
    if (other->count > 0 && other->max > d.max) {
      d.max = other->max;
      d.max_location = other->argmax;
    }
  }
  return d;
}

}  // namespace

OneSidedDistance one_sided_hausdorff_distance(const TriangleSoup& from, const TriangleAabbTree& to,
                                              const HausdorffOptions& options) {
  return summarize(sample_distances(from, to, options, 0, "the sampled surface"));
}

OneSidedDistance one_sided_hausdorff_distance(const TriangleSoup& from, const TriangleSoup& to,
                                              const HausdorffOptions& options) {
  validate(to, "the target surface");
  return one_sided_hausdorff_distance(from, TriangleAabbTree(to), options);
}

HausdorffResult hausdorff_distance(const TriangleSoup& a, const TriangleSoup& reference,
                                   const HausdorffOptions& options) {
  validate(a, "the first surface");
  validate(reference, "the reference");
  const TriangleAabbTree tree_a(a);
  const TriangleAabbTree tree_b(reference);
  const Sampled ab = sample_distances(a, tree_b, options, 0, "the first surface");
  const Sampled ba = sample_distances(reference, tree_a, options, 1, "the reference");

  HausdorffResult r;
  r.a_to_b = summarize(ab);
  r.b_to_a = summarize(ba);
  r.max = std::max(r.a_to_b.max, r.b_to_a.max);
  Accumulator both = ab.area;
  both.merge(ba.area);
  r.mean = both.mean;
  r.sd = both.sd();
  r.reference_diagonal = bounding_box_diagonal(reference);
  return r;
}

double bounding_box_diagonal(const TriangleSoup& soup) {
  Aabb box;
  for (const Triangle& t : soup.triangles) {
    for (const std::uint32_t v : t) {
      if (v < soup.points.size()) box.expand(soup.points[v]);
    }
  }
  return box.diagonal();
}

double surface_area(const TriangleSoup& soup) {
  double area = 0.0;
  for (const Triangle& t : soup.triangles) {
    if (t[0] < soup.points.size() && t[1] < soup.points.size() && t[2] < soup.points.size()) {
      area += triangle_area(soup, t);
    }
  }
  return area;
}

}  // namespace hpdsmt

// SPDX-License-Identifier: GPL-3.0-or-later
// Replaying the MT's vertex removals to carry points from T_0 to a front (§8 of the paper).
#include "hpdsmt/param/base_domain.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "hpdsmt/geometry/aabb_tree.h"
#include "hpdsmt/geometry/closest_point.h"
#include "hpdsmt/mesh/exceptions.h"
#include "param_internal.h"

namespace hpdsmt {

namespace {

using param_detail::Vec2;

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(norm(cross(a, b)), dot(a, b));
}

enum class Flattening { polar, unit_disk, regular_polygon };

// The ring of the removed sample p (counter-clockwise) flattened around the origin (p): the
// re-scaled polar map k(z) = z^a / |z|^((a-1)h) of the geodesic polar coordinates, or the
// unit disk (r = 1, same angles), or a regular polygon.
void flatten(const MultiTriangulation& mt, std::uint32_t p, const std::vector<std::uint32_t>& ring,
             StarAngles angles, double h, Flattening mode, std::vector<Vec2>& z) {
  const std::size_t n = ring.size();
  const Vec3& c = mt.samples[p].position;
  std::vector<double> theta(n);
  double total = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (mode == Flattening::regular_polygon || angles == StarAngles::uniform) {
      theta[k] = std::numbers::pi / 3.0;
    } else {
      theta[k] = angle_between(mt.samples[ring[k]].position - c, mt.samples[ring[(k + 1) % n]].position - c);
    }
    total += theta[k];
  }
  const double a = 2.0 * std::numbers::pi / total;
  double psi = 0.0;
  z.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    double rho = 1.0;
    if (mode == Flattening::polar) {
      const double r = distance(mt.samples[ring[k]].position, c);
      rho = std::pow(r, a - (a - 1.0) * h);
    }
    z[k] = {rho * std::cos(psi), rho * std::sin(psi)};
    psi += a * theta[k];
  }
}

// The current front during the replay: for every sample the front's triangles around it (MT
// triangle indices) and its polar chart (param_detail::polar_layout, the charts BaseCharts
// gives on the final front), built when asked for and dropped when its star changes. A point
// location's `face` is an MT triangle here.
class FrontCharts {
 public:
  FrontCharts(const MultiTriangulation& mt, std::span<const std::uint32_t> triangles)
      : mt_(&mt), around_(mt.samples.size()), star_(mt.samples.size()), built_(mt.samples.size(), 0) {
    for (std::uint32_t t : triangles) add(t);
  }

  void add(std::uint32_t t) {
    for (std::uint32_t s : mt_->triangles[t].vertices) {
      around_[s].push_back(t);
      built_[s] = 0;
    }
  }
  void remove(std::uint32_t t) {
    for (std::uint32_t s : mt_->triangles[t].vertices) {
      auto& a = around_[s];
      a.erase(std::find(a.begin(), a.end(), t));
      built_[s] = 0;
    }
  }
  [[nodiscard]] std::span<const std::uint32_t> around(std::uint32_t s) const { return around_[s]; }
  [[nodiscard]] const Triangle& triangle(std::uint32_t t) const { return mt_->triangles[t].vertices; }
  [[nodiscard]] const Vec3& position(std::uint32_t s) const { return mt_->samples[s].position; }
  /// Whether images may be drawn with a face unfolded beside a star (image_chart): off
  /// during the replay, where the fronts are finer than the input and such images mean
  /// little; on for the front reached, as in check_bijectivity.
  [[nodiscard]] bool unfolds() const { return unfolds_; }
  /// One face out of a star only (image_chart): the replay keeps its choices of before.
  [[nodiscard]] int unfold_depth() const { return 1; }
  void set_unfolds(bool on) { unfolds_ = on; }

  [[nodiscard]] std::span<const param_detail::StarFace> star(std::uint32_t w) const {
    if (built_[w] == 0) build(w);
    return star_[w];
  }
  [[nodiscard]] const std::array<Vec2, 3>* corners(std::uint32_t w, std::uint32_t face) const {
    for (const param_detail::StarFace& s : star(w)) {
      if (s.face == face) return &s.corners;
    }
    return nullptr;
  }
  [[nodiscard]] const std::array<Vec2, 3>& chart_corners(std::uint32_t w, std::uint32_t face) const {
    const auto* c = corners(w, face);
    if (c == nullptr) throw InvalidArgument("parametrize: sample " + std::to_string(w) + " is not a corner of triangle " + std::to_string(face));
    return *c;
  }
  /// The smallest sample common to the given triangles (BaseCharts: the smallest base vertex,
  /// the same one, base vertices being numbered in sample order), or none.
  [[nodiscard]] std::uint32_t common_vertex(std::span<const std::uint32_t> faces) const {
    std::uint32_t best = BaseLocation::none;
    for (std::uint32_t w : mt_->triangles[faces[0]].vertices) {
      bool all = true;
      for (std::uint32_t f : faces) {
        const auto& t = mt_->triangles[f].vertices;
        all = all && (t[0] == w || t[1] == w || t[2] == w);
      }
      if (all) best = std::min(best, w);
    }
    return best;
  }

 private:
  void build(std::uint32_t w) const {
    // Triangle (w, a, b), counter-clockwise, links ring vertex a to b.
    std::vector<std::array<std::uint32_t, 3>> links;  // a, b, triangle
    for (std::uint32_t t : around_[w]) {
      const auto& v = mt_->triangles[t].vertices;
      const int k = v[0] == w ? 0 : (v[1] == w ? 1 : 2);
      links.push_back({v[(k + 1) % 3], v[(k + 2) % 3], t});
    }
    const std::size_t n = links.size();
    for (std::size_t k = 1; k < n; ++k) {
      const auto it = std::find_if(links.begin() + static_cast<std::ptrdiff_t>(k), links.end(),
                                   [&](const auto& l) { return l[0] == links[k - 1][1]; });
      if (it == links.end()) {
        throw InvalidArgument("parametrize: the front around sample " + std::to_string(w) + " is not a disk");
      }
      std::iter_swap(links.begin() + static_cast<std::ptrdiff_t>(k), it);
    }
    if (n < 3 || links[n - 1][1] != links[0][0]) {
      throw InvalidArgument("parametrize: the front around sample " + std::to_string(w) + " is not a disk");
    }
    std::vector<Vec3> ring(n);
    for (std::size_t k = 0; k < n; ++k) ring[k] = mt_->samples[links[k][0]].position;
    const std::vector<Vec2> layout = param_detail::polar_layout(mt_->samples[w].position, ring);
    auto& star = star_[w];
    star.clear();
    for (std::size_t k = 0; k < n; ++k) {
      const auto& v = mt_->triangles[links[k][2]].vertices;
      std::array<Vec2, 3> corners;
      for (int i = 0; i < 3; ++i) {
        corners[i] = v[i] == w ? Vec2{0.0, 0.0} : (v[i] == links[k][0] ? layout[k] : layout[(k + 1) % n]);
      }
      star.push_back({links[k][2], corners});
    }
    built_[w] = 1;
  }

  const MultiTriangulation* mt_;
  std::vector<std::vector<std::uint32_t>> around_;
  mutable std::vector<std::vector<param_detail::StarFace>> star_;
  mutable std::vector<std::uint8_t> built_;
  bool unfolds_ = false;
};

// The input mesh as the replay needs it: triangles, the triangles around each vertex, rings.
struct InputTopology {
  TriangleSoup soup;
  std::vector<std::vector<std::uint32_t>> faces_of;
  std::vector<std::vector<std::uint32_t>> ring;
};

InputTopology input_topology(const TriangleMesh& input) {
  InputTopology in;
  in.soup = input.to_soup();
  in.faces_of.resize(input.n_vertices());
  for (std::uint32_t t = 0; t < in.soup.triangles.size(); ++t) {
    for (std::uint32_t v : in.soup.triangles[t]) in.faces_of[v].push_back(t);
  }
  in.ring.resize(input.n_vertices());
  for (Vertex v : input.vertices()) {
    for (Vertex n : input.one_ring(v)) in.ring[v.idx].push_back(n.idx);
  }
  return in;
}

// What an input triangle's image is in the current front.
enum class ImageStatus : std::uint8_t { positive, folded, no_chart, unmapped };

ImageStatus image_status(const FrontCharts& charts, std::span<const BaseLocation> loc, const Triangle& t) {
  using Kind = param_detail::TriangleImage::Kind;
  const param_detail::TriangleImage im = param_detail::image_of(charts, loc, t);
  if (im.kind == Kind::unmapped) return ImageStatus::unmapped;
  if (im.kind == Kind::no_chart) return ImageStatus::no_chart;
  return param_detail::positive_image(im) ? ImageStatus::positive : ImageStatus::folded;
}

// MAPS' local fix over the vertices of the bad images among `triangles` (folded or collapsed;
// with `count_no_chart` also those without a chart): each is tried at the mean of its
// neighbours' images, halfway to it, and three-quarters of the way towards each neighbour,
// in the chart of a front vertex common to the faces of its ring; a move is kept only when
// fewer of its own triangles are bad, so the number of bad images only decreases. `moved(v,
// old)` is told of every kept move. Returns the moves kept.
template <class OnMove>
std::size_t untangle(const FrontCharts& charts, const InputTopology& in, std::vector<BaseLocation>& loc,
                     std::span<const std::uint32_t> triangles, int passes, bool count_no_chart, OnMove&& moved) {
  const auto bad = [&](std::uint32_t t) {
    const ImageStatus s = image_status(charts, loc, in.soup.triangles[t]);
    return s == ImageStatus::folded || (count_no_chart && s == ImageStatus::no_chart);
  };
  const auto bad_around = [&](std::uint32_t v) {
    std::size_t n = 0;
    for (std::uint32_t t : in.faces_of[v]) n += bad(t) ? 1 : 0;
    return n;
  };
  std::size_t total = 0;
  std::vector<std::uint32_t> vertices, faces;
  std::vector<Vec2> ring_q, targets;
  for (int pass = 0; pass < passes; ++pass) {
    vertices.clear();
    for (std::uint32_t t : triangles) {
      if (!bad(t)) continue;
      for (std::uint32_t v : in.soup.triangles[t]) vertices.push_back(v);
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::size_t moves = 0;
    for (std::uint32_t v : vertices) {
      if (!loc[v].valid()) continue;
      const std::size_t before = bad_around(v);
      if (before == 0) continue;
      faces.assign(1, loc[v].face);
      bool mapped = true;
      for (std::uint32_t n : in.ring[v]) {
        mapped = mapped && loc[n].valid();
        if (mapped) faces.push_back(loc[n].face);
      }
      if (!mapped) continue;
      const std::uint32_t w = charts.common_vertex(faces);
      if (w == BaseLocation::none) {
        // No chart holds the ring, so no point of one can be tried. On the front reached,
        // where a triangle without a chart is bad, v is tried next to each neighbour's image
        // instead (a quarter and half of the way from it to its face's centre, and at the
        // centre), which puts v's triangles with that neighbour in one face.
        if (!count_no_chart) continue;
        const BaseLocation old = loc[v];
        std::size_t best_bad = before;
        BaseLocation best_loc = old;
        for (std::uint32_t n : in.ring[v]) {
          const BaseLocation ln = loc[n];
          for (const double t : {0.25, 0.5, 1.0}) {
            loc[v] = {ln.face, (1.0 - t) * ln.u + t / 3.0, (1.0 - t) * ln.v + t / 3.0};
            const std::size_t now = bad_around(v);
            if (now < best_bad) {
              best_bad = now;
              best_loc = loc[v];
            }
            if (best_bad == 0) break;
          }
          if (best_bad == 0) break;
        }
        loc[v] = best_loc;
        if (best_bad < before) {
          ++moves;
          moved(v, old);
        }
        continue;
      }
      Vec2 mean;
      ring_q.clear();
      for (std::uint32_t n : in.ring[v]) {
        ring_q.push_back(param_detail::at(charts.chart_corners(w, loc[n].face), param_detail::bary_of(loc[n])));
        mean = mean + ring_q.back() * (1.0 / static_cast<double>(in.ring[v].size()));
      }
      const Vec2 here = param_detail::at(charts.chart_corners(w, loc[v].face), param_detail::bary_of(loc[v]));
      // A non-convex ring's kernel need not hold the mean: also points towards it.
      targets.assign({mean, (mean + here) * 0.5});
      for (const Vec2& q : ring_q) targets.push_back(mean * 0.75 + q * 0.25);
      const BaseLocation old = loc[v];
      std::size_t best_bad = before;
      BaseLocation best_loc = old;
      for (const Vec2& target : targets) {
        double best = -std::numeric_limits<double>::infinity();
        BaseLocation candidate;
        for (const param_detail::StarFace& s : charts.star(w)) {
          const std::array<double, 3> b = param_detail::barycentric(target, s.corners);
          const double m = std::min({b[0], b[1], b[2]});
          if (m > best) {
            best = m;
            const std::array<double, 3> c = param_detail::clamp_barycentric(b);
            candidate = {s.face, c[1], c[2]};
          }
        }
        if (best < -1e-9) continue;
        loc[v] = candidate;
        const std::size_t now = bad_around(v);
        if (now < best_bad) {
          best_bad = now;
          best_loc = candidate;
        }
        if (best_bad == 0) break;
      }
      loc[v] = best_loc;
      if (best_bad < before) {
        ++moves;
        moved(v, old);
      }
    }
    total += moves;
    if (moves == 0) break;
  }
  return total;
}
}  // namespace

std::vector<std::uint8_t> drain_front(const MtGraph& graph) {
  std::vector<std::uint8_t> applied(graph.n_nodes(), 1);
  applied[graph.drain()] = 0;
  return applied;
}

Parametrization parametrize(const MtGraph& graph, const TriangleMesh& input, std::span<const std::uint8_t> applied,
                            const ParamOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const MultiTriangulation& mt = graph.mt();
  if (applied.size() != graph.n_nodes()) {
    throw InvalidArgument("parametrize: " + std::to_string(applied.size()) + " front flags for " +
                          std::to_string(graph.n_nodes()) + " nodes");
  }
  if (const std::string why = check_front(graph, applied); !why.empty()) {
    throw InvalidArgument("parametrize: invalid front: " + why);
  }
  if (!(options.h >= 0.0 && options.h <= 1.0)) throw InvalidArgument("parametrize: h must lie in [0, 1]");

  Parametrization out;
  ParamStats& stats = out.stats;
  const std::uint32_t nv = input.n_vertices();
  const auto ns = static_cast<std::uint32_t>(mt.samples.size());
  // Input vertices then MT samples, each at an MT triangle of the current front with
  // barycentric coordinates (1 - u - v, u, v) of its vertices, in order.
  std::vector<BaseLocation> loc(std::size_t{nv} + ns);
  std::vector<std::vector<std::uint32_t>> bucket(mt.triangles.size());

  // -- initial location on |T_0| ------------------------------------------------------
  const std::span<const std::uint32_t> root = graph.created(graph.mt().root());
  TriangleSoup root_soup;
  root_soup.points.reserve(ns);
  for (const MtSample& s : mt.samples) root_soup.points.push_back(s.position);
  for (std::uint32_t t : root) root_soup.triangles.push_back(mt.triangles[t].vertices);
  const TriangleAabbTree tree(root_soup);
  std::vector<Vec3> root_normal(root.size());
  for (std::size_t i = 0; i < root.size(); ++i) {
    const auto& v = root_soup.triangles[i];
    root_normal[i] = cross(root_soup.points[v[1]] - root_soup.points[v[0]], root_soup.points[v[2]] - root_soup.points[v[0]]);
  }
  std::uint32_t hint = ClosestHit::no_face;
  double sum_distance = 0.0;
  for (Vertex v : input.vertices()) {
    const Vec3& q = input.position(v);
    Vec3 normal;
    for (Face f : input.incident_faces(v)) normal += face_normal(input, f) * face_area(input, f);
    ClosestHit hit = tree.closest_point(q, {.hint_face = hint});
    if (!hit.found()) {
      ++stats.unmapped_vertices;
      continue;
    }
    hint = hit.face;
    const bool back_facing = dot(root_normal[hit.face], normal) < 0.0;
    stats.initial_back_facing += back_facing ? 1 : 0;
    // The normal line through q approximates the inverse of the closest-point projection of
    // |T_0| onto the input surface, which is bijective where T_0 is close to the surface;
    // the closest point of q on |T_0| is not (it collapses concave regions onto edges and
    // vertices of T_0). Take the nearest front-facing crossing of the line within a few
    // times the distance, else the closest point.
    if (options.initial == InitialLocation::normal_line || back_facing) {
      const Vec3 n = normalized(normal);
      const double reach = 4.0 * std::sqrt(hit.squared_distance) + 1e-9 * (1.0 + norm(q));
      double best = std::numeric_limits<double>::infinity();
      ClosestHit chosen;
      for (std::uint32_t f : tree.triangles_in_ball(q, reach)) {
        if (dot(root_normal[f], n) <= 0.0) continue;
        const auto& tv = root_soup.triangles[f];
        const Vec3& a = root_soup.points[tv[0]];
        const Vec3& b = root_soup.points[tv[1]];
        const Vec3& c = root_soup.points[tv[2]];
        const double denom = dot(root_normal[f], n);
        const double t = dot(root_normal[f], a - q) / denom;
        const Vec3 x = q + n * t;
        const double area = norm(root_normal[f]);
        const double b0 = dot(cross(b - x, c - x), root_normal[f]) / (area * area);
        const double b1 = dot(cross(c - x, a - x), root_normal[f]) / (area * area);
        const double b2 = 1.0 - b0 - b1;
        if (b0 < -1e-12 || b1 < -1e-12 || b2 < -1e-12) continue;
        if (std::abs(t) < best) {
          best = std::abs(t);
          chosen.face = f;
          chosen.point = x;
          chosen.squared_distance = t * t;
          chosen.barycentric = {b0, b1, b2};
        }
      }
      if (chosen.found()) {
        stats.initial_normal_line += 1;
        stats.initial_back_facing_fixed += back_facing ? 1 : 0;
        hit = chosen;
        hit.barycentric = param_detail::clamp_barycentric(hit.barycentric);
      } else if (back_facing) {
        ClosestHit front;
        double nearest = std::numeric_limits<double>::infinity();
        for (std::uint32_t f : tree.triangles_in_ball(q, reach)) {
          if (dot(root_normal[f], n) <= 0.0) continue;
          const auto& tv = root_soup.triangles[f];
          const TriangleClosestPoint cp = closest_point_on_triangle(q, root_soup.points[tv[0]],
                                                                    root_soup.points[tv[1]], root_soup.points[tv[2]]);
          if (cp.squared_distance < nearest) {
            nearest = cp.squared_distance;
            front.face = f;
            front.point = cp.point;
            front.squared_distance = cp.squared_distance;
            front.barycentric = cp.barycentric;
          }
        }
        if (front.found()) {
          ++stats.initial_back_facing_fixed;
          hit = front;
        }
      }
    }
    const double d = std::sqrt(hit.squared_distance);
    stats.initial_max_distance = std::max(stats.initial_max_distance, d);
    sum_distance += d;
    loc[v.idx] = {root[hit.face], hit.barycentric[1], hit.barycentric[2]};
    bucket[root[hit.face]].push_back(v.idx);
  }
  stats.initial_mean_distance = nv > 0 ? sum_distance / nv : 0.0;
  for (std::uint32_t t : root) {
    for (int k = 0; k < 3; ++k) {
      BaseLocation& l = loc[std::size_t{nv} + mt.triangles[t].vertices[k]];
      if (l.valid()) continue;
      l = {t, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0};
      bucket[t].push_back(nv + mt.triangles[t].vertices[k]);
    }
  }

  // -- the input's images on |T_0| and MAPS' local fix there ----------------------------
  const InputTopology in = input_topology(input);
  const auto n_input = static_cast<std::uint32_t>(in.soup.triangles.size());
  FrontCharts charts(mt, root);
  std::vector<ImageStatus> status(n_input);
  const auto restatus_all = [&]() {
    for (std::uint32_t t = 0; t < n_input; ++t) status[t] = image_status(charts, loc, in.soup.triangles[t]);
  };
  const auto count = [&](ImageStatus s) { return static_cast<std::size_t>(std::count(status.begin(), status.end(), s)); };
  std::vector<std::uint32_t> all_triangles(n_input);
  for (std::uint32_t t = 0; t < n_input; ++t) all_triangles[t] = t;
  // Untangling moves a point to another triangle: listed there too (a triangle's list may
  // hold points that have left it or duplicates; readers check loc and a stamp).
  const auto moved_to_bucket = [&](std::uint32_t v, const BaseLocation&) { bucket[loc[v].face].push_back(v); };
  restatus_all();
  stats.folded_at_root = count(ImageStatus::folded);
  stats.no_chart_at_root = count(ImageStatus::no_chart);
  if (stats.folded_at_root > 0) {
    stats.untangle_moves += untangle(charts, in, loc, all_triangles, options.untangle_passes, false, moved_to_bucket);
    restatus_all();
  }

  // -- replay the removals --------------------------------------------------------------
  std::vector<std::uint8_t> live(applied.begin(), applied.end());  // the front being reached
  std::vector<std::uint32_t> point_stamp(loc.size(), 0), triangle_stamp(n_input, 0);
  std::uint32_t stamp = 0;
  std::vector<std::uint32_t> ring, moving, affected;
  std::vector<ImageStatus> affected_status;
  std::vector<std::pair<std::uint32_t, BaseLocation>> undo;  // (point, its location before)
  std::vector<Vec2> z;
  std::vector<std::array<Vec2, 3>> new_flat;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> links;
  const auto log_move = [&](std::uint32_t v, const BaseLocation& old) {
    undo.emplace_back(v, old);
    bucket[loc[v].face].push_back(v);
  };
  for (std::uint32_t j = 1; j < graph.drain(); ++j) {
    if (applied[j] == 0) continue;
    const std::span<const std::uint32_t> preds = graph.predecessors(j);
    if (std::any_of(preds.begin(), preds.end(), [&](std::uint32_t i) { return live[i] == 0; })) {
      live[j] = 0;  // above a kept vertex
      ++stats.kept_above;
      continue;
    }
    const std::uint32_t p = mt.nodes[j].sample;
    const std::span<const std::uint32_t> floor = graph.floor(j);
    const std::span<const std::uint32_t> created = graph.created(j);
    // The ring: floor triangle (p, a, b) counter-clockwise gives a -> b.
    links.clear();
    for (std::uint32_t t : floor) {
      const auto& v = mt.triangles[t].vertices;
      int k = 0;
      while (k < 3 && v[k] != p) ++k;
      if (k == 3) {
        throw InvalidArgument("parametrize: the floor of node " + std::to_string(j) +
                              " is not the star of its sample " + std::to_string(p));
      }
      links.emplace_back(v[(k + 1) % 3], v[(k + 2) % 3]);
    }
    ring.clear();
    ring.push_back(links.front().first);
    while (ring.size() <= links.size()) {
      const auto it = std::find_if(links.begin(), links.end(), [&](const auto& l) { return l.first == ring.back(); });
      if (it == links.end()) break;
      if (it->second == ring.front()) break;
      ring.push_back(it->second);
    }
    if (ring.size() != links.size()) {
      throw InvalidArgument("parametrize: the star of sample " + std::to_string(p) + " (node " +
                            std::to_string(j) + ") is not a disk");
    }
    const auto slot = [&](std::uint32_t s) -> std::uint32_t {
      const auto it = std::find(ring.begin(), ring.end(), s);
      return it == ring.end() ? MultiTriangulation::invalid : static_cast<std::uint32_t>(it - ring.begin());
    };
    const std::size_t n = ring.size();
    for (std::uint32_t t : created) {
      for (std::uint32_t s : mt.triangles[t].vertices) {
        if (slot(s) == MultiTriangulation::invalid) {
          throw InvalidArgument("parametrize: node " + std::to_string(j) + " creates a triangle off the ring of its star");
        }
      }
    }

    // The points of the star, and the input triangles whose image the removal can change:
    // those with a vertex in the star, and those drawn in the chart of a ring vertex (whose
    // star changes), i.e. with a vertex in a triangle around a ring vertex.
    ++stamp;
    moving.clear();
    for (std::uint32_t t : floor) {
      for (std::uint32_t id : bucket[t]) {
        if (loc[id].face != t || point_stamp[id] == stamp) continue;
        point_stamp[id] = stamp;
        moving.push_back(id);
      }
    }
    for (std::uint32_t t : floor) charts.remove(t);
    for (std::uint32_t t : created) charts.add(t);
    affected.clear();
    const auto touch = [&](std::uint32_t id) {
      if (id >= nv) return;
      for (std::uint32_t t : in.faces_of[id]) {
        if (triangle_stamp[t] == stamp) continue;
        triangle_stamp[t] = stamp;
        affected.push_back(t);
      }
    };
    for (std::uint32_t id : moving) touch(id);
    for (std::uint32_t w : ring) {
      for (std::uint32_t t : charts.around(w)) {
        for (std::uint32_t id : bucket[t]) {
          if (loc[id].face != t || point_stamp[id] == stamp) continue;
          point_stamp[id] = stamp;
          touch(id);
        }
      }
    }

    // Flatten the star (falling back as §8 says when the planar domains do not agree) and
    // move its points into the new triangles; returns the folds the removal makes: images
    // among `affected` positive before and folded (or collapsed) after. An image without a
    // chart before (its vertices in front triangles with no common vertex, as on the fine
    // fronts, finer than the input) that comes out folded is a fold of the start, not of this
    // removal: left to the local fix.
    const auto star_ok = [&]() {
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2& a = z[k];
        const Vec2& b = z[(k + 1) % n];
        if (!(param_detail::cross2(a, b) > 1e-12 * param_detail::norm2(a) * param_detail::norm2(b))) return false;
      }
      return true;
    };
    const auto new_ok = [&]() {
      for (std::uint32_t t : created) {
        const auto& v = mt.triangles[t].vertices;
        const std::uint32_t s0 = slot(v[0]), s1 = slot(v[1]), s2 = slot(v[2]);
        const double scale = param_detail::norm2(z[s1] - z[s0]) * param_detail::norm2(z[s2] - z[s0]);
        if (!(param_detail::orient(z[s0], z[s1], z[s2]) > 1e-12 * scale)) return false;
      }
      return true;
    };
    std::size_t folded_now = 0;
    const auto evaluate = [&]() {
      std::size_t made = 0;
      folded_now = 0;
      affected_status.resize(affected.size());
      for (std::size_t i = 0; i < affected.size(); ++i) {
        affected_status[i] = image_status(charts, loc, in.soup.triangles[affected[i]]);
        const bool folded = affected_status[i] == ImageStatus::folded;
        folded_now += folded ? 1 : 0;
        made += folded && status[affected[i]] == ImageStatus::positive ? 1 : 0;
      }
      return made;
    };
    const auto relocate = [&](double h, Flattening mode, bool first) {
      flatten(mt, p, ring, options.angles, h, mode, z);
      if (mode == Flattening::polar && !star_ok()) {
        stats.flipped_star_flattenings += first ? 1 : 0;
        flatten(mt, p, ring, options.angles, h, Flattening::regular_polygon, z);
      } else if (!new_ok()) {
        stats.unit_disk_flattenings += first && mode == Flattening::polar ? 1 : 0;
        flatten(mt, p, ring, options.angles, h, Flattening::unit_disk, z);
        if (!new_ok()) flatten(mt, p, ring, options.angles, h, Flattening::regular_polygon, z);
      }
      new_flat.clear();
      for (std::uint32_t t : created) {
        const auto& v = mt.triangles[t].vertices;
        new_flat.push_back({z[slot(v[0])], z[slot(v[1])], z[slot(v[2])]});
      }
      for (std::uint32_t id : moving) {
        const auto& v = mt.triangles[loc[id].face].vertices;
        std::array<Vec2, 3> corner;
        for (int k = 0; k < 3; ++k) corner[k] = v[k] == p ? Vec2{0.0, 0.0} : z[slot(v[k])];
        const Vec2 q = param_detail::at(corner, param_detail::bary_of(loc[id]));
        std::size_t best = 0;
        std::array<double, 3> best_bary{};
        double best_min = -std::numeric_limits<double>::infinity();
        for (std::size_t c = 0; c < new_flat.size(); ++c) {
          const std::array<double, 3> b = param_detail::barycentric(q, new_flat[c]);
          const double m = std::min({b[0], b[1], b[2]});
          if (m > best_min) {
            best_min = m;
            best = c;
            best_bary = b;
          }
        }
        if (first && best_min < -1e-9) {
          ++stats.points_outside;
          stats.worst_outside = std::min(stats.worst_outside, best_min);
        }
        stats.point_moves += first ? 1 : 0;
        undo.emplace_back(id, loc[id]);
        const std::array<double, 3> b = param_detail::clamp_barycentric(best_bary);
        loc[id] = {created[best], b[1], b[2]};
        bucket[created[best]].push_back(id);
      }
      return evaluate();
    };
    const auto undo_moves = [&]() {
      for (auto it = undo.rbegin(); it != undo.rend(); ++it) loc[it->first] = it->second;
      undo.clear();
      for (std::uint32_t t : created) bucket[t].clear();
    };
    const auto fix = [&]() {
      stats.untangle_moves += untangle(charts, in, loc, affected, options.untangle_passes, false, log_move);
      return evaluate();
    };

    undo.clear();
    const bool fixing = options.untangle_passes > 0;
    std::size_t made = relocate(options.h, Flattening::polar, true);
    const bool folding = made > 0;
    if (fixing && folded_now > 0) made = fix();
    if (folding) {
      // MAPS' remedies for flipped triangles, in turn: the local fix (done), a re-flattening
      // (h = 0, then the unit disk) with the local fix, keeping the vertex.
      ++stats.folding_removals;
      stats.local_fixes += made == 0 ? 1 : 0;
      for (const auto& [h, mode] : {std::pair{0.0, Flattening::polar}, std::pair{options.h, Flattening::unit_disk}}) {
        if (made == 0 || (mode == Flattening::polar && options.h == 0.0)) continue;
        undo_moves();
        made = relocate(h, mode, false);
        if (fixing && folded_now > 0) made = fix();
        stats.reflattenings += made == 0 ? 1 : 0;
      }
      if (made > 0 && !options.keep_folding_vertices) {
        undo_moves();
        (void)relocate(options.h, Flattening::polar, false);
        if (fixing && folded_now > 0) (void)fix();
        made = 0;
      }
    }
    const bool accepted = made == 0;
    if (accepted) {
      ++stats.nodes_applied;
      for (std::size_t i = 0; i < affected.size(); ++i) status[affected[i]] = affected_status[i];
      for (std::uint32_t t : floor) {
        bucket[t].clear();
        bucket[t].shrink_to_fit();
      }
    } else {
      // Keep the vertex: the node (and every node above it) stays out of the front.
      undo_moves();
      for (std::uint32_t t : created) charts.remove(t);
      for (std::uint32_t t : floor) charts.add(t);
      live[j] = 0;
      ++stats.kept_vertices;
    }
    undo.clear();
  }

  // -- the last local fix, on the front reached ------------------------------------------
  charts.set_unfolds(true);
  restatus_all();
  stats.folded_before_final_fix = count(ImageStatus::folded) + count(ImageStatus::no_chart);
  if (stats.folded_before_final_fix > 0) {
    stats.untangle_moves += untangle(charts, in, loc, all_triangles, options.untangle_passes, true, moved_to_bucket);
  }

  // -- read the locations off the front --------------------------------------------------
  out.applied = std::move(live);
  out.base = front_mesh(mt, front_triangles(graph, out.applied));
  std::vector<std::uint32_t> face_of(mt.triangles.size(), BaseLocation::none);
  for (std::uint32_t f = 0; f < out.base.face_triangle.size(); ++f) face_of[out.base.face_triangle[f]] = f;
  const auto location = [&](const BaseLocation& l) {
    BaseLocation b = l;
    if (!l.valid()) return b;
    b.face = face_of[l.face];
    if (b.face == BaseLocation::none) {
      throw InvalidArgument("parametrize: a point ended in MT triangle " + std::to_string(l.face) +
                            ", which is not in the front");
    }
    return b;
  };
  out.vertex_location.reserve(nv);
  for (std::uint32_t i = 0; i < nv; ++i) out.vertex_location.push_back(location(loc[i]));
  out.sample_location.reserve(ns);
  for (std::uint32_t s = 0; s < ns; ++s) {
    out.sample_location.push_back(location(loc[std::size_t{nv} + s]));
    if (!out.sample_location.back().valid()) ++stats.unmapped_samples;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace hpdsmt

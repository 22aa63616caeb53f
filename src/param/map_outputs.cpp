// SPDX-License-Identifier: GPL-3.0-or-later
// Traced base edges, per-face charts and the semi-regular remesh of a parametrization.
#include "hpdsmt/param/map_outputs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "param_internal.h"

namespace hpdsmt {

using param_detail::BaseCharts;
using param_detail::TriangleImage;
using param_detail::Vec2;

namespace {

// Input triangles listed under every base face one of their vertices lies in.
std::vector<std::vector<std::uint32_t>> triangles_by_face(const Parametrization& param, const TriangleSoup& soup) {
  std::vector<std::vector<std::uint32_t>> by_face(param.base.mesh.triangles.size());
  for (std::uint32_t t = 0; t < soup.triangles.size(); ++t) {
    std::array<std::uint32_t, 3> f{};
    for (int i = 0; i < 3; ++i) f[i] = param.vertex_location[soup.triangles[t][i]].face;
    for (int i = 0; i < 3; ++i) {
      if (f[i] == BaseLocation::none) continue;
      if ((i > 0 && f[i] == f[0]) || (i > 1 && f[i] == f[1])) continue;
      by_face[f[i]].push_back(t);
    }
  }
  return by_face;
}

double min3(const std::array<double, 3>& b) { return std::min({b[0], b[1], b[2]}); }

}  // namespace

std::vector<std::uint32_t> face_charts(const Parametrization& param, const TriangleMesh& input) {
  const BaseCharts charts(param.base.mesh);
  const TriangleSoup soup = input.to_soup();
  std::vector<std::uint32_t> out(soup.triangles.size(), BaseLocation::none);
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    const TriangleImage im = param_detail::image_of(charts, param.vertex_location, soup.triangles[t]);
    if (im.kind == TriangleImage::Kind::unmapped) continue;
    out[t] = im.faces[0];
    if (im.kind != TriangleImage::Kind::vertex_chart) continue;
    const Vec2 c = (im.q[0] + im.q[1] + im.q[2]) * (1.0 / 3.0);
    double best = -std::numeric_limits<double>::infinity();
    for (const BaseCharts::StarFace& s : charts.star(im.chart_vertex)) {
      const double m = min3(param_detail::barycentric(c, s.corners));
      if (m > best) {
        best = m;
        out[t] = s.face;
      }
    }
  }
  return out;
}

TracedEdges trace_base_edges(const Parametrization& param, const TriangleMesh& input) {
  const BaseCharts charts(param.base.mesh);
  const TriangleMesh& base = charts.mesh();
  const TriangleSoup soup = input.to_soup();
  const auto& loc = param.vertex_location;
  TracedEdges out;
  out.base_edges = base.n_edges();
  const auto base_edge = [&](std::uint32_t a, std::uint32_t b) {
    return TriangleMesh::edge(base.find_halfedge(Vertex(a), Vertex(b))).idx;
  };

  // Crossings of every input edge with the base edges, in the chart of a vertex common to
  // the base faces of its two ends.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> crossing(input.n_edges());  // (base edge, point)
  for (Edge e : input.edges()) {
    const auto ends = input.vertices(e);
    const BaseLocation& la = loc[ends[0].idx];
    const BaseLocation& lb = loc[ends[1].idx];
    if (!la.valid() || !lb.valid() || la.face == lb.face) continue;
    const std::array<std::uint32_t, 2> faces{la.face, lb.face};
    const std::uint32_t w = charts.common_vertex(faces);
    if (w == BaseLocation::none) continue;
    const Vec2 qa = param_detail::at(charts.chart_corners(w, la.face), param_detail::bary_of(la));
    const Vec2 qb = param_detail::at(charts.chart_corners(w, lb.face), param_detail::bary_of(lb));
    for (const BaseCharts::StarFace& s : charts.star(w)) {
      const Triangle& t = param.base.mesh.triangles[s.face];
      for (int i = 0; i < 3; ++i) {
        const int k = (i + 1) % 3;
        const std::uint32_t id = base_edge(t[i], t[k]);
        if (std::any_of(crossing[e.idx].begin(), crossing[e.idx].end(), [&](const auto& c) { return c.first == id; }))
          continue;
        const Vec2 c0 = s.corners[i], c1 = s.corners[k];
        const double d = param_detail::cross2(qb - qa, c1 - c0);
        if (d == 0.0) continue;
        const double sa = param_detail::cross2(c0 - qa, c1 - c0) / d;  // along the input edge
        const double sb = param_detail::cross2(c0 - qa, qb - qa) / d;  // along the base edge
        if (!(sa >= 0.0 && sa <= 1.0 && sb >= 0.0 && sb <= 1.0)) continue;
        const Vec3 p = input.position(ends[0]) + (input.position(ends[1]) - input.position(ends[0])) * sa;
        crossing[e.idx].emplace_back(id, static_cast<std::uint32_t>(out.points.size()));
        out.points.push_back(p);
      }
    }
  }

  // Preimages of the base vertices: the input triangle whose image holds the chart origin.
  const std::vector<std::vector<std::uint32_t>> by_face = triangles_by_face(param, soup);
  std::vector<std::uint32_t> anchor_triangle(base.n_vertices(), BaseLocation::none);
  std::vector<std::uint32_t> anchor_point(base.n_vertices(), BaseLocation::none);
  for (Vertex w : base.vertices()) {
    double best = -std::numeric_limits<double>::infinity();
    std::array<double, 3> best_bary{};
    for (const BaseCharts::StarFace& s : charts.star(w.idx)) {
      for (std::uint32_t t : by_face[s.face]) {
        std::array<Vec2, 3> q;
        bool in_chart = true;
        for (int i = 0; i < 3 && in_chart; ++i) {
          const BaseLocation& l = loc[soup.triangles[t][i]];
          const auto* c = l.valid() ? charts.corners(w.idx, l.face) : nullptr;
          in_chart = c != nullptr;
          if (in_chart) q[i] = param_detail::at(*c, param_detail::bary_of(l));
        }
        if (!in_chart) continue;
        const std::array<double, 3> b = param_detail::barycentric({0.0, 0.0}, q);
        if (min3(b) > best) {
          best = min3(b);
          best_bary = b;
          anchor_triangle[w.idx] = t;
        }
      }
    }
    if (anchor_triangle[w.idx] == BaseLocation::none) continue;
    const std::array<double, 3> b = param_detail::clamp_barycentric(best_bary);
    const Triangle& t = soup.triangles[anchor_triangle[w.idx]];
    anchor_point[w.idx] = static_cast<std::uint32_t>(out.points.size());
    out.points.push_back(soup.points[t[0]] * b[0] + soup.points[t[1]] * b[1] + soup.points[t[2]] * b[2]);
  }

  // Segments inside each input triangle, per base edge.
  std::vector<std::vector<std::array<std::uint32_t, 2>>> segments(base.n_edges());
  for (Face f : input.faces()) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> here;
    const Halfedge h0 = input.halfedge(f);
    Halfedge h = h0;
    do {
      for (const auto& c : crossing[TriangleMesh::edge(h).idx]) here.push_back(c);
      h = input.next(h);
    } while (h != h0);
    std::sort(here.begin(), here.end());
    for (std::size_t i = 0; i < here.size();) {
      std::size_t k = i;
      while (k < here.size() && here[k].first == here[i].first) ++k;
      const std::uint32_t id = here[i].first;
      if (k - i == 2) {
        segments[id].push_back({here[i].second, here[i + 1].second});
      } else if (k - i == 1) {
        const auto ends = base.vertices(Edge(id));
        for (Vertex w : ends) {
          if (anchor_triangle[w.idx] == f.idx) segments[id].push_back({here[i].second, anchor_point[w.idx]});
        }
      }
      i = k;
    }
  }

  // Chain each base edge's segments into polylines from one end to the other.
  for (Edge e : base.edges()) {
    auto& seg = segments[e.idx];
    if (seg.empty()) {
      ++out.incomplete;
      continue;
    }
    std::map<std::uint32_t, std::vector<std::size_t>> at_point;
    for (std::size_t s = 0; s < seg.size(); ++s) {
      at_point[seg[s][0]].push_back(s);
      at_point[seg[s][1]].push_back(s);
    }
    std::vector<std::uint8_t> used(seg.size(), 0);
    std::size_t pieces = 0;
    const auto walk = [&](std::uint32_t start) {
      std::vector<std::uint32_t> line{start};
      for (;;) {
        std::size_t next = seg.size();
        for (std::size_t s : at_point[line.back()]) {
          if (used[s] == 0) {
            next = s;
            break;
          }
        }
        if (next == seg.size()) break;
        used[next] = 1;
        line.push_back(seg[next][0] == line.back() ? seg[next][1] : seg[next][0]);
      }
      if (line.size() > 1) {
        out.polylines.push_back(std::move(line));
        ++pieces;
      }
    };
    const auto ends = base.vertices(e);
    const std::uint32_t a = anchor_point[ends[0].idx], b = anchor_point[ends[1].idx];
    if (a != BaseLocation::none && at_point.count(a) != 0) walk(a);
    const bool whole = pieces == 1 && out.polylines.back().back() == b &&
                       std::all_of(used.begin(), used.end(), [](std::uint8_t u) { return u != 0; });
    for (const auto& [point, list] : at_point) {
      if (list.size() == 1 && used[list[0]] == 0) walk(point);
    }
    for (std::size_t s = 0; s < seg.size(); ++s) {
      if (used[s] == 0) walk(seg[s][0]);
    }
    (whole ? out.complete : out.incomplete) += 1;
  }
  return out;
}

Remesh semi_regular_remesh(const Parametrization& param, const TriangleMesh& input, int k) {
  if (k < 1) throw InvalidArgument("semi_regular_remesh: k must be at least 1, got " + std::to_string(k));
  const BaseCharts charts(param.base.mesh);
  const TriangleSoup soup = input.to_soup();
  const auto& base = param.base.mesh;
  const auto& eq = param_detail::equilateral();
  Remesh out;

  // Candidates per base face: the input triangles whose image may meet it, with their
  // image in the face's equilateral chart.
  struct Candidate {
    std::uint32_t triangle;
    std::array<Vec2, 3> q;
  };
  std::vector<std::vector<Candidate>> cand(base.triangles.size());
  for (std::uint32_t t = 0; t < soup.triangles.size(); ++t) {
    const TriangleImage im = param_detail::image_of(charts, param.vertex_location, soup.triangles[t]);
    if (im.kind == TriangleImage::Kind::one_face) {
      cand[im.faces[0]].push_back({t, im.q});
    } else if (im.kind == TriangleImage::Kind::vertex_chart) {
      for (const BaseCharts::StarFace& s : charts.star(im.chart_vertex)) {
        Candidate c{t, {}};
        double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
        for (int i = 0; i < 3; ++i) {
          c.q[i] = param_detail::at(eq, param_detail::barycentric(im.q[i], s.corners));
          lo_x = std::min(lo_x, c.q[i].x), hi_x = std::max(hi_x, c.q[i].x);
          lo_y = std::min(lo_y, c.q[i].y), hi_y = std::max(hi_y, c.q[i].y);
        }
        if (hi_x < 0.0 || lo_x > 1.0 || hi_y < 0.0 || lo_y > eq[2].y) continue;
        cand[s.face].push_back(c);
      }
    }
  }

  // Parameter points, shared along base edges and at base vertices.
  std::map<std::array<std::uint32_t, 4>, std::uint32_t> index;  // (kind, a, b, i)
  const auto key = [&](std::uint32_t f, int i, int j) -> std::array<std::uint32_t, 4> {
    const Triangle& t = base.triangles[f];
    const auto n = static_cast<std::uint32_t>(k);
    const auto ui = static_cast<std::uint32_t>(i), uj = static_cast<std::uint32_t>(j);
    const auto on_edge = [&](std::uint32_t a, std::uint32_t b, std::uint32_t along) -> std::array<std::uint32_t, 4> {
      if (along == 0) return {0, a, 0, 0};
      if (along == n) return {0, b, 0, 0};
      return a < b ? std::array<std::uint32_t, 4>{1, a, b, along} : std::array<std::uint32_t, 4>{1, b, a, n - along};
    };
    if (uj == 0) return on_edge(t[0], t[1], ui);
    if (ui == 0) return on_edge(t[0], t[2], uj);
    if (ui + uj == n) return on_edge(t[1], t[2], uj);
    return {2, f, ui, uj};
  };
  for (std::uint32_t f = 0; f < base.triangles.size(); ++f) {
    // Bins over the face's chart for the point location.
    const auto& cs = cand[f];
    const int g = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(cs.size()) / 2.0)));
    std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(g) * g);
    const auto cell = [&](double x, double y, int& cx, int& cy) {
      cx = std::clamp(static_cast<int>(std::floor(x * g)), 0, g - 1);
      cy = std::clamp(static_cast<int>(std::floor(y / eq[2].y * g)), 0, g - 1);
    };
    for (std::uint32_t c = 0; c < cs.size(); ++c) {
      int x0, y0, x1, y1;
      cell(std::min({cs[c].q[0].x, cs[c].q[1].x, cs[c].q[2].x}), std::min({cs[c].q[0].y, cs[c].q[1].y, cs[c].q[2].y}), x0, y0);
      cell(std::max({cs[c].q[0].x, cs[c].q[1].x, cs[c].q[2].x}), std::max({cs[c].q[0].y, cs[c].q[1].y, cs[c].q[2].y}), x1, y1);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) bins[static_cast<std::size_t>(y) * g + x].push_back(c);
    }
    const auto lift = [&](Vec2 p) {
      int cx, cy;
      cell(p.x, p.y, cx, cy);
      double best = -std::numeric_limits<double>::infinity();
      std::array<double, 3> best_bary{1.0, 0.0, 0.0};
      std::uint32_t best_t = BaseLocation::none;
      const auto test = [&](std::uint32_t c) {
        const std::array<double, 3> b = param_detail::barycentric(p, cs[c].q);
        if (min3(b) > best) {
          best = min3(b);
          best_bary = b;
          best_t = cs[c].triangle;
        }
      };
      for (std::uint32_t c : bins[static_cast<std::size_t>(cy) * g + cx]) test(c);
      if (best < -1e-9) {
        for (std::uint32_t c = 0; c < cs.size(); ++c) test(c);
      }
      if (best_t == BaseLocation::none) {
        ++out.unlocated;
        out.worst_outside = -std::numeric_limits<double>::infinity();
        return param.base.mesh.points[base.triangles[f][0]];
      }
      if (best < -1e-9) {
        ++out.unlocated;
        out.worst_outside = std::min(out.worst_outside, best);
      }
      const std::array<double, 3> b = param_detail::clamp_barycentric(best_bary);
      const Triangle& t = soup.triangles[best_t];
      return soup.points[t[0]] * b[0] + soup.points[t[1]] * b[1] + soup.points[t[2]] * b[2];
    };
    std::vector<std::uint32_t> grid(static_cast<std::size_t>(k + 1) * (k + 1), 0);
    for (int j = 0; j <= k; ++j) {
      for (int i = 0; i + j <= k; ++i) {
        const auto kk = key(f, i, j);
        auto it = index.find(kk);
        if (it == index.end()) {
          const double u = static_cast<double>(i) / k, v = static_cast<double>(j) / k;
          const Vec2 p = param_detail::at(eq, {1.0 - u - v, u, v});
          it = index.emplace(kk, static_cast<std::uint32_t>(out.mesh.points.size())).first;
          out.mesh.points.push_back(lift(p));
        }
        grid[static_cast<std::size_t>(j) * (k + 1) + i] = it->second;
      }
    }
    const auto id = [&](int i, int j) { return grid[static_cast<std::size_t>(j) * (k + 1) + i]; };
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i + j < k; ++i) {
        out.mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        if (i + j + 1 < k) out.mesh.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  return out;
}

}  // namespace hpdsmt

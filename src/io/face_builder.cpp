// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>

#include "hpdsmt/io/polygon_triangulation.h"
#include "io/readers.h"

namespace hpdsmt::io_detail {

void FaceBuilder::add(std::span<const std::uint32_t> face) {
  ++polygons_;
  if (face.size() == 3) {
    mesh_.triangles.push_back({face[0], face[1], face[2]});
    return;
  }
  ++polygons_triangulated_;
  if (points_final_) {
    triangulate_polygon(mesh_.points, face, mesh_.triangles);
    return;
  }
  // Keep the file order of the triangles: reserve the polygon's n - 2 slots now.
  pending_.push_back({mesh_.triangles.size(), pending_indices_.size(), face.size()});
  pending_indices_.insert(pending_indices_.end(), face.begin(), face.end());
  mesh_.triangles.resize(mesh_.triangles.size() + face.size() - 2);
}

void FaceBuilder::finish() {
  for (const Pending& p : pending_) {
    scratch_.clear();
    triangulate_polygon(mesh_.points, std::span(pending_indices_).subspan(p.first_index, p.size), scratch_);
    std::copy(scratch_.begin(), scratch_.end(),
              mesh_.triangles.begin() + static_cast<std::ptrdiff_t>(p.first_triangle));
  }
  pending_.clear();
  pending_indices_.clear();
}

}  // namespace hpdsmt::io_detail

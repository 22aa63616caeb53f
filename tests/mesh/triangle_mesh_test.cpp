// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include "hpdsmt/mesh/triangle_mesh.h"
using namespace hpdsmt;
TEST(TriangleMesh, Tetrahedron) {
  TriangleSoup s{{{0,0,0},{1,0,0},{0,1,0},{0,0,1}}, {{0,2,1},{0,1,3},{1,2,3},{0,3,2}}};
  const TriangleMesh m = TriangleMesh::from_soup(s);
  EXPECT_EQ(m.n_edges(), 6u);
  EXPECT_EQ(m.check_invariants(), "");
}

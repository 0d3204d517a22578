// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/fem/structured-mesh.hpp"

#include <gtest/gtest.h>

#include "kfb/errors.hpp"

namespace {

using kfb::StructuredMesh;

TEST(StructuredMesh, NodeNumberingAndPositionsFollowTheSpec) {
  const StructuredMesh mesh(3.0, 2.0, 3, 2);
  EXPECT_EQ(mesh.numNodes(), 12);
  EXPECT_EQ(mesh.numElements(), 6);
  // Node (i, j) has id i + j(nx+1) and sits at (i Lx/nx, j Ly/ny).
  EXPECT_EQ(mesh.nodeId(2, 1), 6);
  EXPECT_DOUBLE_EQ(mesh.nodePosition(6)(0), 2.0);
  EXPECT_DOUBLE_EQ(mesh.nodePosition(6)(1), 1.0);
  EXPECT_DOUBLE_EQ(mesh.nodePosition(11)(0), 3.0);
  EXPECT_DOUBLE_EQ(mesh.nodePosition(11)(1), 2.0);
  for (int id = 0; id < mesh.numNodes(); ++id) EXPECT_EQ(mesh.isOnTopEdge(id), id >= 8) << id;
}

TEST(StructuredMesh, ElementsAreCounterClockwiseFromLowerLeft) {
  const StructuredMesh mesh(3.0, 2.0, 3, 2);
  for (int e = 0; e < mesh.numElements(); ++e) {
    const auto c = mesh.elementCorners(e);
    // Signed area by the shoelace formula: positive for counter-clockwise corners.
    double area2 = 0;
    for (int a = 0; a < 4; ++a) {
      const int b = (a + 1) % 4;
      area2 += c(0, a) * c(1, b) - c(0, b) * c(1, a);
    }
    EXPECT_NEAR(area2 / 2, 1.0, 1e-14);
    EXPECT_LE(c(0, 0), c(0, 1));
    EXPECT_LE(c(1, 0), c(1, 3));
  }
  const auto nodes = mesh.elementNodes(4);  // element (1, 1)
  EXPECT_EQ(nodes[0], 5);
  EXPECT_EQ(nodes[1], 6);
  EXPECT_EQ(nodes[2], 10);
  EXPECT_EQ(nodes[3], 9);
}

TEST(StructuredMesh, RejectsBadSizesNamingTheKey) {
  auto message = [](auto&& make) {
    try {
      make();
    } catch (const kfb::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message([] { StructuredMesh(3, 2, 0, 2); }).find("mesh.nx"), std::string::npos);
  EXPECT_NE(message([] { StructuredMesh(3, 2, 3, -1); }).find("mesh.ny"), std::string::npos);
  EXPECT_NE(message([] { StructuredMesh(0, 2, 3, 2); }).find("mesh.Lx"), std::string::npos);
  EXPECT_NE(message([] { StructuredMesh(3, std::nan(""), 3, 2); }).find("mesh.Ly"),
            std::string::npos);
  EXPECT_NE(message([] { StructuredMesh(3, 2, 100000, 100000); }).find("too fine"),
            std::string::npos);
}

}  // namespace

#include "sim/branch_table.h"

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace ddvnb {
namespace {

constexpr const char* kTable =
    "x1,y1,z1,x2,y2,z2,radius\n"
    "0,0,0,0,0,-100,8.5\n"
    "0,0,-100,-10,0,-120,7.25\n"
    "0,0,-100,20,0,-140,6\n"
    "-10,0,-120,-20,0,-150,4.5\n";

TEST(BranchTable, ReproducesRadiiAndInfersParents) {
  const AirwayTree tree = ParseBranchTable(kTable, "table.csv");
  ASSERT_EQ(tree.branches.size(), 4u);
  EXPECT_DOUBLE_EQ(tree.branches[0].radius_mm, 8.5);
  EXPECT_DOUBLE_EQ(tree.branches[1].radius_mm, 7.25);
  EXPECT_DOUBLE_EQ(tree.branches[2].radius_mm, 6);
  EXPECT_DOUBLE_EQ(tree.branches[3].radius_mm, 4.5);
  EXPECT_EQ(tree.branches[1].parent, 0);
  EXPECT_EQ(tree.branches[2].parent, 0);
  EXPECT_EQ(tree.branches[3].parent, 1);
  EXPECT_EQ(tree.branches[3].generation, 2);
  EXPECT_EQ(tree.branches[0].children, (std::vector<int>{1, 2}));
}

TEST(BranchTable, ExplicitIdsAndParentsInAnyRowOrder) {
  const AirwayTree tree = ParseBranchTable(
      "id,parent,x1,y1,z1,x2,y2,z2,radius,generation\n"
      "10,-1,0,0,0,0,0,-100,8,0\n"
      "30,20,1,0,-120,2,0,-130,3,2\n"
      "20,10,0,0,-100,1,0,-120,5,1\n",
      "ids.csv");
  ASSERT_EQ(tree.branches.size(), 3u);
  EXPECT_DOUBLE_EQ(tree.branches[1].radius_mm, 5);  // renumbered breadth-first: row "20" is branch 1
  EXPECT_EQ(tree.branches[2].parent, 1);
  EXPECT_DOUBLE_EQ(tree.branches[2].radius_mm, 3);
}

TEST(BranchTable, BadTablesNameTheProblem) {
  EXPECT_ERROR_MENTIONS(ParseBranchTable("x1,y1,z1,x2,y2,radius\n0,0,0,0,0,1\n", "t.csv"), "t.csv", "missing column 'z2'");
  EXPECT_ERROR_MENTIONS(ParseBranchTable("x1,y1,z1,x2,y2,z2,radius\n0,0,0,0,0,-1,abc\n", "t.csv"), "t.csv:2",
                        "'radius'", "abc");
  EXPECT_ERROR_MENTIONS(ParseBranchTable("x1,y1,z1,x2,y2,z2,radius\n0,0,0,0,0,-1,-2\n", "t.csv"), "t.csv:2", "radius",
                        "> 0");
  EXPECT_ERROR_MENTIONS(ParseBranchTable("x1,y1,z1,x2,y2,z2,radius\n0,0,0,0,0,-1,2\n5,5,5,6,6,6,1\n", "t.csv"),
                        "t.csv:3", "no parent");
  EXPECT_ERROR_MENTIONS(ParseBranchTable("x1,y1,z1,x2,y2,z2,radius\n0,0,0,0,0,-1\n", "t.csv"), "t.csv:2", "columns");
  EXPECT_ERROR_MENTIONS(ParseBranchTable("", "empty.csv"), "empty.csv");
  // Found by tests/fuzz: a generation of 4.4e46 was cast to int (undefined behaviour), not refused.
  EXPECT_ERROR_MENTIONS(ParseBranchTable("x1,y1,z1,x2,y2,z2,radius,generation\n0,0,0,0,0,-1,2,44444444444444444444\n",
                                         "t.csv"),
                        "t.csv:2", "'generation'", "at most 9 digits");
}

}  // namespace
}  // namespace ddvnb

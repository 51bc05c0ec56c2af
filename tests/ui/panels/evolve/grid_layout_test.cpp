// The Evolve workspace's layout, hit-testing, reordering and plot arithmetic
// (ui/panels/evolve/grid_layout.h).
#include "ui/panels/evolve/grid_layout.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::ui {
namespace {

TEST(GridShapeFor, OutOfRangeCountsAreClamped) {
  EXPECT_EQ(GridShapeFor(0).Cells(), 1);
  EXPECT_EQ(GridShapeFor(-5).Cells(), 1);
  EXPECT_EQ(GridShapeFor(40).columns, 4);
  EXPECT_EQ(GridShapeFor(40).rows, 4);
}

TEST(GridShapeFor, PaperGridsAreThreeByThreeFourByThreeAndFourByFour) {
  EXPECT_EQ(GridShapeFor(9).columns, 3);
  EXPECT_EQ(GridShapeFor(9).rows, 3);
  EXPECT_EQ(GridShapeFor(12).columns, 4);
  EXPECT_EQ(GridShapeFor(12).rows, 3);
  EXPECT_EQ(GridShapeFor(16).columns, 4);
  EXPECT_EQ(GridShapeFor(16).rows, 4);
}

TEST(GridShapeFor, EveryCountFitsWithLessThanOneSpareRow) {
  for (int n = 1; n <= kMaxGridTiles; ++n) {
    const GridShape g = GridShapeFor(n);
    EXPECT_GE(g.Cells(), n) << n;
    EXPECT_LT(g.Cells() - n, g.columns) << n;
    EXPECT_GE(g.columns, g.rows) << n;
  }
}

TEST(TileRect, TilesAreEqualAndSeparatedByTheGap) {
  const GridRect area{100, 50, 810, 610};
  const GridShape shape{4, 3};
  const GridRect first = TileRect(area, shape, 0, 10);
  EXPECT_FLOAT_EQ(first.x, 110);
  EXPECT_FLOAT_EQ(first.y, 60);
  EXPECT_FLOAT_EQ(first.width, (810 - 50) / 4.0f);
  EXPECT_FLOAT_EQ(first.height, (610 - 40) / 3.0f);
  const GridRect last = TileRect(area, shape, 11, 10);
  EXPECT_FLOAT_EQ(last.x + last.width, 100 + 810 - 10);
  EXPECT_FLOAT_EQ(last.y + last.height, 50 + 610 - 10);
  const GridRect second = TileRect(area, shape, 1, 10);
  EXPECT_FLOAT_EQ(second.x - (first.x + first.width), 10);
  const GridRect below = TileRect(area, shape, 4, 10);
  EXPECT_FLOAT_EQ(below.x, first.x);
  EXPECT_FLOAT_EQ(below.y - (first.y + first.height), 10);
}

TEST(TileRect, IndexOutsideTheShapeIsEmpty) {
  EXPECT_FLOAT_EQ(TileRect({0, 0, 100, 100}, {2, 2}, 4, 0).width, 0);
  EXPECT_FLOAT_EQ(TileRect({0, 0, 100, 100}, {2, 2}, -1, 0).width, 0);
}

TEST(TileAt, FindsTheTileUnderThePointAndNothingInGaps) {
  const GridRect area{0, 0, 410, 310};
  const GridShape shape{4, 3};
  for (int i = 0; i < 12; ++i) {
    const GridRect r = TileRect(area, shape, i, 10);
    EXPECT_EQ(TileAt(area, shape, 12, 10, r.x + r.width / 2, r.y + r.height / 2), i);
    EXPECT_EQ(TileAt(area, shape, 12, 10, r.x + 0.5f, r.y + 0.5f), i);
  }
  EXPECT_EQ(TileAt(area, shape, 12, 10, 5, 5), -1);     // the outer gap
  EXPECT_EQ(TileAt(area, shape, 12, 10, 105, 50), -1);  // between columns 0 and 1
  EXPECT_EQ(TileAt(area, shape, 12, 10, -1, 50), -1);   // left of the area
  EXPECT_EQ(TileAt(area, shape, 12, 10, 50, 400), -1);  // below it
}

TEST(TileAt, EmptyCellsOfTheLastRowAreNotTiles) {
  const GridRect area{0, 0, 300, 300};
  const GridShape shape = GridShapeFor(7);  // 3 x 3, two cells empty
  const GridRect r = TileRect(area, shape, 8, 0);
  EXPECT_EQ(TileAt(area, shape, 7, 0, r.x + 1, r.y + 1), -1);
  const GridRect six = TileRect(area, shape, 6, 0);
  EXPECT_EQ(TileAt(area, shape, 7, 0, six.x + 1, six.y + 1), 6);
}

TEST(MoveInOrder, DraggingLaterOntoEarlierShiftsTheOnesBetweenBack) {
  const std::vector<int> order{10, 11, 12, 13, 14};
  EXPECT_EQ(MoveInOrder(order, 3, 1), (std::vector<int>{10, 13, 11, 12, 14}));
}

TEST(MoveInOrder, DraggingEarlierOntoLaterShiftsTheOnesBetweenForward) {
  const std::vector<int> order{10, 11, 12, 13, 14};
  EXPECT_EQ(MoveInOrder(order, 0, 4), (std::vector<int>{11, 12, 13, 14, 10}));
}

TEST(MoveInOrder, OutOfRangeOrSamePositionLeavesTheOrder) {
  const std::vector<int> order{1, 2, 3};
  EXPECT_EQ(MoveInOrder(order, 1, 1), order);
  EXPECT_EQ(MoveInOrder(order, -1, 0), order);
  EXPECT_EQ(MoveInOrder(order, 0, 3), order);
  EXPECT_TRUE(MoveInOrder({}, 0, 0).empty());
}

TEST(RankAt, NumberKeyPutsTheTileAtThatRank) {
  const std::vector<int> order{5, 6, 7, 8};
  EXPECT_EQ(RankAt(order, 2, 1), (std::vector<int>{7, 5, 6, 8}));
  EXPECT_EQ(RankAt(order, 0, 3), (std::vector<int>{6, 7, 5, 8}));
  // Rank 9 on a grid of 4 puts it last.
  EXPECT_EQ(RankAt(order, 1, 9), (std::vector<int>{5, 7, 8, 6}));
}

TEST(PlotRangeOf, CoversBothSeriesWithHeadroomAndSkipsNonFinite) {
  const std::vector<float> best{1.0f, 3.0f, NAN};
  const std::vector<float> mean{0.0f, INFINITY, 2.0f};
  const PlotRange r = PlotRangeOf(best, mean);
  EXPECT_FLOAT_EQ(r.lo, -0.15f);
  EXPECT_FLOAT_EQ(r.hi, 3.15f);
}

TEST(PlotRangeOf, ConstantSeriesIsWidenedAroundItsValue) {
  const std::vector<float> flat{2.0f, 2.0f};
  const PlotRange r = PlotRangeOf(flat, {}, 1.0f);
  EXPECT_FLOAT_EQ(0.5f * (r.lo + r.hi), 2.0f);
  EXPECT_NEAR(r.hi - r.lo, 1.1f, 1e-6f);
}

TEST(PlotRangeOf, NothingFiniteIsZeroToOne) {
  const std::vector<float> none{NAN};
  const PlotRange r = PlotRangeOf(none, {});
  EXPECT_FLOAT_EQ(r.lo, 0.0f);
  EXPECT_FLOAT_EQ(r.hi, 1.0f);
}

TEST(PlotAxes, MapsGenerationsAndValuesAndBack) {
  PlotAxes axes{100, 500, 20, 220, 8, {0.0f, 10.0f}};
  EXPECT_FLOAT_EQ(axes.X(0), 100);
  EXPECT_FLOAT_EQ(axes.X(8), 500);
  EXPECT_FLOAT_EQ(axes.X(4), 300);
  EXPECT_FLOAT_EQ(axes.Y(0.0f), 220);  // the bottom
  EXPECT_FLOAT_EQ(axes.Y(10.0f), 20);  // the top
  EXPECT_FLOAT_EQ(axes.Y(2.5f), 170);
  EXPECT_EQ(axes.GenerationAt(300), 4);
  EXPECT_EQ(axes.GenerationAt(326), 5);  // 5.04 rounds to 5
  EXPECT_EQ(axes.GenerationAt(310), 4);  // 4.2 rounds to 4
  EXPECT_EQ(axes.GenerationAt(-50), 0);
  EXPECT_EQ(axes.GenerationAt(9000), 8);
}

TEST(PlotAxes, ASingleGenerationSitsInTheMiddle) {
  PlotAxes axes{100, 500, 20, 220, 0, {0.0f, 1.0f}};
  EXPECT_FLOAT_EQ(axes.X(0), 300);
  EXPECT_EQ(axes.GenerationAt(480), 0);
}

}  // namespace
}  // namespace kinevo::ui

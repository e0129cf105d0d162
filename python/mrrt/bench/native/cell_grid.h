// An occupancy grid grown by the robot's radius, as mrrt's own grid worlds grow it: every
// blocked cell becomes the rounded square of the points closer than `radius` to its square.
// python/mrrt/bench/ompl_cells.py answers the same query in Python and writes the `grid`
// field read here.

#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "json_lines.h"

class CellGrid
{
public:
    // `blocked` row by row from the top (as the map is drawn), `width` x `height` cells of side
    // `resolution` with the lower-left corner at (ox, oy); grown by `radius`, at least a
    // billionth of a side so that touching a cell is no gap.
    CellGrid(int width, int height, double resolution, double ox, double oy, double radius,
             std::vector<std::uint8_t> blocked)
      : w_(width), h_(height), s_(resolution), ox_(ox), oy_(oy),
        r_(std::max(radius, 1e-9 * resolution)), top_(std::move(blocked))
    {
    }

    // Whether (x, y) is strictly closer than the radius to a blocked cell's square, the cell
    // (c, j) (j counted from the bottom) being [ox + c s, ox + c s + s] x [oy + j s, oy + j s + s].
    // Cost: the (2 r / s + 2)^2 cells around the point.
    bool hits(double x, double y) const
    {
        const long c0 = col(x - r_), c1 = col(x + r_), j0 = row(y - r_), j1 = row(y + r_);
        if (c1 < 0 || j1 < 0 || c0 >= w_ || j0 >= h_)
            return false;
        const long ca = std::max(c0, 0L), cb = std::min(c1, static_cast<long>(w_) - 1);
        const long ja = std::max(j0, 0L), jb = std::min(j1, static_cast<long>(h_) - 1);
        const double rr = r_ * r_;
        for (long j = ja; j <= jb; ++j)
        {
            const std::uint8_t *line = &top_[static_cast<std::size_t>(h_ - 1 - j) * w_];
            const double y0 = oy_ + static_cast<double>(j) * s_, y1 = y0 + s_;
            const double dy = std::max({y0 - y, 0.0, y - y1});
            for (long c = ca; c <= cb; ++c)
            {
                if (!line[c])
                    continue;
                const double x0 = ox_ + static_cast<double>(c) * s_, x1 = x0 + s_;
                const double dx = std::max({x0 - x, 0.0, x - x1});
                if (dx * dx + dy * dy < rr)
                    return true;
            }
        }
        return false;
    }

    // Whether some point of the segment (ax, ay)-(bx, by) is strictly closer than the radius to
    // a blocked cell's square. The segment is walked in steps of a cell; at each step the
    // blocked cells within reach of that stretch are measured exactly (segment to square).
    bool segmentHits(double ax, double ay, double bx, double by) const
    {
        const double len = std::hypot(bx - ax, by - ay);
        const long steps = std::max(1L, static_cast<long>(std::ceil(len / s_)));
        const double reach = r_ + s_;
        for (long k = 0; k < steps; ++k)
        {
            const double t0 = static_cast<double>(k) / steps, t1 = static_cast<double>(k + 1) / steps;
            const double px = ax + (bx - ax) * t0, py = ay + (by - ay) * t0;
            const double qx = ax + (bx - ax) * t1, qy = ay + (by - ay) * t1;
            const long c0 = std::max(col(std::min(px, qx) - reach), 0L);
            const long c1 = std::min(col(std::max(px, qx) + reach), static_cast<long>(w_) - 1);
            const long j0 = std::max(row(std::min(py, qy) - reach), 0L);
            const long j1 = std::min(row(std::max(py, qy) + reach), static_cast<long>(h_) - 1);
            for (long j = j0; j <= j1; ++j)
            {
                const std::uint8_t *line = &top_[static_cast<std::size_t>(h_ - 1 - j) * w_];
                for (long c = c0; c <= c1; ++c)
                    if (line[c] && segmentBoxDistance(px, py, qx, qy, c, j) < r_)
                        return true;
            }
        }
        return false;
    }

    // The largest fraction t of the segment (ax, ay)-(bx, by) with [0, t] in no grown cell
    // (bisection to a millionth; the start is taken as free).
    double firstContact(double ax, double ay, double bx, double by) const
    {
        double lo = 0.0, hi = 1.0;
        for (int i = 0; i < 20; ++i)
        {
            const double mid = 0.5 * (lo + hi);
            if (segmentHits(ax, ay, ax + (bx - ax) * mid, ay + (by - ay) * mid))
                hi = mid;
            else
                lo = mid;
        }
        return lo;
    }

private:
    int w_, h_;
    double s_, ox_, oy_, r_;

    // Distance from the segment (px, py)-(qx, qy) to the square of cell (c, j): 0 when they
    // meet, else the least of the ends' distances to the square and the corners' to the
    // segment.
    double segmentBoxDistance(double px, double py, double qx, double qy, long c, long j) const
    {
        const double x0 = ox_ + static_cast<double>(c) * s_, x1 = x0 + s_;
        const double y0 = oy_ + static_cast<double>(j) * s_, y1 = y0 + s_;
        // Liang-Barsky clip: does the segment enter the square?
        double t0 = 0.0, t1 = 1.0;
        const double dx = qx - px, dy = qy - py;
        const double pv[4] = {-dx, dx, -dy, dy}, qv[4] = {px - x0, x1 - px, py - y0, y1 - py};
        bool meets = true;
        for (int i = 0; i < 4 && meets; ++i)
        {
            if (pv[i] == 0.0)
                meets = qv[i] >= 0.0;
            else
            {
                const double t = qv[i] / pv[i];
                if (pv[i] < 0.0)
                    t0 = std::max(t0, t);
                else
                    t1 = std::min(t1, t);
                meets = t0 <= t1;
            }
        }
        if (meets)
            return 0.0;
        auto toBox = [&](double x, double y) {
            const double ex = std::max({x0 - x, 0.0, x - x1}), ey = std::max({y0 - y, 0.0, y - y1});
            return std::hypot(ex, ey);
        };
        const double len2 = dx * dx + dy * dy;
        auto toSegment = [&](double x, double y) {
            const double u = len2 > 0.0 ? ((x - px) * dx + (y - py) * dy) / len2 : 0.0;
            const double t = std::min(1.0, std::max(0.0, u));
            return std::hypot(px + t * dx - x, py + t * dy - y);
        };
        return std::min({toBox(px, py), toBox(qx, qy), toSegment(x0, y0), toSegment(x1, y0),
                         toSegment(x0, y1), toSegment(x1, y1)});
    }
    std::vector<std::uint8_t> top_;  // 1 blocked, row 0 the top

    long col(double x) const { return static_cast<long>(std::floor((x - ox_) / s_)); }
    long row(double y) const { return static_cast<long>(std::floor((y - oy_) / s_)); }
};

// The optional `grid` field: {"width", "height", "resolution", "origin": [ox, oy], "radius",
// "runs": [free, blocked, free, ...]}, the runs alternating from a free one and covering the
// cells row by row from the top. Null or absent: no grid.
inline std::shared_ptr<const CellGrid> gridField(const Json &obj)
{
    const Json *g = obj.find("grid");
    if (g == nullptr || g->kind == Json::Kind::Null)
        return nullptr;
    if (g->kind != Json::Kind::Object)
        throw std::runtime_error("grid: must be an object");
    const double w = numberField(*g, "width"), h = numberField(*g, "height");
    if (w < 1.0 || h < 1.0 || w != std::floor(w) || h != std::floor(h) || w * h > 1e9)
        throw std::runtime_error("grid: width and height must be whole numbers of cells >= 1");
    const double res = numberField(*g, "resolution"), radius = numberField(*g, "radius");
    if (res <= 0.0 || radius < 0.0)
        throw std::runtime_error("grid: resolution must be > 0 and radius >= 0 metres");
    const auto origin = numbersField(*g, "origin", 2);
    const Json *runs = g->find("runs");
    if (runs == nullptr || runs->kind != Json::Kind::Array)
        throw std::runtime_error("grid.runs: must be a list of run lengths");
    const auto n = static_cast<std::size_t>(w * h);
    std::vector<std::uint8_t> cells;
    cells.reserve(n);
    std::uint8_t value = 0;
    for (const auto &run : runs->items)
    {
        if (run.kind != Json::Kind::Number || run.number < 0.0 || run.number != std::floor(run.number) ||
            cells.size() + run.number > static_cast<double>(n))
            throw std::runtime_error("grid.runs: each run must be a whole number, all of them width x height");
        cells.insert(cells.end(), static_cast<std::size_t>(run.number), value);
        value ^= 1;
    }
    if (cells.size() != n)
        throw std::runtime_error("grid.runs: the runs must cover width x height cells");
    return std::make_shared<const CellGrid>(static_cast<int>(w), static_cast<int>(h), res, origin[0], origin[1],
                                            radius, std::move(cells));
}

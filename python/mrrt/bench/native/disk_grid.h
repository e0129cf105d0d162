// The disk world of mrrt_ompl_bench: inflated disks in a uniform grid, with exact point and
// segment queries (free = inside the bounds and in no disk's open interior).

#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

struct Disk
{
    double x, y, r;  // centre and radius, metres (already inflated by the robot radius)
};

// Squared distance from (px, py) to the segment a-b, and the parameter of the closest point.
inline double segmentDistance2(double ax, double ay, double bx, double by, double px, double py)
{
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
    t = std::min(1.0, std::max(0.0, t));
    const double ex = ax + t * dx - px, ey = ay + t * dy - py;
    return ex * ex + ey * ey;
}

// Every disk is listed in each cell whose rectangle it overlaps. A point is tested against the
// disks of its own cell; a segment against the disks of every cell it crosses, each once. Any
// disk that contains a point of the segment overlaps that point's cell, so it is tested: the
// queries are exact, the grid only skips disks that cannot matter.
//
// Not thread-safe (per-query stamps avoid testing a disk twice); OMPL's RRT family calls the
// checkers from one thread.
class DiskGrid
{
public:
    DiskGrid(const std::array<double, 4> &bounds, std::vector<Disk> disks) : b_(bounds), disks_(std::move(disks))
    {
        const double w = std::max(b_[2] - b_[0], 1e-9), h = std::max(b_[3] - b_[1], 1e-9);
        // Cell side: about two typical radii (most queries then see a handful of disks), but no
        // finer than a few cells per disk, so building stays O(disks).
        std::vector<double> radii;
        for (const auto &d : disks_)
            radii.push_back(d.r);
        double typical = std::max(w, h);
        if (!radii.empty())
        {
            std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
            typical = 2.0 * radii[radii.size() / 2];
        }
        const double maxCells = std::max<double>(64.0, 4.0 * static_cast<double>(disks_.size()));
        double side = std::max({typical, std::sqrt(w * h / maxCells), 1e-6});
        nx_ = static_cast<int>(std::min(4096.0, std::max(1.0, std::ceil(w / side))));
        ny_ = static_cast<int>(std::min(4096.0, std::max(1.0, std::ceil(h / side))));
        cell_ = std::max(w / nx_, h / ny_);
        slack_ = 1e-7 * cell_;

        // Per-cell lists, then one compact offsets + ids layout.
        std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(nx_) * ny_);
        for (std::uint32_t id = 0; id < disks_.size(); ++id)
        {
            const Disk &d = disks_[id];
            const int ix0 = clampX(d.x - d.r - slack_), ix1 = clampX(d.x + d.r + slack_);
            const int iy0 = clampY(d.y - d.r - slack_), iy1 = clampY(d.y + d.r + slack_);
            for (int iy = iy0; iy <= iy1; ++iy)
                for (int ix = ix0; ix <= ix1; ++ix)
                {
                    // Distance from the centre to the cell's rectangle.
                    const double cx0 = b_[0] + ix * cell_, cy0 = b_[1] + iy * cell_;
                    const double qx = std::min(std::max(d.x, cx0), cx0 + cell_);
                    const double qy = std::min(std::max(d.y, cy0), cy0 + cell_);
                    const double r = d.r + slack_;
                    if ((qx - d.x) * (qx - d.x) + (qy - d.y) * (qy - d.y) <= r * r)
                        lists[static_cast<std::size_t>(iy) * nx_ + ix].push_back(id);
                }
        }
        offsets_.assign(lists.size() + 1, 0);
        for (std::size_t c = 0; c < lists.size(); ++c)
            offsets_[c + 1] = offsets_[c] + static_cast<std::uint32_t>(lists[c].size());
        ids_.reserve(offsets_.back());
        for (const auto &l : lists)
            ids_.insert(ids_.end(), l.begin(), l.end());
        cellStamp_.assign(lists.size(), 0);
        diskStamp_.assign(disks_.size(), 0);
    }

    double cellSize() const { return cell_; }

    bool inBounds(double x, double y) const
    {
        return x >= b_[0] && x <= b_[2] && y >= b_[1] && y <= b_[3];
    }

    // Free: inside the bounds and in no disk's open interior.
    bool pointFree(double x, double y) const
    {
        if (!inBounds(x, y))
            return false;
        const std::size_t c = static_cast<std::size_t>(clampY(y)) * nx_ + clampX(x);
        for (std::uint32_t k = offsets_[c]; k < offsets_[c + 1]; ++k)
        {
            const Disk &d = disks_[ids_[k]];
            if ((x - d.x) * (x - d.x) + (y - d.y) * (y - d.y) < d.r * d.r)
                return false;
        }
        return true;
    }

    // Whether the segment a-b misses every disk's open interior (the bounds are convex: two free
    // end points keep the segment inside them).
    bool segmentFree(double ax, double ay, double bx, double by) const
    {
        return visitSegment(ax, ay, bx, by, [&](const Disk &d) {
            return segmentDistance2(ax, ay, bx, by, d.x, d.y) >= d.r * d.r;
        });
    }

    // The smallest t in [0, 1] at which a + t (b - a) enters a disk or leaves the bounds; 1 when
    // it does neither.
    double firstContact(double ax, double ay, double bx, double by) const
    {
        const double dx = bx - ax, dy = by - ay;
        double first = 1.0;
        // Leaving the bounds (slab test per axis).
        const double p[2] = {ax, ay}, d[2] = {dx, dy};
        for (int k = 0; k < 2; ++k)
        {
            if (d[k] > 0.0 && p[k] + d[k] > b_[2 + k])
                first = std::min(first, (b_[2 + k] - p[k]) / d[k]);
            if (d[k] < 0.0 && p[k] + d[k] < b_[k])
                first = std::min(first, (b_[k] - p[k]) / d[k]);
        }
        visitSegment(ax, ay, bx, by, [&](const Disk &c) {
            // |a - c + t d|^2 = r^2, smallest root.
            const double fx = ax - c.x, fy = ay - c.y;
            const double qa = dx * dx + dy * dy, qb = fx * dx + fy * dy, qc = fx * fx + fy * fy - c.r * c.r;
            if (qc < 0.0)
                first = 0.0;  // a itself is inside
            else if (qa > 0.0 && qb * qb - qa * qc > 0.0)
            {
                const double t = (-qb - std::sqrt(qb * qb - qa * qc)) / qa;
                if (t >= 0.0 && t < first)
                    first = t;
            }
            return first > 0.0;
        });
        return std::max(0.0, first);
    }

private:
    std::array<double, 4> b_;
    std::vector<Disk> disks_;
    double cell_ = 1.0, slack_ = 0.0;
    int nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> offsets_, ids_;
    mutable std::vector<std::uint32_t> cellStamp_, diskStamp_;
    mutable std::uint32_t query_ = 0;

    int clampX(double x) const
    {
        const double f = std::floor((x - b_[0]) / cell_);
        return f < 0.0 || std::isnan(f) ? 0 : static_cast<int>(std::min<double>(f, nx_ - 1));
    }
    int clampY(double y) const
    {
        const double f = std::floor((y - b_[1]) / cell_);
        return f < 0.0 || std::isnan(f) ? 0 : static_cast<int>(std::min<double>(f, ny_ - 1));
    }

    // Calls f(disk) once for each disk listed in a cell the segment crosses, until f returns
    // false (then returns false). The segment is cut into pieces no longer than a cell; each
    // piece's box, grown by a hair against rounding, covers at most 2 x 2 cells.
    template <class F>
    bool visitSegment(double ax, double ay, double bx, double by, F f) const
    {
        if (++query_ == 0)
        {
            std::fill(cellStamp_.begin(), cellStamp_.end(), 0);
            std::fill(diskStamp_.begin(), diskStamp_.end(), 0);
            query_ = 1;
        }
        const double len = std::hypot(bx - ax, by - ay);
        const int pieces = std::max(1, static_cast<int>(std::ceil(len / cell_)));
        double px = ax, py = ay;
        for (int k = 1; k <= pieces; ++k)
        {
            const double t = static_cast<double>(k) / pieces;
            const double qx = k == pieces ? bx : ax + t * (bx - ax);
            const double qy = k == pieces ? by : ay + t * (by - ay);
            const int ix0 = clampX(std::min(px, qx) - slack_), ix1 = clampX(std::max(px, qx) + slack_);
            const int iy0 = clampY(std::min(py, qy) - slack_), iy1 = clampY(std::max(py, qy) + slack_);
            for (int iy = iy0; iy <= iy1; ++iy)
                for (int ix = ix0; ix <= ix1; ++ix)
                {
                    const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
                    if (cellStamp_[c] == query_)
                        continue;
                    cellStamp_[c] = query_;
                    for (std::uint32_t j = offsets_[c]; j < offsets_[c + 1]; ++j)
                    {
                        const std::uint32_t id = ids_[j];
                        if (diskStamp_[id] == query_)
                            continue;
                        diskStamp_[id] = query_;
                        if (!f(disks_[id]))
                            return false;
                    }
                }
            px = qx;
            py = qy;
        }
        return true;
    }
};

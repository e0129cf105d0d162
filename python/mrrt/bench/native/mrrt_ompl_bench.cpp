// mrrt_ompl_bench: OMPL's RRT, RRTConnect, RRTstar and InformedRRTstar on mrrt's disk worlds and
// occupancy grids, the native anchor of the benchmarks (python/mrrt/bench/ompl_native.py builds
// and drives it). disk_grid.h holds the disks and their exact queries, cell_grid.h the grid's,
// json_lines.h the input and output,
// ompl_glue.h what this program shares with mrrt_ompl_dubins.cpp (the reading loop, clocks).
//
// Build (the Python helper does this on demand and caches the binary):
//   g++ -O2 -std=c++17 mrrt_ompl_bench.cpp -o mrrt_ompl_bench $(pkg-config --cflags --libs ompl)
// with the `-L_link_dirs-NOTFOUND` that Debian's ompl.pc (1.5.2) emits dropped.
// Run:
//   mrrt_ompl_bench [FILE]        problems from FILE, or from stdin when FILE is absent or "-"
//
// Input: one problem per line, a JSON object (the world as mrrt's core sees it, already
// inflated by the robot radius; the robot is a point):
//   {"id": 0, "free_bounds": [x0, y0, x1, y1], "disks": [[cx, cy, r], ...],
//    "start": [x, y], "goal": [x, y], "planner": "RRTConnect", "seed": 0,
//    "time_limit": 1.0, "simplify": true, "range": 3.0, "goal_bias": 0.05,
//    "first_solution": false, "motion_resolution": 0}
// An optional `grid` (cell_grid.h's gridField: the blocked cells as run lengths, grown by the
// robot radius) adds an occupancy grid to the disks.
// `range` (metres), `goal_bias`, `time_limit` (seconds), `simplify`, `first_solution` and
// `motion_resolution` may be left out (defaults as above). `first_solution` stops RRTstar / InformedRRTstar at their first
// exact solution instead of refining until `time_limit`; RRT and RRTConnect always stop there.
//
// Output: one JSON object per problem, in input order, flushed line by line:
//   {"id", "planner", "seed", "ompl_seed", "status", "success", "exact", "time_solve",
//    "time_simplify", "time_total", "cpu_solve", "cpu_simplify", "length", "n_vertices",
//    "tree_states", "simplified_valid", "path": [[x, y], ...], "grid_cell", "ompl_version"}
// Times are seconds of std::chrono::steady_clock around solve() and simplifyMax() only;
// time_total is their sum (setup, the grid and the JSON are outside); cpu_* are the same spans
// in the thread's CPU time. `length` and `path` are
// null / empty unless `success` (an exact solution). A line that cannot be read gives
// {"id": ..., "error": "..."} and the batch goes on.
//
// Collision model (the same as mrrt-core's): a state is free when it lies in free_bounds
// (inclusive) and in no disk's open interior, so touching a disk counts as free. Both checks
// are exact for circles, through a uniform grid:
//   * StateValidityChecker: the disks listed in the point's cell, squared-distance test.
//   * MotionValidator: the disks listed in every cell the segment crosses, each tested once by
//     the exact point-to-segment distance; with a grid, every blocked cell within reach of the
//     segment by the exact segment-to-square distance. No discretisation resolution is involved, so OMPL is
//     neither slowed down by fine sampling nor let through thin walls by coarse sampling.
//   * With `motion_resolution` > 0 (metres), OMPL's own DiscreteMotionValidator instead: the
//     states that far apart along a motion, each through the StateValidityChecker above (the
//     set-up most OMPL users have; it can miss a chord of a disk shorter than the spacing).
//
// Seeds: every ompl::RNG takes its seed from one process-wide seed generator when it is
// constructed. ompl::RNG::setSeed() re-seeds that generator; after the first RNG exists OMPL
// logs an error ("Changing seed now will not lead to deterministic sampling") but still
// re-seeds it. Each run calls setSeed() before it constructs anything (state space, planner,
// nearest-neighbour structures, samplers, simplifier), so a run depends only on its own seed,
// not on the runs before it in the batch; the misleading message is silenced around that call.
// OMPL ignores a seed of 0, so the seed given to OMPL is `seed + 1` (reported as ompl_seed).

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cell_grid.h"
#include "disk_grid.h"
#include "json_lines.h"
#include "ompl_glue.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

// --- OMPL glue -------------------------------------------------------------------------------

inline const double *xy(const ob::State *s)
{
    return s->as<ob::RealVectorStateSpace::StateType>()->values;
}

class DiskValidityChecker : public ob::StateValidityChecker
{
public:
    DiskValidityChecker(const ob::SpaceInformationPtr &si, std::shared_ptr<const DiskGrid> grid,
                        std::shared_ptr<const CellGrid> cells)
      : ob::StateValidityChecker(si), grid_(std::move(grid)), cells_(std::move(cells))
    {
    }

    bool isValid(const ob::State *s) const override
    {
        const double *p = xy(s);
        return grid_->pointFree(p[0], p[1]) && !(cells_ && cells_->hits(p[0], p[1]));
    }

private:
    std::shared_ptr<const DiskGrid> grid_;
    std::shared_ptr<const CellGrid> cells_;  // null without an occupancy grid
};

// Exact straight-line motions: valid when the end state is free and the segment misses every
// disk (OMPL assumes the first state is valid, as its DiscreteMotionValidator does).
class DiskMotionValidator : public ob::MotionValidator
{
public:
    DiskMotionValidator(const ob::SpaceInformationPtr &si, std::shared_ptr<const DiskGrid> grid,
                        std::shared_ptr<const CellGrid> cells)
      : ob::MotionValidator(si), grid_(std::move(grid)), cells_(std::move(cells))
    {
    }

    bool checkMotion(const ob::State *s1, const ob::State *s2) const override
    {
        const bool ok = free(s1, s2);
        ok ? ++valid_ : ++invalid_;
        return ok;
    }

    bool checkMotion(const ob::State *s1, const ob::State *s2,
                     std::pair<ob::State *, double> &lastValid) const override
    {
        if (free(s1, s2))
        {
            ++valid_;
            return true;
        }
        ++invalid_;
        const double *a = xy(s1), *b = xy(s2);
        lastValid.second = grid_->firstContact(a[0], a[1], b[0], b[1]);
        if (cells_)
            lastValid.second = std::min(lastValid.second, cells_->firstContact(a[0], a[1], b[0], b[1]));
        if (lastValid.first != nullptr)
            si_->getStateSpace()->interpolate(s1, s2, lastValid.second, lastValid.first);
        return false;
    }

private:
    std::shared_ptr<const DiskGrid> grid_;
    std::shared_ptr<const CellGrid> cells_;  // null without an occupancy grid

    bool free(const ob::State *s1, const ob::State *s2) const
    {
        const double *a = xy(s1), *b = xy(s2);
        return grid_->pointFree(b[0], b[1]) && grid_->segmentFree(a[0], a[1], b[0], b[1]) &&
               !(cells_ && (cells_->hits(b[0], b[1]) || cells_->segmentHits(a[0], a[1], b[0], b[1])));
    }
};

struct Problem
{
    std::string id = "null";  // echoed as JSON
    std::array<double, 4> bounds{};
    std::vector<Disk> disks;
    std::shared_ptr<const CellGrid> cells;  // null without an occupancy grid
    double start[2]{}, goal[2]{};
    std::string planner;
    std::uint32_t seed = 0;
    double timeLimit = 1.0;    // seconds
    bool simplify = true;
    double range = 3.0;        // metres: the longest edge a planner adds
    double goalBias = 0.05;    // RRT, RRTstar, InformedRRTstar
    bool firstSolution = false;
    double motionResolution = 0.0;  // metres; 0: the exact motion validator
};

Problem readProblem(const Json &obj)
{
    if (obj.kind != Json::Kind::Object)
        throw std::runtime_error("a problem line must be a JSON object");
    Problem p;
    p.id = jsonEcho(obj.find("id"));
    const auto b = numbersField(obj, "free_bounds", 4);
    std::copy(b.begin(), b.end(), p.bounds.begin());
    if (!(p.bounds[0] <= p.bounds[2] && p.bounds[1] <= p.bounds[3]))
        throw std::runtime_error("free_bounds: must be [xmin, ymin, xmax, ymax] with min <= max");
    p.disks = disksField(obj);
    p.cells = gridField(obj);
    const auto s = numbersField(obj, "start", 2), g = numbersField(obj, "goal", 2);
    p.start[0] = s[0], p.start[1] = s[1], p.goal[0] = g[0], p.goal[1] = g[1];
    const Json *planner = obj.find("planner");
    if (planner == nullptr || planner->kind != Json::Kind::String)
        throw std::runtime_error("planner: must be RRT, RRTConnect, RRTstar or InformedRRTstar");
    p.planner = planner->text;
    const double seed = numberField(obj, "seed");
    if (seed < 0.0 || seed >= 4294967295.0 || seed != std::floor(seed))
        throw std::runtime_error("seed: must be an integer in [0, 2^32 - 2]");
    p.seed = static_cast<std::uint32_t>(seed);
    p.timeLimit = numberField(obj, "time_limit", &p.timeLimit);
    if (p.timeLimit <= 0.0)
        throw std::runtime_error("time_limit: must be > 0 seconds");
    p.simplify = boolField(obj, "simplify", p.simplify);
    p.range = numberField(obj, "range", &p.range);
    if (p.range <= 0.0)
        throw std::runtime_error("range: must be > 0 metres");
    p.goalBias = numberField(obj, "goal_bias", &p.goalBias);
    if (p.goalBias < 0.0 || p.goalBias > 1.0)
        throw std::runtime_error("goal_bias: must be in [0, 1]");
    p.firstSolution = boolField(obj, "first_solution", p.firstSolution);
    p.motionResolution = numberField(obj, "motion_resolution", &p.motionResolution);
    if (!(p.motionResolution >= 0.0))
        throw std::runtime_error("motion_resolution: must be >= 0 metres (0: exact motion checks)");
    return p;
}

ob::PlannerPtr makePlanner(const Problem &p, const ob::SpaceInformationPtr &si)
{
    if (p.planner == "RRT")
    {
        auto planner = std::make_shared<og::RRT>(si);
        planner->setRange(p.range);
        planner->setGoalBias(p.goalBias);
        return planner;
    }
    if (p.planner == "RRTConnect")
    {
        auto planner = std::make_shared<og::RRTConnect>(si);
        planner->setRange(p.range);
        return planner;
    }
    if (p.planner == "RRTstar" || p.planner == "InformedRRTstar")
    {
        std::shared_ptr<og::RRTstar> planner;
        if (p.planner == "RRTstar")
            planner = std::make_shared<og::RRTstar>(si);
        else
            planner = std::make_shared<og::InformedRRTstar>(si);
        planner->setRange(p.range);
        planner->setGoalBias(p.goalBias);
        return planner;
    }
    throw std::runtime_error("planner: must be RRT, RRTConnect, RRTstar or InformedRRTstar, got \"" +
                             p.planner + "\"");
}

std::string run(const Problem &p)
{
    using Clock = std::chrono::steady_clock;
    const std::uint32_t omplSeed = p.seed + 1;

    // Seed first: everything random below takes its seed from the generator set here.
    ompl::msg::noOutputHandler();
    ompl::RNG::setSeed(omplSeed);
    ompl::msg::restorePreviousOutputHandler();

    auto space = std::make_shared<ob::RealVectorStateSpace>(2);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, p.bounds[0]);
    bounds.setLow(1, p.bounds[1]);
    bounds.setHigh(0, p.bounds[2]);
    bounds.setHigh(1, p.bounds[3]);
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto grid = std::make_shared<const DiskGrid>(p.bounds, p.disks);
    si->setStateValidityChecker(std::make_shared<DiskValidityChecker>(si, grid, p.cells));
    if (p.motionResolution > 0.0)
    {
        // OMPL's own DiscreteMotionValidator (what setup() installs): states every
        // motion_resolution metres along the motion, each checked exactly. The resolution is
        // a fraction of the space's largest extent, hence the division.
        const double extent = space->getMaximumExtent();
        si->setStateValidityCheckingResolution(extent > 0.0 ? std::min(1.0, p.motionResolution / extent) : 1.0);
    }
    else
        si->setMotionValidator(std::make_shared<DiskMotionValidator>(si, grid, p.cells));
    si->setup();

    ob::ScopedState<> start(space), goal(space);
    start[0] = p.start[0], start[1] = p.start[1];
    goal[0] = p.goal[0], goal[1] = p.goal[1];
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);
    auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
    if (p.firstSolution)  // any path satisfies an infinite threshold: RRTstar stops at its first
        objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
    pdef->setOptimizationObjective(objective);

    ob::PlannerPtr planner = makePlanner(p, si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(p.timeLimit);

    const double c0 = threadCpu();
    const auto t0 = Clock::now();
    const ob::PlannerStatus status = planner->solve(ptc);
    const auto t1 = Clock::now();
    const double cpuSolve = threadCpu() - c0;
    const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;

    double timeSimplify = 0.0, cpuSimplify = 0.0, length = std::numeric_limits<double>::infinity();
    std::string validAfter = "null";
    std::ostringstream path;
    std::size_t vertices = 0;
    if (exact)
    {
        og::PathGeometric solution(*pdef->getSolutionPath()->as<og::PathGeometric>());
        if (p.simplify)
        {
            og::PathSimplifier simplifier(si);  // no goal region: the goal is one state
            const double c2 = threadCpu();
            const auto t2 = Clock::now();
            const bool valid = simplifier.simplifyMax(solution);
            const auto t3 = Clock::now();
            cpuSimplify = threadCpu() - c2;
            timeSimplify = std::chrono::duration<double>(t3 - t2).count();
            validAfter = valid ? "true" : "false";
        }
        length = solution.length();
        vertices = solution.getStateCount();
        for (std::size_t k = 0; k < vertices; ++k)
        {
            const double *v = xy(solution.getState(k));
            path << (k ? "," : "") << "[" << jsonNumber(v[0]) << "," << jsonNumber(v[1]) << "]";
        }
    }
    ob::PlannerData data(si);
    planner->getPlannerData(data);

    const double timeSolve = std::chrono::duration<double>(t1 - t0).count();
    std::ostringstream out;
    out << "{\"id\":" << p.id << ",\"planner\":" << jsonString(p.planner) << ",\"seed\":" << p.seed
        << ",\"ompl_seed\":" << omplSeed << ",\"status\":" << jsonString(status.asString())
        << ",\"success\":" << (exact ? "true" : "false") << ",\"exact\":" << (exact ? "true" : "false")
        << ",\"time_solve\":" << jsonNumber(timeSolve) << ",\"time_simplify\":" << jsonNumber(timeSimplify)
        << ",\"time_total\":" << jsonNumber(timeSolve + timeSimplify) << ",\"cpu_solve\":" << jsonNumber(cpuSolve)
        << ",\"cpu_simplify\":" << jsonNumber(cpuSimplify) << ",\"length\":" << jsonNumber(length)
        << ",\"n_vertices\":" << vertices << ",\"tree_states\":" << data.numVertices()
        << ",\"simplified_valid\":" << validAfter << ",\"path\":[" << path.str() << "]"
        << ",\"grid_cell\":" << jsonNumber(grid->cellSize())
        << ",\"motion_resolution\":" << jsonNumber(p.motionResolution) << ",\"ompl_version\":\"" << omplVersion()
        << "\"}";
    return out.str();
}

int main(int argc, char **argv)
{
    return serveJsonLines(argc, argv, "mrrt_ompl_bench",
                          "usage: mrrt_ompl_bench [FILE|-]   (JSON problems, one per line; see the source)",
                          [](const Json &obj) { return run(readProblem(obj)); });
}

// mrrt_ompl_dubins: OMPL's RRTConnect in the Dubins car's state space (x, y, yaw; forward only,
// turning radius bounded) on mrrt's disk worlds and occupancy grids, the native anchor of pose benchmarks
// (python/mrrt/bench/ompl_dubins.py builds and drives it). The world, the input and the output
// are those of mrrt_ompl_bench.cpp, with poses for points.
//
// Build (the Python helper does this on demand and caches the binary):
//   g++ -O2 -std=c++17 mrrt_ompl_dubins.cpp -o mrrt_ompl_dubins $(pkg-config --cflags --libs ompl)
// with the `-L_link_dirs-NOTFOUND` that Debian's ompl.pc (1.5.2) emits dropped.
// Run:
//   mrrt_ompl_dubins [FILE]        problems from FILE, or from stdin when FILE is absent or "-"
//
// Input: one problem per line, a JSON object:
//   {"id": 0, "free_bounds": [x0, y0, x1, y1], "disks": [[cx, cy, r], ...],
//    "start": [x, y, yaw], "goal": [x, y, yaw], "turning_radius": 1.0, "seed": 0,
//    "time_limit": 1.0, "simplify": true, "range": 3.0, "motion_resolution": 0.03,
//    "pose_step": 0.02, "grid": null}
// `planner` may be given and must be "RRTConnect". `time_limit`, `simplify`, `range` (metres of
// Dubins length) and `pose_step` may be left out (defaults as above); `motion_resolution`
// (metres, > 0) is required. `grid` (cell_grid.h's gridField) adds an occupancy grid, its
// cells grown by the robot radius, beside the disks.
//
// Output: one JSON object per problem, in input order, flushed line by line:
//   {"id", "planner", "seed", "ompl_seed", "status", "success", "exact", "time_solve",
//    "time_simplify", "time_total", "cpu_solve", "cpu_simplify", "length", "n_vertices",
//    "simplified_valid", "poses": [[x, y, yaw], ...], "turning_radius", "motion_resolution",
//    "ompl_version"}
// `length` is the path's length in the Dubins space (the sum of the Dubins distances between
// its vertices, metres); `poses` are the path's vertices and, between consecutive ones, the
// states cutting their Dubins curve into equal parts of at most `pose_step` metres. Times as
// in mrrt_ompl_bench.cpp: solve() and simplifyMax() only. A line that cannot be read gives
// {"id": ..., "error": "..."} and the batch goes on.
//
// Collision model: a state is free when its position lies in free_bounds and in no disk's open
// interior (touching counts as free), exactly, through the grid of disk_grid.h, and, with a
// `grid`, in no grown cell (cell_grid.h: closer than the radius to no blocked square). A motion is
// checked by OMPL's DiscreteMotionValidator: states `motion_resolution` metres apart along the
// Dubins curve, each through that check (there is no exact test for a Dubins curve here).
//
// Seeds: as in mrrt_ompl_bench.cpp, each run re-seeds OMPL with `seed + 1` before it builds
// anything, so a run depends on its own seed only.

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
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

using Se2 = ob::SE2StateSpace::StateType;

class PoseValidityChecker : public ob::StateValidityChecker
{
public:
    PoseValidityChecker(const ob::SpaceInformationPtr &si, std::shared_ptr<const DiskGrid> grid,
                        std::shared_ptr<const CellGrid> cells)
      : ob::StateValidityChecker(si), grid_(std::move(grid)), cells_(std::move(cells))
    {
    }

    bool isValid(const ob::State *s) const override
    {
        const auto *p = s->as<Se2>();
        return grid_->pointFree(p->getX(), p->getY()) && !(cells_ && cells_->hits(p->getX(), p->getY()));
    }

private:
    std::shared_ptr<const DiskGrid> grid_;
    std::shared_ptr<const CellGrid> cells_;  // null without an occupancy grid
};

struct Problem
{
    std::string id = "null";  // echoed as JSON
    std::array<double, 4> bounds{};
    std::vector<Disk> disks;
    std::shared_ptr<const CellGrid> cells;  // null without an occupancy grid
    double start[3]{}, goal[3]{};  // x, y (metres), yaw (radians)
    double turningRadius = 1.0;    // metres
    std::uint32_t seed = 0;
    double timeLimit = 1.0;         // seconds
    bool simplify = true;
    double range = 3.0;             // metres of Dubins length: the longest edge RRTConnect adds
    double motionResolution = 0.0;  // metres between checked states along a motion
    double poseStep = 0.02;         // metres between output poses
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
    const auto s = numbersField(obj, "start", 3), g = numbersField(obj, "goal", 3);
    std::copy(s.begin(), s.end(), p.start);
    std::copy(g.begin(), g.end(), p.goal);
    const Json *planner = obj.find("planner");
    if (planner != nullptr && (planner->kind != Json::Kind::String || planner->text != "RRTConnect"))
        throw std::runtime_error("planner: must be RRTConnect");
    p.turningRadius = numberField(obj, "turning_radius");
    if (p.turningRadius <= 0.0)
        throw std::runtime_error("turning_radius: must be > 0 metres");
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
    p.motionResolution = numberField(obj, "motion_resolution");
    if (p.motionResolution <= 0.0)
        throw std::runtime_error("motion_resolution: must be > 0 metres");
    p.poseStep = numberField(obj, "pose_step", &p.poseStep);
    if (p.poseStep <= 0.0)
        throw std::runtime_error("pose_step: must be > 0 metres");
    return p;
}

void writePose(std::ostream &out, const ob::State *state, bool first)
{
    const auto *s = state->as<Se2>();
    out << (first ? "" : ",") << "[" << jsonNumber(s->getX()) << "," << jsonNumber(s->getY()) << ","
        << jsonNumber(s->getYaw()) << "]";
}

std::string run(const Problem &p)
{
    using Clock = std::chrono::steady_clock;
    const std::uint32_t omplSeed = p.seed + 1;

    // Seed first: everything random below takes its seed from the generator set here.
    ompl::msg::noOutputHandler();
    ompl::RNG::setSeed(omplSeed);
    ompl::msg::restorePreviousOutputHandler();

    auto space = std::make_shared<ob::DubinsStateSpace>(p.turningRadius);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, p.bounds[0]);
    bounds.setLow(1, p.bounds[1]);
    bounds.setHigh(0, p.bounds[2]);
    bounds.setHigh(1, p.bounds[3]);
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    auto grid = std::make_shared<const DiskGrid>(p.bounds, p.disks);
    si->setStateValidityChecker(std::make_shared<PoseValidityChecker>(si, grid, p.cells));
    // OMPL's DiscreteMotionValidator (what setup() installs) spaces its states by a fraction of
    // the space's largest extent, hence the division.
    const double extent = space->getMaximumExtent();
    si->setStateValidityCheckingResolution(extent > 0.0 ? std::min(1.0, p.motionResolution / extent) : 1.0);
    si->setup();

    ob::ScopedState<ob::DubinsStateSpace> start(space), goal(space);
    start->setXY(p.start[0], p.start[1]);
    start->setYaw(p.start[2]);
    goal->setXY(p.goal[0], p.goal[1]);
    goal->setYaw(p.goal[2]);
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));

    auto planner = std::make_shared<og::RRTConnect>(si);
    planner->setRange(p.range);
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
    std::ostringstream poses;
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
        // Each Dubins curve between consecutive vertices in equal parts of at most poseStep.
        ob::ScopedState<ob::DubinsStateSpace> work(space);
        writePose(poses, solution.getState(0), true);
        for (std::size_t i = 0; i + 1 < vertices; ++i)
        {
            const ob::State *a = solution.getState(i), *b = solution.getState(i + 1);
            const auto n = std::max(1.0, std::ceil(space->distance(a, b) / p.poseStep));
            for (double k = 1.0; k < n; k += 1.0)
            {
                space->interpolate(a, b, k / n, work.get());
                writePose(poses, work.get(), false);
            }
            writePose(poses, b, false);
        }
    }

    const double timeSolve = std::chrono::duration<double>(t1 - t0).count();
    std::ostringstream out;
    out << "{\"id\":" << p.id << ",\"planner\":\"RRTConnect\",\"seed\":" << p.seed
        << ",\"ompl_seed\":" << omplSeed << ",\"status\":" << jsonString(status.asString())
        << ",\"success\":" << (exact ? "true" : "false") << ",\"exact\":" << (exact ? "true" : "false")
        << ",\"time_solve\":" << jsonNumber(timeSolve) << ",\"time_simplify\":" << jsonNumber(timeSimplify)
        << ",\"time_total\":" << jsonNumber(timeSolve + timeSimplify) << ",\"cpu_solve\":" << jsonNumber(cpuSolve)
        << ",\"cpu_simplify\":" << jsonNumber(cpuSimplify) << ",\"length\":" << jsonNumber(length)
        << ",\"n_vertices\":" << vertices << ",\"simplified_valid\":" << validAfter << ",\"poses\":["
        << poses.str() << "],\"turning_radius\":" << jsonNumber(p.turningRadius)
        << ",\"motion_resolution\":" << jsonNumber(p.motionResolution) << ",\"ompl_version\":\"" << omplVersion()
        << "\"}";
    return out.str();
}

int main(int argc, char **argv)
{
    return serveJsonLines(argc, argv, "mrrt_ompl_dubins",
                          "usage: mrrt_ompl_dubins [FILE|-]   (JSON problems, one per line; see the source)",
                          [](const Json &obj) { return run(readProblem(obj)); });
}

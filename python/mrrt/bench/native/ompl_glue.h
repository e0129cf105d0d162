// What mrrt's two OMPL programs (mrrt_ompl_bench.cpp, mrrt_ompl_dubins.cpp) share around their
// planning: OMPL's version and messages, the thread's CPU clock, the `disks` field of a problem
// line, and the loop that reads problem lines and writes one answer line each.

#pragma once

#include <ompl/config.h>
#include <ompl/util/Console.h>

#include <time.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "disk_grid.h"
#include "json_lines.h"

inline std::string omplVersion()
{
    return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
           std::to_string(OMPL_PATCH_VERSION);
}

// CPU seconds of the calling thread: with the wall clock, tells how much of a run was lost to
// other processes on a busy machine.
inline double threadCpu()
{
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The `disks` field: a list of [cx, cy, r], each finite, r >= 0.
inline std::vector<Disk> disksField(const Json &obj)
{
    const Json *disks = obj.find("disks");
    if (disks == nullptr || disks->kind != Json::Kind::Array)
        throw std::runtime_error("disks: must be a list of [cx, cy, r]");
    std::vector<Disk> out;
    for (const auto &d : disks->items)
    {
        if (d.kind != Json::Kind::Array || d.items.size() != 3)
            throw std::runtime_error("disks: each disk must be [cx, cy, r]");
        for (const auto &v : d.items)
            if (v.kind != Json::Kind::Number || !std::isfinite(v.number))
                throw std::runtime_error("disks: each disk must be three finite numbers");
        Disk k{d.items[0].number, d.items[1].number, d.items[2].number};
        if (k.r < 0.0)
            throw std::runtime_error("disks: a radius must be >= 0");
        out.push_back(k);
    }
    return out;
}

// OMPL's messages go to stderr (its default handler prints info to stdout, which carries our
// results), warnings and errors only.
class StderrHandler : public ompl::msg::OutputHandler
{
public:
    void log(const std::string &text, ompl::msg::LogLevel level, const char *filename, int line) override
    {
        if (level >= ompl::msg::LOG_WARN)
            std::cerr << "ompl: " << text << " (" << filename << ":" << line << ")\n";
    }
};

// The program's main: `--help` prints `usage`, `--version` OMPL's version as JSON; otherwise
// every non-blank line of FILE (stdin when absent or "-") is a JSON problem, answered by
// `answer` on one flushed output line, or by {"id": ..., "error": "..."} when it throws, and
// the batch goes on.
inline int serveJsonLines(int argc, char **argv, const char *name, const char *usage,
                          const std::function<std::string(const Json &)> &answer)
{
    const std::string arg = argc > 1 ? argv[1] : "-";
    if (arg == "-h" || arg == "--help")
    {
        std::cout << usage << "\n";
        return 0;
    }
    if (arg == "--version")
    {
        std::cout << "{\"ompl_version\":\"" << omplVersion() << "\"}\n";
        return 0;
    }
    std::ifstream file;
    if (arg != "-")
    {
        file.open(arg);
        if (!file)
        {
            std::cerr << name << ": " << arg << ": cannot open\n";
            return 2;
        }
    }
    std::istream &in = arg == "-" ? std::cin : file;

    StderrHandler handler;
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    std::string line;
    while (std::getline(in, line))
    {
        if (line.find_first_not_of(" \t\r") == std::string::npos)
            continue;
        std::string id = "null";
        try
        {
            const Json obj = JsonReader(line).document();
            if (obj.kind == Json::Kind::Object)
                id = jsonEcho(obj.find("id"));
            std::cout << answer(obj) << "\n" << std::flush;
        }
        catch (const std::exception &e)
        {
            std::cout << "{\"id\":" << id << ",\"error\":" << jsonString(e.what()) << "}\n" << std::flush;
        }
    }
    return 0;
}

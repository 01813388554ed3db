// brickvox: the command-line tool. One subcommand per job.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "commands.h"

namespace {
const char* kUsage =
    "usage: brickvox <command> [options]\n"
    "\n"
    "commands:\n"
    "  voxelize   build the brickmap of a scene (glTF, OBJ or the built-in scene), report it,\n"
    "             optionally export it to .vdb and validate it against OpenVDB\n"
    "  trace      trace a picture of a scene through its brickmap (normals, shaded, ao, heat),\n"
    "             optionally checking every primary ray against brute force\n"
    "  bench      time builds per stage, CPU vs Vulkan, on the shared models and a crowd\n"
    "\n"
    "Run 'brickvox <command> --help' for the options of a command.\n";
}

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const std::string cmd = argv[1];
    int (*run)(int, char**) = cmd == "voxelize" ? bvxtool::runVoxelize : cmd == "trace" ? bvxtool::runTrace : cmd == "bench" ? bvxtool::runBench : nullptr;
    if (!run) {
        std::fprintf(stderr, "brickvox: unknown command '%s'\n\n%s", cmd.c_str(), kUsage);
        return 2;
    }
    // No exception leaves a command: one line naming it, exit status 2 (a bad request or a failed
    // build, as the commands' own errors). The commands check their limits first; this is the net.
    try {
        const int rc = run(argc, argv);
        // What went to stdout (the report, --json) must have reached it: a full disk or a closed
        // pipe is an error, not a success with half a report.
        if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
            std::fprintf(stderr, "brickvox %s: cannot write to standard output: %s\n", cmd.c_str(), std::strerror(errno));
            return rc == 0 ? 1 : rc;
        }
        return rc;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "brickvox %s: out of memory (the request is too large for this machine)\n", cmd.c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "brickvox %s: unexpected error: %s\n", cmd.c_str(), e.what());
    } catch (...) {
        std::fprintf(stderr, "brickvox %s: unexpected error (unknown exception)\n", cmd.c_str());
    }
    return 2;
}

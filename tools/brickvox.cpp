// brickvox: the command-line tool. One subcommand per job.
#include <cstdio>
#include <cstring>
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
    if (cmd == "voxelize") return bvxtool::runVoxelize(argc, argv);
    if (cmd == "trace") return bvxtool::runTrace(argc, argv);
    if (cmd == "bench") return bvxtool::runBench(argc, argv);
    std::fprintf(stderr, "brickvox: unknown command '%s'\n\n%s", cmd.c_str(), kUsage);
    return 2;
}

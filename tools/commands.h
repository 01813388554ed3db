#pragma once
namespace bvxtool {
// Each returns the process exit status: 0 success, 1 check failed, 2 bad usage or input.
int runVoxelize(int argc, char** argv);
int runTrace(int argc, char** argv);
int runBench(int argc, char** argv);
int runBenchScene(int argc, char** argv);  // bench --scene: brickvox against Embree, OpenVDB, a naive voxelizer
}

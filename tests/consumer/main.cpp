// Builds the brickmap of one triangle through the installed package and checks it.
#include <cstdio>

#include <brickvox/builder.h>
#include <brickvox/io.h>
#include <brickvox/vdb.h>

int main() {
    const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    bvx::MeshView v;
    v.positions = pos;
    v.vertexCount = 3;
    v.triangleCount = 1;
    auto b = bvx::Builder::create({});
    if (!b) return 1;
    if (bvx::Status s = (*b)->build({&v, 1}, bvx::GridSpec::fit(32)); !s) {
        std::fprintf(stderr, "%s\n", s.message().c_str());
        return 1;
    }
    auto vc = bvx::validateOccupancy((*b)->result());
    std::printf("bricks %zu, missed %llu, spurious %llu\n", (*b)->result().brickCount(),
                vc ? (unsigned long long)vc->missed : 99ull, vc ? (unsigned long long)vc->spurious : 99ull);
    return (*b)->result().brickCount() > 0 && vc && vc->missed == 0 && vc->spurious == 0 ? 0 : 1;
}

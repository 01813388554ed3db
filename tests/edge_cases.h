// Operands of the watertight test's edge function a*b - c*d (trace/intersect.h edgeFunction, and
// bvxEdgeFunction in brickvox_trace.glsl) where float rounding cancels: c*d within a few ulps of
// a*b, so the rounded products are often equal while the exact difference is not zero; and the
// exact sign, from double (a product of two floats is exact in double, and a double difference has
// the exact sign).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace bvxtest {

inline int exactEdgeSign(float a, float b, float c, float d) {
    const double e = double(a) * double(b) - double(c) * double(d);
    return e > 0 ? 1 : e < 0 ? -1 : 0;
}

// Random significands and signs, exponents in 2^[-20, 20] (products far from overflow and from the
// subnormals, where Dekker's product is exact); c random, d = a*b/c rounded and its neighbours,
// plus exact ties (c, d = a, b swapped or scaled by two) and zeros.
inline std::vector<std::array<float, 4>> edgeFunctionCases(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> sig(1.0, 2.0);
    std::uniform_int_distribution<int> expo(-20, 20), coin(0, 1);
    auto rnd = [&] { return float(std::ldexp(sig(rng), expo(rng))) * (coin(rng) ? 1.0f : -1.0f); };
    std::vector<std::array<float, 4>> cases;
    for (std::size_t i = 0; i < n; ++i) {
        const float a = rnd(), b = rnd(), c = rnd();
        const float d = float(double(a) * double(b) / double(c));
        cases.push_back({a, b, c, d});
        cases.push_back({a, b, c, std::nextafter(d, 2.0f * d)});
        cases.push_back({a, b, c, std::nextafter(d, 0.0f)});
        if (i % 16 == 0) {
            cases.push_back({a, b, b, a});                // exactly zero
            cases.push_back({a, b, 2.0f * a, 0.5f * b});  // exactly zero
            cases.push_back({a, 0.0f, c, 0.0f});
        }
    }
    return cases;
}

}  // namespace bvxtest

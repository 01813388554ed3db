// fdivRn(a, b): the IEEE-754 binary32 quotient a / b rounded to nearest, ties to even — exactly
// what C++ `a / b` on float gives (SSE/AVX, no fast-math) — computed with integer arithmetic.
// Vulkan only promises 2.5 ULP for float division (and implementations differ), so any decision
// that must be identical on the CPU and the GPU divides with this instead of '/'.
//
// Domain: every input. Normal and subnormal operands and results are exact (gradual underflow
// reproduced bit for bit: the result is built from its bits, never from float arithmetic); the
// sign is the xor of the signs; x/0 = ±inf, 0/0, inf/inf and NaN operands give a quiet NaN,
// x/inf = ±0, overflow rounds to ±inf. (A device that flushes denormals may still flush a
// subnormal operand before it gets here, or the subnormal result where the caller uses it: keep
// values that must match the CPU out of the subnormal range.)
//
// Method: both significands are normalised to 24 bits (ma, mb in [2^23, 2^24)); q = (ma << 39) / mb
// is an integer in (2^38, 2^40) that carries at least 15 bits below the last kept bit, and the
// remainder tells whether anything nonzero lies beyond them (the sticky bit). Rounding at the
// position the result exponent asks for (23 bits below the leading one for a normal result,
// fewer for a subnormal one) then follows the usual guard/sticky rule.
//
// Needs GL_EXT_shader_explicit_arithmetic_types_int64 (64-bit integer division). Cost: one
// 64-bit unsigned division and remainder plus ~30 integer operations.
#ifndef BVX_FDIV_GLSL
#define BVX_FDIV_GLSL
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

// Normalises the magnitude bits `m` (exponent + mantissa, nonzero, finite) of a float to a 24-bit
// significand with the hidden bit at 2^23; returns the biased exponent that goes with it
// (1 - shift for a subnormal input).
int bvxFdivUnpack(uint m, out uint sig) {
    int e = int(m >> 23u);
    sig = m & 0x007FFFFFu;
    if (e == 0) {
        int s = 23 - findMSB(sig);  // sig != 0: a subnormal input
        sig <<= uint(s);
        return 1 - s;
    }
    sig |= 0x00800000u;
    return e;
}

float fdivRn(float a, float b) {
    const uint ua = floatBitsToUint(a), ub = floatBitsToUint(b);
    const uint sign = (ua ^ ub) & 0x80000000u;
    const uint ma = ua & 0x7FFFFFFFu, mb = ub & 0x7FFFFFFFu;
    const uint INF = 0x7F800000u, QNAN = 0x7FC00000u;
    if (ma > INF || mb > INF) return uintBitsToFloat(QNAN);                      // NaN operand
    if (ma == INF) return uintBitsToFloat(mb == INF ? QNAN : (sign | INF));      // inf / x
    if (mb == INF) return uintBitsToFloat(sign);                                 // x / inf
    if (mb == 0u) return uintBitsToFloat(ma == 0u ? QNAN : (sign | INF));       // x / 0
    if (ma == 0u) return uintBitsToFloat(sign);                                  // 0 / x

    uint sa, sb;
    const int ea = bvxFdivUnpack(ma, sa), eb = bvxFdivUnpack(mb, sb);
    const uint64_t num = uint64_t(sa) << 39u;
    const uint64_t q = num / uint64_t(sb);                     // in (2^38, 2^40)
    const bool sticky = num - q * uint64_t(sb) != 0ul;
    // a / b = q * 2^(ea - eb - 39) (+ the sticky remainder); q's leading bit is 2^38 or 2^39.
    const int msb = q >= (uint64_t(1) << 39u) ? 39 : 38;
    const int biased = ea - eb + 127 + msb - 39;               // biased exponent of the result
    if (biased >= 255) return uintBitsToFloat(sign | INF);
    // Bits of q below the result's last mantissa bit: 15 or 16, more when the result is subnormal.
    const int shift = (msb - 23) + max(0, 1 - biased);
    if (shift > 41) return uintBitsToFloat(sign);               // below half the least subnormal
    const uint64_t mant = q >> uint(shift);
    const uint64_t rest = q - (mant << uint(shift));
    const uint64_t halfUlp = uint64_t(1) << uint(shift - 1);
    const bool up = rest > halfUlp || (rest == halfUlp && (sticky || (mant & 1ul) != 0ul));
    // Exponent field + significand: a carry out of the significand bumps the exponent (up to inf,
    // or from the largest subnormal to the least normal) by itself.
    const uint bits = (uint(max(biased, 1) - 1) << 23u) + uint(mant) + (up ? 1u : 0u);
    return uintBitsToFloat(sign | bits);
}

#endif

// Counter-based random numbers: every ray has its own stream keyed by (seed,
// ray index), so a result depends on the seed alone, never on how rays are
// shared among threads.
#ifndef MARSCHNER_TRACE_RANDOM_H
#define MARSCHNER_TRACE_RANDOM_H

#include <cmath>
#include <cstdint>

namespace marschner_trace {

// The SplitMix64 finaliser: a bijective mix of 64 bits.
inline uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

class RayRandom {
public:
    RayRandom(uint64_t seed, uint64_t ray) : key_(mix64(mix64(seed) ^ (ray * 0xd1b54a32d192ed03ULL))) {}
    explicit RayRandom(uint64_t key) : key_(key) {}

    // The key of a branch of this stream (0 reflected, 1 transmitted): a path's
    // draws then depend only on which branches led to it, never on the order in
    // which paths are followed or on which of them absorption ended.
    uint64_t branch_key(int branch) const
    {
        return mix64(key_ ^ (branch ? 0x8cb92ba72f3d8dd7ULL : 0x5851f42d4c957f2dULL));
    }

    // Uniform in (0, 1): the 53-bit value plus one half, never 0 or 1.
    double uniform()
    {
        uint64_t z = mix64(key_ + (++counter_) * 0x9e3779b97f4a7c15ULL);
        return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
    }

    // Two independent standard normals (Box-Muller).
    void gaussian_pair(double &a, double &b)
    {
        double r = std::sqrt(-2.0 * std::log(uniform()));
        double t = 6.283185307179586477 * uniform();
        a = r * std::cos(t);
        b = r * std::sin(t);
    }

private:
    uint64_t key_;
    uint64_t counter_ = 0;
};

} // namespace marschner_trace

#endif

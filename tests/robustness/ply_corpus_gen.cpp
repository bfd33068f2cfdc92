// ply_corpus_gen OUTDIR N: writes N files gen_NNN.ply from tests/fuzz/ply_generator.hpp,
// each from a fixed pseudo-random choice stream (seed = its number), for the CLI
// sandbox test. Mostly ordinary choices with a few odd ones, so that the files get
// deep into the data; the same files on every run and machine.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "ply_generator.hpp"

namespace {

std::uint64_t splitmix64(std::uint64_t& s) {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: ply_corpus_gen OUTDIR N\n");
        return 2;
    }
    const std::string dir = argv[1];
    const long n = std::strtol(argv[2], nullptr, 10);
    for (long i = 0; i < n; ++i) {
        std::uint64_t state = std::uint64_t(i) * 7919u + 1u;
        // 16..1039 choices; about one in four (a tenth for later files) is not zero
        const std::size_t length = 16 + std::size_t(splitmix64(state) % 1024);
        const std::uint64_t odd = i % 2 == 0 ? 4 : 10;
        std::vector<std::uint8_t> choices(length);
        for (auto& c : choices) {
            const std::uint64_t r = splitmix64(state);
            c = r % odd == 0 ? std::uint8_t(r >> 32) : std::uint8_t(0);
        }
        const std::string text = tframe_fuzz::generate_ply(choices.data(), choices.size());
        char name[32];
        std::snprintf(name, sizeof name, "/gen_%03ld.ply", i);
        std::ofstream out(dir + name, std::ios::binary);
        out.write(text.data(), std::streamsize(text.size()));
        if (!out) {
            std::fprintf(stderr, "ply_corpus_gen: cannot write %s%s\n", dir.c_str(), name);
            return 1;
        }
    }
    return 0;
}

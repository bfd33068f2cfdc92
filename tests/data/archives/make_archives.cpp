// tests/data/archives/make_archives.cpp - writes the sample archives of this directory
// (see README.md): each value of samples.hpp, in the portable binary archive (little and
// big endian) and JSON, named <value>.v<format version>.<le|be|json>.
//
//   g++ -std=c++20 -I include -I /usr/include/eigen3 -DEIGEN_MAX_ALIGN_BYTES=16 -DEIGEN_MAX_STATIC_ALIGN_BYTES=16 \
//       tests/data/archives/make_archives.cpp build/src/libtframe.a -ltbb -o /tmp/make_archives
//   /tmp/make_archives tests/data/archives
#include <fstream>
#include <iostream>
#include <string>

#include "samples.hpp"
#include "tframe/serialize.hpp"

namespace {
std::string dir;
template <class X>
void write(const std::string& name, const X& x) {
    const std::string stem = dir + "/" + name + ".v" + std::to_string(tframe::detail::kArchiveVersion);
    std::ofstream le(stem + ".le", std::ios::binary), be(stem + ".be", std::ios::binary), js(stem + ".json");
    tframe::save_binary(le, x, false);
    tframe::save_binary(be, x, true);
    tframe::save_json(js, x);
}
}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: make_archives DIR\n";
        return 2;
    }
    dir = argv[1];
    using namespace tframe::samples;
    write("frame", frame());
    write("moving_frame_double", moving_frame_double());
    write("moving_frame_float", moving_frame_float());
    write("moving_point", moving_point());
    write("points", points());
    write("moving_frames", moving_frames());
    write("frames", frames());
    write("named_frame", named_frame());
    write("named", named());
    return 0;
}

// libFuzzer target: the PLY reader on files built by the structure-aware generator
// (ply_generator.hpp), so that most inputs get past the header and into the data.
// Any input must end in a tframe::ply::Error or a successful read, never a crash,
// hang or huge allocation. The reader is called in read_all() only.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "ply_generator.hpp"
#include "tframe/ply.hpp"

namespace {

// The reader's whole call site: keep it as tests/fuzz/ply_fuzz.cpp reads.
void read_all(const std::string& text) {
    tframe::ply::PlyReader r("fuzz.ply", std::make_unique<std::istringstream>(text));
    tframe::ply::Chunk c;
    while (r.current_element()) r.read(c, 4096, 1 << 20);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text = tframe_fuzz::generate_ply(data, size);
    try {
        read_all(text);
    } catch (const tframe::ply::Error&) {
    }
    return 0;
}

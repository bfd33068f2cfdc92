// libFuzzer target: the PLY reader on arbitrary bytes. Any input must end in a
// tframe::ply::Error or a successful read, never a crash, hang or huge allocation.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "tframe/ply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        auto in = std::make_unique<std::istringstream>(std::string(reinterpret_cast<const char*>(data), size));
        tframe::ply::PlyReader r("fuzz.ply", std::move(in));
        tframe::ply::Chunk c;
        while (r.current_element()) r.read(c, 4096, 1 << 20);
    } catch (const tframe::ply::Error&) {
    }
    return 0;
}

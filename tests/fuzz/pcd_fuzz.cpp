// libFuzzer target: the PCD reader on arbitrary bytes (its corpus: the files PCL wrote,
// tests/data/pcd, in every DATA). Any input must end in a tframe::cloud::Error or a
// successful read, never a crash, hang or huge allocation.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <sstream>
#include <string>

#include "tframe/pcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        auto in = std::make_unique<std::istringstream>(std::string(reinterpret_cast<const char*>(data), size));
        tframe::pcd::PcdReader r("fuzz.pcd", std::move(in));
        tframe::cloud::Chunk c;
        while (r.current_element()) r.read(c, 4096, 1 << 20);
    } catch (const tframe::cloud::Error&) {
    }
    return 0;
}

// libFuzzer targets: the deserializers on arbitrary bytes, built twice, once for the
// portable binary archive and once for JSON (TFRAME_FUZZ_JSON). The first byte picks
// the type. Any input must end in an exception or a valid value, never a crash or an
// allocation the input does not justify.
#include <cereal/archives/json.hpp>
#include <cereal/archives/portable_binary.hpp>

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "tframe/serialize.hpp"

namespace {
template <class X>
void try_load(const std::string& bytes, bool json) {
    try {
        std::istringstream is(bytes);
        X x{};
        if (json)
            tframe::load_json(is, x);
        else
            tframe::load_binary(is, x);
    } catch (const std::exception&) {
    }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
#ifdef TFRAME_FUZZ_JSON
    const bool json = true;
#else
    const bool json = false;
#endif
    const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    switch ((data[0] >> 1) % 8) {
        case 0: try_load<tframe::Frame<double>>(bytes, json); break;
        case 1: try_load<tframe::MovingFrame<float>>(bytes, json); break;
        case 2: try_load<tframe::MovingPoint<double>>(bytes, json); break;
        case 3: try_load<tframe::Points<float>>(bytes, json); break;
        case 4: try_load<tframe::MovingPoints<double>>(bytes, json); break;
        case 5: try_load<tframe::FrameBatch<float>>(bytes, json); break;
        case 6: try_load<tframe::MovingFrameBatch<double>>(bytes, json); break;
        default: {
            try {
                std::istringstream is(bytes);
                tframe::Named<tframe::Frame<double>> n(tframe::Frame<double>(), "a", "b");
                if (json)
                    tframe::load_json(is, n);
                else
                    tframe::load_binary(is, n);
            } catch (const std::exception&) {
            }
        }
    }
    return 0;
}

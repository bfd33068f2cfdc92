// Must NOT compile: the subscripts do not chain (tests/CMakeLists.txt expects the
// static_assert's message in the compiler output).
#include <tframe/checked.hpp>

TFRAME_FRAME_TAG(World);
TFRAME_FRAME_TAG(Base);
TFRAME_FRAME_TAG(Tool);

int main() {
    using namespace tframe;
    const Typed<Frame<double>, Tool, Base> tb{Frame<double>()};
    const Typed<Frame<double>, Base, World> bw{Frame<double>()};
    const Typed<Frame<double>, Tool, World> tw{Frame<double>()};
    const Typed<Vec3<double>, Tool> p{Vec3<double>::Zero()};
    (void)tb, (void)bw, (void)tw, (void)p;
    auto bad = tb >> !bw;
    (void)bad;
}
